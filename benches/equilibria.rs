//! Speed of the conservative analysis (issue: conservative analysis):
//!
//!     cargo bench --bench equilibria [-- FILTER]
//!
//! Criterion group `equilibria` (medians in target/criterion/equilibria/BENCH/new/estimates.json):
//! - `folds`: the four folds eps_l(E), E = 100, 200, 300, 400, of the stable buckled family,
//!   found by continuation in eps from eps = 0.15 and located, from the known starts;
//! - `search`: the systematic search that provides those starts (four levels);
//! - `dop853_plain`, `dop853_variations`: DOP853 on the sleigh over t in [0, 10] without and
//!   with the variational equations; the number of steps is the benchmark's throughput
//!   (benchmark.json beside estimates.json), so time per step = median / steps.

use criterion::{Criterion, SamplingMode, Throughput, criterion_group, criterion_main};
use sleigh::models::two_link_sleigh::TwoLinkSleigh;
use sleigh_analysis::equilibria::{FamilyOptions, continue_equilibrium};
use sleigh_analysis::equilibria::{SearchOptions, find_equilibria};
use sleigh_analysis::integrate::{Integrator, Options};
use std::hint::black_box;
use std::time::Duration;

#[path = "support/config.rs"]
mod config;

const ENERGIES: [f64; 4] = [100.0, 200.0, 300.0, 400.0];

fn equilibria(c: &mut Criterion) {
    let mut m = TwoLinkSleigh::default();
    let starts: Vec<Vec<f64>> = ENERGIES
        .iter()
        .map(|&e| {
            let r = find_equilibria(&mut m, e, &SearchOptions::default()).expect("search");
            r.equilibria
                .iter()
                .find(|q| q.stable && q.state[0] > 0.0 && q.state[3] > 0.0)
                .expect("stable buckled")
                .state
                .clone()
        })
        .collect();
    let folds = |m: &mut TwoLinkSleigh| -> Vec<f64> {
        ENERGIES
            .iter()
            .zip(&starts)
            .flat_map(|(e, s)| {
                let b = continue_equilibrium(m, s, *e, "eps", &FamilyOptions::default().with_range(0.005, 0.28))
                    .expect("branch");
                b.special_points
                    .iter()
                    .filter(|p| p.kind.label() == "LP")
                    .map(|p| p.param)
                    .collect::<Vec<_>>()
            })
            .collect()
    };
    eprintln!(
        "equilibria/folds: eps_l(E) for E = 100, 200, 300, 400: {:?}",
        folds(&mut m)
    );

    let mut group = c.benchmark_group("equilibria");
    group.bench_function("folds", |b| b.iter(|| folds(&mut m)));
    // The search takes ~1.7 s: criterion's minimum of 10 samples of one call each (flat
    // sampling); the settings go back to the defaults for the integrator below.
    group.sample_size(10);
    group.sampling_mode(SamplingMode::Flat);
    group.measurement_time(Duration::from_secs(10));
    group.bench_function("search", |b| {
        b.iter(|| {
            for &e in &ENERGIES {
                black_box(find_equilibria(&mut m, e, &SearchOptions::default()).expect("search"));
            }
        })
    });
    group.sample_size(100);
    group.sampling_mode(SamplingMode::Auto);
    group.measurement_time(Duration::from_secs(3));

    let x0 = [20.0, 3.0, 0.5, 0.3];
    let opts = Options::with_tol(1e-10, 1e-12);
    let mut integ = Integrator::for_model(&m);
    let f = integ.flow(&m, 0.0, &x0, 10.0, &opts).expect("flow");
    group.throughput(Throughput::Elements(
        (f.stats.accepted_steps + f.stats.rejected_steps) as u64,
    ));
    group.bench_function("dop853_plain", |b| {
        b.iter(|| {
            integ
                .flow(&m, 0.0, black_box(&x0), 10.0, &opts)
                .expect("flow")
                .stats
                .accepted_steps
        })
    });
    let f = integ
        .flow_with_variations(&m, 0.0, &x0, 10.0, &opts, None)
        .expect("flow");
    group.throughput(Throughput::Elements(
        (f.stats.accepted_steps + f.stats.rejected_steps) as u64,
    ));
    group.bench_function("dop853_variations", |b| {
        b.iter(|| {
            integ
                .flow_with_variations(&m, 0.0, black_box(&x0), 10.0, &opts, None)
                .expect("flow")
                .stats
                .accepted_steps
        })
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = config::criterion();
    targets = equilibria
}
criterion_main!(benches);

//! Cost per step of the DOP853 integrator on 4-dimensional test models, with and without the
//! variational equations. Plain `std::time::Instant`, many repetitions, medians printed.
//!
//! Run: `cargo bench -p sleigh-analysis --bench integrator`.

#[path = "../tests/common/mod.rs"]
mod common;

use common::{Kepler, Linear};
use sleigh_analysis::integrate::{Integrator, Options};
use sleigh_generated::Model;
use std::hint::black_box;
use std::time::Instant;

const REPETITIONS: usize = 101;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn minimum(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

/// Median and minimum nanoseconds per accepted step of `run` (which returns the number of
/// accepted steps), and the number of steps. The minimum is the figure to trust on a busy
/// machine.
fn per_step(mut run: impl FnMut() -> usize) -> ([f64; 2], usize) {
    let steps = run(); // warm-up
    let samples: Vec<f64> = (0..REPETITIONS)
        .map(|_| {
            let start = Instant::now();
            let steps = black_box(run());
            start.elapsed().as_nanos() as f64 / steps as f64
        })
        .collect();
    ([median(samples.clone()), minimum(&samples)], steps)
}

fn rhs_cost<M: Model>(m: &M, x: &[f64]) -> (f64, f64) {
    let n = m.dim();
    let mut f = vec![0.0; n];
    let mut j = vec![0.0; n * n];
    let calls = 100_000;
    let rhs = median(
        (0..REPETITIONS / 4)
            .map(|_| {
                let start = Instant::now();
                for i in 0..calls {
                    m.rhs(i as f64 * 1e-6, black_box(x), &mut f);
                    black_box(&f);
                }
                start.elapsed().as_nanos() as f64 / calls as f64
            })
            .collect(),
    );
    let both = median(
        (0..REPETITIONS / 4)
            .map(|_| {
                let start = Instant::now();
                for i in 0..calls {
                    m.rhs_and_jacobian(i as f64 * 1e-6, black_box(x), &mut f, &mut j);
                    black_box(&j);
                }
                start.elapsed().as_nanos() as f64 / calls as f64
            })
            .collect(),
    );
    (rhs, both)
}

fn bench<M: Model>(name: &str, m: &M, x0: &[f64], t1: f64, param: usize) {
    let opts = Options::with_tol(1e-10, 1e-12);
    let mut integ = Integrator::for_model(m);
    let (plain, steps) = per_step(|| integ.flow(m, 0.0, x0, t1, &opts).map_or(1, |r| r.stats.accepted_steps));
    let (var, _) = per_step(|| {
        integ
            .flow_with_variations(m, 0.0, x0, t1, &opts, None)
            .map_or(1, |r| r.stats.accepted_steps)
    });
    let (var_p, _) = per_step(|| {
        integ
            .flow_with_variations(m, 0.0, x0, t1, &opts, Some(param))
            .map_or(1, |r| r.stats.accepted_steps)
    });
    let times: Vec<f64> = (1..=steps).map(|i| t1 * i as f64 / steps as f64).collect();
    let (dense, _) = per_step(|| {
        integ
            .sample(m, 0.0, x0, &times, &opts, |_, x| {
                black_box(x);
            })
            .map_or(1, |r| r.stats.accepted_steps)
    });
    let (rhs, rhs_jac) = rhs_cost(m, x0);
    println!("{name} ({steps} steps over t = {t1}, rtol 1e-10), ns per step, median (min):");
    println!("  model alone: rhs {rhs:.1} ns, rhs_and_jacobian {rhs_jac:.1} ns per call");
    let row = |what: &str, [med, min]: [f64; 2]| println!("  {what:<40} {med:8.1} ({min:.1})");
    row("state only", plain);
    row("state + monodromy Phi", var);
    row("state + Phi + dx/dp", var_p);
    row("state + dense output (1 sample/step)", dense);
}

fn main() {
    bench(
        "kepler, e = 0.5",
        &Kepler::new(1.0),
        &Kepler::pericentre(0.5),
        20.0 * std::f64::consts::PI,
        0,
    );
    bench(
        "linear 4x4, forced",
        &Linear::general4(),
        &[1.0, 0.5, -0.3, 0.1],
        200.0,
        1,
    );
}

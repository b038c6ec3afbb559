//! Speed of the conservative analysis (issue: conservative analysis):
//!
//!     cargo bench --bench equilibria
//!
//! The four folds eps_l(E), E = 100, 200, 300, 400, of the stable buckled family, found by
//! continuation in eps from eps = 0.15 and located; timed separately: the continuation and
//! location from the known start, and the systematic search that provides the starts. Also the
//! integrator's cost per step on the sleigh with and without variational equations.

#[path = "support/timing.rs"]
mod timing;

use sleigh::models::two_link_sleigh::TwoLinkSleigh;
use sleigh_analysis::equilibria::branch::{FamilyOptions, continue_equilibrium};
use sleigh_analysis::equilibria::family::FamilyParameter;
use sleigh_analysis::equilibria::search::{SearchOptions, find_equilibria};
use sleigh_analysis::integrate::{Integrator, Options};
use std::hint::black_box;
use std::time::Instant;

fn median_ms(runs: usize, mut f: impl FnMut()) -> f64 {
    f();
    let mut v: Vec<f64> = (0..runs)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let mut m = TwoLinkSleigh::default();
    let energies = [100.0, 200.0, 300.0, 400.0];
    let starts: Vec<Vec<f64>> = energies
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
    let mut folds = Vec::new();
    let continuation = median_ms(7, || {
        folds.clear();
        for (e, s) in energies.iter().zip(&starts) {
            let b = continue_equilibrium(
                &mut m,
                s,
                *e,
                FamilyParameter::Model(0),
                (0.005, 0.28),
                &FamilyOptions::default(),
            )
            .expect("branch");
            folds.extend(
                b.special_points
                    .iter()
                    .filter(|p| p.kind.label() == "LP")
                    .map(|p| p.param),
            );
        }
        black_box(&folds);
    });
    let search = median_ms(3, || {
        for &e in &energies {
            black_box(find_equilibria(&mut m, e, &SearchOptions::default()).expect("search"));
        }
    });
    println!("folds eps_l(E) for E = 100, 200, 300, 400: {folds:?}");
    println!("continuation in eps from 0.15 with the four folds located: {continuation:.2} ms (all four)");
    println!("systematic search for the starting equilibria (four levels): {search:.1} ms");

    let x0 = [20.0, 3.0, 0.5, 0.3];
    let opts = Options::with_tol(1e-10, 1e-12);
    let mut integ = Integrator::for_model(&m);
    let mut per_step = |variations: bool| {
        let mut steps = 0usize;
        let ms = median_ms(9, || {
            if variations {
                let f = integ
                    .flow_with_variations(&m, 0.0, &x0, 10.0, &opts, None)
                    .expect("flow");
                steps = f.stats.accepted_steps + f.stats.rejected_steps;
            } else {
                let f = integ.flow(&m, 0.0, &x0, 10.0, &opts).expect("flow");
                steps = f.stats.accepted_steps + f.stats.rejected_steps;
            }
        });
        ms * 1e6 / steps as f64
    };
    let plain = per_step(false);
    let var = per_step(true);
    println!("DOP853 on the two-link sleigh: {plain:.0} ns per step, {var:.0} ns per step with variational equations");
}

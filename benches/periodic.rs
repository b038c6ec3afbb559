//! Speed of the periodic-orbit analysis on the two-link sleigh (A = 1, c = 0.001, eps = 0.15):
//!
//!     cargo bench --bench periodic
//!
//! Prints medians (and minima, the figure to trust on a busy 2-core machine) of: one buckled
//! orbit by Newton shooting from a nearby guess (target 2 ms), the whole continuation of the
//! buckled family in Omega over [17, 27] with its special points located (target 0.05 s), and
//! the fold curve in (Omega, A) from the first fold across Omega in [17, 27] (target 0.4 s),
//! plus the cost of one map evaluation with its variational equations.

#[path = "support/timing.rs"]
mod timing;

use sleigh::models::two_link_sleigh::TwoLinkSleigh;
use sleigh_analysis::periodic::{
    CurveOptions, ExtendedKind, OrbitContinuationOptions, OrbitOptions, OrbitSpecialKind, Stroboscopic,
    continue_bifurcation, continue_orbit, find_orbit,
};
use sleigh_generated::Model;
use std::hint::black_box;
use std::time::Instant;

/// Median and minimum of `runs` timed calls, in milliseconds, after one warm-up call.
fn time_ms<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, f64) {
    black_box(f());
    let mut v: Vec<f64> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            black_box(f());
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    v.sort_by(f64::total_cmp);
    (v[v.len() / 2], v[0])
}

fn main() {
    let mut m = TwoLinkSleigh::default();
    let options = OrbitOptions::default();
    // The buckled orbit at Omega = 21 (converged once, from the simulated state).
    let Ok(orbit) = find_orbit(&m, &[23.0851, 20.3774, 2.6547, 1.8896], &options) else {
        eprintln!("the buckled orbit was not found; nothing to measure");
        return;
    };
    let guess: Vec<f64> = orbit.state0.iter().map(|x| x * (1.0 + 1e-3)).collect();

    let mut strobe = match Stroboscopic::new(&m, &options) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            return;
        }
    };
    let eval = timing::median_ns(21, 20, || {
        black_box(strobe.map_with_variations(&m, &orbit.state0, Some(6)).is_ok());
    });
    let eval_plain = timing::median_ns(21, 20, || {
        black_box(strobe.map_with_variations(&m, &orbit.state0, None).is_ok());
    });
    println!(
        "one map evaluation with variations: {:.0} us with the Omega sensitivity, {:.0} us without",
        eval / 1e3,
        eval_plain / 1e3
    );

    let (med, min) = time_ms(51, || find_orbit(&m, &guess, &options).map(|o| o.newton_iterations));
    let iterations = find_orbit(&m, &guess, &options).map_or(0, |o| o.newton_iterations);
    println!(
        "orbit from a guess 1e-3 off ({iterations} Newton steps): median {med:.3} ms, min {min:.3} ms (target 2 ms)"
    );

    let copts = OrbitContinuationOptions::default().with_range(17.0, 27.0);
    let (med, min) = time_ms(11, || {
        continue_orbit(&mut m, &orbit.state0, "Omega", &copts).map(|b| b.points.len())
    });
    let branch = continue_orbit(&mut m, &orbit.state0, "Omega", &copts);
    let (points, specials, runs) = branch.as_ref().map_or((0, 0, 0), |b| {
        (
            b.points.len(),
            b.special_points
                .iter()
                .filter(|s| s.kind != OrbitSpecialKind::EP)
                .count(),
            b.map_evaluations,
        )
    });
    println!(
        "Omega continuation over [17, 27] ({points} points, {specials} special points located, {runs} map runs): \
         median {med:.1} ms, min {min:.1} ms (target 50 ms)"
    );

    let Some(lp) = branch.ok().and_then(|b| {
        b.special(OrbitSpecialKind::LP)
            .min_by(|a, b| a.param.total_cmp(&b.param))
            .cloned()
    }) else {
        eprintln!("no fold found; no fold curve to measure");
        return;
    };
    let curve_options = CurveOptions::default().with_ranges((17.0, 27.0), (0.5, 1.5));
    let (med, min) = time_ms(5, || {
        continue_bifurcation(
            &mut m,
            &lp.state0,
            lp.param,
            ExtendedKind::Fold,
            "Omega",
            "A",
            &curve_options,
        )
        .map(|c| c.points.len())
    });
    let curve = continue_bifurcation(
        &mut m,
        &lp.state0,
        lp.param,
        ExtendedKind::Fold,
        "Omega",
        "A",
        &curve_options,
    );
    let (points, runs) = curve.as_ref().map_or((0, 0), |c| (c.points.len(), c.map_evaluations));
    println!(
        "fold curve in (Omega, A) from Omega = {:.4} across [17, 27] ({points} points, {runs} map runs): \
         median {med:.1} ms, min {min:.1} ms (target 400 ms)",
        lp.param
    );
    black_box(m.params());
}

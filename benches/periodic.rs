//! Speed of the periodic-orbit analysis on the two-link sleigh (A = 1, c = 0.001, eps = 0.15):
//!
//!     cargo bench --bench periodic [-- FILTER]
//!
//! Criterion group `periodic` (medians in target/criterion/periodic/BENCH/new/estimates.json):
//! - `map_plain`, `map_omega_sensitivity`: one stroboscopic map evaluation with its
//!   variational equations, without and with the sensitivity to Omega;
//! - `orbit`: one buckled orbit by Newton shooting from a guess 1e-3 off (target 2 ms);
//! - `omega_continuation`: the whole continuation of the buckled family in Omega over [17, 27]
//!   with its special points located (target 0.05 s);
//! - `omega_continuation_2_threads`: the same on two threads (the second side and half of the
//!   special points on a second copy of the model; the same branch, checked);
//! - `fold_curve`: the fold curve in (Omega, A) from the first fold across Omega in [17, 27]
//!   (target 0.4 s); `fold_curve_2_threads` the same with its two directions on two threads;
//! - `ns_curve`: the curve in (Omega, A) of a Neimark-Sacker point of the period-2 gait born at
//!   the flip, A in [0.5, 1.5].
//!
//!
//! Criterion group `cycle` (autonomous cycles, interpreted specs of tests/specs/):
//! - `vdp_cycle`: van der Pol's limit cycle at mu = 1 by single shooting from the state (0, 1.5)
//!   with the period from the first return; `vdp_cycle_4_segments` the same by multiple
//!   shooting over 4 segments;
//! - `hopf_continuation`: `lienard_fold.toml` from its subcritical H point at mu = 0 (located
//!   on the equilibrium branch first, outside the timing), the first cycle from the normal form
//!   and the branch over mu in [-0.5, 0.3] with its fold of cycles located.
//!
//! What each measured computation found (points, special points, map runs) is printed before
//! it is timed, so that a figure cannot silently come from a run that failed early.

use criterion::{Criterion, SamplingMode, criterion_group, criterion_main};
use sleigh::models::two_link_sleigh::TwoLinkSleigh;
use sleigh_analysis::continuation::Direction;
use sleigh_analysis::cycle::{
    CycleContinuationOptions, CycleOptions, HopfPoint, continue_cycle, cycle_from_hopf, find_cycle,
};
use sleigh_analysis::periodic::{
    BifurcationCurve, CurveKind, CurveOptions, CurveStart, OrbitContinuationOptions, OrbitOptions, OrbitSpecialKind,
    OrbitSpecialPoint, Stroboscopic, continue_bifurcation, continue_bifurcation_with_spare, continue_orbit,
    continue_orbit_with_spare, continue_period_doubled, find_orbit,
};
use sleigh_analysis::steady::{BranchOptions, SteadySpecialKind, continue_steady};
use std::hint::black_box;
use std::time::Duration;

#[path = "support/config.rs"]
mod config;

fn periodic(c: &mut Criterion) {
    let mut m = TwoLinkSleigh::default();
    let options = OrbitOptions::default();
    // The buckled orbit at Omega = 21, converged once from the simulated state.
    let orbit = find_orbit(&m, &[23.0851, 20.3774, 2.6547, 1.8896], &options).expect("the buckled orbit at Omega = 21");
    let guess: Vec<f64> = orbit.state0.iter().map(|x| x * (1.0 + 1e-3)).collect();

    let mut group = c.benchmark_group("periodic");
    let mut strobe = Stroboscopic::new(&m, &options).expect("stroboscopic map");
    group.bench_function("map_omega_sensitivity", |b| {
        b.iter(|| {
            strobe
                .map_with_variations(&m, black_box(&orbit.state0), Some(6))
                .is_ok()
        })
    });
    group.bench_function("map_plain", |b| {
        b.iter(|| strobe.map_with_variations(&m, black_box(&orbit.state0), None).is_ok())
    });

    let iterations = find_orbit(&m, &guess, &options)
        .expect("orbit from the perturbed guess")
        .newton_iterations;
    eprintln!("periodic/orbit: from a guess 1e-3 off, {iterations} Newton steps");
    group.bench_function("orbit", |b| {
        b.iter(|| {
            find_orbit(&m, black_box(&guess), &options)
                .expect("orbit")
                .newton_iterations
        })
    });

    let copts = OrbitContinuationOptions::default().with_range(17.0, 27.0);
    let branch = continue_orbit(&mut m, &orbit.state0, "Omega", &copts).expect("Omega branch");
    let specials: Vec<String> = branch
        .special_points
        .iter()
        .filter(|s| s.kind != OrbitSpecialKind::EP)
        .map(|s| format!("{:?} {:.6}", s.kind, s.param))
        .collect();
    eprintln!(
        "periodic/omega_continuation: over [17, 27], {} points, {} map runs, special points located: {}",
        branch.points.len(),
        branch.map_evaluations,
        specials.join(", ")
    );
    // A continuation takes ~0.1 s and a fold curve about as long: 20 samples of one call each
    // give a stable median in a few seconds.
    group.sample_size(20);
    group.sampling_mode(SamplingMode::Flat);
    group.measurement_time(Duration::from_secs(4));
    group.bench_function("omega_continuation", |b| {
        b.iter(|| {
            continue_orbit(&mut m, black_box(&orbit.state0), "Omega", &copts)
                .expect("Omega branch")
                .points
                .len()
        })
    });

    // The same on two threads (the backward side and half of the special points on a second
    // copy of the model): the same branch, bit for bit.
    let mut spare = TwoLinkSleigh::default();
    let two =
        continue_orbit_with_spare(&mut m, Some(&mut spare), &orbit.state0, "Omega", &copts).expect("Omega branch");
    assert_eq!(two, branch, "the branch on two threads differs from the one on one");
    group.bench_function("omega_continuation_2_threads", |b| {
        b.iter(|| {
            continue_orbit_with_spare(&mut m, Some(&mut spare), black_box(&orbit.state0), "Omega", &copts)
                .expect("Omega branch")
                .points
                .len()
        })
    });

    let lp = branch
        .special(OrbitSpecialKind::LP)
        .min_by(|a, b| a.param.total_cmp(&b.param))
        .cloned()
        .expect("a fold on the Omega branch");
    let curve_options = CurveOptions::default().with_ranges((17.0, 27.0), (0.5, 1.5));
    let curve = in_omega_and_a(&mut m, &lp, CurveKind::LP, &curve_options);
    eprintln!(
        "periodic/fold_curve: in (Omega, A) from Omega = {:.6} across [17, 27], {} points, {} map runs",
        lp.param,
        curve.points.len(),
        curve.map_evaluations
    );
    group.bench_function("fold_curve", |b| {
        b.iter(|| in_omega_and_a(&mut m, &lp, CurveKind::LP, &curve_options).points.len())
    });
    let lp_start = CurveStart {
        kind: CurveKind::LP,
        param: "Omega".into(),
        value: lp.param,
        state0: lp.state0.clone(),
    };
    let fold_on_two = |m: &mut TwoLinkSleigh, spare: &mut TwoLinkSleigh| {
        continue_bifurcation_with_spare(m, Some(spare), &lp_start, "A", &curve_options).expect("a curve in (Omega, A)")
    };
    assert_eq!(
        fold_on_two(&mut m, &mut spare),
        curve,
        "the fold curve on two threads differs"
    );
    group.bench_function("fold_curve_2_threads", |b| {
        b.iter(|| fold_on_two(&mut m, &mut spare).points.len())
    });

    // The period-2 gait born at the flip, and the curve of its NS point near Omega = 26.5057.
    let pd = branch
        .special(OrbitSpecialKind::PD)
        .next()
        .cloned()
        .expect("a flip on the Omega branch");
    let (_, doubled) = continue_period_doubled(&mut m, &branch, &pd, &copts, 1e-3).expect("period-2 branch");
    let ns = doubled
        .special(OrbitSpecialKind::NS)
        .max_by(|a, b| a.param.total_cmp(&b.param))
        .cloned()
        .expect("an NS point on the period-2 branch");
    let ns_options = CurveOptions::default()
        .with_orbit(OrbitOptions::default().with_periods(2))
        .with_ranges((17.0, 27.0), (0.5, 1.5));
    let curve = in_omega_and_a(&mut m, &ns, CurveKind::NS, &ns_options);
    eprintln!(
        "periodic/ns_curve: the period-2 gait's NS point at Omega = {:.6} in (Omega, A), A in [0.5, 1.5], {} points, {} map runs",
        ns.param,
        curve.points.len(),
        curve.map_evaluations
    );
    // About 0.2 s a curve: 10 samples.
    group.sample_size(10);
    group.bench_function("ns_curve", |b| {
        b.iter(|| in_omega_and_a(&mut m, &ns, CurveKind::NS, &ns_options).points.len())
    });
    group.finish();
}

/// The curve in (Omega, A) of the special point `start` of an Omega branch.
fn in_omega_and_a(
    m: &mut TwoLinkSleigh,
    start: &OrbitSpecialPoint,
    kind: CurveKind,
    options: &CurveOptions,
) -> BifurcationCurve {
    let start = CurveStart {
        kind,
        param: "Omega".into(),
        value: start.param,
        state0: start.state0.clone(),
    };
    continue_bifurcation(m, &start, "A", options).expect("a curve in (Omega, A)")
}

/// An interpreted spec of tests/specs/.
fn test_spec(name: &str) -> Box<dyn sleigh_generated::Model> {
    let path = format!("{}/tests/specs/{name}.toml", env!("CARGO_MANIFEST_DIR"));
    sleigh::source::load(&path).expect("a test spec").model
}

fn cycles(c: &mut Criterion) {
    let mut group = c.benchmark_group("cycle");
    let vdp = test_spec("van_der_pol");
    let options = CycleOptions::default();
    let cycle = find_cycle(&*vdp, &[0.0, 1.5], None, &options).expect("van der Pol's cycle");
    eprintln!(
        "cycle/vdp_cycle: period {:.12} after {} Newton steps, trivial multiplier defect {:.1e}",
        cycle.period, cycle.newton_iterations, cycle.floquet.trivial_defect
    );
    group.bench_function("vdp_cycle", |b| {
        b.iter(|| {
            find_cycle(&*vdp, black_box(&[0.0, 1.5]), None, &options)
                .expect("cycle")
                .period
        })
    });

    let multiple = options.clone().with_segments(4);
    group.bench_function("vdp_cycle_4_segments", |b| {
        b.iter(|| {
            find_cycle(&*vdp, black_box(&[0.0, 1.5]), None, &multiple)
                .expect("cycle")
                .period
        })
    });

    let mut m = test_spec("lienard_fold");
    let equilibria =
        continue_steady(&mut *m, &[0.0, 0.0], 0, (-0.5, 0.3), &BranchOptions::default()).expect("equilibria");
    let h = equilibria
        .special_points
        .iter()
        .find(|s| s.kind == SteadySpecialKind::H)
        .expect("an H point");
    let data = h.hopf.as_ref().expect("its normal form");
    let hopf = HopfPoint {
        state: h.state.clone(),
        param: 0,
        value: h.param,
        omega: data.frequency,
        l1: *data.lyapunov.as_ref().expect("l1"),
    };
    let mut copts = CycleContinuationOptions::default().with_range(-0.5, 0.3);
    copts.continuation.direction = Direction::Backward;
    let mut run = || {
        let start = cycle_from_hopf(&mut *m, &hopf, 0.01, &copts.cycle).expect("the first cycle");
        continue_cycle(&mut *m, &start.cycle, 0, &copts).expect("the cycle branch")
    };
    let branch = run();
    let specials: Vec<String> = branch
        .special_points
        .iter()
        .filter(|s| s.kind != OrbitSpecialKind::EP)
        .map(|s| format!("{:?} {:.6}", s.kind, s.point.param))
        .collect();
    eprintln!(
        "cycle/hopf_continuation: {} points, {} variational runs, special points: {}",
        branch.points.len(),
        branch.evaluations,
        specials.join(", ")
    );
    // About 0.2 s a run: 20 samples of one call.
    group.sample_size(20);
    group.sampling_mode(SamplingMode::Flat);
    group.measurement_time(Duration::from_secs(5));
    group.bench_function("hopf_continuation", |b| b.iter(|| run().points.len()));
    group.finish();
}

criterion_group! {
    name = benches;
    config = config::criterion();
    targets = periodic, cycles
}
criterion_main!(benches);

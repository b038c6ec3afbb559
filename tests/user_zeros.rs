//! User zeros (AUTO's `UZ`) on the two-link sleigh's turning gait, against independent
//! computations: a zero of the parameter or of a state component against Newton shooting at
//! that value, a zero of the mean speed and of the heading change against bisection in the
//! parameter on orbits of fixed parameter; the slip boundary `friction_utilisation = 1`
//! continued in (Omega, A), each of its points re-evaluated by shooting at its parameters; and
//! the command line's refusals.
//!
//! Run with `--nocapture` to see the numbers.

mod common;

use common::sleigh;
use sleigh::models::two_link_sleigh::TwoLinkSleigh;
use sleigh_analysis::periodic::{
    CurveOptions, OrbitBranch, OrbitContinuationOptions, OrbitOptions, OrbitSpecialKind, OrbitSpecialPoint,
    OrbitSummary, SummaryOptions, UserZero, ZeroStart, continue_orbit, continue_zero, find_orbit, locate_user_zeros,
    parse_zero, summarize,
};
use sleigh_generated::Model;

const A: usize = 5;
const OMEGA: usize = 6;
/// The turning gait at Omega = 21.
const TURNING: [f64; 4] = [23.0852, 20.3774, 2.6547, 1.8896];

fn zero(m: &TwoLinkSleigh, text: &str, limit: Option<f64>) -> UserZero {
    parse_zero(m.info(), text, 1.0, limit, "--zero").unwrap_or_else(|e| panic!("{e}"))
}

/// The turning gait's branch in Omega over `range`, with the zeros of `zeros` located.
fn branch(m: &mut TwoLinkSleigh, range: (f64, f64), zeros: &[UserZero]) -> (OrbitBranch, OrbitContinuationOptions) {
    let options = OrbitContinuationOptions::default().with_range(range.0, range.1);
    let mut b = continue_orbit(m, &TURNING, "Omega", &options).unwrap_or_else(|e| panic!("{e}"));
    locate_user_zeros(m, &mut b, zeros, &options, &SummaryOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    (b, options)
}

fn zeros_of(b: &OrbitBranch, i: usize) -> Vec<&OrbitSpecialPoint> {
    let found: Vec<_> = b.special(OrbitSpecialKind::UZ(i)).collect();
    assert!(found.iter().all(|s| s.located), "{found:?}");
    found
}

/// `f` of the summary of the orbit at Omega = `omega`, by shooting from `guess` (updated to
/// the orbit).
fn at_omega(m: &mut TwoLinkSleigh, omega: f64, guess: &mut Vec<f64>, f: &dyn Fn(&OrbitSummary) -> f64) -> f64 {
    m.set_param(OMEGA, omega);
    let o = find_orbit(&*m, guess, &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    guess.clone_from(&o.state0);
    f(&summarize(&*m, &o, &SummaryOptions::default()).unwrap_or_else(|e| panic!("{e}")))
}

/// The state of the branch point nearest to `omega` (a guess for shooting there that does not
/// come from the located zero).
fn nearest(b: &OrbitBranch, omega: f64) -> Vec<f64> {
    b.points
        .iter()
        .min_by(|x, y| (x.param - omega).abs().total_cmp(&(y.param - omega).abs()))
        .map(|q| q.state0.clone())
        .unwrap_or_default()
}

/// `|a - b|_inf / max(1, |b|_inf)`. Both states are Newton solutions of `P(x) = x` to the
/// residual `1e-11` (the location's corrector, the shooting), and `(Phi - I)^-1` amplifies a
/// residual into the state by up to `1 / (1 - mu)`, about 30 for the multiplier 0.966 of these
/// orbits: two correct solutions differ by some `1e-10` in a state of size 24, `5e-12` of it.
fn relative_gap(a: &[f64], b: &[f64]) -> f64 {
    let size = b.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max) / size
}

#[test]
fn a_zero_of_the_parameter_or_of_a_state_is_the_orbit_there() {
    let mut m = TwoLinkSleigh::default();
    let zeros = [zero(&m, "param=22", None), zero(&m, "w1=20.5", None)];
    let (b, _) = branch(&mut m, (20.0, 23.0), &zeros);
    let param = zeros_of(&b, 0);
    let state = zeros_of(&b, 1);
    assert_eq!(param.len(), 1, "{:?}", b.special_points);
    // w1 rises through 20.5 and falls back over the window.
    assert_eq!(state.len(), 2, "{:?}", b.special_points);
    // Newton shooting at Omega = 22 from the nearest point of the branch, not from the zero.
    let p = param[0];
    assert!((p.param - 22.0).abs() < 1e-12, "{}", p.param);
    let near = nearest(&b, 22.0);
    m.set_param(OMEGA, 22.0);
    let direct = find_orbit(&m, &near, &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let gap = relative_gap(&p.state0, &direct.state0);
    println!("UZ param = 22: |x - x_Newton| / |x| = {gap:.1e}");
    assert!(gap < 1e-10, "{:?} against {:?}", p.state0, direct.state0);
    // Each zero of w1 is an orbit (a fixed point of the map at its Omega) with w1 = 20.5.
    for s in state {
        assert!((s.state0[1] - 20.5).abs() < 1e-10, "{:?}", s.state0);
        m.set_param(OMEGA, s.param);
        let direct = find_orbit(&m, &nearest(&b, s.param), &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        let gap = relative_gap(&s.state0, &direct.state0);
        println!(
            "UZ w1 = 20.5 at Omega = {:.12}: |x - x_Newton| / |x| = {gap:.1e}",
            s.param
        );
        assert!(gap < 1e-10);
    }
}

#[test]
fn zeros_of_the_speed_and_the_heading_change_agree_with_bisection() {
    let mut m = TwoLinkSleigh::default();
    let (speed, heading) = (20.0, 7.0);
    let zeros = [
        zero(&m, &format!("mean_speed={speed}"), None),
        zero(&m, &format!("heading_change={heading}"), None),
    ];
    let (b, _) = branch(&mut m, (20.5, 22.5), &zeros);
    let observe = |which: usize| {
        move |s: &OrbitSummary| {
            let o = &s.observables;
            if which == 0 {
                o.mean_speed.unwrap_or(f64::NAN) - speed
            } else {
                o.heading_change.unwrap_or(f64::NAN) - heading
            }
        }
    };
    for (i, name) in ["mean_speed", "heading_change"].iter().enumerate() {
        let found = zeros_of(&b, i);
        assert_eq!(found.len(), 1, "{name}: {:?}", b.special_points);
        let uz = found[0];
        // Bisection in Omega over the step of the branch that holds the zero, on orbits
        // shot at fixed Omega: no arclength, no Illinois.
        let (mut lo, mut hi) = (uz.param - 0.05, uz.param + 0.05);
        let mut guess = uz.state0.clone();
        let f = observe(i);
        let f_lo = at_omega(&mut m, lo, &mut guess, &f);
        let f_hi = at_omega(&mut m, hi, &mut guess, &f);
        assert!(f_lo * f_hi < 0.0, "{name}: no bracket {f_lo} {f_hi}");
        while hi - lo > 1e-11 {
            let mid = 0.5 * (lo + hi);
            let f_mid = at_omega(&mut m, mid, &mut guess, &f);
            if (f_mid < 0.0) == (f_lo < 0.0) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let bisected = 0.5 * (lo + hi);
        println!("UZ {name}: Omega = {:.12}, bisection {bisected:.12}", uz.param);
        assert!(
            (uz.param - bisected).abs() < 1e-9,
            "{name}: {} against {bisected}",
            uz.param
        );
    }
}

/// The slip boundary of the turning gait: `max |lambda| = mu N` with `mu N = 110` crosses the
/// stable branch at A = 1 at Omega = 21.57 (the gait slips above it, up to the fold); followed
/// in (Omega, A), every point is an orbit whose utilisation, re-evaluated by shooting at its
/// parameters, is 1 to 1e-8.
#[test]
fn the_slip_boundary_is_a_curve_of_orbits_at_the_friction_limit() {
    let mut m = TwoLinkSleigh::default();
    let limit = 110.0;
    let z = zero(&m, "friction_utilisation=1", Some(limit));
    let (b, options) = branch(&mut m, (20.5, 24.0), std::slice::from_ref(&z));
    let found = zeros_of(&b, 0);
    assert_eq!(found.len(), 1, "{:?}", b.special_points);
    let start = ZeroStart::at(&b, found[0]).unwrap_or_else(|e| panic!("{e}"));
    let curve_options = CurveOptions::default()
        .with_orbit(options.orbit.clone())
        .with_ranges((17.0, 27.0), (0.5, 1.5));
    let summary = SummaryOptions::default();
    let curve = continue_zero(&mut m, &start, "A", &z, &curve_options, &summary).unwrap_or_else(|e| panic!("{e}"));
    println!(
        "slip boundary mu N = {limit}: {} points, ends {:?}",
        curve.points.len(),
        curve
            .ends
            .iter()
            .map(|e| (e.param, e.param2, e.note.clone()))
            .collect::<Vec<_>>()
    );
    assert!(curve.points.len() > 5);
    // The curve passes through both zeros of the branch at A = 1.
    for s in &found {
        let nearest = curve
            .points
            .iter()
            .map(|p| (p.param - s.param).hypot(p.param2 - 1.0))
            .fold(f64::INFINITY, f64::min);
        assert!(nearest < 0.5, "the curve misses the zero at Omega = {}", s.param);
    }
    let mut worst: f64 = 0.0;
    for p in curve.points.iter().step_by(3) {
        m.set_param(OMEGA, p.param);
        m.set_param(A, p.param2);
        let o = find_orbit(&m, &p.state0, &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        let s = summarize(&m, &o, &summary).unwrap_or_else(|e| panic!("{e}"));
        let utilisation = s.observables.constraint_force_max[0].max_abs / limit;
        worst = worst.max((utilisation - 1.0).abs());
        assert!((p.observable - 1.0).abs() < 1e-8, "{p:?}");
    }
    let lowest = curve.points.iter().map(|p| p.param2).fold(f64::INFINITY, f64::min);
    println!("re-evaluated by shooting: largest |utilisation - 1| = {worst:.1e}; lowest A on the curve {lowest:.6}");
    assert!(worst < 1e-8, "{worst}");
}

#[test]
fn a_bad_zero_name_is_refused_with_the_names_there_are() {
    let base = [
        "two_link_sleigh",
        "--guess",
        "23.0852,20.3774,2.6547,1.8896",
        "--param",
        "Omega",
        "--range",
        "20:22",
    ];
    let mut args = vec!["continue-orbit"];
    args.extend(base);
    args.extend(["--zero", "top_speed=1"]);
    let (code, _, err) = sleigh(&args);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("top_speed") && err.contains("mean_speed") && err.contains("constraint_force_max.knife_edge"),
        "{err}"
    );
    // The friction utilisation needs the friction limit.
    let mut args = vec!["continue-zero"];
    args.extend(base);
    args.extend([
        "--param2",
        "A",
        "--range2",
        "0.5:1.5",
        "--zero",
        "friction_utilisation=1",
    ]);
    let (code, _, err) = sleigh(&args);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--friction"), "{err}");
    // A value that is not a number, and a zero the branch does not reach (exit code 1).
    args.pop();
    args.push("mean_speed=fast");
    let (code, _, err) = sleigh(&args);
    assert_eq!(code, 2, "{err}");
    args.pop();
    args.push("mean_speed=1000");
    let (code, _, err) = sleigh(&args);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("nothing to follow"), "{err}");
}

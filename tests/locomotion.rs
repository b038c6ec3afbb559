//! The gait observables of the two-link sleigh's orbits against independent computations: the
//! net displacement and turning radius against a direct simulation of the reduced state with
//! its group coordinates, the input power against the model's own power function and the
//! energy balance of a periodic orbit, the mirror pair of turning gaits, the straight gait; and
//! an orbit's own fold state accepted by shooting (so branches chain from the command line), a
//! branch point located to the accuracy of a fold, a fold curve without a spurious cusp at its
//! start, and the command line's observables, weight, `--segments`, `--special` and
//! `--max-points`.
//!
//! Run with `--nocapture` to see the numbers.

mod common;

use common::sleigh;
use sleigh::models::two_link_sleigh::TwoLinkSleigh;
use sleigh_analysis::integrate::{Integrator, Options};
use sleigh_analysis::periodic::{
    CurveOptions, CurveSpecialKind, GaitObservables, Orbit, OrbitContinuationOptions, OrbitOptions, OrbitSpecialKind,
    SummaryOptions, continue_bifurcation_from, continue_orbit, find_orbit, find_orbit_multiple, orbit_path, summarize,
};
use sleigh_analysis::reconstruct::Reconstructed;
use sleigh_generated::{Model, Parts};
use std::f64::consts::PI;

const OMEGA: usize = 6;

fn simulate(m: &TwoLinkSleigh, x0: &[f64], periods: usize) -> Vec<f64> {
    let t = 2.0 * PI / m.params()[OMEGA];
    let mut integ = Integrator::for_model(m);
    let run = integ
        .flow(m, 0.0, x0, periods as f64 * t, &Options::with_tol(1e-10, 1e-12))
        .unwrap_or_else(|e| panic!("{e}"));
    run.x
}

/// The buckled (turning) gait at the defaults, from a buckled start settled for 600 periods.
fn buckled(m: &TwoLinkSleigh) -> Orbit {
    let eps: f64 = 0.15;
    let (m1, m2, b, a, d) = (eps, 1.0 - eps, eps, 2.0 * eps, 1.0 - eps);
    let delta = (-(m1 * b + m2 * a) / (m2 * d)).acos();
    let x = simulate(m, &[25.8, 3.0, 0.0, delta], 600);
    find_orbit(m, &x, &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn observables(m: &TwoLinkSleigh, o: &Orbit) -> GaitObservables {
    summarize(m, o, &SummaryOptions::default())
        .unwrap_or_else(|e| panic!("{e}"))
        .observables
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs())
}

#[test]
fn displacement_and_radius_match_a_direct_simulation() {
    let m = TwoLinkSleigh::default();
    let o = buckled(&m);
    let obs = observables(&m, &o);
    println!("buckled gait: {obs:?}");
    // The reduced state with (x, y, theta), integrated over three periods on its own at another
    // tolerance; the contact point (px, py) = (x, y).
    let system = Reconstructed::new(TwoLinkSleigh::default());
    let mut integ = Integrator::for_model(&system);
    let mut y = o.state0.clone();
    y.extend_from_slice(&[0.0, 0.0, 0.0]);
    let mut points = vec![[0.0, 0.0]];
    let mut headings = vec![0.0];
    for k in 1..=3 {
        let run = integ
            .flow(&system, 0.0, &y, k as f64 * o.period, &Options::with_tol(1e-13, 1e-13))
            .unwrap_or_else(|e| panic!("{e}"));
        points.push([run.x[4], run.x[5]]);
        headings.push(run.x[6]);
    }
    let dist = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
    let d = obs.net_displacement.unwrap_or(f64::NAN);
    println!(
        "net displacement {d:.12} against the simulation {:.12}",
        dist(points[0], points[1])
    );
    assert!(rel(d, dist(points[0], points[1])) < 1e-8);
    // Every period is the first moved rigidly: the same chord, the same heading change.
    assert!(rel(d, dist(points[1], points[2])) < 1e-8 && rel(d, dist(points[2], points[3])) < 1e-8);
    let dtheta = obs.heading_change.unwrap_or(f64::NAN);
    assert!(rel(dtheta, headings[1]) < 1e-8, "{dtheta} vs {}", headings[1]);
    // The stroboscopic points lie on one circle: its circumradius from three of them.
    let (a, b, c) = (
        dist(points[0], points[1]),
        dist(points[1], points[2]),
        dist(points[0], points[2]),
    );
    let area2 = ((points[1][0] - points[0][0]) * (points[2][1] - points[0][1])
        - (points[2][0] - points[0][0]) * (points[1][1] - points[0][1]))
        .abs();
    let circumradius = a * b * c / (2.0 * area2);
    let chord_radius = d / (2.0 * (0.5 * dtheta).sin().abs());
    println!("chord radius {chord_radius:.10}, circumradius of the simulated points {circumradius:.10}");
    assert!(rel(chord_radius, circumradius) < 1e-7);
    // The averaged motion is slower than the contact point itself (it wiggles).
    let r = obs.turning_radius.unwrap_or(f64::NAN);
    let (v, vf) = (
        obs.mean_speed.unwrap_or(f64::NAN),
        obs.forward_speed.unwrap_or(f64::NAN),
    );
    println!("turning radius {r:.10}, forward speed {vf:.10}, mean speed {v:.10}");
    assert!(vf > 0.0 && vf <= v, "forward {vf}, mean {v}");
    assert!(rel(vf, r * dtheta.abs() / o.period) < 1e-14);
}

/// The same gait cut at another section time: the stroboscopic points (and the chord between
/// them) move, the gait does not.
#[test]
fn the_observables_do_not_depend_on_the_section_time() {
    let m = TwoLinkSleigh::default();
    let o = buckled(&m);
    let t0 = o.period / 3.0;
    let path = orbit_path(&m, &o, 1, 3, &Options::with_tol(1e-13, 1e-13)).unwrap_or_else(|e| panic!("{e}"));
    let shifted =
        find_orbit(&m, &path.state[1], &OrbitOptions::default().with_t0(t0)).unwrap_or_else(|e| panic!("{e}"));
    let (a, b) = (observables(&m, &o), observables(&m, &shifted));
    println!("section 0: {a:?}\nsection T/3: {b:?}");
    let get = |v: Option<f64>| v.unwrap_or(f64::NAN);
    assert!(
        rel(get(a.net_displacement), get(b.net_displacement)) > 1e-3,
        "the chord moves"
    );
    for (x, y) in [
        (a.turning_radius, b.turning_radius),
        (a.forward_speed, b.forward_speed),
        (a.mean_speed, b.mean_speed),
        (a.heading_change, b.heading_change),
        (Some(a.mean_input_power), Some(b.mean_input_power)),
    ] {
        assert!(rel(get(x), get(y)) < 1e-9, "{x:?} vs {y:?}");
    }
}

#[test]
fn input_power_is_the_forcing_power_and_balances_the_dissipation() {
    let mut m = TwoLinkSleigh::default();
    let o = buckled(&m);
    let obs = observables(&m, &o);
    // Means over the same 256 samples of the model's power with some parts only.
    let path = orbit_path(&m, &o, 1, 256, &Options::with_tol(1e-12, 1e-12)).unwrap_or_else(|e| panic!("{e}"));
    let mut mean_power = |parts: Parts| {
        m.set_parts(parts);
        let s: f64 = path.t[..256].iter().zip(&path.state).map(|(t, x)| m.power(*t, x)).sum();
        s / 256.0
    };
    let forcing = mean_power(Parts {
        dissipation: false,
        forcing: true,
    });
    let dissipation = mean_power(Parts {
        dissipation: true,
        forcing: false,
    });
    let all = mean_power(Parts::ALL);
    println!(
        "mean input power {:.12}, the model's forcing power {forcing:.12}, dissipation {dissipation:.12}, total {all:.3e}",
        obs.mean_input_power
    );
    assert!(obs.mean_input_power > 0.0);
    assert!(rel(obs.mean_input_power, forcing) < 1e-12);
    // The energy returns after a period: what the forcing puts in, the damping takes out.
    assert!(rel(obs.mean_input_power, -dissipation) < 1e-8);
    let cot = obs.cost_of_transport(2.0).unwrap_or(f64::NAN);
    assert!(
        rel(
            cot,
            obs.mean_input_power / (2.0 * obs.forward_speed.unwrap_or(f64::NAN))
        ) < 1e-15
    );
}

/// The reflection (u, w1, w2, delta) -> (u, -w1, -w2, -delta) with the half-period shift of the
/// forcing A sin(Omega t) maps the buckled gait onto its mirror image.
#[test]
fn the_mirror_turning_gaits_have_opposite_heading_change_and_equal_speed() {
    let m = TwoLinkSleigh::default();
    let o = buckled(&m);
    let path = orbit_path(&m, &o, 1, 2, &Options::with_tol(1e-13, 1e-13)).unwrap_or_else(|e| panic!("{e}"));
    let half = &path.state[1];
    let guess = [half[0], -half[1], -half[2], -half[3]];
    let mirror = find_orbit(&m, &guess, &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let (a, b) = (observables(&m, &o), observables(&m, &mirror));
    println!("turning gait {a:?}\nmirror {b:?}");
    let get = |v: Option<f64>| v.unwrap_or(f64::NAN);
    assert!(get(a.heading_change).abs() > 1.0);
    assert!(rel(get(a.heading_change), -get(b.heading_change)) < 1e-9);
    // Not the net displacement: the mirror image is cut half a period later, and the chord
    // between stroboscopic points of a turning gait depends on where it is cut.
    for (x, y) in [
        (a.mean_speed, b.mean_speed),
        (a.forward_speed, b.forward_speed),
        (a.turning_radius, b.turning_radius),
        (Some(a.mean_input_power), Some(b.mean_input_power)),
        (a.cost_of_transport(1.0), b.cost_of_transport(1.0)),
    ] {
        assert!(rel(get(x), get(y)) < 1e-9, "{x:?} vs {y:?}");
    }
}

#[test]
fn the_straight_gait_does_not_turn() {
    let m = TwoLinkSleigh::default();
    let x = simulate(&m, &[0.5, 0.0, 0.0, 0.0], 1500);
    let o = find_orbit(&m, &x, &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let obs = observables(&m, &o);
    println!("straight gait {obs:?}");
    assert!(obs.heading_change.unwrap_or(f64::NAN).abs() < 1e-9);
    assert_eq!(obs.turning_radius, None);
    let d = obs.net_displacement.unwrap_or(f64::NAN);
    assert!(d > 1.0);
    assert!(rel(obs.forward_speed.unwrap_or(f64::NAN), d / o.period) < 1e-15);
}

/// The far fold of the buckled family (Omega about 100.5, |state| about 130) as `continue-orbit`
/// locates it: shooting at that parameter from that state must accept it as it is, where
/// `Phi - I` is singular and the residual (about 1e-10) is at the noise floor of the map.
#[test]
fn shooting_accepts_a_fold_state_as_it_is() {
    let mut m = TwoLinkSleigh::default();
    // A point of the fast branch near the fold (from `continue-orbit --range 20:110`), so that
    // the continuation to it is short.
    m.set_param(OMEGA, 99.5);
    let start = [120.204, 64.779, 51.221, 2.3435];
    let options = OrbitContinuationOptions::default().with_range(99.0, 102.0);
    let branch = continue_orbit(&mut m, &start, "Omega", &options).unwrap_or_else(|e| panic!("{e}"));
    let fold = branch
        .special(OrbitSpecialKind::LP)
        .next()
        .unwrap_or_else(|| panic!("no fold in [99, 102]: {:?}", branch.special_points));
    println!("fold at Omega = {:.12}, state0 {:?}", fold.param, fold.state0);
    m.set_param(OMEGA, fold.param);
    for segments in [1, 3] {
        let o = if segments == 1 {
            find_orbit(&m, &fold.state0, &OrbitOptions::default())
        } else {
            find_orbit_multiple(&m, &fold.state0, segments, &OrbitOptions::default())
        }
        .unwrap_or_else(|e| panic!("{segments} segment(s): {e}"));
        println!(
            "{segments} segment(s): residual {:.1e} after {} iterations",
            o.residual, o.newton_iterations
        );
        let moved = o
            .state0
            .iter()
            .zip(&fold.state0)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(moved < 1e-6, "{segments} segment(s) moved the fold state by {moved:e}");
    }
}

/// A branch point of the straight family at A = 1.9 (a multiplier +1 where the branch does not
/// turn), continued from a point of the branch near it (a point of `continue-orbit --set A=1.9`
/// from the straight gait over [1, 30]): located to the accuracy of the map, a multiplier at +1
/// to 1e-8, where the engine's own location used to stop after the corrector's four iterations
/// about 1e-6 away in the parameter, a multiplier 0.99995 there.
#[test]
fn a_branch_point_is_located_like_a_fold() {
    let mut m = TwoLinkSleigh::default();
    m.set_param(5, 1.9);
    m.set_param(OMEGA, 3.1733439857373202);
    let start = [
        73.40626412326871,
        -0.8702480399162661,
        -1.5163769953650463,
        -1.683245487989121,
    ];
    let options = OrbitContinuationOptions::default().with_range(3.1, 3.4);
    let branch = continue_orbit(&mut m, &start, "Omega", &options).unwrap_or_else(|e| panic!("{e}"));
    let bp: Vec<_> = branch.special(OrbitSpecialKind::BP).collect();
    assert_eq!(bp.len(), 1, "{:?}", branch.special_points);
    let b = bp[0];
    println!(
        "BP at Omega = {:.13}, multipliers {:?} ({:?})",
        b.param, b.multipliers, b.note
    );
    assert!(b.located, "{b:?}");
    let closest = b
        .multipliers
        .iter()
        .map(|mu| (mu.re - 1.0).hypot(mu.im))
        .fold(f64::INFINITY, f64::min);
    assert!(closest < 1e-8, "{b:?}");
}

// ---------------------------------------------------------------------------------------------
// The command line.

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = sleigh(args);
    assert_eq!(code, 0, "sleigh {}: {err}", args.join(" "));
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("sleigh {}: {e}", args.join(" ")))
}

/// The weight is a number or a parameter, and the cost of transport scales as its inverse; the
/// state the command prints is accepted back as a guess, by single and by multiple shooting.
#[test]
fn orbit_prints_the_observables_with_the_weight_chosen() {
    let guess = [
        "orbit",
        "two_link_sleigh",
        "--guess",
        "23.085,20.377,2.655,1.890",
        "--json",
    ];
    let one = json(&guess);
    let with = |extra: &[&str]| json(&[&guess[..], extra].concat());
    let two = with(&["--weight", "2"]);
    // A parameter as the weight: its value is read (any parameter will do for the check).
    let named = with(&["--weight", "Omega"]);
    let cot = |v: &serde_json::Value| v["observables"]["cost_of_transport"].as_f64().unwrap_or(f64::NAN);
    assert!(cot(&one) > 0.0);
    assert!(rel(cot(&one), 2.0 * cot(&two)) < 1e-15);
    assert_eq!(named["observables"]["weight"].as_f64(), Some(21.0));
    assert!(rel(cot(&one), 21.0 * cot(&named)) < 1e-15);
    assert!(one["observables"]["heading_change"].as_f64().unwrap_or(0.0).abs() > 1.0);
    let (code, _, err) = sleigh(&[&guess[..], &["--weight", "wheel"]].concat());
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--weight") && err.contains("wheel"), "{err}");
    let state: Vec<String> = one["state0"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|v| format!("{}", v.as_f64().unwrap_or(f64::NAN)))
                .collect()
        })
        .unwrap_or_default();
    let again = state.join(",");
    for segments in ["1", "4"] {
        let v = json(&[
            "orbit",
            "two_link_sleigh",
            "--guess",
            &again,
            "--segments",
            segments,
            "--json",
        ]);
        assert_eq!(v["segments"].as_u64(), Some(segments.parse().unwrap_or(0)));
        assert!(v["residual"].as_f64().unwrap_or(1.0) < 1e-9, "{v}");
    }
}

/// `continue-bifurcation --special K` starts from the K-th fold of the branch `continue-orbit`
/// prints with the same settings; a K beyond the branch's folds is a numerical failure (exit 1).
#[test]
fn continue_bifurcation_starts_from_the_chosen_fold() {
    let common = [
        "two_link_sleigh",
        "--guess",
        "23.085,20.377,2.655,1.890",
        "--param",
        "Omega",
        "--range",
        "17:27",
    ];
    let branch = json(&[&["continue-orbit"][..], &common, &["--max-points", "100", "--json"]].concat());
    let folds: Vec<f64> = branch["special_points"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter(|s| s["type"] == "LP")
                .filter_map(|s| s["param"].as_f64())
                .collect()
        })
        .unwrap_or_default();
    assert_eq!(folds.len(), 3, "{folds:?}");
    let curve = |k: &str| {
        sleigh(
            &[
                &["continue-bifurcation"][..],
                &common,
                &[
                    "--param2",
                    "A",
                    "--type",
                    "LP",
                    "--range2",
                    "0.5:1.5",
                    "--special",
                    k,
                    "--branch-max-points",
                    "100",
                    "--max-points",
                    "5",
                    "--json",
                ],
            ]
            .concat(),
        )
    };
    for (k, fold) in ["1", "2", "3"].iter().zip(&folds) {
        let (code, out, err) = curve(k);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap_or_default();
        assert_eq!(v["start"]["param"].as_f64(), Some(*fold), "--special {k}");
        // At most 5 points per direction, the start included once.
        let n = v["curve"].as_array().map_or(0, Vec::len);
        assert!(n <= 11, "{n} points");
    }
    let (code, _, err) = curve("4");
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("3 LP"), "{err}");
}

/// One fold curve of the buckled family in (Omega, A), followed from two of its folds at A = 1:
/// the same cusps from both, and none at the start. (Each side of a curve used to begin with
/// the borders the other side ended with; normalized against those, the null vectors could come
/// out reversed at the start, and the first step's cusp test changed sign there: a spurious
/// cusp at (24.612, 0.996) next to the start at Omega = 24.606.)
#[test]
fn a_fold_curve_has_the_same_cusps_from_either_fold() {
    let mut m = TwoLinkSleigh::default();
    let start = buckled(&m).state0;
    let options = OrbitContinuationOptions::default().with_range(17.0, 27.0);
    let branch = continue_orbit(&mut m, &start, "Omega", &options).unwrap_or_else(|e| panic!("{e}"));
    let folds: Vec<_> = branch.special(OrbitSpecialKind::LP).collect();
    assert_eq!(folds.len(), 3, "{:?}", branch.special_points);
    let curve = CurveOptions::default().with_ranges((5.0, 60.0), (0.2, 4.0));
    let mut cusps = |k: usize| {
        let c = continue_bifurcation_from(&mut m, &branch, folds[k], "A", &curve).unwrap_or_else(|e| panic!("{e}"));
        let mut v: Vec<(f64, f64)> = c
            .special_points
            .iter()
            .filter(|s| s.kind == CurveSpecialKind::CP)
            .map(|s| (s.param, s.param2))
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        println!("from the fold at Omega = {:.6}: cusps {v:?}", folds[k].param);
        v
    };
    let (a, b) = (cusps(0), cusps(1));
    assert_eq!(a.len(), 2, "{a:?}");
    assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
    for (x, y) in a.iter().zip(&b) {
        // The cusps are located on the arclength to the curve's location tolerance, 1e-8.
        assert!((x.0 - y.0).abs() < 1e-7 && (x.1 - y.1).abs() < 1e-7, "{x:?} vs {y:?}");
    }
}

//! Forced periodic orbits of the generated models: the two-link sleigh's coexisting buckled
//! and straight ("figure-8") gaits at A = 1, Omega = 21, the buckled family continued in Omega
//! over [17, 27] with every special point, its fold curve in (Omega, A), the flip's
//! period-doubled branch, and the forced Duffing oscillator's folds against the jumps of slow
//! frequency sweeps.
//!
//! Run with `--nocapture` to see the numbers.

use sleigh::models::duffing::Duffing;
use sleigh::models::two_link_sleigh::TwoLinkSleigh;
use sleigh_analysis::integrate::{Integrator, Options};
use sleigh_analysis::periodic::{
    CurveOptions, CurveSpecialKind, DoubledStart, Gait, Orbit, OrbitBranch, OrbitContinuationOptions, OrbitOptions,
    OrbitProblem, OrbitSpecialKind, OrbitSpecialPoint, Stroboscopic, SummaryOptions, continue_bifurcation_from,
    continue_orbit, continue_period_doubled, find_orbit, ns_lyapunov_coefficient, orbit_path, summarize,
};
use sleigh_generated::{Locomotion, Model};
use std::f64::consts::PI;

const OMEGA: usize = 6;

/// The state after `periods` forcing periods from `x0` (a simulation, not shooting).
fn simulate(m: &TwoLinkSleigh, x0: &[f64], periods: usize) -> Vec<f64> {
    let t = 2.0 * PI / m.params()[OMEGA];
    let mut integ = Integrator::for_model(m);
    let run = integ
        .flow(m, 0.0, x0, periods as f64 * t, &Options::with_tol(1e-10, 1e-12))
        .unwrap_or_else(|e| panic!("{e}"));
    run.x
}

/// The buckled orbit: from a turning start (buckled angle delta* with cos delta* =
/// -(m1 b + m2 a)/(m2 d), fast forward motion) simulated for 600 periods, then Newton.
fn buckled(m: &TwoLinkSleigh) -> Orbit {
    let eps: f64 = 0.15;
    let (m1, m2, b, a, d) = (eps, 1.0 - eps, eps, 2.0 * eps, 1.0 - eps);
    let delta = (-(m1 * b + m2 * a) / (m2 * d)).acos();
    let x = simulate(m, &[25.8, 3.0, 0.0, delta], 600);
    find_orbit(m, &x, &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

/// The straight orbit: from a slow straight start simulated for 1500 periods, then Newton.
fn straight(m: &TwoLinkSleigh) -> Orbit {
    let x = simulate(m, &[0.5, 0.0, 0.0, 0.0], 1500);
    find_orbit(m, &x, &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn harmonic(samples: &[f64], k: usize) -> f64 {
    let n = samples.len() as f64;
    let (mut re, mut im) = (0.0, 0.0);
    for (j, s) in samples.iter().enumerate() {
        let phase = 2.0 * PI * (k * j) as f64 / n;
        re += s * phase.cos();
        im += s * phase.sin();
    }
    2.0 * re.hypot(im) / n
}

#[test]
fn buckled_and_straight_gaits_coexist_and_are_stable() {
    let m = TwoLinkSleigh::default();
    let b = buckled(&m);
    let s = straight(&m);
    for (name, o) in [("buckled", &b), ("straight", &s)] {
        println!(
            "{name}: state0 {:?}, multipliers {:?}, Liouville defect {:.1e}, Newton {:?}",
            o.state0, o.floquet.multipliers, o.floquet.liouville_defect, o.residual_history
        );
        assert!(o.floquet.stable, "{name} orbit unstable: {:?}", o.floquet.multipliers);
        assert!(o.residual < 1e-9);
        assert!(o.floquet.liouville_defect < 1e-9);
    }
    let opts = SummaryOptions::default();
    let sb = summarize(&m, &b, &opts).unwrap_or_else(|e| panic!("{e}"));
    let ss = summarize(&m, &s, &opts).unwrap_or_else(|e| panic!("{e}"));
    println!("buckled summary {sb:?}\nstraight summary {ss:?}");
    // Buckled: fast turning on a tight circle (radius below the body length 2).
    assert!(sb.mean[1] > 10.0, "mean w1 {}", sb.mean[1]);
    assert_eq!(sb.turning_source.as_deref(), Some("w1"));
    match sb.gait {
        Some(Gait::Turning { radius: Some(r) }) => assert!(r > 0.1 && r < 2.0, "radius {r}"),
        ref g => panic!("buckled gait {g:?}"),
    }
    assert!(
        sb.mean[3].abs() > 1.0,
        "the joint stays buckled: mean delta {}",
        sb.mean[3]
    );
    // Straight: mean delta = mean w1 = 0, u oscillating at twice the forcing frequency.
    assert!(ss.mean[1].abs() < 1e-9 && ss.mean[3].abs() < 1e-9, "{:?}", ss.mean);
    assert_eq!(ss.gait, Some(Gait::Straight));
    assert!(ss.energy_range[0] < ss.energy_range[1]);
    let path = orbit_path(&m, &s, 1, 256, &opts.integration).unwrap_or_else(|e| panic!("{e}"));
    let u: Vec<f64> = path.state[..256].iter().map(|x| x[0]).collect();
    let (h1, h2) = (harmonic(&u, 1), harmonic(&u, 2));
    println!("straight: u harmonics at Omega {h1:.3e}, at 2 Omega {h2:.3e}");
    assert!(h2 > 100.0 * h1, "u oscillates at 2 Omega: {h1:e} {h2:e}");
    // The contact point: the straight gait goes away (about 4.5 per period), the buckled one
    // keeps circling near its start.
    let far = |o: &Orbit| {
        let p = orbit_path(&m, o, 20, 16, &opts.integration).unwrap_or_else(|e| panic!("{e}"));
        let c = p.position(&m.info().locomotion).unwrap_or_default();
        c.iter().map(|q| q[0].hypot(q[1])).fold(0.0, f64::max)
    };
    let (fb, fs) = (far(&b), far(&s));
    println!("largest distance from the start over 20 periods: buckled {fb:.3}, straight {fs:.3}");
    assert!(fb < 10.0 && fs > 50.0);
}

/// The turning rate, the gait and the speed come from the roles the spec declares, and from
/// nothing else: the mean of the heading rate w1 and the heading's change per period agree (the
/// kinematics say theta_dot = w1), a model without roles gets none of them, and a role the model
/// does not have is an error.
#[test]
fn the_turning_rate_comes_from_the_declared_roles_only() {
    let m = TwoLinkSleigh::default();
    let b = buckled(&m);
    let declared = summarize(&m, &b, &SummaryOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(declared.turning_source.as_deref(), Some("w1"));
    let roles = |locomotion: Locomotion| SummaryOptions {
        locomotion: Some(locomotion),
        ..SummaryOptions::default()
    };
    let heading_only = Locomotion {
        heading_rate: None,
        ..m.info().locomotion.clone()
    };
    let h = summarize(&m, &b, &roles(heading_only)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(h.turning_source.as_deref(), Some("theta"));
    let (mean_rate, per_period) = (declared.turning_rate.unwrap(), h.turning_rate.unwrap());
    println!("turning rate: mean of w1 {mean_rate:.12}, heading change per period {per_period:.12}");
    assert!((mean_rate - per_period).abs() < 1e-8 * mean_rate.abs());
    match (&h.gait, &declared.gait) {
        (Some(Gait::Turning { radius: Some(a) }), Some(Gait::Turning { radius: Some(b) })) => {
            assert!((a - b).abs() < 1e-8 * b, "radius {a} against {b}")
        }
        gaits => panic!("both turning, with a radius: {gaits:?}"),
    }

    let none = summarize(&m, &b, &roles(Locomotion::default())).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        (none.turning_rate, none.heading_change, none.mean_speed, none.gait),
        (None, None, None, None)
    );
    assert_eq!((none.energy_range, none.mean), (declared.energy_range, declared.mean));

    let unknown = Locomotion {
        heading_rate: Some("w9".into()),
        ..Locomotion::default()
    };
    let e = summarize(&m, &b, &roles(unknown)).err().map(|e| e.to_string());
    assert!(e.as_ref().is_some_and(|e| e.contains("`w9`")), "{e:?}");

    // The shipped oscillator declares its forcing frequency and no locomotion.
    let mut duffing = Duffing::default();
    assert_eq!(duffing.info().forcing_frequency.as_deref(), Some("Omega"));
    let a = duffing.info().parameter_index("A").unwrap();
    duffing.set_param(a, 0.05);
    let o = find_orbit(&duffing, &[0.0, 0.0], &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let s = summarize(&duffing, &o, &SummaryOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((s.turning_rate, s.gait, s.mean_speed), (None, None, None));
}

fn branch(m: &mut TwoLinkSleigh, start: &[f64], options: &OrbitContinuationOptions) -> OrbitBranch {
    continue_orbit(m, start, "Omega", options).unwrap_or_else(|e| panic!("{e}"))
}

fn specials(b: &OrbitBranch) -> Vec<(OrbitSpecialKind, f64)> {
    b.special_points
        .iter()
        .filter(|s| s.kind != OrbitSpecialKind::EP)
        .map(|s| (s.kind, s.param))
        .collect()
}

#[test]
fn buckled_branch_in_omega_has_every_special_point_located() {
    let mut m = TwoLinkSleigh::default();
    let start = buckled(&m).state0;
    let default = OrbitContinuationOptions::default().with_range(17.0, 27.0);
    let b = branch(&mut m, &start, &default);
    // The same branch with a 100x tighter integration (branch points too: the default
    // integrates them at 1e-10, the special points at 1e-12) and 4x shorter steps.
    let mut tight = default.clone().with_steps(0.05, 1e-7, 0.5).with_branch_tolerances(None);
    tight.orbit = tight.orbit.with_tol(1e-14, 1e-14);
    let t = branch(&mut m, &start, &tight);
    let (sb, st) = (specials(&b), specials(&t));
    for s in &b.special_points {
        println!(
            "{} Omega = {:.12} multipliers {:?} ({})",
            s.kind,
            s.param,
            s.multipliers,
            s.note.as_deref().unwrap_or("")
        );
    }
    let count = |v: &[(OrbitSpecialKind, f64)], k| v.iter().filter(|s| s.0 == k).count();
    assert_eq!(count(&sb, OrbitSpecialKind::LP), 3, "{sb:?}");
    assert_eq!(count(&sb, OrbitSpecialKind::PD), 1, "{sb:?}");
    assert_eq!(sb.len(), 4, "{sb:?}");
    // Every special point is found again, at the same place to 1e-10.
    assert_eq!(sb.len(), st.len(), "{sb:?} vs {st:?}");
    for (x, y) in sb.iter().zip(&st) {
        assert_eq!(x.0, y.0);
        println!("{} {:.12} vs tight {:.12}: {:.1e}", x.0, x.1, y.1, (x.1 - y.1).abs());
        assert!((x.1 - y.1).abs() < 1e-10, "{x:?} vs {y:?}");
    }
    for s in b.special_points.iter().filter(|s| s.kind != OrbitSpecialKind::EP) {
        assert!(s.located, "{s:?}");
        let target = if s.kind == OrbitSpecialKind::PD { -1.0 } else { 1.0 };
        let closest = s
            .multipliers
            .iter()
            .map(|m| (m.re - target).hypot(m.im))
            .fold(f64::INFINITY, f64::min);
        assert!(closest < 1e-8, "{s:?}");
    }
    // Liouville's check along the branch: the relative defect |det Phi exp(-int tr J) - 1| on
    // the tight branch, the absolute |det Phi - exp(int tr J)| on the default one (the
    // determinant is about 3e-8, and the relative error of the smallest multiplier, 5e-8,
    // dominates the relative defect at the default branch tolerance, 1e-10, where it is about
    // 1e-7).
    let worst = t.max_liouville_defect();
    println!(
        "largest Liouville defect: relative {worst:.2e} (rtol 1e-14), {:.2e} (default, branch \
         points at rtol 1e-10); absolute {:.2e} (default)",
        b.max_liouville_defect(),
        b.max_liouville_defect_absolute()
    );
    assert!(worst <= 1e-10);
    assert!(b.max_liouville_defect_absolute() <= 1e-10);
    for p in &b.points {
        let det: f64 = p.multipliers.iter().map(|m| m.re.hypot(m.im)).product();
        let scale = p.liouville_defect_absolute / p.liouville_defect;
        // |det Phi| is the product of the multipliers' moduli; the absolute defect is the
        // relative one times exp(int tr J) = det Phi to the accuracy of the defect.
        assert!((scale / det - 1.0).abs() < 1e-6, "{p:?}");
    }
    // Stable exactly between the first fold and the flip, except on the fold-fold middle part.
    let lp: Vec<f64> = sb.iter().filter(|s| s.0 == OrbitSpecialKind::LP).map(|s| s.1).collect();
    let pd = sb
        .iter()
        .find(|s| s.0 == OrbitSpecialKind::PD)
        .map_or(f64::NAN, |s| s.1);
    let stable: Vec<f64> = b.points.iter().filter(|p| p.stable).map(|p| p.param).collect();
    let lo = stable.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = stable.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    println!("stable orbits for Omega in [{lo:.4}, {hi:.4}], folds {lp:?}, flip {pd}");
    assert!(lo >= lp[0] - 1e-9 && hi <= pd + 1e-9);
    assert!(b.points.iter().any(|p| !p.stable && p.param > 24.55 && p.param < 24.6));
    assert_eq!(m.params()[OMEGA], 21.0);
}

#[test]
fn fold_curve_in_omega_and_amplitude() {
    let mut m = TwoLinkSleigh::default();
    let start = buckled(&m).state0;
    let b = branch(
        &mut m,
        &start,
        &OrbitContinuationOptions::default().with_range(17.0, 27.0),
    );
    let mut lps: Vec<_> = b.special(OrbitSpecialKind::LP).cloned().collect();
    lps.sort_by(|x, y| x.param.total_cmp(&y.param));
    assert_eq!(lps.len(), 3);
    let options = CurveOptions::default().with_ranges((17.0, 27.0), (0.5, 1.5));
    for lp in [&lps[0], &lps[2]] {
        let curve = continue_bifurcation_from(&mut m, &b, lp, "A", &options).unwrap_or_else(|e| panic!("{e}"));
        println!(
            "fold curve from Omega = {:.6}: {} points, {} map runs",
            lp.param,
            curve.points.len(),
            curve.map_evaluations
        );
        for s in &curve.special_points {
            println!(
                "  {} at (Omega, A) = ({:.8}, {:.8}): {}",
                s.kind.label(),
                s.param,
                s.param2,
                s.note.as_deref().unwrap_or("")
            );
        }
        for p in &curve.points {
            let closest = p
                .multipliers
                .iter()
                .map(|m| (m.re - 1.0).hypot(m.im))
                .fold(f64::INFINITY, f64::min);
            assert!(closest < 1e-7, "{p:?}");
            assert!(p.param >= 17.0 - 1e-12 && p.param <= 27.0 + 1e-12);
            assert!(p.param2 >= 0.5 - 1e-12 && p.param2 <= 1.5 + 1e-12);
        }
        assert_eq!(curve.special(CurveSpecialKind::EP).count(), 2);
        // It passes through the LP point it started from, at A = 1.
        assert!(
            curve
                .points
                .iter()
                .any(|p| (p.param2 - 1.0).abs() < 1e-12 && (p.param - lp.param).abs() < 1e-9)
        );
    }
    // The two close folds (24.5445 and 24.6056 at A = 1) are one curve with a cusp above A = 1.
    let curve = continue_bifurcation_from(&mut m, &b, &lps[2], "A", &options).unwrap_or_else(|e| panic!("{e}"));
    let cusps: Vec<_> = curve.special(CurveSpecialKind::CP).collect();
    assert_eq!(cusps.len(), 1, "{:?}", curve.special_points);
    assert!(cusps[0].param2 > 1.0 && cusps[0].param > 24.0 && cusps[0].param < 24.6);
    // Following the curve through the cusp it crosses A = 1 again, at the other fold.
    let crossings: Vec<f64> = curve
        .points
        .windows(2)
        .filter(|w| (w[0].param2 - 1.0) * (w[1].param2 - 1.0) <= 0.0)
        .map(|w| {
            let s = (1.0 - w[0].param2) / (w[1].param2 - w[0].param2);
            w[0].param + s * (w[1].param - w[0].param)
        })
        .collect();
    println!("fold curve crosses A = 1 at Omega = {crossings:?}");
    assert!(
        crossings.iter().any(|w| (w - lps[1].param).abs() < 1e-2),
        "{crossings:?}"
    );
}

/// The flip of the buckled gait's Omega branch, the switch there and the period-2 branch.
fn period_doubled(m: &mut TwoLinkSleigh) -> (OrbitSpecialPoint, DoubledStart, OrbitBranch) {
    let start = buckled(m).state0;
    let options = OrbitContinuationOptions::default().with_range(17.0, 27.0);
    let b = branch(m, &start, &options);
    let pd = b
        .special(OrbitSpecialKind::PD)
        .next()
        .cloned()
        .unwrap_or_else(|| panic!("no flip"));
    let (switch, doubled) = continue_period_doubled(m, &b, &pd, &options, 1e-3).unwrap_or_else(|e| panic!("{e}"));
    (pd, switch, doubled)
}

#[test]
fn flip_switches_onto_the_period_doubled_branch() {
    let mut m = TwoLinkSleigh::default();
    let (pd, doubled_start, doubled) = period_doubled(&mut m);
    println!("switched at Omega = {:.10}: {doubled_start:?}", pd.param);
    assert_eq!(doubled.periods, 2);
    assert!(doubled_start.distance_from_primary > 1e-4);
    m.set_param(OMEGA, doubled_start.param);
    let mut twice = Stroboscopic::new(&m, &OrbitOptions::default().with_periods(2)).unwrap_or_else(|e| panic!("{e}"));
    let image = twice.map(&m, &doubled_start.state0).unwrap_or_else(|e| panic!("{e}"));
    let residual = image
        .iter()
        .zip(&doubled_start.state0)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(residual < 1e-9, "{residual:e}");
    for s in &doubled.special_points {
        println!(
            "  period 2: {} at Omega = {:.10} arclength {:.4} ({})",
            s.kind,
            s.param,
            s.arclength,
            s.note.as_deref().unwrap_or("")
        );
    }
    assert!(doubled.points.len() > 5);
    // The doubled branch passes through the flip it was born at: a branch point there, which
    // is the PD point of the primary branch.
    let births: Vec<_> = doubled.special(OrbitSpecialKind::BP).collect();
    assert!(
        !births.is_empty() && births.iter().all(|s| s.param == pd.param && s.state0 == pd.state0),
        "{births:?}"
    );
    // Every NS point by its extended system (on one side, the best conditioned pair of entries
    // of G converges to a root where only those two vanish; the next pair finds the NS point).
    for s in doubled.special(OrbitSpecialKind::NS) {
        let note = s.note.as_deref().unwrap_or("");
        assert!(note.starts_with("Neimark-Sacker system"), "{note}");
    }
    // The two sides of the switch are one orbit (x and P(x) are both fixed points of P^2, with
    // similar monodromies): the same NS and PD points on both, found independently.
    for kind in [OrbitSpecialKind::NS, OrbitSpecialKind::PD] {
        let side = |positive: bool| {
            let mut v: Vec<f64> = doubled
                .special(kind)
                .filter(|s| (s.arclength > 0.0) == positive)
                .map(|s| s.param)
                .collect();
            v.sort_by(f64::total_cmp);
            v
        };
        let (minus, plus) = (side(false), side(true));
        assert!(!minus.is_empty(), "no {kind} on the doubled branch");
        assert_eq!(minus.len(), plus.len(), "{kind}: {minus:?} vs {plus:?}");
        for (a, b) in minus.iter().zip(&plus) {
            assert!((a - b).abs() < 1e-9, "{kind}: {a} vs {b}");
        }
    }
    m.set_param(OMEGA, 21.0);
}

#[test]
fn neimark_sacker_curve_of_the_period_doubled_gait() {
    // The period-2 gait born at the flip has an NS point near Omega = 26.5057 (A = 1); its
    // curve in (Omega, A) is checked where it ends on A = 1.5 against a one-parameter
    // continuation of the period-2 orbits in Omega at that A, an independent computation.
    let mut m = TwoLinkSleigh::default();
    let (_, _, doubled) = period_doubled(&mut m);
    let ns = doubled
        .special(OrbitSpecialKind::NS)
        .max_by(|a, b| a.param.total_cmp(&b.param))
        .cloned()
        .unwrap_or_else(|| panic!("no NS on the doubled branch"));
    let twice = OrbitOptions::default().with_periods(2);
    let curve_options = CurveOptions::default()
        .with_orbit(twice.clone())
        .with_ranges((17.0, 27.0), (0.5, 1.5));
    let curve = continue_bifurcation_from(&mut m, &doubled, &ns, "A", &curve_options).unwrap_or_else(|e| panic!("{e}"));
    for s in &curve.special_points {
        println!(
            "{} at (Omega, A) = ({:.10}, {:.10}): {:?}",
            s.kind.label(),
            s.param,
            s.param2,
            s.note
        );
    }
    println!("{} points, {} map runs", curve.points.len(), curve.map_evaluations);
    // Every point: a pair of multipliers on the unit circle at the angle of the curve (the
    // eigenvalues of the monodromy against the bordered system that defines the curve).
    for p in &curve.points {
        let kappa = p.kappa.unwrap_or(f64::NAN);
        let on_circle = p.multipliers.iter().any(|m| {
            let r = m.re.hypot(m.im);
            m.im > 0.0 && (r - 1.0).abs() < 1e-8 && (m.re / r - kappa).abs() < 1e-8
        });
        assert!(on_circle, "{p:?}");
    }
    // Through the start, and across the whole A range.
    assert!(
        curve
            .points
            .iter()
            .any(|p| (p.param - ns.param).abs() < 1e-9 && p.param2 == 1.0)
    );
    let top = curve
        .special(CurveSpecialKind::EP)
        .find(|s| s.param2 == 1.5)
        .cloned()
        .unwrap_or_else(|| panic!("the curve does not reach A = 1.5: {:?}", curve.special_points));
    assert!(curve.special(CurveSpecialKind::EP).any(|s| s.param2 == 0.5));
    // At A = 1.5: the period-2 orbits continued in Omega from the curve's end orbit.
    m.set_param(5, 1.5);
    m.set_param(OMEGA, top.param);
    let around = OrbitContinuationOptions::default()
        .with_orbit(twice)
        .with_range(top.param - 0.2, top.param + 0.2);
    let fixed_a = continue_orbit(&mut m, &top.state0, "Omega", &around).unwrap_or_else(|e| panic!("{e}"));
    let found: Vec<f64> = fixed_a.special(OrbitSpecialKind::NS).map(|s| s.param).collect();
    println!(
        "NS at A = 1.5: curve {:.10}, one-parameter continuation {found:?}",
        top.param
    );
    assert!(
        found.iter().any(|p| (p - top.param).abs() < 1e-8),
        "{found:?} vs {}",
        top.param
    );
    m.set_param(5, 1.0);
    m.set_param(OMEGA, 21.0);
}

#[test]
fn the_supercritical_torus_of_the_period_doubled_gait_has_the_predicted_size() {
    // The NS point of the period-2 gait at Omega = 26.4317 has a negative first Lyapunov
    // coefficient d: just past it, where the period-2 orbit has a pair |mu| = 1 + eps, the
    // iterates of P^2 settle on an invariant curve, in normal-form coordinates the circle
    // |z|^2 = eps / |d|. With |q| = 1 the state is x* + z q + conj(z q), so the largest distance
    // from x* on that curve is 2 |z| sigma_1, sigma_1 the larger singular value of [Re q, Im q].
    // Simulated here against that prediction, which only holds to leading order in eps.
    let mut m = TwoLinkSleigh::default();
    let (_, _, doubled) = period_doubled(&mut m);
    let ns = doubled
        .special(OrbitSpecialKind::NS)
        .min_by(|a, b| a.param.total_cmp(&b.param))
        .cloned()
        .unwrap_or_else(|| panic!("no NS on the doubled branch"));
    let twice = OrbitOptions::default().with_periods(2);
    let kappa = ns
        .multipliers
        .iter()
        .filter(|m| m.im > 0.0)
        .map(|m| m.re / m.re.hypot(m.im))
        .next()
        .unwrap_or(f64::NAN);
    m.set_param(OMEGA, ns.param);
    let d = {
        let mut problem = OrbitProblem::new(&mut m, OMEGA, &twice).unwrap_or_else(|e| panic!("{e}"));
        let mut y = ns.state0.clone();
        y.push(ns.param);
        ns_lyapunov_coefficient(&mut problem, &y, kappa).unwrap_or_else(|e| panic!("{e}"))
    };
    assert!(d < 0.0, "supercritical: d = {d}");
    let omega = ns.param + 0.002;
    m.set_param(OMEGA, omega);
    let fixed = find_orbit(&m, &ns.state0, &twice).unwrap_or_else(|e| panic!("{e}"));
    let eps = fixed.floquet.moduli()[0] - 1.0;
    assert!(
        eps > 0.0 && eps < 0.01,
        "just past the NS point: {:?}",
        fixed.floquet.multipliers
    );
    let mut strobe = Stroboscopic::new(&m, &twice).unwrap_or_else(|e| panic!("{e}"));
    let phi = strobe
        .map_with_variations(&m, &fixed.state0, None)
        .unwrap_or_else(|e| panic!("{e}"))
        .monodromy;
    let evd = sleigh_analysis::linalg::eigen(&phi, 4).unwrap_or_else(|e| panic!("{e}"));
    let k = (0..4)
        .max_by(|&i, &j| evd.values[i].norm().total_cmp(&evd.values[j].norm()))
        .unwrap_or(0);
    let (a, b): (Vec<f64>, Vec<f64>) = evd.vectors[k].iter().map(|c| (c.re, c.im)).unzip();
    let dot = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(x, y)| x * y).sum::<f64>();
    let (aa, bb, ab) = (dot(&a, &a), dot(&b, &b), dot(&a, &b));
    let sigma1 = (0.5 * (aa + bb) + (0.25 * (aa - bb).powi(2) + ab * ab).sqrt()).sqrt();
    let predicted = 2.0 * (eps / d.abs()).sqrt() * sigma1;
    // 6000 iterates: the transient decays like (1 + eps)^-k, e^-14 here.
    let mut x: Vec<f64> = fixed.state0.iter().map(|v| v * (1.0 + 1e-4)).collect();
    let mut largest: f64 = 0.0;
    for k in 0..6000 {
        x = strobe.map(&m, &x).unwrap_or_else(|e| panic!("{e}"));
        if k >= 5000 {
            let dist = x
                .iter()
                .zip(&fixed.state0)
                .map(|(p, q)| (p - q).powi(2))
                .sum::<f64>()
                .sqrt();
            largest = largest.max(dist);
        }
    }
    println!(
        "Omega = NS + 0.002: eps = {eps:.3e}, d = {d:.3e}: invariant curve up to {largest:.4} from the orbit, \
         predicted {predicted:.4}"
    );
    assert!((largest / predicted - 1.0).abs() < 0.15, "{largest} vs {predicted}");
    m.set_param(OMEGA, 21.0);
}

/// Largest |x| over the last period after `settle` periods at the model's Omega, continuing
/// from `x` (each run covers whole periods from t = 0, so the forcing phase is continuous when
/// Omega changes between runs).
fn settled_amplitude(m: &Duffing, integ: &mut Integrator, x: &mut Vec<f64>, settle: usize) -> f64 {
    let t = 2.0 * PI / m.params()[4];
    let opts = Options::with_tol(1e-10, 1e-12);
    let end = integ
        .flow(m, 0.0, x, settle as f64 * t, &opts)
        .unwrap_or_else(|e| panic!("{e}"));
    *x = end.x;
    let mut amp: f64 = 0.0;
    let times: Vec<f64> = (1..=64).map(|k| t * k as f64 / 64.0).collect();
    let end = integ
        .sample(m, 0.0, x, &times, &opts, |_, s| amp = amp.max(s[1].abs()))
        .unwrap_or_else(|e| panic!("{e}"));
    *x = end.x;
    amp
}

#[test]
fn duffing_folds_match_the_jumps_of_slow_sweeps() {
    // x'' + 0.1 x' + x + x^3 = 0.3 cos(Omega t): the hardening response curve has two folds.
    let mut m = Duffing::default();
    m.set_param(4, 0.6);
    let orbit = find_orbit(&m, &[0.0, 0.0], &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let b = continue_orbit(
        &mut m,
        &orbit.state0,
        "Omega",
        &OrbitContinuationOptions::default().with_range(0.6, 2.5),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let mut lp: Vec<f64> = b.special(OrbitSpecialKind::LP).map(|s| s.param).collect();
    lp.sort_by(f64::total_cmp);
    assert_eq!(lp.len(), 2, "{:?}", b.special_points);
    // Sweeps: dOmega = 0.001 every 30 forcing periods, up from 1.0 and back down.
    let step = 1e-3;
    let mut integ = Integrator::for_model(&m);
    let mut x = vec![0.0, 0.0];
    let mut jump = |m: &mut Duffing, from: f64, to: f64, x: &mut Vec<f64>| -> Option<f64> {
        let n = ((to - from) / step).abs().round() as usize;
        let dir = (to - from).signum();
        let mut prev = f64::NAN;
        for k in 0..=n {
            let w = from + dir * step * k as f64;
            m.set_param(4, w);
            let a = settled_amplitude(m, &mut integ, x, 30);
            if prev.is_finite() && (a - prev).abs() > 0.2 {
                return Some(w);
            }
            prev = a;
        }
        None
    };
    let up = jump(&mut m, 1.0, 1.9, &mut x).unwrap_or_else(|| panic!("no jump sweeping up"));
    let down = jump(&mut m, 1.9, 1.2, &mut x).unwrap_or_else(|| panic!("no jump sweeping down"));
    println!(
        "Duffing folds at Omega = {:.10}, {:.10}; jumps: sweeping up at {up:.3} (+{:.4}), down at {down:.3} ({:.4})",
        lp[0],
        lp[1],
        up - lp[1],
        down - lp[0]
    );
    // A jump happens after the fold is passed, within a few sweep steps (the slow passage).
    assert!(up >= lp[1] && up - lp[1] < 5.0 * step, "{up} vs {}", lp[1]);
    assert!(down <= lp[0] && lp[0] - down < 5.0 * step, "{down} vs {}", lp[0]);
}

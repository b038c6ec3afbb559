//! Two-parameter continuation of folds and flips on hand-written models: the fold curve of the
//! forced Duffing oscillator in (Omega, A), whose two folds meet at a cusp, and the flip curve
//! of the parametrically forced oscillator in (delta, eps), the boundary of its first
//! instability tongue.

mod common_periodic;

use common_periodic::{Duffing, MathieuPair, NormalFormNs, Oscillator, ode};
use sleigh_analysis::ode::Ode;
use sleigh_analysis::periodic::{
    BifurcationCurve, CurveOptions, CurveSpecialKind, OrbitContinuationOptions, OrbitOptions, OrbitSpecialKind,
    OrbitSpecialPoint, continue_bifurcation_from, continue_orbit, find_orbit,
};
use sleigh_generated::Model;

/// Where the curve crosses `param2 = level`, by linear interpolation between points.
fn crossings(points: &[sleigh_analysis::periodic::CurvePoint], level: f64) -> Vec<f64> {
    points
        .windows(2)
        .filter(|w| (w[0].param2 - level) * (w[1].param2 - level) <= 0.0 && w[0].param2 != w[1].param2)
        .map(|w| {
            let s = (level - w[0].param2) / (w[1].param2 - w[0].param2);
            w[0].param + s * (w[1].param - w[0].param)
        })
        .collect()
}

#[test]
fn duffing_fold_curve_has_a_cusp_joining_both_folds() {
    let mut m = ode(Duffing, &[0.1, 1.0, 1.0, 0.3, 0.6]);
    let orbit = find_orbit(&m, &[0.0, 0.0], &OrbitOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let branch = continue_orbit(
        &mut m,
        &orbit.state0,
        "Omega",
        &OrbitContinuationOptions::default().with_range(0.6, 2.5),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let mut lp: Vec<_> = branch.special(OrbitSpecialKind::LP).cloned().collect();
    lp.sort_by(|a, b| a.param.total_cmp(&b.param));
    assert_eq!(lp.len(), 2);
    let upper = &lp[1];
    let options = CurveOptions::default().with_ranges((0.6, 2.5), (0.01, 0.5));
    let curve = continue_bifurcation_from(&mut m, &branch, upper, "A", &options).unwrap_or_else(|e| panic!("{e}"));
    for s in &curve.special_points {
        println!("{} at (Omega, A) = ({:.8}, {:.8})", s.kind.label(), s.param, s.param2);
    }
    let cusps: Vec<_> = curve.special(CurveSpecialKind::CP).collect();
    assert_eq!(cusps.len(), 1, "{:?}", curve.special_points);
    let cp = cusps[0];
    assert!(cp.param2 < 0.3 && cp.param > 1.0 && cp.param < lp[0].param, "{cp:?}");
    // At the cusp the fold's quadratic coefficient vanishes: the neighbouring points have
    // opposite signs of the test, and the multiplier there is 1.
    let closest = cp
        .multipliers
        .iter()
        .map(|m| (m.re - 1.0).hypot(m.im))
        .fold(f64::INFINITY, f64::min);
    assert!(closest < 1e-6, "{:?}", cp.multipliers);
    // Through the cusp, the curve comes back to A = 0.3 at the other fold.
    let x = crossings(&curve.points, 0.3);
    println!("crossings of A = 0.3: {x:?} (folds {}, {})", lp[0].param, lp[1].param);
    // (Linear interpolation between curve points: good to about the curve step squared.)
    assert!(x.iter().any(|w| (w - lp[0].param).abs() < 1e-2), "{x:?}");
    assert!(x.iter().any(|w| (w - lp[1].param).abs() < 1e-9), "{x:?}");
    for p in &curve.points {
        let closest = p
            .multipliers
            .iter()
            .map(|m| (m.re - 1.0).hypot(m.im))
            .fold(f64::INFINITY, f64::min);
        assert!(closest < 1e-7, "{p:?}");
    }
    assert_eq!(m.params()[3], 0.3, "parameters restored");
}

#[test]
fn flip_curve_is_the_instability_tongue() {
    // c1, delta, eps, beta, c2, k2, A, Omega
    let p = [0.05, 0.3, 0.5, 1.0, 1e-4, 2.0, 0.5, 2.0];
    let mut m = ode(MathieuPair, &p);
    let branch = continue_orbit(
        &mut m,
        &[0.0; 4],
        "delta",
        &OrbitContinuationOptions::default().with_range(0.3, 1.8),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let mut pd: Vec<_> = branch.special(OrbitSpecialKind::PD).cloned().collect();
    pd.sort_by(|a, b| a.param.total_cmp(&b.param));
    assert_eq!(pd.len(), 2);
    let options = CurveOptions::default().with_ranges((0.3, 1.8), (0.02, 0.8));
    let curve = continue_bifurcation_from(&mut m, &branch, &pd[0], "eps", &options).unwrap_or_else(|e| panic!("{e}"));
    for p in &curve.points {
        let closest = p
            .multipliers
            .iter()
            .map(|m| (m.re + 1.0).hypot(m.im))
            .fold(f64::INFINITY, f64::min);
        assert!(closest < 1e-7, "{p:?}");
    }
    // The tongue: both edges at eps = 0.5 lie on the one curve, which turns at its tip (the
    // smallest eps, about c1 Omega = 0.1 for this damping) near delta = Omega^2 / 4 = 1.
    let x = crossings(&curve.points, 0.5);
    println!(
        "flip curve crosses eps = 0.5 at delta = {x:?} (flips {}, {})",
        pd[0].param, pd[1].param
    );
    assert!(x.iter().any(|d| (d - pd[0].param).abs() < 1e-9));
    assert!(x.iter().any(|d| (d - pd[1].param).abs() < 1e-3), "{x:?}");
    let tip = curve
        .points
        .iter()
        .min_by(|a, b| a.param2.total_cmp(&b.param2))
        .unwrap_or_else(|| panic!("empty curve"));
    println!("tongue tip near (delta, eps) = ({:.4}, {:.4})", tip.param, tip.param2);
    assert!(
        (tip.param - 1.0).abs() < 0.05 && tip.param2 > 0.05 && tip.param2 < 0.2,
        "{tip:?}"
    );
    assert!(curve.special(CurveSpecialKind::EP).count() == 2);
}

#[test]
fn neimark_sacker_curve_of_the_undamped_oscillator_with_its_resonances() {
    // x'' + c x' + k x = A cos(Omega t): the multipliers exp((-c/2 +- i sqrt(k - c^2/4)) T)
    // are on the unit circle exactly when c = 0, so the NS curve in (c, k) is the line c = 0,
    // with cos theta = cos(sqrt(k) T), T = 2 pi / Omega. Its strong resonances in k in
    // [0.5, 1.6]: R3 where sqrt(k) T = 4 pi / 3, R4 where sqrt(k) T = 3 pi / 2.
    let omega = 1.3;
    let mut m = ode(Oscillator, &[0.05, 1.0, 0.7, omega]);
    let (_, curve) = ns_curve_from_rest(&mut m, "c", "k", (0.5, 1.6));
    for s in &curve.special_points {
        println!(
            "{} at (c, k) = ({:.3e}, {:.10}): {:?}",
            s.kind.label(),
            s.param,
            s.param2,
            s.note
        );
    }
    let t = 2.0 * std::f64::consts::PI / omega;
    let (lo, hi) = curve
        .points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.param2), b.max(p.param2))
        });
    assert!(lo == 0.5 && hi == 1.6, "the curve spans the k range: [{lo}, {hi}]");
    for p in &curve.points {
        assert!(p.param.abs() < 1e-9, "c = {:e} at k = {}", p.param, p.param2);
        let kappa = p.kappa.unwrap_or(f64::NAN);
        assert!((kappa - (p.param2.sqrt() * t).cos()).abs() < 1e-9, "{p:?}");
        assert!(
            p.multipliers.iter().all(|m| (m.re.hypot(m.im) - 1.0).abs() < 1e-9),
            "{p:?}"
        );
        let orbit = Oscillator::orbit(&[p.param, p.param2, 0.7, omega]);
        assert!((p.state0[0] - orbit[0]).abs() < 1e-9 && (p.state0[1] - orbit[1]).abs() < 1e-9);
    }
    let at = |kind| curve.special(kind).map(|s| s.param2).collect::<Vec<f64>>();
    let r3 = at(CurveSpecialKind::R3);
    let r4 = at(CurveSpecialKind::R4);
    let k3 = (2.0 * omega / 3.0).powi(2);
    let k4 = (3.0 * omega / 4.0).powi(2);
    assert!(r3.len() == 1 && (r3[0] - k3).abs() < 1e-7, "R3 {r3:?} vs {k3}");
    assert!(r4.len() == 1 && (r4[0] - k4).abs() < 1e-7, "R4 {r4:?} vs {k4}");
    for kind in [
        CurveSpecialKind::R1,
        CurveSpecialKind::R2,
        CurveSpecialKind::LPNS,
        CurveSpecialKind::PDNS,
    ] {
        assert_eq!(curve.special(kind).count(), 0, "{:?}", curve.special_points);
    }
    assert_eq!(curve.special(CurveSpecialKind::EP).count(), 2);
}

#[test]
fn normal_form_jacobians_match_differences() {
    // The hand-written derivatives of the test field, against central differences.
    let m = ode(NormalFormNs, &[0.1, 1.0, 0.3, -0.2, 0.7, 1.3]);
    let u = [0.3, -0.4];
    let (mut jac, mut pjac) = ([0.0; 4], [0.0; 12]);
    m.jacobian(0.0, &u, &mut jac);
    m.param_jacobian(0.0, &u, &mut pjac);
    let h = 1e-6;
    for k in 0..2 {
        let (mut a, mut b) = (u, u);
        a[k] += h;
        b[k] -= h;
        let (mut fa, mut fb) = ([0.0; 2], [0.0; 2]);
        m.rhs(0.0, &a, &mut fa);
        m.rhs(0.0, &b, &mut fb);
        for r in 0..2 {
            assert!(
                ((fa[r] - fb[r]) / (2.0 * h) - jac[r * 2 + k]).abs() < 1e-8,
                "J[{r}][{k}]"
            );
        }
    }
    for k in 0..6 {
        let mut mp = ode(NormalFormNs, &[0.1, 1.0, 0.3, -0.2, 0.7, 1.3]);
        let base = mp.params().to_vec();
        let (mut fa, mut fb) = ([0.0; 2], [0.0; 2]);
        mp.set_param(k, base[k] + h);
        mp.rhs(0.0, &u, &mut fa);
        mp.set_param(k, base[k] - h);
        mp.rhs(0.0, &u, &mut fb);
        for r in 0..2 {
            assert!(
                ((fa[r] - fb[r]) / (2.0 * h) - pjac[r * 6 + k]).abs() < 1e-8,
                "dF{r}/dp{k}"
            );
        }
    }
}

#[test]
fn chenciner_point_of_a_normal_form_in_curved_coordinates() {
    // r' = mu r + a r^3 + b r^5 in coordinates with quadratic terms: the NS curve in (mu, a) is
    // mu = 0, its first Lyapunov coefficient is proportional to a (the curved coordinates
    // change it by no offset: the quadratic terms' contributions must cancel, which checks
    // them), so the Chenciner point is at a = 0.
    let mut m = ode(NormalFormNs, &[-0.02, 1.0, 0.3, -1.0, 0.7, 1.3]);
    let (ns, curve) = ns_curve_from_rest(&mut m, "mu", "a", (-0.5, 0.5));
    assert!(ns.param.abs() < 1e-10, "NS at mu = {}", ns.param);
    for s in &curve.special_points {
        println!(
            "{} at (mu, a) = ({:.3e}, {:.10}): {:?}",
            s.kind.label(),
            s.param,
            s.param2,
            s.note
        );
    }
    let ratios: Vec<f64> = curve
        .points
        .iter()
        .filter(|p| p.param2.abs() > 0.05)
        .map(|p| p.first_lyapunov.unwrap_or(f64::NAN) / p.param2)
        .collect();
    println!("d / a along the curve: {ratios:?}");
    for p in &curve.points {
        assert!(p.param.abs() < 1e-9, "mu = {:e} at a = {}", p.param, p.param2);
    }
    // In polar form the map is r -> r (1 + a T r^2 + ...); with |q| = 1 the state is
    // x = z q + conj(z q), |x|^2 = 2 |z|^2, so d = 2 a T. The second differences of the
    // monodromy (step 1e-3) carry a relative error of about 2e-5.
    let t = 2.0 * std::f64::consts::PI / 1.3;
    assert!(
        ratios.iter().all(|r| (r / (2.0 * t) - 1.0).abs() < 1e-4),
        "{ratios:?} vs 2T = {}",
        2.0 * t
    );
    // Its zero: d = 0 at a = 0, to that error over the slope 2T (about 1e-5 in a).
    let ch: Vec<f64> = curve.special(CurveSpecialKind::CH).map(|s| s.param2).collect();
    assert!(ch.len() == 1 && ch[0].abs() < 2e-5, "Chenciner at a = {ch:?}");
}

/// The NS point of the fixed point 0 in `param` over [-0.05, 0.05] (the start value inside),
/// and its curve in (`param`, `param2`) over `range2`.
fn ns_curve_from_rest(
    m: &mut Ode,
    param: &str,
    param2: &str,
    range2: (f64, f64),
) -> (OrbitSpecialPoint, BifurcationCurve) {
    let branch = continue_orbit(
        m,
        &[0.0, 0.0],
        param,
        &OrbitContinuationOptions::default().with_range(-0.05, 0.05),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let ns = branch
        .special(OrbitSpecialKind::NS)
        .next()
        .unwrap_or_else(|| panic!("no NS point: {:?}", branch.special_points))
        .clone();
    let options = CurveOptions::default().with_ranges((-0.05, 0.05), range2);
    let curve = continue_bifurcation_from(m, &branch, &ns, param2, &options).unwrap_or_else(|e| panic!("{e}"));
    (ns, curve)
}

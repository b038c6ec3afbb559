//! Curves of folds and Hopf points of equilibria in two parameters against the normal forms of
//! their codimension-two points: the Bogdanov-Takens normal form (fold curve `b1 = b2^2 / 4`,
//! Hopf curve `b1 = 0`, `b2 < 0`, BT at the origin), the same in coordinates bent by a
//! nonlinear change (the curves in the parameter plane do not move), the cusp normal form
//! (fold curve `27 b1^2 = 4 b2^3`, CP at the origin) and the Bautin normal form (Hopf curve
//! `beta1 = 0` with `l1 = 2 beta2`, GH at `beta2 = 0`); a curve of centres (`l1 = 0`
//! identically: no GH reported from its noise); and the refusals: a start that is no LP
//! or H point, equal parameters, a start outside the ranges.

mod common_periodic;

use common_periodic::{Field, ode};
use sleigh_analysis::ode::Ode;
use sleigh_analysis::steady::{
    BranchOptions, SteadyBranch, SteadyCurve, SteadyCurveKind, SteadyCurveOptions, SteadyCurveSpecialKind, SteadyError,
    SteadySpecialKind, continue_steady, continue_steady_curve_from,
};
use sleigh_generated::Model;

/// The Bogdanov-Takens normal form `x' = y`, `y' = b1 + b2 x + x^2 + s x y`, parameters
/// `(b1, b2, s)`; with `bent`, written in `X = x`, `Y = y + x^2`:
/// `X' = Y - X^2`, `Y' = b1 + b2 X + X^2 + (s + 2) X (Y - X^2)`.
struct Bt {
    bent: bool,
}

impl Field for Bt {
    fn name(&self) -> &'static str {
        "bogdanov_takens"
    }
    fn states(&self) -> &'static [&'static str] {
        &["x", "y"]
    }
    fn params(&self) -> &'static [&'static str] {
        &["b1", "b2", "s"]
    }
    fn rhs(&self, p: &[f64], _t: f64, v: &[f64], out: &mut [f64]) {
        let (x, y) = (v[0], v[1]);
        if self.bent {
            let u = y - x * x;
            out[0] = u;
            out[1] = p[0] + p[1] * x + x * x + (p[2] + 2.0) * x * u;
        } else {
            out[0] = y;
            out[1] = p[0] + p[1] * x + x * x + p[2] * x * y;
        }
    }
    fn jac(&self, p: &[f64], _t: f64, v: &[f64], out: &mut [f64]) {
        let (x, y) = (v[0], v[1]);
        if self.bent {
            let u = y - x * x;
            let k = p[2] + 2.0;
            out.copy_from_slice(&[-2.0 * x, 1.0, p[1] + 2.0 * x + k * (u - 2.0 * x * x), k * x]);
        } else {
            out.copy_from_slice(&[0.0, 1.0, p[1] + 2.0 * x + p[2] * y, p[2] * x]);
        }
    }
    fn pjac(&self, _p: &[f64], _t: f64, v: &[f64], out: &mut [f64]) {
        let (x, y) = (v[0], v[1]);
        let s_column = if self.bent { x * (y - x * x) } else { x * y };
        out.copy_from_slice(&[0.0, 0.0, 0.0, 1.0, x, s_column]);
    }
    fn energy(&self, _p: &[f64], x: &[f64]) -> f64 {
        (x[0] * x[0] + x[1] * x[1]) / 2.0
    }
    fn power(&self, _p: &[f64], _t: f64, _x: &[f64]) -> f64 {
        0.0
    }
}

/// The cusp normal form `x' = b1 + b2 x - x^3`, parameters `(b1, b2)`.
struct Cusp;

impl Field for Cusp {
    fn name(&self) -> &'static str {
        "cusp"
    }
    fn states(&self) -> &'static [&'static str] {
        &["x"]
    }
    fn params(&self) -> &'static [&'static str] {
        &["b1", "b2"]
    }
    fn rhs(&self, p: &[f64], _t: f64, x: &[f64], out: &mut [f64]) {
        out[0] = p[0] + p[1] * x[0] - x[0].powi(3);
    }
    fn jac(&self, p: &[f64], _t: f64, x: &[f64], out: &mut [f64]) {
        out[0] = p[1] - 3.0 * x[0] * x[0];
    }
    fn pjac(&self, _p: &[f64], _t: f64, x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[1.0, x[0]]);
    }
    fn energy(&self, _p: &[f64], x: &[f64]) -> f64 {
        x[0] * x[0] / 2.0
    }
    fn power(&self, _p: &[f64], _t: f64, _x: &[f64]) -> f64 {
        0.0
    }
}

/// The Bautin normal form, in polar form `r' = r (beta1 + beta2 r^2 - r^4)`, `theta' = 1`:
/// `x' = c x - y`, `y' = x + c y` with `c = beta1 + beta2 r^2 - r^4`; parameters
/// `(beta1, beta2)`.
struct Bautin;

impl Field for Bautin {
    fn name(&self) -> &'static str {
        "bautin"
    }
    fn states(&self) -> &'static [&'static str] {
        &["x", "y"]
    }
    fn params(&self) -> &'static [&'static str] {
        &["beta1", "beta2"]
    }
    fn rhs(&self, p: &[f64], _t: f64, v: &[f64], out: &mut [f64]) {
        let (x, y) = (v[0], v[1]);
        let r2 = x * x + y * y;
        let c = p[0] + p[1] * r2 - r2 * r2;
        out[0] = c * x - y;
        out[1] = x + c * y;
    }
    fn jac(&self, p: &[f64], _t: f64, v: &[f64], out: &mut [f64]) {
        let (x, y) = (v[0], v[1]);
        let r2 = x * x + y * y;
        let c = p[0] + p[1] * r2 - r2 * r2;
        // dc/dx = 2 x (beta2 - 2 r^2), dc/dy likewise.
        let g = 2.0 * (p[1] - 2.0 * r2);
        out.copy_from_slice(&[c + g * x * x, g * x * y - 1.0, 1.0 + g * x * y, c + g * y * y]);
    }
    fn pjac(&self, _p: &[f64], _t: f64, v: &[f64], out: &mut [f64]) {
        let (x, y) = (v[0], v[1]);
        let r2 = x * x + y * y;
        out.copy_from_slice(&[x, x * r2, y, y * r2]);
    }
    fn energy(&self, _p: &[f64], x: &[f64]) -> f64 {
        (x[0] * x[0] + x[1] * x[1]) / 2.0
    }
    fn power(&self, _p: &[f64], _t: f64, _x: &[f64]) -> f64 {
        0.0
    }
}

/// The unforced Duffing oscillator `x' = v`, `v' = -c v - k u - u^3` in `u = x - X0` (the
/// equilibrium off the origin, so that the differences of `l1` carry rounding noise), parameters
/// `(c, k)`: a Hopf curve `c = 0` of centres (`l1 = 0` identically, conservative) ending at the
/// BT point `c = k = 0`.
struct Centre;

const X0: f64 = 0.37;

impl Field for Centre {
    fn name(&self) -> &'static str {
        "centre"
    }
    fn states(&self) -> &'static [&'static str] {
        &["x", "v"]
    }
    fn params(&self) -> &'static [&'static str] {
        &["c", "k"]
    }
    fn rhs(&self, p: &[f64], _t: f64, s: &[f64], out: &mut [f64]) {
        out[0] = s[1];
        let u = s[0] - X0;
        out[1] = -p[0] * s[1] - p[1] * u - u.powi(3);
    }
    fn jac(&self, p: &[f64], _t: f64, s: &[f64], out: &mut [f64]) {
        let u = s[0] - X0;
        out.copy_from_slice(&[0.0, 1.0, -p[1] - 3.0 * u * u, -p[0]]);
    }
    fn pjac(&self, _p: &[f64], _t: f64, s: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[0.0, 0.0, -s[1], X0 - s[0]]);
    }
    fn energy(&self, _p: &[f64], s: &[f64]) -> f64 {
        s[1] * s[1] / 2.0 + (s[0] - X0).powi(4) / 4.0
    }
    fn power(&self, _p: &[f64], _t: f64, _x: &[f64]) -> f64 {
        0.0
    }
}

/// The branch through `start` in parameter 0 over `range`, and its one point of `kind`.
fn branch_point(m: &mut Ode, start: &[f64], range: (f64, f64), kind: SteadySpecialKind) -> (SteadyBranch, usize) {
    let branch = continue_steady(m, start, 0, range, &BranchOptions::default()).unwrap();
    let found: Vec<usize> = (0..branch.special_points.len())
        .filter(|&k| branch.special_points[k].kind == kind)
        .collect();
    assert_eq!(found.len(), 1, "{:?}", branch.special_points);
    (branch, found[0])
}

fn curve_from(m: &mut Ode, branch: &SteadyBranch, k: usize, ranges: ((f64, f64), (f64, f64))) -> SteadyCurve {
    let options = SteadyCurveOptions::default().with_ranges(ranges.0, ranges.1);
    let before = m.params().to_vec();
    let param2 = m.info().parameter_names[1].clone();
    let curve = continue_steady_curve_from(m, branch, &branch.special_points[k], &param2, &options).unwrap();
    assert_eq!(m.params(), before.as_slice(), "parameters restored");
    curve
}

fn only(curve: &SteadyCurve, kind: SteadyCurveSpecialKind) -> &sleigh_analysis::steady::SteadyCurveSpecialPoint {
    let found: Vec<_> = curve.special(kind).collect();
    assert_eq!(found.len(), 1, "{kind:?}: {:?}", curve.special_points);
    found[0]
}

/// The fold and Hopf curves of the BT normal form (`bent`: in the bent coordinates).
fn bogdanov_takens(bent: bool) {
    // b2 = -1: equilibria x^2 - x + b1 = 0; H at b1 = 0 (x = 0), LP at b1 = 1/4 (x = 1/2).
    let mut m = ode(Bt { bent }, &[-0.1, -1.0, 1.0]);
    let x0 = (1.0 - 1.4f64.sqrt()) / 2.0;
    let start = [x0, if bent { x0 * x0 } else { 0.0 }];
    let ranges = ((-1.0, 1.0), (-1.5, 1.5));

    let (branch, k) = branch_point(&mut m, &start, (-0.5, 0.5), SteadySpecialKind::LP);
    let fold = curve_from(&mut m, &branch, k, ranges);
    assert_eq!(fold.kind, SteadyCurveKind::LP);
    assert!(fold.points.len() > 10);
    for p in &fold.points {
        assert!(
            (p.param - p.param2 * p.param2 / 4.0).abs() < 1e-10,
            "b1 = b2^2/4: {p:?}"
        );
        assert!((p.state[0] + p.param2 / 2.0).abs() < 1e-10, "x = -b2/2: {p:?}");
    }
    // Both ends on the b2 range, the curve through the origin.
    let b2: Vec<f64> = fold.special(SteadyCurveSpecialKind::EP).map(|e| e.param2).collect();
    assert!(
        b2.iter().any(|v| (v + 1.5).abs() < 1e-9) && b2.iter().any(|v| (v - 1.5).abs() < 1e-9),
        "{b2:?}"
    );
    let bt = only(&fold, SteadyCurveSpecialKind::BT);
    assert!(bt.located);
    assert!(bt.param.abs() < 1e-8 && bt.param2.abs() < 1e-8, "BT at {bt:?}");
    assert!(bt.state.iter().all(|v| v.abs() < 1e-8), "{bt:?}");
    // The quadratic coefficient does not vanish (x^2 has coefficient 1): no cusp, no other point.
    assert_eq!(fold.special_points.len(), 3, "{:?}", fold.special_points);

    let (branch, k) = branch_point(&mut m, &start, (-0.5, 0.5), SteadySpecialKind::H);
    let hopf = curve_from(&mut m, &branch, k, ranges);
    assert_eq!(hopf.kind, SteadyCurveKind::H);
    for p in &hopf.points {
        assert!(p.param.abs() < 1e-10 && p.param2 < 1e-8, "b1 = 0, b2 < 0: {p:?}");
        assert!(p.state.iter().all(|v| v.abs() < 1e-10), "at the origin: {p:?}");
        // kappa = omega^2 = det J = -b2.
        let kappa = hopf.test_value(p, SteadyCurveSpecialKind::BT).unwrap();
        assert!((kappa + p.param2).abs() < 1e-10, "kappa {kappa} at b2 = {}", p.param2);
    }
    let bt = only(&hopf, SteadyCurveSpecialKind::BT);
    assert!(bt.param.abs() < 1e-8 && bt.param2.abs() < 1e-8, "BT at {bt:?}");
    let ends: Vec<_> = hopf.special(SteadyCurveSpecialKind::EP).collect();
    assert!(ends.iter().any(|e| (e.param2 + 1.5).abs() < 1e-9), "{ends:?}");
    assert!(
        ends.iter()
            .any(|e| e.note.as_deref().is_some_and(|n| n.contains("Bogdanov-Takens"))),
        "the curve ends past BT: {ends:?}"
    );
    // l1 keeps its sign along the curve: no GH.
    assert_eq!(hopf.special(SteadyCurveSpecialKind::GH).count(), 0);
}

#[test]
fn bogdanov_takens_normal_form() {
    bogdanov_takens(false);
}

#[test]
fn bogdanov_takens_curves_do_not_move_under_a_change_of_coordinates() {
    bogdanov_takens(true);
}

#[test]
fn cusp_normal_form() {
    // b2 = 1, b1 = 0: x = 0 on the middle branch, folds at x = -+ 1/sqrt 3.
    let mut m = ode(Cusp, &[0.0, 1.0]);
    let branch = continue_steady(&mut m, &[0.0], 0, (-1.0, 1.0), &BranchOptions::default()).unwrap();
    let k = branch
        .special_points
        .iter()
        .position(|s| s.kind == SteadySpecialKind::LP)
        .unwrap();
    let curve = curve_from(&mut m, &branch, k, ((-1.0, 1.0), (-0.5, 1.2)));
    for p in &curve.points {
        let (b1, b2, x) = (p.param, p.param2, p.state[0]);
        assert!(
            (27.0 * b1 * b1 - 4.0 * b2.powi(3)).abs() < 1e-10,
            "27 b1^2 = 4 b2^3: {p:?}"
        );
        assert!((b2 - 3.0 * x * x).abs() < 1e-10, "{p:?}");
    }
    let cp = only(&curve, SteadyCurveSpecialKind::CP);
    assert!(cp.located);
    assert!(
        cp.param.abs() < 1e-8 && cp.param2.abs() < 1e-8 && cp.state[0].abs() < 1e-8,
        "CP at {cp:?}"
    );
    // Through the cusp onto the other fold: both ends on b2 = 1.2, with b1 of both signs.
    let ends: Vec<_> = curve.special(SteadyCurveSpecialKind::EP).collect();
    assert_eq!(ends.len(), 2);
    assert!(ends.iter().all(|e| (e.param2 - 1.2).abs() < 1e-9), "{ends:?}");
    assert!(ends[0].param * ends[1].param < 0.0);
}

#[test]
fn bautin_normal_form() {
    // beta2 = -1/2: a supercritical Hopf point at beta1 = 0.
    let mut m = ode(Bautin, &[-0.3, -0.5]);
    let (branch, k) = branch_point(&mut m, &[0.0, 0.0], (-1.0, 1.0), SteadySpecialKind::H);
    let curve = curve_from(&mut m, &branch, k, ((-1.0, 1.0), (-1.0, 1.0)));
    for p in &curve.points {
        assert!(
            p.param.abs() < 1e-10 && p.state.iter().all(|v| v.abs() < 1e-10),
            "{p:?}"
        );
        // With |q| = 1 the normal form r' = r (beta1 + beta2 r^2) has l1 = 2 beta2.
        let l1 = curve.test_value(p, SteadyCurveSpecialKind::GH).unwrap();
        assert!((l1 - 2.0 * p.param2).abs() < 2e-8, "l1 {l1} at beta2 = {}", p.param2);
    }
    let gh = only(&curve, SteadyCurveSpecialKind::GH);
    assert!(gh.located);
    // l1 carries the O(h^2) truncation of the second differences (h = 1e-4: 1.5e-8 from the
    // r^4 term), so its zero sits 7.5e-9 from beta2 = 0.
    assert!(gh.param.abs() < 1e-10 && gh.param2.abs() < 1e-8, "GH at {gh:?}");
    assert_eq!(
        curve.special_points.len(),
        3,
        "GH and the two ends: {:?}",
        curve.special_points
    );
}

#[test]
fn a_curve_of_centres_has_no_generalized_hopf_points() {
    let mut m = ode(Centre, &[-0.2, 1.0]);
    let (branch, k) = branch_point(&mut m, &[X0, 0.0], (-0.5, 0.5), SteadySpecialKind::H);
    let curve = curve_from(&mut m, &branch, k, ((-0.5, 0.5), (-0.5, 1.5)));
    for p in &curve.points {
        assert!(p.param.abs() < 1e-10 && p.param2 > -1e-8, "c = 0, k > 0: {p:?}");
    }
    assert_eq!(
        curve.special(SteadyCurveSpecialKind::GH).count(),
        0,
        "{:?}",
        curve.special_points
    );
    let bt = only(&curve, SteadyCurveSpecialKind::BT);
    assert!(bt.param.abs() < 1e-8 && bt.param2.abs() < 1e-8, "BT at {bt:?}");
}

#[test]
fn refusals() {
    let mut m = ode(Bautin, &[-0.3, -0.5]);
    let branch = continue_steady(&mut m, &[0.0, 0.0], 0, (-1.0, 1.0), &BranchOptions::default()).unwrap();
    let ep = branch
        .special_points
        .iter()
        .find(|s| s.kind == SteadySpecialKind::EP)
        .unwrap();
    let options = SteadyCurveOptions::default().with_ranges((-1.0, 1.0), (-1.0, 1.0));
    let invalid = |r: Result<SteadyCurve, SteadyError>, words: &str| match r {
        Err(SteadyError::InvalidInput { message }) => assert!(message.contains(words), "{message}"),
        other => panic!("expected bad input ({words}), got {other:?}"),
    };
    invalid(
        continue_steady_curve_from(&mut m, &branch, ep, "beta2", &options),
        "starts at an LP or H point",
    );
    let h = branch
        .special_points
        .iter()
        .find(|s| s.kind == SteadySpecialKind::H)
        .unwrap();
    invalid(
        continue_steady_curve_from(&mut m, &branch, h, "beta1", &options),
        "must differ",
    );
    invalid(
        continue_steady_curve_from(&mut m, &branch, h, "gamma", &options),
        "gamma",
    );
    let outside = SteadyCurveOptions::default().with_ranges((-1.0, 1.0), (0.0, 1.0));
    invalid(
        continue_steady_curve_from(&mut m, &branch, h, "beta2", &outside),
        "outside the ranges",
    );
}

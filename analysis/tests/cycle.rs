//! Cycles of autonomous models against the Hopf normal form in polar coordinates,
//! `r' = r (mu + l r^2 + q r^4)`, `theta' = omega`: cycles at the roots of
//! `mu + l r^2 + q r^4 = 0`, of period `2 pi / omega`, with the non-trivial multiplier
//! `exp(T d/dr[mu + l r^2 + q r^4] r) = exp(T r^2 (2 l + 4 q r^2))`; with `q < 0 < l` a fold of
//! cycles at `mu = -l^2 / (4 q)`. Single against multiple shooting on an unstable cycle, the
//! continuation with its fold, the switch at a Hopf point of an equilibrium branch, and the
//! refusals (an equilibrium as guess, a guess near no cycle, a degenerate Hopf point). And the
//! first period doubling of Rössler's system (`a = b = 0.2`, at `c = 2.8324`), cross-checked: a
//! multiplier -1 where it is located, the doubled cycle of twice the period that is not the
//! primary one.

mod common_periodic;

use common_periodic::{Field, ode};
use sleigh_analysis::cycle::{
    Cycle, CycleContinuationOptions, CycleOptions, HopfPoint, continue_cycle, continue_period_doubled_cycle,
    cycle_from_hopf, find_cycle,
};
use sleigh_analysis::integrate::{Integrator, Options};
use sleigh_analysis::ode::Ode;
use sleigh_analysis::periodic::{OrbitError, OrbitSpecialKind};
use sleigh_analysis::steady::{BranchOptions, SteadySpecialKind, continue_steady};
use sleigh_generated::Model;
use std::f64::consts::PI;

/// `x' = mu x - omega y + g(r^2) x`, `y' = omega x + mu y + g(r^2) y`, `g = l r^2 + q r^4`;
/// parameters `(mu, l, q, omega)`.
struct Polar;

impl Field for Polar {
    fn name(&self) -> &'static str {
        "polar_hopf"
    }
    fn states(&self) -> &'static [&'static str] {
        &["x", "y"]
    }
    fn params(&self) -> &'static [&'static str] {
        &["mu", "l", "q", "omega"]
    }
    fn rhs(&self, p: &[f64], _t: f64, v: &[f64], out: &mut [f64]) {
        let (x, y) = (v[0], v[1]);
        let r2 = x * x + y * y;
        let a = p[0] + p[1] * r2 + p[2] * r2 * r2;
        out[0] = a * x - p[3] * y;
        out[1] = p[3] * x + a * y;
    }
    fn jac(&self, p: &[f64], _t: f64, v: &[f64], out: &mut [f64]) {
        let (x, y) = (v[0], v[1]);
        let r2 = x * x + y * y;
        let a = p[0] + p[1] * r2 + p[2] * r2 * r2;
        // da/dx = (2 l + 4 q r^2) x
        let g = 2.0 * p[1] + 4.0 * p[2] * r2;
        out[0] = a + g * x * x;
        out[1] = -p[3] + g * x * y;
        out[2] = p[3] + g * x * y;
        out[3] = a + g * y * y;
    }
    fn pjac(&self, _p: &[f64], _t: f64, v: &[f64], out: &mut [f64]) {
        let (x, y) = (v[0], v[1]);
        let r2 = x * x + y * y;
        out.copy_from_slice(&[x, x * r2, x * r2 * r2, -y, y, y * r2, y * r2 * r2, x]);
    }
    fn energy(&self, _p: &[f64], x: &[f64]) -> f64 {
        (x[0] * x[0] + x[1] * x[1]) / 2.0
    }
    fn power(&self, _p: &[f64], _t: f64, _x: &[f64]) -> f64 {
        0.0
    }
}

fn radius(c: &[f64]) -> f64 {
    c[0].hypot(c[1])
}

/// The non-trivial multiplier of the cycle of radius `r` (see the module doc).
fn multiplier(p: &[f64], r: f64) -> f64 {
    let r2 = r * r;
    (2.0 * PI / p[3] * r2 * (2.0 * p[1] + 4.0 * p[2] * r2)).exp()
}

fn check_cycle(c: &Cycle, p: &[f64], r: f64, tol: f64) {
    assert!(
        (radius(&c.state0) - r).abs() < tol,
        "radius {} against {r}",
        radius(&c.state0)
    );
    assert!((c.period - 2.0 * PI / p[3]).abs() < tol, "period {}", c.period);
    let others = c.floquet.nontrivial();
    assert_eq!(others.len(), 1);
    let mu = multiplier(p, r);
    assert!(
        (others[0].re - mu).abs() < tol * mu.max(1.0) && others[0].im == 0.0,
        "{others:?} against {mu}"
    );
    assert_eq!(c.stable(), mu < 1.0);
    assert!(c.floquet.trivial_defect < 1e-9, "trivial multiplier {:?}", c.floquet);
    assert!(c.floquet.eigenvector_defect < 1e-9, "{:?}", c.floquet);
    assert!(c.floquet.floquet.liouville_defect < 1e-9, "{:?}", c.floquet);
}

#[test]
fn supercritical_cycle_radius_period_and_multiplier() {
    let p = [0.2, -1.0, 0.0, 2.0];
    let m = ode(Polar, &p);
    let r = 0.2f64.sqrt();
    // A guess off the cycle and off its period; without a period, the first return gives it.
    for (segments, period) in [(1, Some(3.0)), (3, Some(3.0)), (1, None)] {
        let options = CycleOptions::default().with_segments(segments);
        let c = find_cycle(&m, &[0.6, 0.1], period, &options).unwrap_or_else(|e| panic!("{e}"));
        check_cycle(&c, &p, r, 1e-10);
        // The phase condition: x_0 on the line through the guess normal to the flow there.
        let mut f = [0.0; 2];
        m.rhs(0.0, &[0.6, 0.1], &mut f);
        let along = f[0] * (c.state0[0] - 0.6) + f[1] * (c.state0[1] - 0.1);
        assert!(along.abs() < 1e-12, "phase condition {along}");
    }
}

#[test]
fn subcritical_unstable_cycle_single_and_multiple_shooting_agree() {
    let p = [-0.2, 1.0, 0.0, 1.5];
    let m = ode(Polar, &p);
    let r = 0.2f64.sqrt();
    let single = find_cycle(&m, &[0.5, 0.0], Some(4.0), &CycleOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let multiple = find_cycle(&m, &[0.5, 0.0], Some(4.0), &CycleOptions::default().with_segments(4))
        .unwrap_or_else(|e| panic!("{e}"));
    for c in [&single, &multiple] {
        check_cycle(c, &p, r, 1e-9);
        assert!(!c.stable());
    }
    assert!((single.state0[0] - multiple.state0[0]).abs() < 1e-10);
    assert!((single.state0[1] - multiple.state0[1]).abs() < 1e-10);
    assert!((single.period - multiple.period).abs() < 1e-10);
    let (a, b) = (single.floquet.nontrivial()[0].re, multiple.floquet.nontrivial()[0].re);
    assert!((a - b).abs() < 1e-9 * a, "{a} {b}");
}

#[test]
fn fold_of_cycles_located_and_both_branches_on_the_oracle() {
    // g = r^2 - r^4: cycles r^2 = (1 +- sqrt(1 + 4 mu))/2, the fold at mu = -1/4, r^2 = 1/2.
    let p = [-0.1, 1.0, -1.0, 1.0];
    let mut m = ode(Polar, &p);
    let outer = ((1.0 + 0.6f64.sqrt()) / 2.0).sqrt();
    let start =
        find_cycle(&m, &[outer + 0.05, 0.0], Some(6.0), &CycleOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    assert!(start.stable());
    let options = CycleContinuationOptions::default().with_range(-0.5, -0.02);
    let branch = continue_cycle(&mut m, &start, 0, &options).unwrap_or_else(|e| panic!("{e}"));
    let folds: Vec<_> = branch.special(OrbitSpecialKind::LP).collect();
    assert_eq!(folds.len(), 1, "{:?}", branch.special_points);
    assert!(
        (folds[0].point.param + 0.25).abs() < 1e-8,
        "LP at {}",
        folds[0].point.param
    );
    assert!((radius(&folds[0].point.state0).powi(2) - 0.5).abs() < 1e-4);
    assert_eq!(branch.special(OrbitSpecialKind::PD).count(), 0);
    let (mut stable, mut unstable) = (0, 0);
    for pt in &branch.points {
        let r2 = radius(&pt.state0).powi(2);
        let d = (1.0 + 4.0 * pt.param).max(0.0).sqrt();
        let on_outer = (r2 - (1.0 + d) / 2.0).abs() < 1e-8;
        let on_inner = (r2 - (1.0 - d) / 2.0).abs() < 1e-8;
        assert!(on_outer || on_inner, "mu = {}: r^2 = {r2}", pt.param);
        assert!((pt.period - 2.0 * PI).abs() < 1e-8);
        if pt.stable {
            stable += 1;
        } else {
            unstable += 1;
        }
        assert!(pt.trivial_defect < 1e-7, "{pt:?}");
        assert_eq!(pt.stable, on_outer || (r2 - 0.5).abs() < 1e-3, "{pt:?}");
    }
    assert!(
        stable > 2 && unstable > 2,
        "{stable} stable, {unstable} unstable points"
    );
    // The model's parameters are restored.
    assert_eq!(m.params(), &p);
}

/// The H point of the equilibrium branch through the origin in `mu`, as `continue-equilibria`
/// finds it.
fn hopf_point(m: &mut Ode) -> HopfPoint {
    let branch = continue_steady(m, &[0.0, 0.0], 0, (-0.3, 0.3), &BranchOptions::default()).unwrap();
    let h = branch
        .special_points
        .iter()
        .find(|s| s.kind == SteadySpecialKind::H)
        .unwrap_or_else(|| panic!("no H point: {:?}", branch.special_points));
    let data = h.hopf.as_ref().unwrap();
    HopfPoint {
        state: h.state.clone(),
        param: 0,
        value: h.param,
        omega: data.frequency,
        l1: *data.lyapunov.as_ref().unwrap(),
    }
}

#[test]
fn hopf_switch_onto_the_cycle_branch_on_the_right_side() {
    for l in [-1.0, 1.0] {
        let p = [-0.25, l, 0.0, 2.0];
        let mut m = ode(Polar, &p);
        let h = hopf_point(&mut m);
        assert!(h.value.abs() < 1e-10 && (h.omega - 2.0).abs() < 1e-10);
        let start = cycle_from_hopf(&mut m, &h, 0.1, &CycleOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(m.params(), &p);
        // The side: mu > 0 (where the origin is unstable) when supercritical, mu < 0 when
        // subcritical; the normal form is exact here, so the predicted mu has the cycle of
        // radius sqrt(2) |z| = 0.1/sqrt(2).
        assert_eq!(start.param_value.signum(), -l, "l = {l}: {}", start.param_value);
        assert!((start.transversality - 1.0).abs() < 1e-6);
        let mut q = p;
        q[0] = start.param_value;
        let r = (-start.param_value / l).sqrt();
        assert!((r - 0.1 / 2f64.sqrt()).abs() < 1e-12);
        check_cycle(&start.cycle, &q, r, 1e-10);
        assert_eq!(start.cycle.stable(), l < 0.0);
        assert!((start.predicted_period - PI).abs() < 1e-10);
        // And the branch from there, away from the H point.
        let range = if l < 0.0 { (0.0, 0.3) } else { (-0.3, 0.0) };
        let options = CycleContinuationOptions::default().with_range(range.0, range.1);
        m.set_params(&start.cycle.params);
        let branch = continue_cycle(&mut m, &start.cycle, 0, &options).unwrap_or_else(|e| panic!("{e}"));
        let far = branch.points.iter().map(|pt| pt.param.abs()).fold(0.0, f64::max);
        assert!(far > 0.29, "the branch reached only |mu| = {far}");
        for pt in &branch.points {
            assert!((radius(&pt.state0).powi(2) + pt.param / l).abs() < 1e-8, "{pt:?}");
            assert_eq!(pt.stable, l < 0.0);
        }
    }
}

#[test]
fn refusals_equilibrium_guess_no_cycle_and_degenerate_hopf() {
    let mut m = ode(Polar, &[0.2, -1.0, 0.0, 1.0]);
    let e = find_cycle(&m, &[0.0, 0.0], Some(6.0), &CycleOptions::default()).err();
    assert!(
        matches!(&e, Some(OrbitError::InvalidInput { message }) if message.contains("equilibrium")),
        "{e:?}"
    );
    // No cycle at all (mu < 0, l < 0): the iterates fall onto the focus or the period leaves
    // its window; a numerical failure, not bad input.
    m.set_param(0, -0.2);
    let e = find_cycle(&m, &[0.5, 0.0], Some(6.0), &CycleOptions::default()).err();
    assert!(
        e.as_ref()
            .is_some_and(|e| !matches!(e, OrbitError::InvalidInput { .. })),
        "{e:?}"
    );
    // A centre (l = q = 0): l1 = 0, the normal form fixes no amplitude.
    let mut centre = ode(Polar, &[-0.25, 0.0, 0.0, 1.0]);
    let h = hopf_point(&mut centre);
    let e = cycle_from_hopf(&mut centre, &h, 0.1, &CycleOptions::default()).err();
    assert!(
        matches!(&e, Some(OrbitError::NoCycle { message }) if message.contains("degenerate")),
        "{e:?}"
    );
}

/// Rössler's system `x' = -y - z`, `y' = x + a y`, `z' = b + z (x - c)`; parameters `(a, b, c)`.
struct Rossler;

impl Field for Rossler {
    fn name(&self) -> &'static str {
        "rossler"
    }
    fn states(&self) -> &'static [&'static str] {
        &["x", "y", "z"]
    }
    fn params(&self) -> &'static [&'static str] {
        &["a", "b", "c"]
    }
    fn rhs(&self, p: &[f64], _t: f64, v: &[f64], out: &mut [f64]) {
        out[0] = -v[1] - v[2];
        out[1] = v[0] + p[0] * v[1];
        out[2] = p[1] + v[2] * (v[0] - p[2]);
    }
    fn jac(&self, p: &[f64], _t: f64, v: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[0.0, -1.0, -1.0, 1.0, p[0], 0.0, v[2], 0.0, v[0] - p[2]]);
    }
    fn pjac(&self, _p: &[f64], _t: f64, v: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[0.0, 0.0, 0.0, v[1], 0.0, 0.0, 0.0, 1.0, -v[2]]);
    }
    fn energy(&self, _p: &[f64], x: &[f64]) -> f64 {
        x.iter().map(|v| v * v).sum::<f64>() / 2.0
    }
    fn power(&self, _p: &[f64], _t: f64, _x: &[f64]) -> f64 {
        0.0
    }
}

#[test]
fn rossler_period_doubling_located_and_switched_onto_the_doubled_cycle() {
    let mut m = ode(Rossler, &[0.2, 0.2, 2.5]);
    // A state on the attracting cycle: the end of a simulation past its transient.
    let mut integrator = Integrator::for_model(&m);
    let settled = integrator
        .flow(&m, 0.0, &[1.0, 1.0, 0.0], 300.0, &Options::with_tol(1e-10, 1e-10))
        .unwrap_or_else(|e| panic!("{e}"));
    let start = find_cycle(&m, &settled.x, None, &CycleOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    assert!(start.stable());
    let options = CycleContinuationOptions::default().with_range(2.5, 3.2);
    let branch = continue_cycle(&mut m, &start, 2, &options).unwrap_or_else(|e| panic!("{e}"));
    let pds: Vec<_> = branch.special(OrbitSpecialKind::PD).collect();
    assert_eq!(pds.len(), 1, "{:?}", branch.special_points);
    let pd = pds[0];
    // Where it is located a non-trivial multiplier is -1 (the trivial one stays 1).
    let at_minus_one = pd
        .point
        .multipliers
        .iter()
        .enumerate()
        .filter(|&(i, _)| i != pd.point.trivial)
        .map(|(_, m)| (m.re + 1.0).hypot(m.im))
        .fold(f64::INFINITY, f64::min);
    assert!(at_minus_one < 1e-6, "{pd:?}");
    assert!(pd.point.trivial_defect < 1e-8);
    assert!(
        pd.point.param > 2.7 && pd.point.param < 2.95,
        "PD at c = {}",
        pd.point.param
    );
    // Stable before, unstable after.
    for p in &branch.points {
        if (p.param - pd.point.param).abs() > 1e-3 {
            assert_eq!(p.stable, p.param < pd.point.param, "{p:?}");
        }
    }
    let (doubled, after) =
        continue_period_doubled_cycle(&mut m, pd, 2, &options, 1e-3).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        (doubled.period / pd.point.period - 2.0).abs() < 1e-3,
        "{} {}",
        doubled.period,
        pd.point.period
    );
    // Not the primary cycle traversed twice: half its period does not bring it back.
    let half = integrator
        .flow(
            &m,
            0.0,
            &doubled.state0,
            doubled.period / 2.0,
            &Options::with_tol(1e-12, 1e-12),
        )
        .unwrap_or_else(|e| panic!("{e}"));
    let back = half
        .x
        .iter()
        .zip(&doubled.state0)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(back > 1e-4, "{back}");
    // Beyond the flip the doubled cycle is the stable one, of about twice the period.
    let beyond: Vec<_> = after
        .points
        .iter()
        .filter(|p| p.param > pd.point.param + 0.05)
        .collect();
    assert!(!beyond.is_empty(), "{:?}", after.ends);
    for p in beyond {
        assert!(p.stable && p.period > 1.9 * pd.point.period, "{p:?}");
    }
}

//! Equilibria of the full right-hand side against analytic oracles: a linear system with a
//! known spectrum, the Hopf normal form (location and first Lyapunov coefficient, both signs),
//! a planar Hopf point with quadratic terms against the Guckenheimer-Holmes formula, a fold with
//! a neutral saddle on its lower branch, and the unforced Duffing oscillator (its equilibria and
//! pitchfork in closed form); and the refusals: a time-dependent right-hand side, a guess from
//! which Newton cannot converge.

mod common_periodic;

use common_periodic::{Duffing, Field, ode};
use sleigh_analysis::linalg::c64;
use sleigh_analysis::steady::{
    BranchOptions, SteadyError, SteadyKind, SteadyOptions, SteadySpecialKind, continue_steady, find_equilibrium,
};
use sleigh_generated::Model;

/// `x' = A x` with `A = [[a, -b, 1], [b, a, 2], [0, 0, c]]`: eigenvalues `a +- i b` and `c`.
struct Linear;

impl Field for Linear {
    fn name(&self) -> &'static str {
        "linear"
    }
    fn states(&self) -> &'static [&'static str] {
        &["x", "y", "z"]
    }
    fn params(&self) -> &'static [&'static str] {
        &["a", "b", "c"]
    }
    fn rhs(&self, p: &[f64], t: f64, x: &[f64], out: &mut [f64]) {
        let mut j = [0.0; 9];
        self.jac(p, t, x, &mut j);
        for i in 0..3 {
            out[i] = (0..3).map(|k| j[i * 3 + k] * x[k]).sum();
        }
    }
    fn jac(&self, p: &[f64], _t: f64, _x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[p[0], -p[1], 1.0, p[1], p[0], 2.0, 0.0, 0.0, p[2]]);
    }
    fn pjac(&self, _p: &[f64], _t: f64, x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[x[0], -x[1], 0.0, x[1], x[0], 0.0, 0.0, 0.0, x[2]]);
    }
    fn energy(&self, _p: &[f64], x: &[f64]) -> f64 {
        x.iter().map(|v| v * v).sum::<f64>() / 2.0
    }
    fn power(&self, _p: &[f64], _t: f64, _x: &[f64]) -> f64 {
        0.0
    }
}

/// A planar Hopf point at `mu = 0`: `x' = mu x - y + f`, `y' = x + mu y + g` with the quadratic
/// and cubic terms `f = a1 x^2 + a2 x y + a3 y^2 + s x r^2 + b x^3`,
/// `g = c1 x^2 + c2 x y + c3 y^2 + s y r^2 + d y^3` (`r^2 = x^2 + y^2`); parameters
/// `(mu, s, a1, a2, a3, b, c1, c2, c3, d)`. With the quadratic and extra cubic coefficients zero
/// it is the normal form.
struct Planar;

impl Field for Planar {
    fn name(&self) -> &'static str {
        "planar_hopf"
    }
    fn states(&self) -> &'static [&'static str] {
        &["x", "y"]
    }
    fn params(&self) -> &'static [&'static str] {
        &["mu", "s", "a1", "a2", "a3", "b", "c1", "c2", "c3", "d"]
    }
    fn rhs(&self, p: &[f64], _t: f64, v: &[f64], out: &mut [f64]) {
        let (x, y) = (v[0], v[1]);
        let r2 = x * x + y * y;
        out[0] = p[0] * x - y + p[2] * x * x + p[3] * x * y + p[4] * y * y + p[1] * x * r2 + p[5] * x.powi(3);
        out[1] = x + p[0] * y + p[6] * x * x + p[7] * x * y + p[8] * y * y + p[1] * y * r2 + p[9] * y.powi(3);
    }
    fn jac(&self, p: &[f64], _t: f64, v: &[f64], out: &mut [f64]) {
        let (x, y) = (v[0], v[1]);
        let r2 = x * x + y * y;
        out[0] = p[0] + 2.0 * p[2] * x + p[3] * y + p[1] * (r2 + 2.0 * x * x) + 3.0 * p[5] * x * x;
        out[1] = -1.0 + p[3] * x + 2.0 * p[4] * y + 2.0 * p[1] * x * y;
        out[2] = 1.0 + 2.0 * p[6] * x + p[7] * y + 2.0 * p[1] * x * y;
        out[3] = p[0] + p[7] * x + 2.0 * p[8] * y + p[1] * (r2 + 2.0 * y * y) + 3.0 * p[9] * y * y;
    }
    fn pjac(&self, _p: &[f64], _t: f64, v: &[f64], out: &mut [f64]) {
        let (x, y) = (v[0], v[1]);
        let r2 = x * x + y * y;
        out.fill(0.0);
        out[..6].copy_from_slice(&[x, x * r2, x * x, x * y, y * y, x.powi(3)]);
        out[10] = y;
        out[11] = y * r2;
        out[16..20].copy_from_slice(&[x * x, x * y, y * y, y.powi(3)]);
    }
    fn energy(&self, _p: &[f64], x: &[f64]) -> f64 {
        (x[0] * x[0] + x[1] * x[1]) / 2.0
    }
    fn power(&self, _p: &[f64], _t: f64, _x: &[f64]) -> f64 {
        0.0
    }
}

/// `x' = mu - x^2`, `y' = -y`: a fold at `mu = 0`; on the lower branch `x = -sqrt(mu)` the
/// eigenvalues `-2x` and `-1` sum to zero at `x = -1/2`, `mu = 1/4` (a neutral saddle).
struct Fold;

impl Field for Fold {
    fn name(&self) -> &'static str {
        "fold"
    }
    fn states(&self) -> &'static [&'static str] {
        &["x", "y"]
    }
    fn params(&self) -> &'static [&'static str] {
        &["mu"]
    }
    fn rhs(&self, p: &[f64], _t: f64, x: &[f64], out: &mut [f64]) {
        out[0] = p[0] - x[0] * x[0];
        out[1] = -x[1];
    }
    fn jac(&self, _p: &[f64], _t: f64, x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[-2.0 * x[0], 0.0, 0.0, -1.0]);
    }
    fn pjac(&self, _p: &[f64], _t: f64, _x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(&[1.0, 0.0]);
    }
    fn energy(&self, _p: &[f64], x: &[f64]) -> f64 {
        x[1] * x[1] / 2.0
    }
    fn power(&self, _p: &[f64], _t: f64, _x: &[f64]) -> f64 {
        0.0
    }
}

fn close(a: c64, (re, im): (f64, f64), tol: f64) -> bool {
    (a.re - re).abs() <= tol && (a.im - im).abs() <= tol
}

#[test]
fn linear_system_newton_and_spectrum() {
    let m = ode(Linear, &[-0.5, 2.0, 3.0]);
    let eq = find_equilibrium(&m, &[1.0, -2.0, 0.5], &SteadyOptions::default()).unwrap();
    assert!(eq.state.iter().all(|v| v.abs() < 1e-14), "{:?}", eq.state);
    assert!(eq.newton_iterations <= 2, "a linear system converges in one step");
    let ev = &eq.spectrum.eigenvalues;
    assert_eq!(ev.len(), 3);
    assert!(
        close(ev[0], (3.0, 0.0), 1e-13) && close(ev[1], (-0.5, 2.0), 1e-13) && close(ev[2], (-0.5, -2.0), 1e-13),
        "{ev:?}"
    );
    assert_eq!((eq.spectrum.left, eq.spectrum.axis, eq.spectrum.right), (2, 0, 1));
    assert_eq!(eq.spectrum.kind, SteadyKind::Saddle);
    let stable = ode(Linear, &[-0.5, 2.0, -3.0]);
    let eq = find_equilibrium(&stable, &[1.0, 1.0, 1.0], &SteadyOptions::default()).unwrap();
    assert_eq!(eq.spectrum.kind, SteadyKind::StableFocus);
    let node = ode(Linear, &[-0.5, 0.0, -3.0]);
    let eq = find_equilibrium(&node, &[1.0, 1.0, 1.0], &SteadyOptions::default()).unwrap();
    assert_eq!(eq.spectrum.kind, SteadyKind::StableNode);
}

#[test]
fn linear_hopf_at_zero_real_part_with_vanishing_lyapunov_coefficient() {
    // The pair a +- 2i crosses the axis at a = 0; a linear field has B = C = 0, so l1 = 0.
    let mut m = ode(Linear, &[-1.0, 2.0, -3.0]);
    let branch = continue_steady(&mut m, &[0.0; 3], 0, (-1.0, 1.0), &BranchOptions::default()).unwrap();
    assert_eq!(m.params(), &[-1.0, 2.0, -3.0], "parameters restored");
    let h: Vec<_> = branch
        .special_points
        .iter()
        .filter(|s| s.kind == SteadySpecialKind::H)
        .collect();
    assert_eq!(h.len(), 1, "{:?}", branch.special_points);
    assert!(h[0].param.abs() < 1e-10, "H at a = {}", h[0].param);
    let hopf = h[0].hopf.as_ref().unwrap();
    assert!((hopf.frequency - 2.0).abs() < 1e-10);
    assert!(hopf.lyapunov.as_ref().unwrap().abs() < 1e-8);
    // Stable focus before, a saddle (the pair on the right, c on the left) after.
    let first = &branch.points[0];
    let last = branch.points.last().unwrap();
    assert_eq!(first.spectrum.kind, SteadyKind::StableFocus);
    assert_eq!(last.spectrum.kind, SteadyKind::Saddle);
    assert!(
        branch
            .special_points
            .iter()
            .all(|s| s.kind != SteadySpecialKind::LP && s.kind != SteadySpecialKind::BP)
    );
}

/// The H point of `Planar` with parameters `p` (mu continued from -0.3, in [-0.4, 0.4]).
fn planar_hopf(p: &[f64]) -> (f64, f64) {
    let mut m = ode(Planar, p);
    m.set_param(0, -0.3);
    let branch = continue_steady(&mut m, &[0.0, 0.0], 0, (-0.4, 0.4), &BranchOptions::default()).unwrap();
    let h: Vec<_> = branch
        .special_points
        .iter()
        .filter(|s| s.kind == SteadySpecialKind::H)
        .collect();
    assert_eq!(h.len(), 1, "{:?}", branch.special_points);
    let hopf = h[0].hopf.as_ref().unwrap();
    assert!((hopf.frequency - 1.0).abs() < 1e-10);
    (h[0].param, *hopf.lyapunov.as_ref().unwrap())
}

#[test]
fn normal_form_hopf_point_and_lyapunov_coefficient_of_both_signs() {
    for s in [-1.0, 1.0] {
        let mut p = vec![0.0; 10];
        p[1] = s;
        let (mu, l1) = planar_hopf(&p);
        assert!(mu.abs() < 1e-10, "H at mu = {mu}");
        // With |q| = 1 the normal form z' = (mu + i) z + s z |z|^2 in real coordinates has
        // l1 = 2 s (see steady::lyapunov).
        assert!((l1 - 2.0 * s).abs() < 1e-8, "s = {s}: l1 = {l1}");
    }
}

#[test]
fn quadratic_terms_enter_as_in_the_guckenheimer_holmes_formula() {
    let (a1, a2, a3, b, c1, c2, c3, d) = (0.5, -1.0, 0.3, -0.2, 0.7, 0.4, -0.6, 0.1);
    let p = [-0.3, 0.0, a1, a2, a3, b, c1, c2, c3, d];
    let (mu, l1) = planar_hopf(&p);
    assert!(mu.abs() < 1e-10, "H at mu = {mu}");
    // Guckenheimer-Holmes (3.4.11) for x' = -y + f, y' = x + g (omega = 1), in the coordinate
    // z = x + i y, i.e. |q|^2 = 1/2 of our normalization: l1 = 2 a.
    let (fxx, fxy, fyy, fxxx) = (2.0 * a1, a2, 2.0 * a3, 6.0 * b);
    let (gxx, gxy, gyy, gyyy) = (2.0 * c1, c2, 2.0 * c3, 6.0 * d);
    let a = (fxxx + gyyy) / 16.0 + (fxy * (fxx + fyy) - gxy * (gxx + gyy) - fxx * gxx + fyy * gyy) / 16.0;
    assert!((l1 - 2.0 * a).abs() < 1e-8, "l1 = {l1}, 2a = {}", 2.0 * a);
    assert!(a.abs() > 0.05, "the quadratic terms matter here: a = {a}");
}

#[test]
fn fold_located_and_the_neutral_saddle_is_not_a_hopf_point() {
    let mut m = ode(Fold, &[1.0]);
    let branch = continue_steady(&mut m, &[1.0, 0.0], 0, (-1.0, 2.0), &BranchOptions::default()).unwrap();
    let kinds: Vec<_> = branch.special_points.iter().map(|s| s.kind.label()).collect();
    let lp: Vec<_> = branch
        .special_points
        .iter()
        .filter(|s| s.kind == SteadySpecialKind::LP)
        .collect();
    assert_eq!(lp.len(), 1, "{kinds:?}");
    assert!(
        lp[0].param.abs() < 1e-10 && lp[0].state[0].abs() < 1e-5,
        "LP at {} {:?}",
        lp[0].param,
        lp[0].state
    );
    let nsa: Vec<_> = branch
        .special_points
        .iter()
        .filter(|s| s.kind == SteadySpecialKind::NSA)
        .collect();
    assert_eq!(nsa.len(), 1, "{kinds:?}");
    assert!((nsa[0].param - 0.25).abs() < 1e-10 && (nsa[0].state[0] + 0.5).abs() < 1e-10);
    assert!(!kinds.contains(&"H"), "{kinds:?}");
    // Upper branch stable, lower a saddle.
    for p in &branch.points {
        if p.state[0] > 1e-3 {
            assert_eq!(p.spectrum.kind, SteadyKind::StableNode);
        } else if p.state[0] < -1e-3 {
            assert_eq!(p.spectrum.kind, SteadyKind::Saddle);
        }
    }
}

#[test]
fn unforced_duffing_equilibria_and_pitchfork() {
    // x'' + c x' + k x + beta x^3 = 0 with k < 0: x = +-sqrt(-k / beta), eigenvalues of
    // lambda^2 + c lambda - 2k = 0 there; x = 0 a saddle.
    let (c, k, beta) = (0.1, -1.0, 2.0);
    let mut m = ode(Duffing, &[c, k, beta, 0.0, 1.2]);
    let eq = find_equilibrium(&m, &[0.9, 0.1], &SteadyOptions::default()).unwrap();
    assert!((eq.state[0] - (-k / beta).sqrt()).abs() < 1e-13 && eq.state[1].abs() < 1e-13);
    let im = (-2.0 * k - c * c / 4.0).sqrt();
    assert!(
        close(eq.spectrum.eigenvalues[0], (-c / 2.0, im), 1e-13),
        "{:?}",
        eq.spectrum.eigenvalues
    );
    assert_eq!(eq.spectrum.kind, SteadyKind::StableFocus);
    // The branch x = 0 in k: a pitchfork (BP) at k = 0, where the buckled pair is born.
    let branch = continue_steady(&mut m, &[0.0, 0.0], 1, (-1.0, 1.0), &BranchOptions::default()).unwrap();
    let bp: Vec<_> = branch
        .special_points
        .iter()
        .filter(|s| s.kind == SteadySpecialKind::BP)
        .collect();
    assert_eq!(
        bp.len(),
        1,
        "{:?}",
        branch.special_points.iter().map(|s| s.kind.label()).collect::<Vec<_>>()
    );
    assert!(bp[0].param.abs() < 1e-10, "BP at k = {}", bp[0].param);
    assert_eq!(branch.points[0].spectrum.kind, SteadyKind::Saddle);
    assert_eq!(branch.points.last().unwrap().spectrum.kind, SteadyKind::StableFocus);
}

#[test]
fn time_dependent_rhs_and_hopeless_guess_are_refused() {
    let m = ode(Duffing, &[0.1, 1.0, 1.0, 0.3, 1.2]);
    match find_equilibrium(&m, &[0.0, 0.0], &SteadyOptions::default()) {
        Err(e @ SteadyError::TimeDependent { .. }) => {
            assert!(e.to_string().contains("forcing amplitude to zero"), "{e}");
        }
        other => panic!("{other:?}"),
    }
    let mut forced = ode(Duffing, &[0.1, 1.0, 1.0, 0.3, 1.2]);
    assert!(matches!(
        continue_steady(&mut forced, &[0.0, 0.0], 1, (0.0, 2.0), &BranchOptions::default()),
        Err(SteadyError::TimeDependent { .. })
    ));
    // x' = -1 - x^2 has no equilibrium.
    let none = ode(Fold, &[-1.0]);
    match find_equilibrium(&none, &[0.3, 0.0], &SteadyOptions::default()) {
        Err(SteadyError::Newton { error }) => assert!(!error.x.is_empty()),
        other => panic!("{other:?}"),
    }
}

/// A chain of `N = 25` unit masses between fixed walls, unit springs (stiffness `K`,
/// tridiagonal `2, -1`), damping `C = c I + (p - c) phi phi^T` with `phi` the lowest mode
/// (`phi_i = sqrt(2/(N+1)) sin(i pi/(N+1))`): 50 states, above the bialternate product's limit
/// of 40. The modes decouple (`phi` is an eigenvector of `K`): the lowest obeys
/// `lambda^2 + p lambda + omega_1^2 = 0`, `omega_1 = 2 sin(pi/(2(N+1)))`, the others
/// `lambda^2 + c lambda + omega_j^2 = 0`, so the pair of the lowest mode crosses the axis at
/// `p = 0` with frequency `omega_1`, and no other pair does for `c > 0`.
struct Chain;

const CHAIN: usize = 25;

fn chain_mode() -> Vec<f64> {
    let k = (2.0 / (CHAIN as f64 + 1.0)).sqrt();
    (1..=CHAIN)
        .map(|i| k * (i as f64 * std::f64::consts::PI / (CHAIN as f64 + 1.0)).sin())
        .collect()
}

impl Field for Chain {
    fn name(&self) -> &'static str {
        "chain"
    }
    fn states(&self) -> &'static [&'static str] {
        let names: Vec<&'static str> = (0..CHAIN)
            .map(|i| &*Box::leak(format!("x{i}").into_boxed_str()))
            .chain((0..CHAIN).map(|i| &*Box::leak(format!("v{i}").into_boxed_str())))
            .collect();
        Box::leak(names.into_boxed_slice())
    }
    fn params(&self) -> &'static [&'static str] {
        &["p", "c"]
    }
    fn rhs(&self, p: &[f64], t: f64, x: &[f64], out: &mut [f64]) {
        let mut j = vec![0.0; 4 * CHAIN * CHAIN];
        self.jac(p, t, x, &mut j);
        let n = 2 * CHAIN;
        for r in 0..n {
            out[r] = (0..n).map(|c| j[r * n + c] * x[c]).sum();
        }
    }
    fn jac(&self, p: &[f64], _t: f64, _x: &[f64], out: &mut [f64]) {
        let (n, phi) = (2 * CHAIN, chain_mode());
        out.fill(0.0);
        for i in 0..CHAIN {
            out[i * n + CHAIN + i] = 1.0;
            let row = (CHAIN + i) * n;
            out[row + i] = -2.0;
            if i > 0 {
                out[row + i - 1] = 1.0;
            }
            if i + 1 < CHAIN {
                out[row + i + 1] = 1.0;
            }
            for k in 0..CHAIN {
                let damping = (p[0] - p[1]) * phi[i] * phi[k] + if i == k { p[1] } else { 0.0 };
                out[row + CHAIN + k] = -damping;
            }
        }
    }
    fn pjac(&self, _p: &[f64], _t: f64, x: &[f64], out: &mut [f64]) {
        let phi = chain_mode();
        let modal: f64 = phi.iter().zip(&x[CHAIN..]).map(|(a, v)| a * v).sum();
        out.fill(0.0);
        for i in 0..CHAIN {
            out[(CHAIN + i) * 2] = -phi[i] * modal;
            out[(CHAIN + i) * 2 + 1] = -(x[CHAIN + i] - phi[i] * modal);
        }
    }
    fn energy(&self, _p: &[f64], _x: &[f64]) -> f64 {
        0.0
    }
    fn power(&self, _p: &[f64], _t: f64, _x: &[f64]) -> f64 {
        0.0
    }
}

#[test]
fn hopf_point_of_a_fifty_state_chain_with_negative_modal_damping() {
    let mut m = ode(Chain, &[-0.2, 0.05]);
    assert_eq!(m.dim(), 50);
    let branch = continue_steady(&mut m, &[0.0; 50], 0, (-0.2, 0.1), &BranchOptions::default()).unwrap();
    let h: Vec<_> = branch
        .special_points
        .iter()
        .filter(|s| s.kind == SteadySpecialKind::H)
        .collect();
    assert_eq!(h.len(), 1, "{:?}", branch.special_points);
    assert!(h[0].converged && h[0].param.abs() < 1e-10, "H at p = {}", h[0].param);
    let omega = 2.0 * (std::f64::consts::PI / (2.0 * (CHAIN as f64 + 1.0))).sin();
    let hopf = h[0].hopf.as_ref().unwrap();
    assert!((hopf.frequency - omega).abs() < 1e-10, "{} vs {omega}", hopf.frequency);
    let note = h[0].note.as_deref().unwrap_or_default();
    assert!(note.contains("arclength") && note.contains("1225 rows"), "{note}");
}

//! Curves of folds and Hopf points of the equilibria of a conservative model on energy levels
//! ([`crate::equilibria`]), in two of (a model parameter, the energy): the unfolded system of
//! the level with a bordered test of the *restricted* spectrum, the test functions of the
//! codimension-two points it has, and the run.
//!
//! # The system
//!
//! In `y = (xi, mu, a, b)`, with `a`, `b` two model parameters or one of them the energy `E0`,
//!
//! ```text
//!     rhs(xi) + mu grad E(xi) = 0,     E(xi) - E0 = 0,     g(xi, a, b) = 0,
//! ```
//!
//! `n + 2` equations in `n + 3` unknowns: the first two are the regular unfolded system of an
//! equilibrium on the level (`mu = 0` at every solution, see [`crate::equilibria`]), `g` the
//! bordered test of [`crate::steady::augmented`] for `M(D)`, with `M(D) = D` (folds) or
//! `2D (.) I` (Hopf points) of the *deflated* Jacobian
//!
//! ```text
//!     D = J + s n n^T,      n = grad E / |grad E|,      s = -(1 + |J|_F).
//! ```
//!
//! At an equilibrium `n^T J = 0` (energy is conserved), so by Brauer's theorem (Horn and
//! Johnson, *Matrix Analysis*, 2nd ed., Thm. 1.1.8, for the left eigenvector `n`) the spectrum
//! of `D` is that of `J` with its trivial zero (the family direction) moved to `s`: the
//! restricted eigenvalues of [`crate::equilibria`] and `s`. Since every eigenvalue has modulus
//! at most `|J|_F < |s|`, `s` sums to zero with none of them and is not zero: `M(D)` is singular
//! exactly where the restricted spectrum has a zero (fold) or a pair summing to zero (Hopf
//! point, or a neutral saddle). Unlike the restriction `Q^T J Q` to a basis of the level, `D` is
//! smooth in `y` (the Householder basis switches its pivot), which the borders and the
//! differences of `g` need; the restricted eigenvalues themselves come from `Q^T J Q`.
//!
//! # Codimension-two points
//!
//! From the restricted spectrum, as on curves of the full system (`spectral`): on Hopf curves
//! BT (`kappa = omega^2 -> 0`: the pair meets on the real axis and the curve ends), ZH (another
//! restricted eigenvalue zero: the Hopf curve meets a fold curve of the level) and HH (a second
//! pair on the axis); on fold curves BT (`w^T v = 0` for the null vectors of `D`: with
//! `D = [[R, r], [0, s]]` in the basis `[Q n]`, `v = (v_R, 0)` and `w = (w_R, w_n)` with `v_R`,
//! `w_R` the null vectors of the restriction `R`, so `w^T v = w_R^T v_R`, the Jordan test of `R`)
//! and ZH. The cusp and the generalized Hopf point need the normal-form coefficients of the
//! flow restricted to the level (its curvature enters them), which are not computed here: CP
//! and GH are not detected on these curves.

use super::borders::{Borders, unit};
use super::curve::{SteadyCurve, SteadyCurveOptions};
use super::driver::curve_of;
use super::kind::{SteadyCurveKind, SteadyCurveSpecialKind};
use super::spectral;
use crate::continuation::options::evaluation_window;
use crate::continuation::{ContinuationProblem, ProblemError, SpecialKind, Stability, continue_branch};
use crate::equilibria::branch::Restore;
use crate::equilibria::family::parameter_column;
use crate::equilibria::{ENERGY, EquilibriumBranch, EquilibriumSpecialPoint, FamilyParameter, StabilityKind};
use crate::equilibria::{classify, restricted_eigenvalues};
use crate::steady::SteadyError;
use crate::steady::augmented::gradient_with_steps;
use sleigh_generated::{Model, Parts};

fn invalid(message: impl Into<String>) -> SteadyError {
    SteadyError::InvalidInput {
        message: message.into(),
    }
}

/// The codimension-two points detected on a curve of `kind` on energy levels, in the order of
/// its test functions (see the module doc).
pub fn level_tests(kind: SteadyCurveKind) -> &'static [SteadyCurveSpecialKind] {
    use SteadyCurveSpecialKind::*;
    match kind {
        SteadyCurveKind::LP => &[BT, ZH],
        SteadyCurveKind::H => &[BT, ZH, HH],
    }
}

/// `J`, `grad E` and the deflated `D` at one point.
struct Deflated {
    rhs: Vec<f64>,
    jac: Vec<f64>,
    grad: Vec<f64>,
    d: Vec<f64>,
}

/// The extended system of the module doc as a continuation problem.
struct LevelCurveProblem<'a, M: Model + ?Sized> {
    model: &'a mut M,
    kind: SteadyCurveKind,
    params: [FamilyParameter; 2],
    /// The level when neither parameter is the energy.
    energy: f64,
    n: usize,
    borders: Borders,
    /// Far outside these the model is not evaluated (a corrector running away).
    window: [(f64, f64); 2],
    stability_tol: f64,
}

impl<M: Model + ?Sized> LevelCurveProblem<'_, M> {
    /// Set the parameters from `y` (refused far outside their windows) and return the level.
    fn apply(&mut self, y: &[f64]) -> Result<f64, ProblemError> {
        let n = self.n;
        let mut level = self.energy;
        for ((parameter, window), &v) in self.params.iter().zip(self.window).zip(&y[n + 1..n + 3]) {
            if !v.is_finite() || v < window.0 || v > window.1 {
                return Err(ProblemError::new(format!(
                    "parameter value {v} is far outside its range (window [{}, {}])",
                    window.0, window.1
                )));
            }
            match *parameter {
                FamilyParameter::Model(k) if self.model.params()[k] != v => self.model.set_param(k, v),
                FamilyParameter::Model(_) => {}
                FamilyParameter::Energy => level = v,
            }
        }
        Ok(level)
    }

    fn check(&self, y: &[f64]) -> Result<(), ProblemError> {
        if y.len() == self.n + 3 {
            Ok(())
        } else {
            Err(ProblemError::new(format!(
                "curve of level equilibria: expected {} unknowns",
                self.n + 3
            )))
        }
    }

    fn deflated(&mut self, y: &[f64]) -> Result<Deflated, ProblemError> {
        self.check(y)?;
        self.apply(y)?;
        let n = self.n;
        let xi = &y[..n];
        let mut rhs = vec![0.0; n];
        let mut jac = vec![0.0; n * n];
        self.model.rhs_and_jacobian(0.0, xi, &mut rhs, &mut jac);
        let mut grad = vec![0.0; n];
        self.model.energy_gradient(xi, &mut grad);
        ProblemError::unless_finite("Jacobian", jac.iter().chain(grad.iter()))?;
        let g2: f64 = grad.iter().map(|g| g * g).sum();
        if g2 == 0.0 {
            return Err(ProblemError::new("grad E vanishes: the level is singular here"));
        }
        let s = -(1.0 + jac.iter().map(|a| a * a).sum::<f64>().sqrt());
        let mut d = jac.clone();
        for r in 0..n {
            for c in 0..n {
                d[r * n + c] += s * grad[r] * grad[c] / g2;
            }
        }
        Ok(Deflated { rhs, jac, grad, d })
    }

    /// The difference steps of `dg/dy`: `6e-6` times the scale of each unknown (the state's
    /// largest component, a parameter's own value), 0 for `mu` and the energy, on which `D` does
    /// not depend.
    fn steps(&self, y: &[f64]) -> Vec<f64> {
        let n = self.n;
        let state = 6e-6 * (1.0 + y[..n].iter().fold(0.0, |a: f64, t| a.max(t.abs())));
        let mut steps = vec![state; n];
        steps.push(0.0);
        for (parameter, v) in self.params.iter().zip(&y[n + 1..]) {
            steps.push(match parameter {
                FamilyParameter::Model(_) => 6e-6 * (1.0 + v.abs()),
                FamilyParameter::Energy => 0.0,
            });
        }
        steps
    }

    fn restricted(&self, at: &Deflated) -> Result<Vec<crate::linalg::c64>, ProblemError> {
        restricted_eigenvalues(&at.jac, &at.grad).map_err(|e| ProblemError::new(e.to_string()))
    }
}

impl<M: Model + ?Sized> ContinuationProblem for LevelCurveProblem<'_, M> {
    fn dim(&self) -> usize {
        self.n + 3
    }

    fn param_index(&self) -> usize {
        self.n + 2
    }

    fn residual_and_jacobian(&mut self, y: &[f64], h: &mut [f64], jac: &mut [f64]) -> Result<(), ProblemError> {
        self.check(y)?;
        let n = self.n;
        let n3 = n + 3;
        if h.len() != n + 2 || jac.len() != (n + 2) * n3 {
            return Err(ProblemError::new("curve of level equilibria: wrong slice sizes"));
        }
        let level = self.apply(y)?;
        let (xi, mu) = (&y[..n], y[n]);
        let at = self.deflated(y)?;
        let rhs = &at.rhs;
        let mut hess = vec![0.0; n * n];
        if mu != 0.0 {
            self.model.energy_hessian(xi, &mut hess);
        }
        let mut columns = [vec![0.0; n], vec![0.0; n]];
        let mut de = [0.0; 2];
        for i in 0..2 {
            de[i] = parameter_column(&mut *self.model, self.params[i], xi, rhs, mu, &mut columns[i]);
        }
        jac.fill(0.0);
        for r in 0..n {
            h[r] = rhs[r] + mu * at.grad[r];
            for c in 0..n {
                jac[r * n3 + c] = at.jac[r * n + c] + mu * hess[r * n + c];
            }
            jac[r * n3 + n] = at.grad[r];
            jac[r * n3 + n + 1] = columns[0][r];
            jac[r * n3 + n + 2] = columns[1][r];
            jac[n * n3 + r] = at.grad[r];
        }
        h[n] = self.model.energy(xi) - level;
        jac[n * n3 + n + 1] = de[0];
        jac[n * n3 + n + 2] = de[1];
        let test = self.borders.test(self.kind, &at.d, n)?;
        h[n + 1] = test.g;
        let kind = self.kind.singular();
        let steps = self.steps(y);
        let mut deflated = |z: &[f64]| self.deflated(z).map(|a| a.d).map_err(|e| e.to_string());
        let row = gradient_with_steps(kind, &mut deflated, y, n, &test, &steps)?;
        jac[(n + 1) * n3..].copy_from_slice(&row);
        ProblemError::unless_finite("model", h.iter().chain(jac.iter()))
    }

    fn residual(&mut self, y: &[f64], h: &mut [f64]) -> Result<(), ProblemError> {
        self.check(y)?;
        let n = self.n;
        if h.len() != n + 2 {
            return Err(ProblemError::new("curve of level equilibria: wrong slice sizes"));
        }
        let level = self.apply(y)?;
        let at = self.deflated(y)?;
        for r in 0..n {
            h[r] = at.rhs[r] + y[n] * at.grad[r];
        }
        h[n] = self.model.energy(&y[..n]) - level;
        h[n + 1] = self.borders.test(self.kind, &at.d, n)?.g;
        ProblemError::unless_finite("model", h.iter())
    }

    fn test_function_names(&self) -> Vec<String> {
        level_tests(self.kind).iter().map(|k| k.label().into()).collect()
    }

    fn test_functions(&mut self, y: &[f64], _tangent: &[f64]) -> Result<Vec<f64>, ProblemError> {
        let at = self.deflated(y)?;
        let eigenvalues = self.restricted(&at)?;
        let (critical, _) = spectral::critical(self.kind, &eigenvalues);
        match self.kind {
            SteadyCurveKind::LP => {
                let test = self.borders.test(self.kind, &at.d, self.n)?;
                let v = unit(&test.v).ok_or_else(|| ProblemError::new("the fold's null vector vanished"))?;
                let w = unit(&test.w).ok_or_else(|| ProblemError::new("the fold's left null vector vanished"))?;
                Ok(vec![
                    w.iter().zip(&v).map(|(a, b)| a * b).sum(),
                    spectral::pair_sums(&eigenvalues, &critical),
                ])
            }
            SteadyCurveKind::H => Ok(vec![
                spectral::critical_kappa(&eigenvalues),
                spectral::product(&eigenvalues, &critical),
                spectral::pair_sums(&eigenvalues, &critical),
            ]),
        }
    }

    fn stability(&mut self, y: &[f64]) -> Result<Option<Stability>, ProblemError> {
        let at = self.deflated(y)?;
        let eigenvalues = self.restricted(&at)?;
        Ok(Some(Stability {
            stable: classify(&eigenvalues, self.stability_tol) == StabilityKind::Stable,
            eigenvalues,
        }))
    }

    fn ends_before(&mut self, y: &[f64]) -> Option<String> {
        if self.kind != SteadyCurveKind::H {
            return None;
        }
        spectral::hopf_curve_end(&self.stability(y).ok()??.eigenvalues)
    }

    fn accept(&mut self, y: &[f64]) -> Result<(), ProblemError> {
        let mut borders = std::mem::take(&mut self.borders);
        let result = borders.accept(y, |b| {
            let at = self.deflated(y)?;
            Ok(b.test(self.kind, &at.d, self.n)?)
        });
        self.borders = borders;
        result
    }
}

fn name_of<M: Model + ?Sized>(model: &M, parameter: FamilyParameter) -> String {
    match parameter {
        FamilyParameter::Model(k) => model.info().parameter_names[k].clone(),
        FamilyParameter::Energy => ENERGY.into(),
    }
}

/// Follow the fold or Hopf point `special` of the family of level equilibria `branch` as a
/// curve in (the branch's parameter, `param2`): `param2` a model parameter (at the branch's
/// level, unless the branch is in the energy) or the energy ([`FamilyParameter::named`]), from
/// its current value (the branch's level for the energy). `options.range` bounds the branch's
/// parameter, `options.range2` the second one. The model's parameters and parts are restored
/// afterwards.
pub fn continue_level_curve<M: Model + ?Sized>(
    model: &mut M,
    branch: &EquilibriumBranch,
    special: &EquilibriumSpecialPoint,
    param2: &str,
    options: &SteadyCurveOptions,
) -> Result<SteadyCurve, SteadyError> {
    let kind = match &special.kind {
        SpecialKind::LP => SteadyCurveKind::LP,
        SpecialKind::User(label) if label == "H" => SteadyCurveKind::H,
        other => {
            return Err(invalid(format!(
                "a curve of level equilibria starts at an LP or H point, not at an {} point",
                other.label()
            )));
        }
    };
    let first = branch.parameter;
    let second = FamilyParameter::named(&*model, param2).map_err(|e| invalid(e.to_string()))?;
    if first == second {
        return Err(invalid("the two parameters of a curve must differ"));
    }
    let n = model.dim();
    if special.state.len() != n || !special.state.iter().all(|v| v.is_finite()) {
        return Err(invalid(format!("the start must be {n} finite numbers, one per state")));
    }
    let ((lo, hi), (lo2, hi2)) = (options.range, options.range2);
    if lo.is_nan() || hi.is_nan() || lo > hi || lo2.is_nan() || hi2.is_nan() || lo2 > hi2 {
        return Err(invalid("empty parameter range"));
    }
    let a0 = special.param;
    let b0 = match second {
        FamilyParameter::Model(k) => model.params()[k],
        FamilyParameter::Energy => branch.energy,
    };
    if !(a0 >= lo && a0 <= hi && b0 >= lo2 && b0 <= hi2) {
        return Err(invalid(format!(
            "the start ({a0}, {b0}) lies outside the ranges [{lo}, {hi}] x [{lo2}, {hi2}]"
        )));
    }
    let names = (name_of(&*model, first), name_of(&*model, second));
    let guard = Restore {
        params: model.params().to_vec(),
        parts: model.parts(),
        model,
    };
    guard.model.set_parts(Parts::CONSERVATIVE);
    let copts = &options.continuation;
    let mut problem = LevelCurveProblem {
        model: &mut *guard.model,
        kind,
        params: [first, second],
        energy: branch.energy,
        n,
        borders: Borders::default(),
        window: [
            evaluation_window(options.range, copts.max_step),
            evaluation_window(options.range2, copts.max_step),
        ],
        stability_tol: options.stability_tol,
    };
    let mut y0 = special.state.clone();
    y0.extend([0.0, a0, b0]);
    let start = problem
        .deflated(&y0)
        .map_err(|e| invalid(format!("the {} start: {e}", kind.label())))?;
    problem.borders =
        Borders::initial(kind, &start.d, n).map_err(|e| invalid(format!("the {} start: {e}", kind.label())))?;
    let copts = copts.for_curve(n + 1, options.range, options.range2);
    let found = continue_branch(&mut problem, &y0, &copts)?;
    let mut curve = curve_of(kind, level_tests(kind), found, n, n + 1);
    (curve.param_name, curve.param2_name) = names;
    Ok(curve)
}

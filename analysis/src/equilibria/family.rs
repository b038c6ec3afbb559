//! A family of equilibria on an energy level as a continuation problem: `y = (xi, mu, p)`,
//!
//! ```text
//! H(y) = [ rhs(xi; p) + mu grad E(xi; p) ]        (n + 1 equations, n + 2 unknowns)
//!        [ E(xi; p) - E0                 ]
//! ```
//!
//! with `p` a model parameter at fixed `E0`, or `p = E0` itself at fixed parameters. The
//! Jacobian is `[[J + mu Hess E, grad E, d rhs/dp + mu d grad E/dp], [grad E^T, 0, dE/dp]]`
//! (`dE/dp = -1` for the energy). Folds of `H` in `p` are exactly the points where the
//! restricted Jacobian `Q^T J Q` is singular: `(v, a)` in the kernel of the state block means
//! `J v + a grad E = 0`, `grad E . v = 0`; dotting with `grad E` and using `grad E^T J = 0`
//! gives `a = 0`, so `J v = 0` with `v` on the level. Two equilibria of the level collide there.
//!
//! Stability is supplied to the engine from the restricted eigenvalues, and one test function,
//! `"H"` = `prod_(i<j) (lambda_i + lambda_j)` over them, vanishes where a complex pair crosses
//! the imaginary axis (or at a neutral saddle; those are filtered out afterwards).

use super::energy::param_derivatives_into;
use super::error::EquilibriumError;
use super::stability::{StabilityKind, classify, hopf_test, restricted_eigenvalues};
use crate::continuation::{ContinuationProblem, ProblemError, Stability};
use crate::linalg::c64;
use crate::parameter::parameter_index;
use sleigh_generated::Model;

/// What is continued.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FamilyParameter {
    /// A model parameter (its index) at fixed energy.
    Model(usize),
    /// The energy level at fixed parameters.
    Energy,
}

impl FamilyParameter {
    /// The parameter named `name` of `model`, or the energy for [`ENERGY`] (or `"E"`).
    pub fn named<M: Model + ?Sized>(model: &M, name: &str) -> Result<FamilyParameter, EquilibriumError> {
        match parameter_index(model, name) {
            Ok(k) => Ok(FamilyParameter::Model(k)),
            Err(_) if name == ENERGY || name == "E" => Ok(FamilyParameter::Energy),
            Err(error) => Err(EquilibriumError::UnknownParameter { error }),
        }
    }
}

/// The column of the unfolded system's Jacobian for `parameter` at `xi` (where the right-hand
/// side is `rhs` and the multiplier `mu`): `d rhs/dp + mu d grad E/dp` into `column`, and the
/// derivative of `E(xi) - E0` returned (`dE/dp`, or `-1` for the energy itself).
pub(crate) fn parameter_column<M: Model + ?Sized>(
    model: &mut M,
    parameter: FamilyParameter,
    xi: &[f64],
    rhs: &[f64],
    mu: f64,
    column: &mut [f64],
) -> f64 {
    match parameter {
        FamilyParameter::Model(k) => {
            let mut d_grad = vec![0.0; xi.len()];
            model.param_derivative(0.0, xi, rhs, k, column);
            let de = param_derivatives_into(model, k, xi, &mut d_grad);
            for (c, d) in column.iter_mut().zip(&d_grad) {
                *c += mu * d;
            }
            de
        }
        FamilyParameter::Energy => {
            column.fill(0.0);
            -1.0
        }
    }
}

/// The name of the energy level as a continuation parameter.
pub const ENERGY: &str = "energy";

/// The continuation problem of equilibria on an energy level (model in its conservative parts).
pub struct EquilibriumFamily<'a, M: Model + ?Sized> {
    model: &'a mut M,
    parameter: FamilyParameter,
    energy: f64,
    n: usize,
    stability_tol: f64,
    hopf: bool,
}

impl<'a, M: Model + ?Sized> EquilibriumFamily<'a, M> {
    /// `energy` is the fixed level (ignored when continuing in the energy).
    pub fn new(model: &'a mut M, parameter: FamilyParameter, energy: f64, stability_tol: f64, hopf: bool) -> Self {
        let n = model.dim();
        EquilibriumFamily {
            model,
            parameter,
            energy,
            n,
            stability_tol,
            hopf,
        }
    }

    /// The model, e.g. to read its parameters.
    pub fn model(&self) -> &M {
        self.model
    }

    /// Set the continued parameter from `y` and return the energy level in effect.
    fn apply(&mut self, y: &[f64]) -> f64 {
        let p = y[self.n + 1];
        match self.parameter {
            FamilyParameter::Model(k) => {
                if self.model.params()[k] != p {
                    self.model.set_param(k, p);
                }
                self.energy
            }
            FamilyParameter::Energy => p,
        }
    }

    /// Sizes of the engine's slices (`n + 2` unknowns, `n + 1` equations).
    fn check(&self, y: &[f64], h: &[f64], jac: Option<usize>) -> Result<(), ProblemError> {
        let (n1, n2) = (self.n + 1, self.n + 2);
        if y.len() != n2 || h.len() != n1 || jac.is_some_and(|l| l != n1 * n2) {
            return Err(ProblemError::new(format!(
                "equilibrium family: expected {n2} unknowns and {n1} equations"
            )));
        }
        Ok(())
    }

    /// Restricted eigenvalues at `y` (parameter applied).
    pub fn eigenvalues(&mut self, y: &[f64]) -> Result<Vec<c64>, ProblemError> {
        if y.len() != self.n + 2 {
            return Err(ProblemError::new(format!(
                "equilibrium family: expected {} unknowns",
                self.n + 2
            )));
        }
        self.apply(y);
        let n = self.n;
        let xi = &y[..n];
        let mut rhs = vec![0.0; n];
        let mut jac = vec![0.0; n * n];
        self.model.rhs_and_jacobian(0.0, xi, &mut rhs, &mut jac);
        let mut grad = vec![0.0; n];
        self.model.energy_gradient(xi, &mut grad);
        restricted_eigenvalues(&jac, &grad).map_err(|e| ProblemError::new(e.to_string()))
    }

    /// The stability class of restricted eigenvalues with the family's tolerance (see
    /// [`classify`]).
    pub fn classify(&self, eigenvalues: &[c64]) -> StabilityKind {
        classify(eigenvalues, self.stability_tol)
    }
}

impl<M: Model + ?Sized> ContinuationProblem for EquilibriumFamily<'_, M> {
    fn dim(&self) -> usize {
        self.n + 2
    }

    fn param_index(&self) -> usize {
        self.n + 1
    }

    fn residual_and_jacobian(&mut self, y: &[f64], h: &mut [f64], jac: &mut [f64]) -> Result<(), ProblemError> {
        self.check(y, h, Some(jac.len()))?;
        let e0 = self.apply(y);
        let n = self.n;
        let (n1, n2) = (n + 1, n + 2);
        let xi = &y[..n];
        let mu = y[n];
        let mut rhs = vec![0.0; n];
        let mut j = vec![0.0; n * n];
        self.model.rhs_and_jacobian(0.0, xi, &mut rhs, &mut j);
        let mut grad = vec![0.0; n];
        self.model.energy_gradient(xi, &mut grad);
        let mut hess = vec![0.0; n * n];
        if mu != 0.0 {
            self.model.energy_hessian(xi, &mut hess);
        }
        let mut column = vec![0.0; n];
        let de = parameter_column(&mut *self.model, self.parameter, xi, &rhs, mu, &mut column);
        for r in 0..n {
            h[r] = rhs[r] + mu * grad[r];
            for c in 0..n {
                jac[r * n2 + c] = j[r * n + c] + mu * hess[r * n + c];
            }
            jac[r * n2 + n] = grad[r];
            jac[r * n2 + n1] = column[r];
            jac[n * n2 + r] = grad[r];
        }
        h[n] = self.model.energy(xi) - e0;
        jac[n * n2 + n] = 0.0;
        jac[n * n2 + n1] = de;
        ProblemError::unless_finite("model", h.iter().chain(jac.iter()))
    }

    fn residual(&mut self, y: &[f64], h: &mut [f64]) -> Result<(), ProblemError> {
        self.check(y, h, None)?;
        let e0 = self.apply(y);
        let n = self.n;
        let xi = &y[..n];
        let mu = y[n];
        let mut grad = vec![0.0; n];
        self.model.energy_gradient(xi, &mut grad);
        self.model.rhs(0.0, xi, &mut h[..n]);
        for r in 0..n {
            h[r] += mu * grad[r];
        }
        h[n] = self.model.energy(xi) - e0;
        ProblemError::unless_finite("model", h.iter())
    }

    fn test_function_names(&self) -> Vec<String> {
        if self.hopf { vec!["H".into()] } else { Vec::new() }
    }

    fn test_functions(&mut self, y: &[f64], _tangent: &[f64]) -> Result<Vec<f64>, ProblemError> {
        if !self.hopf {
            return Ok(Vec::new());
        }
        Ok(vec![hopf_test(&self.eigenvalues(y)?)])
    }

    fn stability(&mut self, y: &[f64]) -> Result<Option<Stability>, ProblemError> {
        let eigenvalues = self.eigenvalues(y)?;
        let stable = self.classify(&eigenvalues) == StabilityKind::Stable;
        Ok(Some(Stability { eigenvalues, stable }))
    }
}

//! Equilibria of the full right-hand side in one model parameter as a continuation problem:
//! `y = (x, p)`, `H(y) = rhs(0, x; p)` (`n` equations, `n + 1` unknowns), with the Jacobian
//! `[J | d rhs/dp]` from the model, the whole spectrum of `J` as the stability, and the one test
//! function `"H"`, `det(2J (.) I) = prod_(i<j) (lambda_i + lambda_j)` (scaled): by the LU of the
//! bialternate product ([`super::bialternate`]) up to [`MAX_HOPF_DIM`] states, and above, where
//! that matrix (`n (n - 1) / 2` rows) is too large to factor at every point, from the eigenvalues
//! of `J`: the sign of the same product times its smallest factor
//! ([`super::bialternate::hopf_test_of_eigenvalues`]), whose sign changes and zeros are the
//! determinant's.

use super::bialternate::{hopf_test, hopf_test_of_eigenvalues};
use super::spectrum::Spectrum;
use crate::continuation::{ContinuationProblem, ProblemError, Stability};
use sleigh_generated::Model;

/// Largest state dimension whose Hopf test is the determinant of the bialternate product (a
/// 780 x 780 LU per point), and whose Hopf points are refined by its bordered system; above it
/// the test is the product of the eigenvalues' pair sums, and the points are located on the
/// arclength.
pub const MAX_HOPF_DIM: usize = 40;

/// The label of the Hopf test function.
pub const HOPF: &str = "H";

/// The continuation problem of the equilibria of `model` in its parameter `param`.
pub struct SteadyProblem<'a, M: Model + ?Sized> {
    model: &'a mut M,
    param: usize,
    n: usize,
    stability_tol: f64,
    hopf: bool,
}

impl<'a, M: Model + ?Sized> SteadyProblem<'a, M> {
    /// Hopf detection on when asked.
    pub fn new(model: &'a mut M, param: usize, stability_tol: f64, hopf: bool) -> Self {
        let n = model.dim();
        SteadyProblem {
            model,
            param,
            n,
            stability_tol,
            hopf,
        }
    }

    /// The model with the parameter of `y` applied.
    pub fn model_at(&mut self, y: &[f64]) -> &M {
        let p = y[self.n];
        if self.model.params()[self.param] != p {
            self.model.set_param(self.param, p);
        }
        self.model
    }

    /// `J = d rhs / dx` at `y`.
    pub fn jacobian(&mut self, y: &[f64]) -> Result<Vec<f64>, ProblemError> {
        let n = self.n;
        if y.len() != n + 1 {
            return Err(ProblemError::new(format!("equilibria: expected {} unknowns", n + 1)));
        }
        let model = self.model_at(y);
        let mut rhs = vec![0.0; n];
        let mut jac = vec![0.0; n * n];
        model.rhs_and_jacobian(0.0, &y[..n], &mut rhs, &mut jac);
        ProblemError::unless_finite("Jacobian", jac.iter())?;
        Ok(jac)
    }

    /// The spectrum of `J` at `y`.
    pub fn spectrum(&mut self, y: &[f64]) -> Result<Spectrum, ProblemError> {
        let jac = self.jacobian(y)?;
        Spectrum::of_jacobian(&jac, self.n, self.stability_tol).map_err(|e| ProblemError::new(e.to_string()))
    }

    /// Whether the Hopf test function is evaluated (asked for at construction).
    pub fn hopf_detection(&self) -> bool {
        self.hopf
    }

    /// Whether the Hopf test and the refinement use the bialternate product (at most
    /// [`MAX_HOPF_DIM`] states; see the module doc).
    pub fn bialternate_hopf(&self) -> bool {
        self.n <= MAX_HOPF_DIM
    }
}

impl<M: Model + ?Sized> ContinuationProblem for SteadyProblem<'_, M> {
    fn dim(&self) -> usize {
        self.n + 1
    }

    fn param_index(&self) -> usize {
        self.n
    }

    fn residual_and_jacobian(&mut self, y: &[f64], h: &mut [f64], jac: &mut [f64]) -> Result<(), ProblemError> {
        let (n, n1) = (self.n, self.n + 1);
        if y.len() != n1 || h.len() != n || jac.len() != n * n1 {
            return Err(ProblemError::new(format!(
                "equilibria: expected {n1} unknowns and {n} equations"
            )));
        }
        let k = self.param;
        let model = self.model_at(y);
        let mut j = vec![0.0; n * n];
        let mut dp = vec![0.0; n];
        model.rhs_jacobian_param(0.0, &y[..n], k, h, &mut j, &mut dp);
        for r in 0..n {
            jac[r * n1..r * n1 + n].copy_from_slice(&j[r * n..(r + 1) * n]);
            jac[r * n1 + n] = dp[r];
        }
        ProblemError::unless_finite("model", h.iter().chain(jac.iter()))
    }

    fn residual(&mut self, y: &[f64], h: &mut [f64]) -> Result<(), ProblemError> {
        let n = self.n;
        if y.len() != n + 1 || h.len() != n {
            return Err(ProblemError::new(format!("equilibria: expected {} unknowns", n + 1)));
        }
        self.model_at(y).rhs(0.0, &y[..n], h);
        ProblemError::unless_finite("model", h.iter())
    }

    fn test_function_names(&self) -> Vec<String> {
        if self.hopf { vec![HOPF.into()] } else { Vec::new() }
    }

    fn test_functions(&mut self, y: &[f64], _tangent: &[f64]) -> Result<Vec<f64>, ProblemError> {
        if !self.hopf {
            return Ok(Vec::new());
        }
        if !self.bialternate_hopf() {
            return Ok(vec![hopf_test_of_eigenvalues(&self.spectrum(y)?.eigenvalues)]);
        }
        let jac = self.jacobian(y)?;
        Ok(vec![
            hopf_test(&jac, self.n).map_err(|e| ProblemError::new(e.to_string()))?,
        ])
    }

    fn stability(&mut self, y: &[f64]) -> Result<Option<Stability>, ProblemError> {
        let spectrum = self.spectrum(y)?;
        Ok(Some(Stability {
            stable: spectrum.kind.is_stable(),
            eigenvalues: spectrum.eigenvalues,
        }))
    }
}

//! A curve of folds or Hopf points of equilibria as a continuation problem: the minimally
//! augmented system `[F(x; p, q); g(x, p, q)] = 0` in `y = (x, p, q)` ([`crate::steady::augmented`]),
//! the test functions of its codimension-two points, and the driver's hooks (see
//! [`crate::continuation::hooks`]).

use super::borders::{Borders, unit};
use super::kind::SteadyCurveKind;
use super::spectral;
use crate::continuation::options::set_curve_params;
use crate::continuation::{ContinuationProblem, ProblemError, Stability};
use crate::steady::augmented::{Bordered, gradient};
use crate::steady::hopf::PairKind;
use crate::steady::lyapunov::lyapunov_of;
use crate::steady::spectrum::Spectrum;
use sleigh_generated::Model;

/// The extended system in `(x, p, q)` as a continuation problem.
pub(super) struct CurveProblem<'a, M: Model + ?Sized> {
    pub(super) model: &'a mut M,
    pub(super) kind: SteadyCurveKind,
    pub(super) p: usize,
    pub(super) q: usize,
    pub(super) n: usize,
    /// The borders of the bordered `M(J)`.
    pub(super) borders: Borders,
    /// Far outside these the model is not evaluated (a corrector running away).
    pub(super) window: [(f64, f64); 2],
    pub(super) stability_tol: f64,
}

impl<M: Model + ?Sized> CurveProblem<'_, M> {
    fn set_params(&mut self, y: &[f64]) -> Result<(), ProblemError> {
        set_curve_params(&mut *self.model, [self.p, self.q], self.window, &y[self.n..self.n + 2])
            .map_err(ProblemError::new)
    }

    /// `J = d rhs / dx` at `y = (x, p, q)`.
    pub(super) fn jacobian(&mut self, y: &[f64]) -> Result<Vec<f64>, ProblemError> {
        let n = self.n;
        if y.len() != n + 2 {
            return Err(ProblemError::new(format!(
                "curve of equilibria: expected {} unknowns",
                n + 2
            )));
        }
        self.set_params(y)?;
        let mut rhs = vec![0.0; n];
        let mut jac = vec![0.0; n * n];
        self.model.rhs_and_jacobian(0.0, &y[..n], &mut rhs, &mut jac);
        ProblemError::unless_finite("Jacobian", jac.iter())?;
        Ok(jac)
    }

    /// `J` and the bordered test at `y`.
    fn test(&mut self, y: &[f64]) -> Result<(Vec<f64>, Bordered), ProblemError> {
        let jac = self.jacobian(y)?;
        let test = self.borders.test(self.kind, &jac, self.n)?;
        Ok((jac, test))
    }

    /// Borders from the critical eigenvectors of `J` at `y` (see [`Borders::initial`]).
    pub(super) fn initial_borders(&mut self, y: &[f64]) -> Result<(), String> {
        let jac = self.jacobian(y).map_err(|e| e.to_string())?;
        self.borders = Borders::initial(self.kind, &jac, self.n)?;
        Ok(())
    }

    /// `w^T B(v, v)` for the unit null vectors `v`, `w` of `J`: `B(v, v) = D_v J v` by a central
    /// difference of the analytic Jacobian (step `6e-6 (1 + |x|_inf)`, error `O(1e-11)`).
    fn quadratic(&mut self, y: &[f64], v: &[f64], w: &[f64]) -> Result<f64, ProblemError> {
        let n = self.n;
        let h = 6e-6 * (1.0 + y[..n].iter().fold(0.0, |a: f64, t| a.max(t.abs())));
        let shifted = |sign: f64| -> Vec<f64> {
            let mut z = y.to_vec();
            for (s, d) in z.iter_mut().zip(v) {
                *s += sign * h * d;
            }
            z
        };
        let (jp, jm) = (self.jacobian(&shifted(1.0))?, self.jacobian(&shifted(-1.0))?);
        Ok((0..n)
            .map(|i| w[i] * (0..n).map(|j| (jp[i * n + j] - jm[i * n + j]) * v[j]).sum::<f64>() / (2.0 * h))
            .sum())
    }
}

impl<M: Model + ?Sized> ContinuationProblem for CurveProblem<'_, M> {
    fn dim(&self) -> usize {
        self.n + 2
    }

    fn param_index(&self) -> usize {
        self.n + 1
    }

    fn residual_and_jacobian(&mut self, y: &[f64], h: &mut [f64], jac: &mut [f64]) -> Result<(), ProblemError> {
        let (n, n2) = (self.n, self.n + 2);
        if y.len() != n2 || h.len() != n + 1 || jac.len() != (n + 1) * n2 {
            return Err(ProblemError::new(format!(
                "curve of equilibria: expected {n2} unknowns and {} equations",
                n + 1
            )));
        }
        self.set_params(y)?;
        let mut j = vec![0.0; n * n];
        let (mut dp, mut dq) = (vec![0.0; n], vec![0.0; n]);
        self.model
            .rhs_jacobian_param(0.0, &y[..n], self.q, &mut h[..n], &mut j, &mut dq);
        self.model
            .rhs_jacobian_param(0.0, &y[..n], self.p, &mut h[..n], &mut j, &mut dp);
        for r in 0..n {
            jac[r * n2..r * n2 + n].copy_from_slice(&j[r * n..(r + 1) * n]);
            jac[r * n2 + n] = dp[r];
            jac[r * n2 + n + 1] = dq[r];
        }
        ProblemError::unless_finite("model", h.iter().chain(jac.iter()))?;
        let test = self.borders.test(self.kind, &j, n)?;
        h[n] = test.g;
        let kind = self.kind.singular();
        let mut jacobian = |z: &[f64]| self.jacobian(z).map_err(|e| e.to_string());
        let row = gradient(kind, &mut jacobian, y, n, &test)?;
        jac[n * n2..].copy_from_slice(&row);
        Ok(())
    }

    fn residual(&mut self, y: &[f64], h: &mut [f64]) -> Result<(), ProblemError> {
        let n = self.n;
        if y.len() != n + 2 || h.len() != n + 1 {
            return Err(ProblemError::new(format!(
                "curve of equilibria: expected {} unknowns",
                n + 2
            )));
        }
        self.set_params(y)?;
        self.model.rhs(0.0, &y[..n], &mut h[..n]);
        h[n] = self.test(y)?.1.g;
        ProblemError::unless_finite("model", h.iter())
    }

    fn test_function_names(&self) -> Vec<String> {
        self.kind.tests().iter().map(|k| k.label().into()).collect()
    }

    fn test_functions(&mut self, y: &[f64], _tangent: &[f64]) -> Result<Vec<f64>, ProblemError> {
        let n = self.n;
        let (jac, test) = self.test(y)?;
        let eigenvalues = Spectrum::of_jacobian(&jac, n, self.stability_tol)
            .map_err(|e| ProblemError::new(e.to_string()))?
            .eigenvalues;
        let (critical, pair) = spectral::critical(self.kind, &eigenvalues);
        match self.kind {
            SteadyCurveKind::LP => {
                let v = unit(&test.v).ok_or_else(|| ProblemError::new("the fold's null vector vanished"))?;
                let w = unit(&test.w).ok_or_else(|| ProblemError::new("the fold's left null vector vanished"))?;
                let wv: f64 = w.iter().zip(&v).map(|(a, b)| a * b).sum();
                Ok(vec![
                    self.quadratic(y, &v, &w)?,
                    wv,
                    spectral::pair_sums(&eigenvalues, &critical),
                ])
            }
            SteadyCurveKind::H => {
                let kappa = spectral::critical_kappa(&eigenvalues);
                // Where the pair is no longer on the axis (past a Bogdanov-Takens point, the
                // step that ends the curve) there is no Lyapunov coefficient: NaN, which no sign
                // change matches.
                let l1 = match pair {
                    Some(PairKind::Hopf { omega }) => {
                        let p = y[n..].to_vec();
                        let mut jacobian = |x: &[f64]| {
                            let mut z = x.to_vec();
                            z.extend_from_slice(&p);
                            self.jacobian(&z).map_err(|e| e.to_string())
                        };
                        lyapunov_of(&mut jacobian, &y[..n], omega).unwrap_or(f64::NAN)
                    }
                    _ => f64::NAN,
                };
                Ok(vec![
                    kappa,
                    l1,
                    spectral::product(&eigenvalues, &critical),
                    spectral::pair_sums(&eigenvalues, &critical),
                ])
            }
        }
    }

    fn stability(&mut self, y: &[f64]) -> Result<Option<Stability>, ProblemError> {
        let jac = self.jacobian(y)?;
        let spectrum =
            Spectrum::of_jacobian(&jac, self.n, self.stability_tol).map_err(|e| ProblemError::new(e.to_string()))?;
        Ok(Some(Stability {
            stable: spectrum.kind.is_stable(),
            eigenvalues: spectrum.eigenvalues,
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
            let jac = self.jacobian(y)?;
            Ok(b.test(self.kind, &jac, self.n)?)
        });
        self.borders = borders;
        result
    }
}

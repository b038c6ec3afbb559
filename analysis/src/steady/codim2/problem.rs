//! A curve of folds or Hopf points of equilibria as a continuation problem: the minimally
//! augmented system `[F(x; p, q); g(x, p, q)] = 0` in `y = (x, p, q)` ([`crate::steady::augmented`]),
//! the test functions of its codimension-two points, and the driver's hooks (see
//! [`crate::continuation::hooks`]).

use super::kind::{SteadyCurveKind, SteadyCurveSpecialKind};
use super::spectral;
use crate::continuation::options::set_curve_params;
use crate::continuation::{ContinuationProblem, ProblemError, Stability};
use crate::linalg::c64;
use crate::linalg::dense::transpose;
use crate::linalg::eigen;
use crate::steady::augmented::{Bordered, bordered_test, gradient};
use crate::steady::hopf::{PairKind, critical_pair_kind, hopf_borders};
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
    /// The borders of the bordered `M(J)`: `b` for its left null vector, `c` for its right one.
    pub(super) b: Vec<f64>,
    pub(super) c: Vec<f64>,
    /// Far outside these the model is not evaluated (a corrector running away).
    pub(super) window: [(f64, f64); 2],
    pub(super) stability_tol: f64,
    /// The first accepted point (the start) and the borders it was accepted with: the driver
    /// starts its second side there, and the start's test values have that orientation of
    /// `v`, `w`, not the one the borders reached at the end of the first side.
    pub(super) start: Option<(Vec<f64>, Vec<f64>, Vec<f64>)>,
}

fn unit(v: &[f64]) -> Option<Vec<f64>> {
    let s = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    (s > 0.0 && s.is_finite()).then(|| v.iter().map(|x| x / s).collect())
}

/// The real unit eigenvector of `a` for its eigenvalue nearest zero.
fn null_vector(a: &[f64], n: usize) -> Result<Vec<f64>, String> {
    let evd = eigen(a, n).map_err(|e| e.to_string())?;
    let k = spectral::nearest_zero(&evd.values)
        .first()
        .copied()
        .ok_or("no eigenvalues")?;
    let re: Vec<f64> = evd.vectors[k].iter().map(|c| c.re).collect();
    let im: Vec<f64> = evd.vectors[k].iter().map(|c| c.im).collect();
    let norm = |x: &[f64]| x.iter().map(|t| t * t).sum::<f64>();
    unit(if norm(&re) >= norm(&im) { &re } else { &im }).ok_or_else(|| "the null vector vanished".into())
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
        let (matrix, m) = self.kind.singular().matrix(&jac, self.n);
        let test = bordered_test(&matrix, m, &self.b, &self.c)?;
        Ok((jac, test))
    }

    /// Borders from the critical eigenvectors at `y`: the null vectors of `J` and `J^T` on a
    /// fold curve, the wedges of the critical planes on a Hopf curve (which must have a pair
    /// `+- i omega` there).
    pub(super) fn initial_borders(&mut self, y: &[f64]) -> Result<(), String> {
        let n = self.n;
        let jac = self.jacobian(y).map_err(|e| e.to_string())?;
        let (b, c) = match self.kind {
            SteadyCurveKind::LP => (null_vector(&transpose(&jac, n), n)?, null_vector(&jac, n)?),
            SteadyCurveKind::H => match hopf_borders(&jac, n)? {
                (b, c, PairKind::Hopf { .. }) => (b, c),
                (_, _, PairKind::NeutralSaddle) => {
                    return Err("the start has no pair +- i omega: a neutral saddle, not a Hopf point".into());
                }
            },
        };
        self.b = b;
        self.c = c;
        Ok(())
    }

    /// The eigenvalues outside the critical set at a point with spectrum `eigenvalues`, by
    /// index: the zero of a fold, the pair of a Hopf point (with what that pair is).
    fn critical(&self, eigenvalues: &[c64]) -> (Vec<usize>, Option<PairKind>) {
        match self.kind {
            SteadyCurveKind::LP => (spectral::nearest_zero(eigenvalues), None),
            SteadyCurveKind::H => match critical_pair_kind(eigenvalues) {
                Some((i, j, kind)) => (vec![i, j], Some(kind)),
                None => (Vec::new(), None),
            },
        }
    }

    /// Whether a zero of the test of `which` located at a point with spectrum `eigenvalues` is
    /// such a point: a zero of a product of pair sums is a ZH or HH point only if the pair is
    /// on the imaginary axis (otherwise a neutral saddle, no bifurcation).
    pub(super) fn confirmed(&self, which: SteadyCurveSpecialKind, eigenvalues: &[c64]) -> bool {
        let pair_sum_test = matches!(
            (self.kind, which),
            (SteadyCurveKind::LP, SteadyCurveSpecialKind::ZH) | (SteadyCurveKind::H, SteadyCurveSpecialKind::HH)
        );
        !pair_sum_test || spectral::axis_pair(eigenvalues, &self.critical(eigenvalues).0, 1e-6)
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
        let (matrix, m) = self.kind.singular().matrix(&j, n);
        let test = bordered_test(&matrix, m, &self.b, &self.c)?;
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
        let (critical, pair) = self.critical(&eigenvalues);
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
                let kappa = match critical[..] {
                    [i, j] => spectral::kappa(&eigenvalues, (i, j)),
                    _ => f64::NAN,
                };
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
        let eigenvalues = self.stability(y).ok()??.eigenvalues;
        let (critical, pair) = self.critical(&eigenvalues);
        if matches!(pair, Some(PairKind::Hopf { .. })) {
            return None;
        }
        let kappa = match critical[..] {
            [i, j] => spectral::kappa(&eigenvalues, (i, j)),
            _ => f64::NAN,
        };
        Some(format!(
            "the critical pair became real (kappa = omega^2 = {kappa:.3e} at the next point): past a \
             Bogdanov-Takens point the system follows neutral saddles, and the Hopf curve ends"
        ))
    }

    fn accept(&mut self, y: &[f64]) -> Result<(), ProblemError> {
        match &self.start {
            None => self.start = Some((y.to_vec(), self.b.clone(), self.c.clone())),
            Some((y0, b, c)) if y0.as_slice() == y => (self.b, self.c) = (b.clone(), c.clone()),
            Some(_) => {}
        }
        let (_, test) = self.test(y)?;
        match (unit(&test.w), unit(&test.v)) {
            (Some(b), Some(c)) => {
                self.b = b;
                self.c = c;
                Ok(())
            }
            _ => Err(ProblemError::new(
                "the bordering vectors could not be updated (the critical kernel is no longer simple?)",
            )),
        }
    }
}

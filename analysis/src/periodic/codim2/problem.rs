//! A bifurcation curve as a continuation problem: the minimally augmented system of a fold or
//! flip in `(x, p, q)` (the NS system of [`super::ns`] in `(x, p, q, kappa)`), with its
//! shooting Jacobians cached by the exact point, the test functions of the codimension-two
//! points of its kind, and the driver's hooks (see [`crate::continuation::hooks`]).

use super::kind::CurveKind;
use super::ns;
use crate::continuation::options::set_curve_params;
use crate::continuation::point::PointState;
use crate::continuation::{
    ContinuationOptions, ContinuationProblem, ProblemError, ProblemLocation, Stability, TestLevel,
};
use crate::linalg::dense;
use crate::periodic::bifurcation::test_values;
use crate::periodic::error::OrbitError;
use crate::periodic::extended::{Borders, ExtendedKind, ShootingJacobian, extended_eval, monodromy};
use crate::periodic::floquet::{Floquet, floquet};
use crate::periodic::lyapunov::ns_lyapunov_coefficient;
use crate::periodic::neimark_sacker::NsBorders;
use crate::periodic::stroboscopic::Stroboscopic;
use crate::periodic::symmetric::{HalfMapEval, half_map};
use sleigh_generated::Model;

/// The last shooting evaluation, by exact `Y`.
pub(super) struct ShootCache {
    y: Vec<f64>,
    with_params: bool,
    h: Vec<f64>,
    jac: Vec<f64>,
    liouville_defect: f64,
}

/// The extended system in `(x, p, q)` (NS curves: `(x, p, q, kappa)`) as a continuation
/// problem.
pub(super) struct CurveProblem<'a, M: Model + ?Sized> {
    pub(super) model: &'a mut M,
    pub(super) strobe: Stroboscopic,
    pub(super) kind: CurveKind,
    pub(super) p: usize,
    pub(super) q: usize,
    pub(super) n: usize,
    pub(super) borders: Borders,
    /// The NS system's borders and defining pair (NS curves).
    pub(super) ns: Option<NsBorders>,
    pub(super) window: [(f64, f64); 2],
    /// The last few evaluations (the Jacobian's two shifted ones must not evict the point's own).
    pub(super) cache: Vec<ShootCache>,
    /// `(Y, quadratic, w^T v)` of the last Jacobian evaluation (fold and flip curves).
    pub(super) tests_at: Option<(Vec<f64>, f64, f64)>,
    pub(super) spread_limit: f64,
    pub(super) liouville_limit: f64,
    /// The relative Liouville defect of every point whose stability the driver asked for.
    pub(super) defects: Vec<(Vec<f64>, f64)>,
    pub(super) evaluations: usize,
    /// The start point with its own borders, from the first accepted point (see `accept`).
    pub(super) start_borders: Option<(Vec<f64>, Borders, Option<NsBorders>)>,
}

impl<M: Model + ?Sized> CurveProblem<'_, M> {
    /// The map the curve's system is shot on at `x`, with the sensitivity to `param`: `P`, or
    /// `G` on a pitchfork curve (the same flip system then defines a pitchfork).
    fn shot(&mut self, x: &[f64], param: Option<usize>) -> Result<HalfMapEval, OrbitError> {
        self.evaluations += 1;
        if self.kind.half_map() {
            return half_map(&mut self.strobe, &*self.model, x, param);
        }
        let e = self.strobe.map_with_variations(&*self.model, x, param)?;
        Ok(HalfMapEval {
            image: e.x1,
            jacobian: e.monodromy,
            dp: e.dp,
            trace_integral: e.trace_integral,
            liouville_defect: e.liouville_defect,
            steps: e.steps,
        })
    }

    fn set_params(&mut self, y: &[f64]) -> Result<(), OrbitError> {
        set_curve_params(&mut *self.model, [self.p, self.q], self.window, &y[self.n..self.n + 2])
            .map_err(OrbitError::invalid)
    }

    /// Replace the borders by the unit null vectors at `y` (NS: the kernel estimates).
    pub(super) fn update_borders(&mut self, y: &[f64]) -> Result<(), OrbitError> {
        let Some(kind) = self.kind.extended() else {
            let ns = self
                .ns
                .clone()
                .ok_or_else(|| OrbitError::invalid("internal: NS borders missing"))?;
            self.ns = Some(ns.updated(self, y)?);
            return Ok(());
        };
        let borders = self.borders.clone();
        let e = extended_eval(self, y, kind, &borders, false)?;
        let unit = |v: &[f64]| -> Option<Vec<f64>> {
            let s = dense::norm(v);
            (s > 0.0 && s.is_finite()).then(|| v.iter().map(|x| x / s).collect())
        };
        if let (Some(c), Some(b)) = (unit(&e.test.v), unit(&e.test.w)) {
            self.borders = Borders { b, c };
        }
        Ok(())
    }

    /// The Floquet multipliers at `y` and the relative Liouville defect of their monodromy.
    pub(super) fn multipliers_at(&mut self, y: &[f64]) -> Result<(Floquet, f64), OrbitError> {
        let n = self.n;
        let y = &y[..n + 2];
        let (_, jac) = ShootingJacobian::shooting(self, y, false)?;
        let phi = monodromy(&jac, n, n + 2);
        let defect = self
            .cache
            .iter()
            .find(|c| c.y == y)
            .map_or(f64::NAN, |c| c.liouville_defect);
        // Only the multipliers and the relative defect are used here: no trace integral.
        let fl = floquet(&phi, n, defect, f64::NAN, self.spread_limit, self.liouville_limit)?;
        Ok((fl, defect))
    }
}

impl<M: Model + ?Sized> ShootingJacobian for CurveProblem<'_, M> {
    fn state_dim(&self) -> usize {
        self.n
    }

    fn directional_params(&self) -> bool {
        false
    }

    fn shooting(&mut self, y: &[f64], with_params: bool) -> Result<(Vec<f64>, Vec<f64>), OrbitError> {
        let n = self.n;
        if y.len() != n + 2 {
            return Err(OrbitError::invalid("curve point has the wrong size"));
        }
        if let Some(c) = self.cache.iter().find(|c| c.y == y && (c.with_params || !with_params)) {
            return Ok((c.h.clone(), c.jac.clone()));
        }
        self.set_params(y)?;
        let x = &y[..n];
        let first = self.shot(x, with_params.then_some(self.p))?;
        let second = if with_params {
            Some(self.shot(x, Some(self.q))?)
        } else {
            None
        };
        let m1 = n + 2;
        let mut jac = vec![0.0; n * m1];
        let h: Vec<f64> = first.image.iter().zip(x).map(|(a, b)| a - b).collect();
        for i in 0..n {
            jac[i * m1..i * m1 + n].copy_from_slice(&first.jacobian[i * n..(i + 1) * n]);
            jac[i * m1 + i] -= 1.0;
            if let Some(dp) = &first.dp {
                jac[i * m1 + n] = dp[i];
            }
            if let Some(dq) = second.as_ref().and_then(|s| s.dp.as_ref()) {
                jac[i * m1 + n + 1] = dq[i];
            }
        }
        if self.cache.len() >= 3 {
            self.cache.remove(0);
        }
        self.cache.push(ShootCache {
            y: y.to_vec(),
            with_params,
            h: h.clone(),
            jac: jac.clone(),
            liouville_defect: first.liouville_defect,
        });
        Ok((h, jac))
    }
}

pub(super) fn problem_error(e: OrbitError) -> ProblemError {
    ProblemError::new(e.to_string())
}

impl<M: Model + ?Sized> ContinuationProblem for CurveProblem<'_, M> {
    fn dim(&self) -> usize {
        self.n + 2 + usize::from(self.kind == CurveKind::NS)
    }

    fn param_index(&self) -> usize {
        self.n + 1
    }

    fn residual_and_jacobian(&mut self, y: &[f64], h: &mut [f64], jac: &mut [f64]) -> Result<(), ProblemError> {
        let Some(kind) = self.kind.extended() else {
            let system = self.ns_system(y, true).map_err(problem_error)?;
            h.copy_from_slice(&system.residual);
            let full = system
                .jacobian
                .ok_or_else(|| ProblemError::new("internal: NS Jacobian missing"))?;
            jac.copy_from_slice(&full);
            return Ok(());
        };
        let borders = self.borders.clone();
        let e = extended_eval(self, y, kind, &borders, true).map_err(problem_error)?;
        h[..self.n].copy_from_slice(&e.h);
        h[self.n] = e.test.g;
        let full = e
            .jac
            .ok_or_else(|| ProblemError::new("internal: extended Jacobian missing"))?;
        jac.copy_from_slice(&full);
        self.tests_at = Some((y.to_vec(), e.quadratic.unwrap_or(f64::NAN), e.wv));
        Ok(())
    }

    fn residual(&mut self, y: &[f64], h: &mut [f64]) -> Result<(), ProblemError> {
        // With the sensitivities already: Newton asks for the Jacobian at this point next
        // unless it has converged, and then the tangent needs it.
        ShootingJacobian::shooting(self, &y[..self.n + 2], true).map_err(problem_error)?;
        let Some(kind) = self.kind.extended() else {
            h.copy_from_slice(&self.ns_system(y, false).map_err(problem_error)?.residual);
            return Ok(());
        };
        let borders = self.borders.clone();
        let e = extended_eval(self, y, kind, &borders, false).map_err(problem_error)?;
        h[..self.n].copy_from_slice(&e.h);
        h[self.n] = e.test.g;
        Ok(())
    }

    fn test_function_names(&self) -> Vec<String> {
        self.kind.tests().iter().map(|k| k.label().into()).collect()
    }

    fn stability(&mut self, y: &[f64]) -> Result<Option<Stability>, ProblemError> {
        let (fl, defect) = self.multipliers_at(y).map_err(problem_error)?;
        self.defects.push((y.to_vec(), defect));
        Ok(Some(Stability {
            eigenvalues: fl.multipliers,
            stable: fl.stable,
        }))
    }

    fn test_level(&self, i: usize) -> Option<TestLevel> {
        self.resonance_level(i)
    }

    fn locate_test(
        &mut self,
        prev: &PointState,
        next: &PointState,
        s_next: f64,
        i: usize,
        _options: &ContinuationOptions,
    ) -> Option<ProblemLocation> {
        self.locate_double_multiplier(prev, next, s_next, i)
    }

    fn ends_before(&mut self, y: &[f64]) -> Option<String> {
        self.ns_end(y)
    }

    fn accept(&mut self, y: &[f64]) -> Result<(), ProblemError> {
        // Each side of the curve begins with an accept at the start. The second side must
        // begin with the start's own borders, not with those the first side ended with: the
        // null vectors turn along a curve, and normalized against far-away borders
        // (`c^T v = 1`) they can come out with the opposite orientation at the start, so that
        // the tests of the first step (`w^T v`, the cusp numerator) change sign there without
        // any R1 or cusp.
        if let Some((at, borders, ns)) = &self.start_borders
            && at.as_slice() == y
        {
            self.borders = borders.clone();
            self.ns = ns.clone();
            return Ok(());
        }
        self.update_borders(y).map_err(|_| {
            ProblemError::new(
                "the bordering vectors could not be updated (the critical multiplier is no longer simple?)",
            )
        })?;
        if self.start_borders.is_none() {
            self.start_borders = Some((y.to_vec(), self.borders.clone(), self.ns.clone()));
        }
        Ok(())
    }

    fn adopt(&mut self, other: &Self) {
        // A side begins at the start with the start's own borders (see `accept`).
        self.borders = other.borders.clone();
        self.ns = other.ns.clone();
        self.start_borders = other.start_borders.clone();
    }

    fn test_functions(&mut self, y: &[f64], _tangent: &[f64]) -> Result<Vec<f64>, ProblemError> {
        let mults = self.multipliers_at(y).map_err(problem_error)?.0.multipliers;
        let [lp, pd, _] = test_values(&mults);
        match self.kind {
            CurveKind::NS => {
                let kappa = y[self.n + 2];
                // Past R1 or R2 (|cos theta| > 1, the step that ends the curve) there is no
                // complex pair and no Lyapunov coefficient: NaN, which no sign change matches.
                let lyapunov = if kappa.abs() < 1.0 {
                    ns_lyapunov_coefficient(self, &y[..self.n + 2], kappa).map_err(problem_error)?
                } else {
                    f64::NAN
                };
                Ok(vec![
                    kappa - 1.0,
                    kappa + 1.0,
                    kappa + 0.5,
                    kappa,
                    ns::others_product(&mults, kappa, 1.0),
                    ns::others_product(&mults, kappa, -1.0),
                    lyapunov,
                ])
            }
            CurveKind::LP | CurveKind::PD | CurveKind::BP => {
                let (quadratic, wv) = match &self.tests_at {
                    Some((ty, a, wv)) if ty.as_slice() == y => (*a, *wv),
                    _ => {
                        let (borders, kind) = (self.borders.clone(), self.kind.extended());
                        let kind = kind.ok_or_else(|| ProblemError::new("internal: not a fold or flip curve"))?;
                        // The quadratic coefficient needs the Jacobian's directional difference.
                        let fold = kind == ExtendedKind::LP;
                        let e = extended_eval(self, y, kind, &borders, fold).map_err(problem_error)?;
                        (e.quadratic.unwrap_or(f64::NAN), e.wv)
                    }
                };
                Ok(if self.kind == CurveKind::LP {
                    vec![quadratic, pd, wv]
                } else {
                    vec![lp, wv]
                })
            }
        }
    }
}

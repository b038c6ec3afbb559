//! Forced periodic orbits as a continuation problem: `H(x, p) = P(x; p) - x = 0`.
//!
//! The unknowns are `y = (x, p)`: the orbit's state at the section time and the parameter. The
//! Jacobian is `[Phi - I | dP/dp]`, with `dP/dp` from the parameter sensitivity of the
//! variational equations (and, for the forcing frequency, the exact period-change term of
//! [`super::stroboscopic`]). Folds of the branch are followed by the pseudo-arclength engine
//! ([`crate::continuation`]); the problem supplies the three multiplier test functions of
//! [`super::bifurcation`] and the Floquet multipliers as stability.
//!
//! Every quantity at a point comes from one variational run, cached by the exact value of `y`:
//! the corrector's residual evaluation, the Jacobian the next iteration asks for at the same
//! point, the test functions and the stability all reuse it.

use super::bifurcation::{TEST_NAMES, test_values};
use super::error::OrbitError;
use super::floquet::{Floquet, floquet};
use super::options::OrbitOptions;
use super::stroboscopic::{MapEval, Stroboscopic};
use super::symmetric::{half_map, half_period_symmetry};
use crate::continuation::{ContinuationProblem, ProblemError, Stability};
use crate::integrate::Tolerances;
use sleigh_generated::Model;

/// The cached evaluation at one `y`.
struct Cached {
    y: Vec<f64>,
    eval: MapEval,
    floquet: Option<Floquet>,
}

/// `P(x; p) - x` for the parameter at index `param` of `model`.
pub struct OrbitProblem<'a, M: Model + ?Sized> {
    model: &'a mut M,
    strobe: Stroboscopic,
    param: usize,
    n: usize,
    spread_limit: f64,
    liouville_limit: f64,
    cache: Option<Cached>,
    /// The Floquet analysis of every point whose stability was asked for, in order.
    records: Vec<(Vec<f64>, Floquet)>,
    /// Parameter values outside this window are refused without integrating (a corrector
    /// diverging far out of the continuation range fails at once instead of integrating at
    /// absurd parameter values).
    window: (f64, f64),
    /// Whether the engine sees the multiplier test functions (off when the caller detects and
    /// locates them itself, as [`super::branch`] does).
    engine_tests: bool,
    /// Whether the problem is `G(x) - x` on the symmetric subspace instead of `P(x) - x`
    /// ([`OrbitProblem::on_symmetric_subspace`]).
    half: bool,
    /// Map evaluations done (variational runs).
    pub evaluations: usize,
}

impl<'a, M: Model + ?Sized> OrbitProblem<'a, M> {
    /// The orbit problem of `model` continued in the parameter of index `param`, with the map,
    /// shooting and Floquet settings of `options`.
    pub fn new(model: &'a mut M, param: usize, options: &OrbitOptions) -> Result<Self, OrbitError> {
        let strobe = Stroboscopic::new(&*model, options)?;
        if param >= model.params().len() {
            return Err(OrbitError::invalid(format!(
                "parameter index {param} out of range ({} parameters)",
                model.params().len()
            )));
        }
        let n = model.dim();
        Ok(OrbitProblem {
            model,
            strobe,
            param,
            n,
            spread_limit: options.spread_limit,
            liouville_limit: options.liouville_limit,
            cache: None,
            records: Vec::new(),
            window: (f64::NEG_INFINITY, f64::INFINITY),
            engine_tests: true,
            half: false,
            evaluations: 0,
        })
    }

    /// The problem restricted to the symmetric subspace: `H(x, p) = G(x; p) - x`, `G` the
    /// half-period map composed with the model's reflection ([`half_map`](crate::periodic::half_map)), whose
    /// roots are the symmetric orbits, at half the integration of `P(x) - x` per evaluation.
    /// Its Jacobian is `[DG - I | dG/dp]`, and its Floquet analysis ([`Self::floquet_at`]) is
    /// that of `DG`: the eigenvalues `lambda` whose squares are the multipliers of `P = G^2`,
    /// with `lambda = -1` the symmetry-breaking pitchfork. Needs a half-period symmetry and
    /// the period of one forcing period.
    pub fn on_symmetric_subspace(mut self) -> Result<Self, OrbitError> {
        half_period_symmetry(&*self.model)?;
        if self.strobe.periods() != 1 {
            return Err(OrbitError::invalid(format!(
                "the symmetric subspace is that of orbits of one forcing period, not {}: the half-period map \
                 of a {}-periodic orbit is not its symmetry",
                self.strobe.periods(),
                self.strobe.periods()
            )));
        }
        self.half = true;
        self.cache = None;
        Ok(self)
    }

    /// Whether the problem is `G(x) - x` ([`Self::on_symmetric_subspace`]).
    pub fn is_half(&self) -> bool {
        self.half
    }

    /// Refuse parameter values outside `[lo, hi]`.
    pub fn with_window(mut self, lo: f64, hi: f64) -> Self {
        self.window = (lo, hi);
        self
    }

    /// Show (or hide) the multiplier test functions to the continuation engine.
    pub fn with_engine_tests(mut self, on: bool) -> Self {
        self.engine_tests = on;
        self
    }

    /// Index of the continuation parameter in the model.
    pub fn param(&self) -> usize {
        self.param
    }

    /// The model, at the parameters of the last evaluation.
    pub fn model(&self) -> &M {
        self.model
    }

    /// The model, mutably (to set its parameters).
    pub fn model_mut(&mut self) -> &mut M {
        self.model
    }

    /// The stroboscopic map the problem evaluates.
    pub fn strobe(&self) -> &Stroboscopic {
        &self.strobe
    }

    /// The Floquet analyses recorded by [`ContinuationProblem::stability`].
    pub fn records(&self) -> &[(Vec<f64>, Floquet)] {
        &self.records
    }

    /// Take over the Floquet records and the evaluation count of `other` (the same problem on
    /// a copy of the model, which traced one side or located some points in parallel).
    pub fn absorb_records(&mut self, other: &mut Self) {
        self.records.append(&mut other.records);
        self.evaluations += std::mem::take(&mut other.evaluations);
    }

    /// Evaluate the map with other integration tolerances from now on (the cached
    /// evaluation, made with the old ones, is dropped).
    pub fn set_tolerances(&mut self, tol: Tolerances) {
        if self.strobe.integration().tol != tol {
            self.strobe.set_tolerances(tol);
            self.cache = None;
        }
    }

    /// The map evaluation at `y` (cached).
    pub fn eval(&mut self, y: &[f64]) -> Result<&MapEval, OrbitError> {
        Ok(&self.cached(y)?.eval)
    }

    fn cached(&mut self, y: &[f64]) -> Result<&mut Cached, OrbitError> {
        let n = self.n;
        if y.len() != n + 1 {
            return Err(OrbitError::invalid(format!(
                "continuation point has {} components, expected {}",
                y.len(),
                n + 1
            )));
        }
        let hit = self.cache.as_ref().is_some_and(|c| c.y == y);
        if !hit {
            self.cache = None;
            let p = y[n];
            if !p.is_finite() {
                return Err(OrbitError::invalid(format!("parameter value {p} is not finite")));
            }
            if p < self.window.0 || p > self.window.1 {
                return Err(OrbitError::invalid(format!(
                    "parameter value {p} is far outside the continuation range (window [{}, {}])",
                    self.window.0, self.window.1
                )));
            }
            if self.model.params()[self.param] != p {
                self.model.set_param(self.param, p);
            }
            let eval = if self.half {
                let g = half_map(&mut self.strobe, &*self.model, &y[..n], Some(self.param))?;
                MapEval {
                    x0: y[..n].to_vec(),
                    x1: g.image,
                    monodromy: g.jacobian,
                    dp: g.dp,
                    trace_integral: g.trace_integral,
                    liouville_defect: g.liouville_defect,
                    steps: g.steps,
                    refinements: 0,
                }
            } else {
                self.strobe
                    .map_with_variations(&*self.model, &y[..n], Some(self.param))?
            };
            self.evaluations += 1;
            self.cache = Some(Cached {
                y: y.to_vec(),
                eval,
                floquet: None,
            });
        }
        self.cache
            .as_mut()
            .ok_or_else(|| OrbitError::invalid("internal: orbit cache empty after evaluation"))
    }

    /// The Floquet analysis at `y` (cached with the evaluation).
    pub fn floquet_at(&mut self, y: &[f64]) -> Result<Floquet, OrbitError> {
        let (n, spread, liouville) = (self.n, self.spread_limit, self.liouville_limit);
        let c = self.cached(y)?;
        if c.floquet.is_none() {
            c.floquet = Some(floquet(
                &c.eval.monodromy,
                n,
                c.eval.liouville_defect,
                c.eval.trace_integral,
                spread,
                liouville,
            )?);
        }
        c.floquet
            .clone()
            .ok_or_else(|| OrbitError::invalid("internal: Floquet cache empty"))
    }

    fn fill(&mut self, y: &[f64], h: &mut [f64], jac: Option<&mut [f64]>) -> Result<(), OrbitError> {
        let n = self.n;
        let e = &self.cached(y)?.eval;
        for i in 0..n {
            h[i] = e.x1[i] - y[i];
        }
        if let Some(jac) = jac {
            let dp =
                e.dp.as_ref()
                    .ok_or_else(|| OrbitError::invalid("internal: parameter sensitivity missing"))?;
            for i in 0..n {
                let row = &mut jac[i * (n + 1)..(i + 1) * (n + 1)];
                row[..n].copy_from_slice(&e.monodromy[i * n..(i + 1) * n]);
                row[i] -= 1.0;
                row[n] = dp[i];
            }
        }
        Ok(())
    }
}

fn problem_error(e: OrbitError) -> ProblemError {
    ProblemError::new(e.to_string())
}

impl<M: Model + ?Sized> ContinuationProblem for OrbitProblem<'_, M> {
    fn dim(&self) -> usize {
        self.n + 1
    }

    fn param_index(&self) -> usize {
        self.n
    }

    fn residual_and_jacobian(&mut self, y: &[f64], h: &mut [f64], jac: &mut [f64]) -> Result<(), ProblemError> {
        self.fill(y, h, Some(jac)).map_err(problem_error)
    }

    fn residual(&mut self, y: &[f64], h: &mut [f64]) -> Result<(), ProblemError> {
        self.fill(y, h, None).map_err(problem_error)
    }

    fn test_function_names(&self) -> Vec<String> {
        if self.engine_tests {
            TEST_NAMES.iter().map(|s| s.to_string()).collect()
        } else {
            Vec::new()
        }
    }

    fn test_functions(&mut self, y: &[f64], _tangent: &[f64]) -> Result<Vec<f64>, ProblemError> {
        if !self.engine_tests {
            return Ok(Vec::new());
        }
        let fl = self.floquet_at(y).map_err(problem_error)?;
        Ok(test_values(&fl.multipliers).to_vec())
    }

    fn stability(&mut self, y: &[f64]) -> Result<Option<Stability>, ProblemError> {
        let fl = self.floquet_at(y).map_err(problem_error)?;
        let stability = Stability {
            eigenvalues: fl.multipliers.clone(),
            stable: fl.stable,
        };
        self.records.push((y.to_vec(), fl));
        Ok(Some(stability))
    }
}

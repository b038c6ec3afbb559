//! Cycles of an autonomous model as a continuation problem in one parameter.
//!
//! The unknowns are `y = (x_0, ..., x_(M-1), T, p)`, the equations those of [`super::shooting`]
//! with the phase condition taken with respect to the last accepted point of the branch
//! (`x_ref` = its `x_0`, normal `f(x_ref)`, updated by [`ContinuationProblem::accept`]): the
//! new cycle's `x_0` is where it crosses the section through its predecessor. The Jacobian
//! `[dH/dz | dH/dp]` has the parameter column from the sensitivity of the variational
//! equations. Folds (LP) and branch points (BP) are the engine's (the parameter component of
//! the tangent, the sign of `det [dH/dy; t^T]`); the problem's test functions are `psi_PD` and
//! `psi_NS` of [`test_values`] over the non-trivial multipliers
//! ([`super::floquet`](mod@super::floquet)), so the trivial multiplier 1 never makes them vanish, located by the
//! engine on the arclength. The period is kept within `[0, max_period]` as a bound of the
//! engine: a branch whose period grows without bound (towards a homoclinic orbit) ends there.

use super::floquet::CycleFloquet;
use super::options::CycleOptions;
use super::shooting::{Phase, Shooting};
use crate::continuation::{ContinuationProblem, ProblemError, Stability};
use crate::periodic::OrbitError;
use crate::periodic::bifurcation::test_values;
use sleigh_generated::Model;

/// The problem's test functions, in the order of [`ContinuationProblem::test_functions`].
pub const CYCLE_TESTS: [&str; 2] = ["PD", "NS"];

/// The shooting equations of a cycle with the parameter at index `param` free.
pub struct CycleProblem<'a, M: Model + ?Sized> {
    model: &'a mut M,
    shooting: Shooting,
    options: CycleOptions,
    param: usize,
    phase: Phase,
    /// The Floquet analysis of every point whose stability or tests were asked for (the last
    /// one first looked up).
    records: Vec<(Vec<f64>, CycleFloquet)>,
}

fn problem_error(e: OrbitError) -> ProblemError {
    ProblemError::new(e.to_string())
}

impl<'a, M: Model + ?Sized> CycleProblem<'a, M> {
    /// From a point `start = (x_0, ..., x_(M-1), T)` of a cycle at the model's current
    /// parameters.
    pub fn new(model: &'a mut M, param: usize, start: &[f64], options: &CycleOptions) -> Result<Self, OrbitError> {
        if param >= model.params().len() {
            return Err(OrbitError::invalid(format!(
                "parameter index {param} out of range ({} parameters)",
                model.params().len()
            )));
        }
        let shooting = Shooting::new(&*model, options)?;
        if start.len() != shooting.size() {
            return Err(OrbitError::invalid(format!(
                "a cycle start over {} segment(s) has {} values, got {}",
                options.segments,
                shooting.size(),
                start.len()
            )));
        }
        let phase = Phase::at(&*model, &start[..model.dim()], options)?;
        Ok(CycleProblem {
            model,
            shooting,
            options: options.clone(),
            param,
            phase,
            records: Vec::new(),
        })
    }

    /// The model whose cycles the problem continues.
    pub fn model(&self) -> &M {
        self.model
    }

    /// Variational runs done so far.
    pub fn evaluations(&self) -> usize {
        self.shooting.evaluations
    }

    fn evaluate(&mut self, y: &[f64]) -> Result<(), OrbitError> {
        let size = self.shooting.size();
        if y.len() != size + 1 {
            return Err(OrbitError::invalid(format!(
                "a continuation point has {} components, expected {}",
                y.len(),
                size + 1
            )));
        }
        let p = y[size];
        if !p.is_finite() {
            return Err(OrbitError::invalid(format!("parameter value {p} is not finite")));
        }
        if self.model.params()[self.param] != p {
            self.model.set_param(self.param, p);
        }
        self.shooting.evaluate(&*self.model, &y[..size], Some(self.param))
    }

    /// The Floquet analysis at `y` (kept).
    pub fn floquet_at(&mut self, y: &[f64]) -> Result<CycleFloquet, OrbitError> {
        if let Some((_, fl)) = self.records.iter().rev().find(|(at, _)| at == y) {
            return Ok(fl.clone());
        }
        self.evaluate(y)?;
        let (_, fl) = self.shooting.floquet(&self.options.orbit)?;
        self.records.push((y.to_vec(), fl.clone()));
        Ok(fl)
    }
}

impl<M: Model + ?Sized> ContinuationProblem for CycleProblem<'_, M> {
    fn dim(&self) -> usize {
        self.shooting.size() + 1
    }

    fn param_index(&self) -> usize {
        self.shooting.size()
    }

    fn residual_and_jacobian(&mut self, y: &[f64], h: &mut [f64], jac: &mut [f64]) -> Result<(), ProblemError> {
        self.evaluate(y).map_err(problem_error)?;
        let stride = self.dim();
        self.shooting
            .fill(&y[..stride - 1], &self.phase, h, Some((jac, stride)));
        Ok(())
    }

    fn residual(&mut self, y: &[f64], h: &mut [f64]) -> Result<(), ProblemError> {
        self.evaluate(y).map_err(problem_error)?;
        self.shooting.fill(&y[..self.dim() - 1], &self.phase, h, None);
        Ok(())
    }

    fn test_function_names(&self) -> Vec<String> {
        CYCLE_TESTS.iter().map(|s| s.to_string()).collect()
    }

    fn test_functions(&mut self, y: &[f64], _tangent: &[f64]) -> Result<Vec<f64>, ProblemError> {
        let fl = self.floquet_at(y).map_err(problem_error)?;
        let [_, pd, ns] = test_values(&fl.nontrivial());
        Ok(vec![pd, ns])
    }

    fn stability(&mut self, y: &[f64]) -> Result<Option<Stability>, ProblemError> {
        let fl = self.floquet_at(y).map_err(problem_error)?;
        Ok(Some(Stability {
            eigenvalues: fl.floquet.multipliers.clone(),
            stable: fl.floquet.stable,
        }))
    }

    fn accept(&mut self, y: &[f64]) -> Result<(), ProblemError> {
        let (n, size) = (self.model.dim(), self.shooting.size());
        if self.model.params()[self.param] != y[size] {
            self.model.set_param(self.param, y[size]);
        }
        self.phase = Phase::at(&*self.model, &y[..n], &self.options).map_err(problem_error)?;
        Ok(())
    }
}

//! The shooting system of a cycle on an energy level as a continuation problem:
//! `y = (x_0, ..., x_(M-1), T, sigma, p)` with `p` a model parameter at fixed energy `E0`, or
//! `p = E0` itself at fixed parameters, and the `n M + 2` equations
//!
//! ```text
//!     phi_tau(x_j; sigma) - x_(j+1) = 0  (j < M, x_M = x_0),   u . (x_0 - x_ref) = 0,   E(x_0) - E0 = 0,
//! ```
//!
//! `phi` the flow of the unfolded field `f + sigma grad E` ([`super::unfolded`]) over `T/M`, the
//! phase condition that of [`crate::cycle::shooting`] (through the last accepted point). The
//! Jacobian has the columns of the autonomous shooting, the column `d phi/d sigma` (a
//! sensitivity run with `sigma` as the parameter), and the parameter column: a second
//! sensitivity run for a model parameter (with `dE/dp` in the energy row), or `-1` in the
//! energy row for the energy. A single cycle at fixed `p` is the corrector of this system with
//! `p` held ([`crate::continuation::corrector::correct`]); a family is its continuation.
//! Test functions: `psi_PD` and `psi_NS` over the restricted multipliers ([`super::floquet`]).

use super::floquet::{LevelFloquet, level_floquet};
use super::unfolded::Unfolded;
use crate::continuation::{ContinuationProblem, ProblemError, Stability};
use crate::cycle::options::CycleOptions;
use crate::cycle::problem::CYCLE_TESTS;
use crate::cycle::shooting::{Phase, Shooting};
use crate::equilibria::FamilyParameter;
use crate::equilibria::StabilityKind;
use crate::equilibria::energy::param_derivatives_into;
use crate::periodic::OrbitError;
use crate::periodic::bifurcation::test_values;
use sleigh_generated::Model;

/// The level shooting system with `parameter` free (see the module doc).
pub(crate) struct LevelCycleProblem<'a, M: Model + ?Sized> {
    pub(crate) unfolded: Unfolded<'a, M>,
    parameter: FamilyParameter,
    /// The level while a model parameter is continued.
    energy: f64,
    sigma_runs: Shooting,
    param_runs: Option<Shooting>,
    phase: Phase,
    options: CycleOptions,
    /// Periods outside this window are refused (a guess that is not near a cycle).
    pub(crate) window: Option<(f64, f64)>,
    records: Vec<(Vec<f64>, LevelFloquet)>,
}

fn problem_error(e: OrbitError) -> ProblemError {
    ProblemError::new(e.to_string())
}

impl<'a, M: Model + ?Sized> LevelCycleProblem<'a, M> {
    /// With the phase condition through `x_ref` (the model in its conservative parts).
    pub fn new(
        model: &'a mut M,
        parameter: FamilyParameter,
        energy: f64,
        x_ref: &[f64],
        options: &CycleOptions,
    ) -> Result<Self, OrbitError> {
        let unfolded = Unfolded::new(model);
        let sigma_runs = Shooting::new(&unfolded, options)?;
        let param_runs = match parameter {
            FamilyParameter::Model(_) => Some(Shooting::new(&unfolded, options)?),
            FamilyParameter::Energy => None,
        };
        let phase = Phase::at(&unfolded, x_ref, options)?;
        Ok(LevelCycleProblem {
            unfolded,
            parameter,
            energy,
            sigma_runs,
            param_runs,
            phase,
            options: options.clone(),
            window: None,
            records: Vec::new(),
        })
    }

    /// Unknowns of the autonomous shooting, `n M + 1` (`sigma` and `p` follow).
    pub fn shooting_size(&self) -> usize {
        self.sigma_runs.size()
    }

    /// Variational runs done so far.
    pub fn evaluations(&self) -> usize {
        self.sigma_runs.evaluations + self.param_runs.as_ref().map_or(0, |r| r.evaluations)
    }

    /// The starts `(x_0, ..., x_(M-1), T)` of a cycle through `x` of period `period`.
    pub fn starts(&mut self, x: &[f64], period: f64) -> Result<Vec<f64>, OrbitError> {
        self.sigma_runs.starts(&self.unfolded, x, period)
    }

    /// Sets `sigma` and the parameter from `y`; the energy level in effect.
    pub fn apply(&mut self, y: &[f64]) -> Result<f64, OrbitError> {
        let s = self.shooting_size();
        if y.len() != s + 2 || !y.iter().all(|v| v.is_finite()) {
            return Err(OrbitError::invalid(format!(
                "a level-cycle point has {} finite components, got {y:?}",
                s + 2
            )));
        }
        if let Some((lo, hi)) = self.window {
            let t = y[s - 1];
            if !(t > lo && t < hi) {
                return Err(OrbitError::NoCycle {
                    message: format!(
                        "the period {t:.6e} left [{lo:.3e}, {hi:.3e}]: it {} — the guess is not near a cycle on \
                         the level",
                        if t <= lo { "collapses towards 0" } else { "blows up" }
                    ),
                });
            }
        }
        let sigma = self.unfolded.sigma_index();
        let mut params = self.unfolded.params().to_vec();
        params[sigma] = y[s];
        let energy = match self.parameter {
            FamilyParameter::Model(k) => {
                params[k] = y[s + 1];
                self.energy
            }
            FamilyParameter::Energy => y[s + 1],
        };
        if params != self.unfolded.params() {
            self.unfolded.set_params(&params);
        }
        Ok(energy)
    }

    fn evaluate(&mut self, y: &[f64], columns: bool) -> Result<f64, OrbitError> {
        let energy = self.apply(y)?;
        let s = self.shooting_size();
        let sigma = Some(self.unfolded.sigma_index());
        self.sigma_runs.evaluate(&self.unfolded, &y[..s], sigma)?;
        if columns && let (Some(runs), FamilyParameter::Model(k)) = (self.param_runs.as_mut(), self.parameter) {
            runs.evaluate(&self.unfolded, &y[..s], Some(k))?;
        }
        Ok(energy)
    }

    fn fill(&mut self, y: &[f64], h: &mut [f64], jac: Option<&mut [f64]>) -> Result<(), OrbitError> {
        let energy = self.evaluate(y, jac.is_some())?;
        let s = self.shooting_size();
        let n = self.unfolded.dim();
        let x0 = &y[..n];
        let stride = s + 2;
        h[s] = self.unfolded.energy(x0) - energy;
        let Some(jac) = jac else {
            self.sigma_runs.fill(&y[..s], &self.phase, h, None);
            return Ok(());
        };
        self.sigma_runs.fill(&y[..s], &self.phase, h, Some((&mut *jac, stride)));
        let row = &mut jac[s * stride..(s + 1) * stride];
        row.fill(0.0);
        self.unfolded.model.energy_gradient(x0, &mut row[..n]);
        match self.parameter {
            FamilyParameter::Energy => row[s + 1] = -1.0,
            FamilyParameter::Model(k) => {
                let mut d_grad = vec![0.0; n];
                row[s + 1] = param_derivatives_into(&mut *self.unfolded.model, k, x0, &mut d_grad);
                if let Some(runs) = self.param_runs.as_ref() {
                    let mut column = vec![0.0; s * (s + 1)];
                    let mut scratch = vec![0.0; s];
                    runs.fill(&y[..s], &self.phase, &mut scratch, Some((&mut column, s + 1)));
                    for r in 0..s {
                        jac[r * stride + s + 1] = column[r * (s + 1) + s];
                    }
                }
            }
        }
        Ok(())
    }

    /// The restricted Floquet analysis at `y` (kept).
    pub fn floquet_at(&mut self, y: &[f64]) -> Result<LevelFloquet, OrbitError> {
        if let Some((_, fl)) = self.records.iter().rev().find(|(at, _)| at == y) {
            return Ok(fl.clone());
        }
        self.evaluate(y, false)?;
        let n = self.unfolded.dim();
        let (phi, defect, trace, f0) = self.sigma_runs.monodromy();
        let mut grad = vec![0.0; n];
        self.unfolded.model.energy_gradient(&y[..n], &mut grad);
        let fl = level_floquet(&phi, f0, &grad, defect, trace, &self.options.orbit)?;
        self.records.push((y.to_vec(), fl.clone()));
        Ok(fl)
    }
}

impl<M: Model + ?Sized> ContinuationProblem for LevelCycleProblem<'_, M> {
    fn dim(&self) -> usize {
        self.shooting_size() + 2
    }

    fn param_index(&self) -> usize {
        self.shooting_size() + 1
    }

    fn residual_and_jacobian(&mut self, y: &[f64], h: &mut [f64], jac: &mut [f64]) -> Result<(), ProblemError> {
        self.fill(y, h, Some(jac)).map_err(problem_error)?;
        ProblemError::unless_finite("level shooting", h.iter().chain(jac.iter()))
    }

    fn residual(&mut self, y: &[f64], h: &mut [f64]) -> Result<(), ProblemError> {
        self.fill(y, h, None).map_err(problem_error)?;
        ProblemError::unless_finite("level shooting", h.iter())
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
            eigenvalues: fl.restricted.floquet.multipliers.clone(),
            stable: fl.stability == StabilityKind::Stable,
        }))
    }

    fn accept(&mut self, y: &[f64]) -> Result<(), ProblemError> {
        self.apply(y).map_err(problem_error)?;
        let n = self.unfolded.dim();
        self.phase = Phase::at(&self.unfolded, &y[..n], &self.options).map_err(problem_error)?;
        Ok(())
    }
}

//! One cycle on an energy level from a guess: the corrector of the level shooting system
//! (`problem`) with the energy held at `E0`.
//!
//! Refusals, each with what to change: a model whose energy is not conserved in its
//! conservative parts (moving constraints), a level below the potential energy at the guess's
//! shape (no motion with that shape has that energy), an equilibrium as the guess, a period
//! that leaves `[T_guess / r, r T_guess]` during Newton, and a converged point where the field
//! vanishes (the iterates fell onto an equilibrium of the level).

use super::floquet::LevelFloquet;
use super::problem::LevelCycleProblem;
use crate::continuation::corrector::correct;
use crate::cycle::options::CycleOptions;
use crate::cycle::shooting::{Phase, field, first_return, max_norm};
use crate::equilibria::FamilyParameter;
use crate::equilibria::branch::Restore;
use crate::periodic::OrbitError;
use crate::steady::autonomy::check_autonomous;
use sleigh_generated::{Model, Parts};

/// A converged cycle on an energy level.
#[derive(Clone, Debug, PartialEq)]
pub struct LevelCycle {
    /// The state on the cycle where the phase condition holds.
    pub state0: Vec<f64>,
    /// The period `T`.
    pub period: f64,
    /// The energy level `E0` (`E(state0) = E0` to Newton's tolerance).
    pub energy: f64,
    /// The model's parameters.
    pub params: Vec<f64>,
    /// The unfolding parameter at the solution (zero up to Newton's tolerance: the check that
    /// the cycle is one of the model's).
    pub sigma: f64,
    /// The multipliers restricted to the level, with the two trivial ones.
    pub floquet: LevelFloquet,
    /// Newton iterations taken.
    pub newton_iterations: usize,
    /// `|residual|_inf` of the level shooting equations.
    pub residual: f64,
    /// The same at every Newton iterate, the guess first.
    pub residual_history: Vec<f64>,
    /// Shooting segments used.
    pub segments: usize,
}

/// Refuses a level that the guess's shape cannot reach and a model whose energy is not
/// conserved (model in its conservative parts).
pub(crate) fn check_level<M: Model + ?Sized>(model: &M, energy: f64, x: &[f64]) -> Result<(), OrbitError> {
    let n = model.dim();
    if x.len() != n || !x.iter().all(|v| v.is_finite()) || !energy.is_finite() {
        return Err(OrbitError::invalid(format!(
            "the state {x:?} must be {n} finite values ({}) and the energy finite",
            model.info().state_names.join(", ")
        )));
    }
    check_autonomous(model, x).map_err(|e| OrbitError::invalid(e.to_string()))?;
    let f = field(model, x);
    let mut grad = vec![0.0; n];
    model.energy_gradient(x, &mut grad);
    let power: f64 = f.iter().zip(&grad).map(|(a, b)| a * b).sum();
    let scale = max_norm(&f) * max_norm(&grad);
    if !(power.abs() <= 1e-8 * scale.max(1e-300)) && scale > 0.0 {
        return Err(OrbitError::invalid(format!(
            "the energy of {} is not conserved by its conservative part (dE/dt = {power:.3e} at {x:?}): cycles on \
             an energy level need a conserved energy",
            model.info().name
        )));
    }
    let velocities = &model.info().velocity_indices;
    if !velocities.is_empty() {
        let mut rest = x.to_vec();
        for &i in velocities {
            rest[i] = 0.0;
        }
        let potential = model.energy(&rest);
        if potential > energy {
            return Err(OrbitError::invalid(format!(
                "the energy level E = {energy} lies below the potential energy {potential} at the shape of the guess \
                 {x:?}: no motion through that shape has this energy; raise --energy or give a guess whose shape \
                 the level reaches"
            )));
        }
    }
    Ok(())
}

/// The cycle of the conservative part of `model` on the level `E = energy` through (near)
/// `guess`, with period near `period` (by default the first return to the section through
/// `guess`). The model's parts are restored afterwards.
pub fn find_level_cycle<M: Model + ?Sized>(
    model: &mut M,
    energy: f64,
    guess: &[f64],
    period: Option<f64>,
    options: &CycleOptions,
) -> Result<LevelCycle, OrbitError> {
    let guard = Restore {
        params: model.params().to_vec(),
        parts: model.parts(),
        model,
    };
    guard.model.set_parts(Parts::CONSERVATIVE);
    check_level(&*guard.model, energy, guess)?;
    options.validate().map_err(OrbitError::invalid)?;
    let phase = Phase::at(&*guard.model, guess, options)?;
    let t_guess = match period {
        Some(t) if t.is_finite() && t > 0.0 => t,
        Some(t) => {
            return Err(OrbitError::invalid(format!(
                "the period guess {t} must be finite and positive"
            )));
        }
        None => first_return(&*guard.model, &phase, options)?,
    };
    let mut problem = LevelCycleProblem::new(&mut *guard.model, FamilyParameter::Energy, energy, guess, options)?;
    let mut y = problem.starts(guess, t_guess)?;
    y.push(0.0);
    y.push(energy);
    problem.window = Some((t_guess / options.period_ratio, t_guess * options.period_ratio));
    solve_level(&mut problem, &y, energy, options)
}

/// Newton on the level system from `y` with its parameter (the last component) held, then the
/// analysis.
pub(crate) fn solve_level<M: Model + ?Sized>(
    problem: &mut LevelCycleProblem<'_, M>,
    y: &[f64],
    energy: f64,
    options: &CycleOptions,
) -> Result<LevelCycle, OrbitError> {
    let mut held = vec![0.0; y.len()];
    held[y.len() - 1] = 1.0;
    let value = y[y.len() - 1];
    solve_constrained(problem, y, &held, value, energy, options)
}

/// Newton on the level system with `constraint . y = value` as the last equation.
pub(crate) fn solve_constrained<M: Model + ?Sized>(
    problem: &mut LevelCycleProblem<'_, M>,
    y: &[f64],
    constraint: &[f64],
    value: f64,
    energy: f64,
    options: &CycleOptions,
) -> Result<LevelCycle, OrbitError> {
    let n = problem.unfolded.dim();
    let s = problem.shooting_size();
    let sol =
        correct(&mut *problem, y, constraint, value, &options.orbit.newton).map_err(|error| OrbitError::Newton {
            context: format!(
                "shooting for a cycle on the energy level {energy} over {} segment(s) from {:?} with period {}",
                options.segments,
                &y[..n],
                y[s - 1]
            ),
            error,
        })?;
    let state0 = sol.x[..n].to_vec();
    Phase::at(&problem.unfolded, &state0, options).map_err(|_| OrbitError::NoCycle {
        message: format!(
            "shooting converged onto an equilibrium of the level ({state0:?}), not a cycle: start from a state on \
             the cycle"
        ),
    })?;
    let floquet = problem.floquet_at(&sol.x)?;
    let level = problem.apply(&sol.x)?;
    let params = problem.unfolded.model.params().to_vec();
    Ok(LevelCycle {
        state0,
        period: sol.x[s - 1],
        energy: level,
        params,
        sigma: sol.x[s],
        floquet,
        newton_iterations: sol.iterations,
        residual: sol.residual_norm,
        residual_history: sol.history,
        segments: options.segments,
    })
}

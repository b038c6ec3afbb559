//! The first cycle on an energy level born at a Hopf point of the equilibria of that level.
//!
//! At an H point of an equilibrium family on a level (a complex pair `+- i omega` of the
//! restricted spectrum, [`crate::equilibria`]) with `J q = i omega q`, `q` lies on the level
//! (`J` maps into `ker grad E^T`), and the linearisation on the level has the oscillations
//! `x* + a Re(q e^(i omega t))`. The cycles of the family start there with amplitude `a -> 0`
//! and period `2 pi / omega`, at a parameter `p(a) = p* + O(a^2)` on one side of `p*` that the
//! cubic terms decide. Instead of the normal form on the level, the first cycle is the solution
//! of the level shooting system with the parameter free and the amplitude held,
//! `Re q . (x_0 - x*) = a |Re q|^2`, from the guess `x_0 = x* + a Re q`, `T = 2 pi / omega`,
//! `p = p*` (the amplitude condition of AUTO's branch switching at Hopf points, Doedel et al.,
//! *AUTO-07p*, sec. 4.3): Newton then finds the side and `p(a)` itself, and the zero-amplitude
//! "cycle" (the equilibrium itself, a solution for every `T`) is excluded by the condition.

use super::cycle::{LevelCycle, check_level, solve_constrained};
use super::problem::LevelCycleProblem;
use crate::cycle::options::CycleOptions;
use crate::equilibria::FamilyParameter;
use crate::equilibria::branch::Restore;
use crate::linalg::c64;
use crate::normal_form::critical_pair;
use crate::periodic::OrbitError;
use sleigh_generated::{Model, Parts};
use std::f64::consts::PI;

/// A Hopf point of an equilibrium family on an energy level.
#[derive(Clone, Debug, PartialEq)]
pub struct LevelHopfPoint {
    /// The equilibrium `x*`.
    pub state: Vec<f64>,
    /// What the family was continued in: a model parameter at fixed energy, or the energy.
    pub parameter: FamilyParameter,
    /// The energy level of the equilibrium.
    pub energy: f64,
    /// `omega` of the critical restricted pair `+- i omega`.
    pub omega: f64,
}

/// The cycle of amplitude `amplitude` born at `h` (see the module doc), from the model's
/// current parameters (those of the Hopf point) with the continued one (or the energy) free.
/// Parameters and parts are restored.
pub fn level_cycle_from_hopf<M: Model + ?Sized>(
    model: &mut M,
    h: &LevelHopfPoint,
    amplitude: f64,
    options: &CycleOptions,
) -> Result<LevelCycle, OrbitError> {
    let n = model.dim();
    if h.state.len() != n || !(amplitude > 0.0 && amplitude.is_finite()) || !(h.omega > 0.0) {
        return Err(OrbitError::invalid(format!(
            "a Hopf start needs a state of {n} values, a positive amplitude (got {amplitude}) and omega > 0 (got {})",
            h.omega
        )));
    }
    if let FamilyParameter::Model(k) = h.parameter
        && k >= model.params().len()
    {
        return Err(OrbitError::invalid(format!("parameter index {k} out of range")));
    }
    let guard = Restore {
        params: model.params().to_vec(),
        parts: model.parts(),
        model,
    };
    guard.model.set_parts(Parts::CONSERVATIVE);
    let mut jac = vec![0.0; n * n];
    guard.model.jacobian(0.0, &h.state, &mut jac);
    let pair = critical_pair(&jac, n, c64::new(0.0, h.omega)).map_err(|error| OrbitError::Linalg {
        context: "the critical eigenvector at the Hopf point".into(),
        error,
    })?;
    if !(pair.lambda.im > 0.0 && pair.lambda.re.abs() <= 1e-6 * pair.lambda.im.max(1.0)) {
        return Err(OrbitError::NoCycle {
            message: format!(
                "the Jacobian at {:?} has no eigenvalue +-i {} (nearest: {:.6e}{:+.6e}i): not a Hopf point",
                h.state, h.omega, pair.lambda.re, pair.lambda.im
            ),
        });
    }
    let re: Vec<f64> = pair.q.iter().map(|c| c.re).collect();
    let guess: Vec<f64> = h.state.iter().zip(&re).map(|(x, q)| x + amplitude * q).collect();
    check_level(&*guard.model, h.energy, &guess)?;
    let period = 2.0 * PI / pair.lambda.im;
    let p0 = match h.parameter {
        FamilyParameter::Model(k) => guard.model.params()[k],
        FamilyParameter::Energy => h.energy,
    };
    let mut problem = LevelCycleProblem::new(&mut *guard.model, h.parameter, h.energy, &guess, options)?;
    let mut y = problem.starts(&guess, period)?;
    y.push(0.0);
    y.push(p0);
    let mut constraint = vec![0.0; y.len()];
    constraint[..n].copy_from_slice(&re);
    let value =
        re.iter().zip(&h.state).map(|(q, x)| q * x).sum::<f64>() + amplitude * re.iter().map(|q| q * q).sum::<f64>();
    solve_constrained(&mut problem, &y, &constraint, value, h.energy, options)
}

//! One equilibrium on an energy level: its description, and Newton polishing from a guess.

use super::error::EquilibriumError;
use super::stability::{StabilityKind, classify, restricted_eigenvalues};
use super::system::level_system;
use crate::linalg::c64;
use crate::newton::{NewtonOptions, solve};
use sleigh_generated::{Model, Parts};

/// An equilibrium of the conservative part on the energy level `E0` (the fields of the CLI's
/// `equilibria` JSON, plus diagnostics).
#[derive(Clone, Debug, PartialEq)]
pub struct Equilibrium {
    /// The equilibrium state `xi`, in the model's state order.
    pub state: Vec<f64>,
    /// `E(state)`.
    pub energy: f64,
    /// Eigenvalues restricted to the energy level (`n - 1`, the trivial zero removed), sorted by
    /// decreasing real part.
    pub eigenvalues: Vec<c64>,
    /// `stability == Stable`.
    pub stable: bool,
    /// The stability class on the level, from the restricted eigenvalues (see
    /// [`classify`]).
    pub stability: StabilityKind,
    /// `|rhs(state)|_inf`.
    pub residual: f64,
    /// `|E(state) - E0|`.
    pub energy_residual: f64,
    /// The unfolding multiplier `mu` at the solution (zero up to rounding).
    pub multiplier: f64,
    /// Newton steps taken by the polish on the unfolded system.
    pub newton_iterations: usize,
}

/// Accepting `|rhs|_inf <= ACCEPT max(1, |xi|_inf)^2` as an equilibrium (rhs is quadratic in the
/// velocities).
pub(crate) const ACCEPT: f64 = 1e-8;

/// Describe the equilibrium `state` of a model already in its conservative parts.
pub fn describe<M: Model + ?Sized>(
    model: &M,
    state: &[f64],
    target_energy: f64,
    multiplier: f64,
    newton_iterations: usize,
    stability_tol: f64,
) -> Result<Equilibrium, EquilibriumError> {
    let n = model.dim();
    if state.len() != n || !state.iter().all(|v| v.is_finite()) {
        return Err(EquilibriumError::InvalidInput {
            message: format!("a state must be {n} finite numbers"),
        });
    }
    let mut rhs = vec![0.0; n];
    let mut jac = vec![0.0; n * n];
    model.rhs_and_jacobian(0.0, state, &mut rhs, &mut jac);
    let mut grad = vec![0.0; n];
    model.energy_gradient(state, &mut grad);
    let eigenvalues = restricted_eigenvalues(&jac, &grad)?;
    let stability = classify(&eigenvalues, stability_tol);
    let energy = model.energy(state);
    Ok(Equilibrium {
        state: state.to_vec(),
        energy,
        eigenvalues,
        stable: stability == StabilityKind::Stable,
        stability,
        residual: rhs.iter().fold(0.0, |a: f64, b| a.max(b.abs())),
        energy_residual: (energy - target_energy).abs(),
        multiplier,
        newton_iterations,
    })
}

/// Newton on the unfolded system from `guess` (model in its conservative parts), accepted when
/// `|rhs|` is small (see [`ACCEPT`]).
pub(crate) fn polish_conservative<M: Model + ?Sized>(
    model: &M,
    guess: &[f64],
    energy: f64,
    newton: &NewtonOptions,
    stability_tol: f64,
) -> Result<Equilibrium, EquilibriumError> {
    let n = model.dim();
    let mut z = guess.to_vec();
    z.push(0.0);
    let sol = solve(
        |z: &[f64], f: &mut [f64], j: Option<&mut [f64]>| level_system(model, energy, z, f, j),
        &z,
        newton,
    )?;
    let eq = describe(model, &sol.x[..n], energy, sol.x[n], sol.iterations, stability_tol)?;
    let scale = eq.state.iter().fold(1.0, |a: f64, b| a.max(b.abs()));
    if eq.residual.is_nan() || eq.residual > ACCEPT * scale * scale {
        return Err(EquilibriumError::NotAnEquilibrium { residual: eq.residual });
    }
    Ok(eq)
}

/// Polish `guess` to an equilibrium on the level `E = energy` by Newton on the unfolded system.
/// The model is switched to [`Parts::CONSERVATIVE`] for the computation and restored after.
pub fn polish_equilibrium<M: Model + ?Sized>(
    model: &mut M,
    guess: &[f64],
    energy: f64,
    newton: &NewtonOptions,
    stability_tol: f64,
) -> Result<Equilibrium, EquilibriumError> {
    if guess.len() != model.dim() || !guess.iter().all(|v| v.is_finite()) || !energy.is_finite() {
        return Err(EquilibriumError::InvalidInput {
            message: format!("guess must be {} finite numbers and the energy finite", model.dim()),
        });
    }
    let parts = model.parts();
    model.set_parts(Parts::CONSERVATIVE);
    let result = polish_conservative(model, guess, energy, newton, stability_tol);
    model.set_parts(parts);
    result
}

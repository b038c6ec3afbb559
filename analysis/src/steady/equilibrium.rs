//! One equilibrium of the full right-hand side: Newton from a guess, and its spectrum.

use super::autonomy::check_autonomous;
use super::error::SteadyError;
use super::spectrum::Spectrum;
use crate::newton::{NewtonOptions, solve};
use sleigh_generated::Model;

/// Settings of [`find_equilibrium`].
#[derive(Clone, Debug, PartialEq)]
pub struct SteadyOptions {
    /// Damped Newton on `rhs(0, x) = 0`.
    pub newton: NewtonOptions,
    /// Relative tolerance of the half planes (see [`spectrum`](crate::steady::Spectrum)).
    pub stability_tol: f64,
}

impl Default for SteadyOptions {
    fn default() -> Self {
        SteadyOptions {
            newton: NewtonOptions::default(),
            stability_tol: 1e-8,
        }
    }
}

/// An equilibrium `rhs(x) = 0` of the model with its current parameters and parts.
#[derive(Clone, Debug, PartialEq)]
pub struct SteadyState {
    /// The equilibrium state, in the model's state order.
    pub state: Vec<f64>,
    /// `|rhs(0, state)|_inf`.
    pub residual: f64,
    /// The eigenvalues of the Jacobian at the equilibrium and its class.
    pub spectrum: Spectrum,
    /// Newton steps taken from the guess.
    pub newton_iterations: usize,
}

/// Newton on `rhs(0, x) = 0` from `guess`, after checking that the right-hand side does not
/// depend on time at the guess (and, once converged, at the equilibrium).
pub fn find_equilibrium<M: Model + ?Sized>(
    model: &M,
    guess: &[f64],
    options: &SteadyOptions,
) -> Result<SteadyState, SteadyError> {
    let n = model.dim();
    if guess.len() != n || !guess.iter().all(|v| v.is_finite()) {
        return Err(SteadyError::InvalidInput {
            message: format!("the guess must be {n} finite numbers, one per state"),
        });
    }
    check_autonomous(model, guess)?;
    let sol = solve(
        |x: &[f64], f: &mut [f64], jac: Option<&mut [f64]>| -> Result<(), String> {
            match jac {
                Some(j) => model.rhs_and_jacobian(0.0, x, f, j),
                None => model.rhs(0.0, x, f),
            }
            Ok(())
        },
        guess,
        &options.newton,
    )?;
    check_autonomous(model, &sol.x)?;
    let mut rhs = vec![0.0; n];
    let mut jac = vec![0.0; n * n];
    model.rhs_and_jacobian(0.0, &sol.x, &mut rhs, &mut jac);
    let spectrum = Spectrum::of_jacobian(&jac, n, options.stability_tol)?;
    Ok(SteadyState {
        residual: rhs.iter().fold(0.0, |a: f64, b| a.max(b.abs())),
        state: sol.x,
        spectrum,
        newton_iterations: sol.iterations,
    })
}

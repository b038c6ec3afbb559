//! Why an equilibrium computation failed.

use crate::continuation::ContinuationError;
use crate::linalg::LinalgError;
use crate::newton::NewtonError;
use crate::parameter::UnknownParameter;
use std::fmt;

/// Why an equilibrium search, polish or continuation failed; its message says what to try.
#[derive(Clone, Debug, PartialEq)]
pub enum EquilibriumError {
    /// Unusable input (sizes, non-finite values, an unknown parameter, empty ranges).
    InvalidInput {
        /// What is unusable, with the values found.
        message: String,
    },
    /// The continued parameter is neither a parameter of the model nor the energy.
    UnknownParameter {
        /// The name asked for and the model's parameter names.
        error: UnknownParameter,
    },
    /// Newton on the unfolded level system did not converge.
    Newton {
        /// The Newton failure, with the last iterate and the residual history.
        error: NewtonError,
    },
    /// The point found is not an equilibrium of the conservative part (`|rhs|` not small: the
    /// model does not conserve its energy in its conservative parts?).
    NotAnEquilibrium {
        /// `|rhs|_inf` at the converged point.
        residual: f64,
    },
    /// The restricted eigenvalues could not be computed.
    Linalg {
        /// The failure of the kernel basis or of the eigenvalue computation.
        error: LinalgError,
    },
    /// The continuation could not start.
    Continuation {
        /// Why the engine could not start.
        error: ContinuationError,
    },
}

impl fmt::Display for EquilibriumError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EquilibriumError::InvalidInput { message } => write!(f, "equilibria: {message}"),
            EquilibriumError::UnknownParameter { error } => {
                write!(f, "equilibria: {error}, nor is it `energy` (the level itself)")
            }
            EquilibriumError::Newton { error } => write!(f, "equilibria: {error}"),
            EquilibriumError::NotAnEquilibrium { residual } => write!(
                f,
                "equilibria: converged to a point with |rhs| = {residual:.3e}, not an equilibrium; \
                 does the model conserve energy without dissipation and forcing?"
            ),
            EquilibriumError::Linalg { error } => write!(f, "equilibria: restricted eigenvalues: {error}"),
            EquilibriumError::Continuation { error } => write!(f, "equilibria: {error}"),
        }
    }
}

impl std::error::Error for EquilibriumError {}

impl From<LinalgError> for EquilibriumError {
    fn from(error: LinalgError) -> Self {
        EquilibriumError::Linalg { error }
    }
}

impl From<NewtonError> for EquilibriumError {
    fn from(error: NewtonError) -> Self {
        EquilibriumError::Newton { error }
    }
}

impl From<ContinuationError> for EquilibriumError {
    fn from(error: ContinuationError) -> Self {
        EquilibriumError::Continuation { error }
    }
}

//! Why a computation of equilibria of the full system failed.

use crate::continuation::ContinuationError;
use crate::linalg::LinalgError;
use crate::newton::NewtonError;
use std::fmt;

/// Why an equilibrium of the full system could not be found or continued; its message says
/// what to try.
#[derive(Clone, Debug, PartialEq)]
pub enum SteadyError {
    /// Unusable input (sizes, non-finite values, a parameter index out of range, empty ranges).
    InvalidInput {
        /// What is unusable, with the values found.
        message: String,
    },
    /// The right-hand side depends on time: a forced model whose forcing is on.
    TimeDependent {
        /// A time at which `rhs(t, x)` differs from `rhs(0, x)`.
        time: f64,
        /// `|rhs(t, x) - rhs(0, x)|_inf` there.
        difference: f64,
        /// The state at which the difference was found (the guess or the equilibrium).
        state: Vec<f64>,
    },
    /// Newton from the guess did not converge.
    Newton {
        /// The Newton failure, with the last iterate and the residual history.
        error: NewtonError,
    },
    /// The spectrum could not be computed.
    Linalg {
        /// The failure of the eigenvalue computation.
        error: LinalgError,
    },
    /// The continuation could not start.
    Continuation {
        /// Why the engine could not start.
        error: ContinuationError,
    },
}

impl fmt::Display for SteadyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SteadyError::InvalidInput { message } => write!(f, "equilibrium: {message}"),
            SteadyError::TimeDependent {
                time,
                difference,
                state,
            } => write!(
                f,
                "equilibrium: the right-hand side depends on time (at the state {state:?} it changes by \
                 {difference:.3e} between t = 0 and t = {time}), so the model has no equilibria as it \
                 stands; set the forcing amplitude to zero (--set NAME=0) to study the autonomous system"
            ),
            SteadyError::Newton { error } => write!(f, "equilibrium: Newton from the guess failed: {error}"),
            SteadyError::Linalg { error } => write!(f, "equilibrium: eigenvalues: {error}"),
            SteadyError::Continuation { error } => write!(f, "equilibrium: {error}"),
        }
    }
}

impl std::error::Error for SteadyError {}

impl From<LinalgError> for SteadyError {
    fn from(error: LinalgError) -> Self {
        SteadyError::Linalg { error }
    }
}

impl From<NewtonError> for SteadyError {
    fn from(error: NewtonError) -> Self {
        SteadyError::Newton { error }
    }
}

impl From<ContinuationError> for SteadyError {
    fn from(error: ContinuationError) -> Self {
        SteadyError::Continuation { error }
    }
}

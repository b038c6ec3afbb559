//! Why a periodic-orbit computation failed: what went wrong, where, and what to try.

use crate::continuation::ContinuationError;
use crate::integrate::IntegrationError;
use crate::linalg::LinalgError;
use crate::newton::NewtonError;
use crate::parameter::UnknownParameter;
use std::fmt;

/// A failed orbit computation. Every variant's `Display` is one sentence a user can act on.
#[derive(Clone, Debug, PartialEq)]
pub enum OrbitError {
    /// Unusable input: sizes, non-finite values, empty ranges, a non-positive period.
    InvalidInput {
        /// What is unusable, with the values found.
        message: String,
    },
    /// A parameter name the model does not have.
    UnknownParameter {
        /// The name asked for.
        name: String,
        /// The model's parameter names.
        available: Vec<String>,
    },
    /// The integration of the model along the orbit stopped early.
    Integration {
        /// Which integration it was (the stroboscopic map from a state, a flow between two times,
        /// the path in the plane).
        context: String,
        /// Why it stopped, with the last good time and state.
        error: IntegrationError,
    },
    /// The trajectory left the region `|x|_inf <= bound` (the orbit escapes, or the guess is
    /// outside the basin of any bounded motion).
    Escaped {
        /// The time at which the state left the region.
        t: f64,
        /// `|x|_inf` there.
        norm: f64,
        /// The bound of the region ([`OrbitOptions::max_state_norm`](super::OrbitOptions::max_state_norm)).
        bound: f64,
    },
    /// Newton's method on the shooting equations did not converge.
    Newton {
        /// Which computation it was part of ("Floquet multipliers", "Newton on the minimally
        /// augmented system", ...).
        context: String,
        /// The Newton failure, with the last iterate and the residual history.
        error: NewtonError,
    },
    /// An eigenvalue or linear solve failed.
    Linalg {
        /// Which computation it was part of ("Floquet multipliers", "Newton on the minimally
        /// augmented system", ...).
        context: String,
        /// The failure of the linear algebra.
        error: LinalgError,
    },
    /// A continuation could not start.
    Continuation {
        /// Why the engine could not start.
        error: ContinuationError,
    },
    /// Branch switching found no new branch (e.g. it fell back onto the primary orbit).
    Switching {
        /// What the switching found instead.
        message: String,
    },
    /// No cycle of an autonomous model where one was looked for (no return to the section, a
    /// Newton run that fell onto an equilibrium, a degenerate Hopf point).
    NoCycle {
        /// What was found instead, and what to try.
        message: String,
    },
}

impl OrbitError {
    pub(crate) fn invalid(message: impl Into<String>) -> Self {
        OrbitError::InvalidInput {
            message: message.into(),
        }
    }
}

impl fmt::Display for OrbitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OrbitError::InvalidInput { message } => write!(f, "periodic orbit: {message}"),
            OrbitError::UnknownParameter { name, available } => write!(
                f,
                "periodic orbit: the model has no parameter named `{name}` (it has: {}); name the \
                 forcing frequency or continuation parameter among these",
                available.join(", ")
            ),
            OrbitError::Integration { context, error } => write!(f, "periodic orbit: {context}: {error}"),
            OrbitError::Escaped { t, norm, bound } => write!(
                f,
                "periodic orbit: the trajectory left the region |x| <= {bound:e} (|x| = {norm:.3e} at \
                 t = {t}); the orbit escapes or the guess is not near a bounded motion: try a guess \
                 closer to the orbit, e.g. the end state of a long simulation"
            ),
            OrbitError::Newton { context, error } => write!(f, "periodic orbit: {context}: {error}"),
            OrbitError::Linalg { context, error } => write!(f, "periodic orbit: {context}: {error}"),
            OrbitError::Continuation { error } => write!(f, "periodic orbit: {error}"),
            OrbitError::Switching { message } => write!(f, "periodic orbit: branch switching: {message}"),
            OrbitError::NoCycle { message } => write!(f, "cycle: {message}"),
        }
    }
}

impl std::error::Error for OrbitError {}

impl From<UnknownParameter> for OrbitError {
    fn from(e: UnknownParameter) -> Self {
        OrbitError::UnknownParameter {
            name: e.name,
            available: e.available,
        }
    }
}

impl From<ContinuationError> for OrbitError {
    fn from(error: ContinuationError) -> Self {
        OrbitError::Continuation { error }
    }
}

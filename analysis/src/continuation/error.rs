//! Why a continuation could not start.

use crate::newton::NewtonError;
use std::fmt;

/// A continuation that could not start. (Once started, failures end the branch with an
/// [`super::EndReason`] and the points computed so far are kept.)
#[derive(Clone, Debug, PartialEq)]
pub enum ContinuationError {
    /// Sizes, options or the start point are unusable.
    InvalidInput {
        /// The first unusable size or setting, with its value.
        message: String,
    },
    /// The start point could not be corrected onto the branch.
    Start {
        /// The corrector's failure at the start (give a solution or a closer guess).
        error: NewtonError,
    },
    /// The Jacobian, tangent or tests at the start point could not be evaluated.
    StartPoint {
        /// The problem's or the linear algebra's error there.
        message: String,
    },
}

impl fmt::Display for ContinuationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ContinuationError::InvalidInput { message } => write!(f, "continuation: {message}"),
            ContinuationError::Start { error } => {
                write!(
                    f,
                    "continuation: the start point is not on a branch ({error}); give a solution or a closer guess"
                )
            }
            ContinuationError::StartPoint { message } => write!(f, "continuation: at the start point: {message}"),
        }
    }
}

impl std::error::Error for ContinuationError {}

//! Why a Lyapunov spectrum could not be computed, with what was computed before.

use super::spectrum::Spectrum;
use crate::integrate::IntegrationError;
use crate::linalg::LinalgError;
use std::fmt;

/// A failed Lyapunov computation; every `Display` says what, where and what to try.
#[derive(Clone, Debug, PartialEq)]
pub enum LyapunovError {
    /// Unusable settings or state (sizes, non-finite values, `t_end` not after the transient).
    InvalidInput {
        /// What is wrong, and what to give instead.
        message: String,
    },
    /// The integration stopped early. `partial` is the spectrum averaged over the intervals
    /// completed before (`None` if the failure came in the transient or the first interval).
    Integration {
        /// "the transient" or "the averaging".
        phase: &'static str,
        /// The integrator's failure, with its last good time and state.
        error: IntegrationError,
        /// The spectrum over the intervals completed before the failure.
        partial: Option<Box<Spectrum>>,
    },
    /// The re-orthonormalisation at time `t` failed (a tangent matrix that over- or underflowed
    /// within one interval).
    Orthonormalisation {
        /// The end of the interval whose tangent matrix could not be factored.
        t: f64,
        /// Why the QR factorization failed.
        error: LinalgError,
        /// The spectrum over the intervals completed before it.
        partial: Option<Box<Spectrum>>,
    },
}

impl LyapunovError {
    pub(crate) fn invalid(message: impl Into<String>) -> Self {
        LyapunovError::InvalidInput {
            message: message.into(),
        }
    }

    /// The spectrum over the intervals completed before the failure, if any.
    pub fn partial(&self) -> Option<&Spectrum> {
        match self {
            LyapunovError::InvalidInput { .. } => None,
            LyapunovError::Integration { partial, .. } | LyapunovError::Orthonormalisation { partial, .. } => {
                partial.as_deref()
            }
        }
    }
}

/// `"; the spectrum up to t = T was [..]"` for a failure with a partial result.
fn partial_note(partial: &Option<Box<Spectrum>>) -> String {
    match partial {
        Some(s) => format!(
            "; the estimate up to t = {} (over {} time units) was {:?}",
            s.t, s.averaged_time, s.exponents
        ),
        None => String::new(),
    }
}

impl fmt::Display for LyapunovError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LyapunovError::InvalidInput { message } => write!(f, "Lyapunov exponents: {message}"),
            LyapunovError::Integration { phase, error, partial } => write!(
                f,
                "Lyapunov exponents: the integration of {phase} failed: {error}{}",
                partial_note(partial)
            ),
            LyapunovError::Orthonormalisation { t, error, partial } => write!(
                f,
                "Lyapunov exponents: the tangent vectors could not be re-orthonormalised at \
                 t = {t} ({error}): they grew or shrank beyond floating point within one interval; \
                 use a shorter interval{}",
                partial_note(partial)
            ),
        }
    }
}

impl std::error::Error for LyapunovError {}

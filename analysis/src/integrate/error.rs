//! Why an integration stopped early, with the last good point kept for the caller.

use std::fmt;

/// Which quantity became NaN or infinite.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NonFiniteQuantity {
    /// The initial state.
    InitialState,
    /// The right-hand side (or a Runge-Kutta stage state made from it).
    Rhs,
    /// The state Jacobian.
    Jacobian,
    /// The parameter derivative of the right-hand side.
    ParamJacobian,
    /// The monodromy or parameter-sensitivity part of the variational equations.
    Variations,
    /// The user's event function.
    EventFunction,
}

impl fmt::Display for NonFiniteQuantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            NonFiniteQuantity::InitialState => "the initial state",
            NonFiniteQuantity::Rhs => "the right-hand side",
            NonFiniteQuantity::Jacobian => "the Jacobian of the right-hand side",
            NonFiniteQuantity::ParamJacobian => "the parameter derivative of the right-hand side",
            NonFiniteQuantity::Variations => "the variational equations (monodromy or sensitivity)",
            NonFiniteQuantity::EventFunction => "the event function",
        })
    }
}

/// An integration that could not reach its end. Every variant that happens during the run keeps
/// the last accepted time `t` and state `x`.
#[derive(Clone, Debug, PartialEq)]
pub enum IntegrationError {
    /// The call itself is unusable (wrong dimension, non-finite times, bad options, ...).
    InvalidInput {
        /// What is wrong with the call, in words (the dimension or option and its value).
        reason: String,
    },
    /// The step size fell below what the floating-point resolution of `t` allows.
    StepSizeUnderflow {
        /// The last accepted time.
        t: f64,
        /// The step size (signed by the direction of integration) that no longer advances `t`.
        h: f64,
        /// The state at `t`.
        x: Vec<f64>,
    },
    /// A quantity became NaN or infinite, and smaller steps did not help.
    NonFinite {
        /// The last accepted time.
        t: f64,
        /// The state at `t`.
        x: Vec<f64>,
        /// Which quantity became NaN or infinite on the attempted step.
        what: NonFiniteQuantity,
    },
    /// `max_steps` steps were attempted before reaching the end.
    MaxStepsExceeded {
        /// The last accepted time.
        t: f64,
        /// The state at `t`.
        x: Vec<f64>,
        /// The limit that was reached ([`Options::max_steps`](super::Options::max_steps)).
        max_steps: usize,
    },
}

impl IntegrationError {
    /// The last good time and state, when the failure happened during the run.
    pub fn last_good(&self) -> Option<(f64, &[f64])> {
        match self {
            IntegrationError::InvalidInput { .. } => None,
            IntegrationError::StepSizeUnderflow { t, x, .. }
            | IntegrationError::NonFinite { t, x, .. }
            | IntegrationError::MaxStepsExceeded { t, x, .. } => Some((*t, x)),
        }
    }
}

impl fmt::Display for IntegrationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            IntegrationError::InvalidInput { reason } => {
                write!(
                    f,
                    "the integration was not started: {reason}; correct the call and try again"
                )
            }
            IntegrationError::StepSizeUnderflow { t, h, x } => write!(
                f,
                "the integration stopped at t = {t}: the step size shrank to {h:e}, too small to \
                 advance t in floating point (state {x:?}); the solution probably blows up here \
                 or the model is singular near this state (e.g. its mass matrix): if neither is \
                 expected, check the model there, or the problem may be too stiff for this \
                 explicit method; integrate to an earlier end time to stay clear of this point"
            ),
            IntegrationError::NonFinite { t, x, what } => write!(
                f,
                "the integration stopped at t = {t}: {what} became NaN or infinite just after this \
                 point and smaller steps did not help (state {x:?}); check the model there \
                 (a singular mass matrix, a division by zero, an overflow) or the initial data"
            ),
            IntegrationError::MaxStepsExceeded { t, x, max_steps } => write!(
                f,
                "the integration stopped at t = {t} after {max_steps} attempted steps without \
                 reaching the end (state {x:?}); raise max_steps, loosen the tolerances, or \
                 integrate over a shorter interval (the problem may be stiff)"
            ),
        }
    }
}

impl std::error::Error for IntegrationError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_say_where_and_what_to_try() {
        let e = IntegrationError::StepSizeUnderflow {
            t: 1.5,
            h: 1e-17,
            x: vec![2.0],
        };
        let msg = e.to_string();
        assert!(msg.contains("t = 1.5") && msg.contains("blows up"), "{msg}");
        assert_eq!(e.last_good(), Some((1.5, &[2.0][..])));
        let e = IntegrationError::NonFinite {
            t: 0.0,
            x: vec![],
            what: NonFiniteQuantity::Jacobian,
        };
        assert!(e.to_string().contains("Jacobian"));
        let e = IntegrationError::MaxStepsExceeded {
            t: 3.0,
            x: vec![1.0],
            max_steps: 10,
        };
        assert!(e.to_string().contains("max_steps"));
        let e = IntegrationError::InvalidInput {
            reason: "x0 has 3 entries".into(),
        };
        assert!(e.to_string().contains("x0 has 3 entries"));
        assert_eq!(e.last_good(), None);
    }
}

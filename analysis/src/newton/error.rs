//! Why Newton's method failed, with what it had reached.

use std::fmt;

/// The cause of a Newton failure.
#[derive(Clone, Debug, PartialEq)]
pub enum NewtonFailure {
    /// Sizes or values of the input are unusable (empty, mismatched, non-finite guess).
    InvalidInput {
        /// What is unusable, with the sizes or values found.
        message: String,
    },
    /// The function reported an error while being evaluated.
    Evaluation {
        /// The Newton step being attempted (0: the evaluation at the initial guess).
        iteration: usize,
        /// The error the function returned, as text.
        message: String,
    },
    /// The residual or the Jacobian contains NaN or infinities.
    NonFinite {
        /// The Newton step being attempted (0: the evaluation at the initial guess).
        iteration: usize,
        /// `"residual"` or `"Jacobian"`.
        what: &'static str,
    },
    /// The Jacobian is singular to working precision.
    SingularJacobian {
        /// The Newton step being attempted (0: the evaluation at the initial guess).
        iteration: usize,
        /// The estimated reciprocal condition number (1-norm) of the Jacobian at that iterate.
        rcond: f64,
    },
    /// No damping factor down to `2^-max_backtracks` decreased `|F|`.
    NoDecrease {
        /// The Newton step being attempted (0: the evaluation at the initial guess).
        iteration: usize,
        /// `|F|_inf` at the iterate the line search started from.
        residual_norm: f64,
    },
    /// The iteration limit was reached before the tolerances were met.
    MaxIterations {
        /// The steps taken (`max_iterations`).
        iterations: usize,
        /// `|F|_inf` at the last iterate.
        residual_norm: f64,
    },
}

/// A failed Newton iteration: the cause, the last accepted iterate and the residual history.
#[derive(Clone, Debug, PartialEq)]
pub struct NewtonError {
    /// Why the iteration stopped, with the iteration and the values involved.
    pub failure: NewtonFailure,
    /// The last accepted iterate (the initial guess if no step was accepted).
    pub x: Vec<f64>,
    /// `|F|_inf` at every accepted iterate (empty if `F` could not be evaluated at the guess).
    pub history: Vec<f64>,
    /// Newton steps accepted.
    pub iterations: usize,
}

impl NewtonError {
    /// The last residual norm reached, if any.
    pub fn last_residual(&self) -> Option<f64> {
        self.history.last().copied()
    }
}

impl fmt::Display for NewtonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let last = match self.last_residual() {
            Some(r) => format!(" (last |F| = {r:.3e} after {} steps)", self.iterations),
            None => String::new(),
        };
        match &self.failure {
            NewtonFailure::InvalidInput { message } => write!(f, "Newton: invalid input: {message}"),
            NewtonFailure::Evaluation { iteration, message } => write!(
                f,
                "Newton: evaluating the function failed at iteration {iteration}: {message}{last}; \
                 try an initial guess inside the domain of the model"
            ),
            NewtonFailure::NonFinite { iteration, what } => write!(
                f,
                "Newton: the {what} is not finite at iteration {iteration}{last}; the iterate left the \
                 region where the model is defined: try a closer initial guess or damping"
            ),
            NewtonFailure::SingularJacobian { iteration, rcond } => write!(
                f,
                "Newton: singular Jacobian at iteration {iteration} (reciprocal condition number \
                 {rcond:.2e}){last}; the solution is degenerate there (a fold or branch point) or the \
                 equations are not independent: try another initial guess, or add a regularising \
                 equation"
            ),
            NewtonFailure::NoDecrease {
                iteration,
                residual_norm,
            } => write!(
                f,
                "Newton: no damped step decreased |F| = {residual_norm:.3e} at iteration {iteration}; \
                 the iterate is near a local minimum of |F| that is not a root: try another initial \
                 guess"
            ),
            NewtonFailure::MaxIterations {
                iterations,
                residual_norm,
            } => write!(
                f,
                "Newton: no convergence in {iterations} iterations (|F| = {residual_norm:.3e}); try a \
                 better initial guess, more iterations or looser tolerances"
            ),
        }
    }
}

impl std::error::Error for NewtonError {}

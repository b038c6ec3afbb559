//! Newton's method for `F(x) = 0`, `F: R^n -> R^n`, and a bracketing scalar root finder.
//!
//! # Method
//!
//! From `x_0`, each step solves `J(x_k) dx = -F(x_k)` (LU with partial pivoting, see
//! [`crate::linalg::Lu`]) and sets `x_{k+1} = x_k + lambda dx`. With damping on, `lambda` is the
//! first of `1, 1/2, 1/4, ...` for which `|F(x_k + lambda dx)|_inf <= (1 - 1e-4 lambda)
//! |F(x_k)|_inf` (backtracking; any norm decreases along the Newton direction for small
//! `lambda`, since `F(x + lambda dx) = (1 - lambda) F(x) + O(lambda^2)`). Convergence: `|F|_inf <=
//! residual_tol`, or a full step with `|dx|_inf <= step_tol (1 + |x|_inf)` (near a regular root
//! the error after such a step is `O(|dx|^2)`). The Jacobian is refused when its estimated
//! reciprocal condition number is below machine epsilon: such a step is noise, and the report
//! "singular at iteration k" is what the caller needs (a fold, a branch point, dependent
//! equations).
//!
//! # Failures
//!
//! Every failure is a [`NewtonError`]: the cause ([`NewtonFailure`]: singular Jacobian at
//! iteration `k`, no decrease, iteration limit, non-finite values, an evaluation error), the last
//! accepted iterate, and the residual history, and its `Display` says what to try. No input
//! makes the iteration panic; it takes at most `max_iterations` steps of at most 60 halvings.
//!
//! [`bracket::illinois`] finds a scalar root in a sign-change bracket (used to locate special
//! points of a continuation and to put a search start on an energy level).

mod bracket;
mod error;
mod options;
mod solution;
mod solve;

pub use bracket::{BracketRoot, illinois};
pub use error::{NewtonError, NewtonFailure};
pub use options::NewtonOptions;
pub use solution::NewtonSolution;
pub use solve::solve;

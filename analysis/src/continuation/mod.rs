//! Pseudo-arclength continuation of solution branches `H(y) = 0`, `H: R^(m+1) -> R^m`, with
//! detection and location of folds, branch points and problem-defined special points.
//!
//! The engine is generic: a [`ContinuationProblem`] gives `H`, its Jacobian, which component of
//! `y` is the parameter, optional test functions and stability; equilibria on energy levels
//! ([`crate::equilibria`]) and periodic orbits are such problems.
//!
//! # The mathematics
//!
//! Near a regular point (`dH/dy` of rank `m`) the solutions form a smooth curve `y(s)`,
//! parametrized by arclength, with unit tangent `t` spanning `ker dH/dy`.
//!
//! - tangent ([`tangent`]): `[dH/dy; t_prev^T] t = [0; 1]`, normalized; the previous tangent
//!   fixes the orientation, so the curve is traversed consistently through folds.
//! - predictor ([`predictor`]): `y_pred = y + ds t + (ds^2/2) kappa`, the tangent line bent by
//!   the curvature `kappa ~ (t - t_prev)/ds_prev` estimated from the previous point (Euler at a
//!   start).
//! - corrector ([`corrector`]): Newton on `[H(y); t^T (y - y_pred)] = 0`, regular at folds.
//! - step control ([`step`], [`driver`](continue_branch)): the step grows by `step_growth` after a fast
//!   corrector, halves after a rejected step (corrector failure, excessive correction or tangent
//!   turn), and the side ends with "step size underflow" below `min_step`; a step crossing a
//!   parameter bound (or a bound of another component, [`Bound`]) is replaced by a corrected
//!   point exactly on the bound.
//! - events ([`events`]): between consecutive points, sign changes of the fold test `t_p` (the
//!   parameter component of the tangent), of the branch-point test `det [dH/dy; t^T]`, and of
//!   the problem's test functions, with the problem's optional ways of locating them
//!   ([`hooks`](TestLevel)).
//! - location ([`locate`]): the zero of the test function on the arclength of the step, by the
//!   Illinois method, every trial point re-corrected onto the branch; folds are then polished
//!   by Newton on the minimally augmented system `[H; g] = 0` ([`fold`](fold_test)), where `g` is the
//!   bordered-determinant test of singularity of `dH/dx`.
//! - output ([`branch`](Branch)): points (state, tangent, stability from the problem), special points
//!   labelled LP, BP, EP or with the problem's labels, each with its parameter, state, residual
//!   and test value, and the reason each side ended (range end, maximum points, step underflow,
//!   closed loop, failure). Partial results are always kept.
//! - two threads ([`continue_branch_parallel`]): the backward side on a second copy of the
//!   problem; each side depends only on the start, so the branch is the same bit for bit.
//!
//! # Example: the two folds of `x^3 - x - lambda = 0`
//!
//! ```
//! use sleigh_analysis::continuation::{ContinuationOptions, ContinuationProblem, ProblemError,
//!     SpecialKind, continue_branch};
//!
//! struct Cubic;
//! impl ContinuationProblem for Cubic {
//!     fn dim(&self) -> usize { 2 }
//!     fn param_index(&self) -> usize { 1 }
//!     fn residual_and_jacobian(&mut self, y: &[f64], h: &mut [f64], j: &mut [f64])
//!         -> Result<(), ProblemError> {
//!         h[0] = y[0].powi(3) - y[0] - y[1];
//!         j[0] = 3.0 * y[0] * y[0] - 1.0;
//!         j[1] = -1.0;
//!         Ok(())
//!     }
//! }
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let options = ContinuationOptions::default().with_range(-1.0, 1.0);
//! let branch = continue_branch(&mut Cubic, &[0.0, 0.0], &options)?;
//! let folds: Vec<f64> = branch.special(&SpecialKind::LP).map(|s| s.param).collect();
//! let lp = 2.0 / (3.0 * 3f64.sqrt());
//! assert_eq!(folds.len(), 2);
//! assert!(folds.iter().any(|p| (p - lp).abs() < 1e-12));
//! assert!(folds.iter().any(|p| (p + lp).abs() < 1e-12));
//! # Ok(())
//! # }
//! ```

mod branch;
pub mod corrector;
mod driver;
mod error;
pub mod events;
pub(crate) mod fold;
mod hooks;
pub mod locate;
pub(crate) mod options;
pub mod point;
pub mod predictor;
mod problem;
pub mod step;
pub mod tangent;

pub use branch::{Branch, BranchEnd, BranchPoint, EndReason, SpecialKind, SpecialPoint};
pub use driver::{continue_branch, continue_branch_parallel};
pub use error::ContinuationError;
pub use fold::{FoldBorders, FoldTest, fold_borders, fold_test};
pub use hooks::{ProblemLocation, TestLevel};
pub use options::{Bound, ContinuationOptions, Direction, Observer, RunEvent};
pub use problem::{ContinuationProblem, ProblemError, Stability};

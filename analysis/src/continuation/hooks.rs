//! What a problem may add to the run of [`super::driver`] beyond `H` and its tests: where a
//! test vanishes on a level of an unknown, its own location of a test's zero, points that end
//! the branch, and state that follows the current point (the hooks of
//! [`super::ContinuationProblem`], all optional).
//!
//! The zero of test `i` between two consecutive points is found by the first of:
//!
//! 1. landing on a level ([`TestLevel`]): when the test vanishes exactly where an unknown
//!    `y_k` takes a known value (a resonance `cos theta = -1/2` of a Neimark-Sacker curve), the
//!    corrector solves `[H(y); y_k - level] = 0` from the point of the step where the test
//!    interpolates linearly to zero: one Newton solve instead of a search;
//! 2. the problem's own location ([`ProblemLocation`], for zeros where `H` itself is singular,
//!    which no corrector on the branch reaches);
//! 3. the Illinois search on the arclength of the step ([`super::locate`]).

/// Test `i` vanishes where `y[index] = level`.
#[derive(Clone, Debug, PartialEq)]
pub struct TestLevel {
    /// The component `k` of `y` whose value marks the zero.
    pub index: usize,
    /// The value of `y_k` at which the test vanishes.
    pub level: f64,
    /// The unknown's name in the note of the located point (`"cos theta"`).
    pub name: String,
}

/// A zero of a test located by the problem.
#[derive(Clone, Debug, PartialEq)]
pub struct ProblemLocation {
    /// The located point: the unknowns of `H(y) = 0`.
    pub y: Vec<f64>,
    /// The arclength from the earlier point of the step, `t . (y - y_prev)`.
    pub s: f64,
    /// The problem's accuracy target was met.
    pub converged: bool,
    /// `|H(y)|_inf`, or the residual of the problem's own system, NaN if unknown.
    pub residual: f64,
    /// Newton iterations or trial corrections spent.
    pub evaluations: usize,
    /// How the point was located.
    pub note: String,
}

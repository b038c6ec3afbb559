//! What a continuation problem provides: `H: R^(m+1) -> R^m`, its Jacobian, the index of the
//! continuation parameter, optional test functions and stability information.

use super::hooks::{ProblemLocation, TestLevel};
use super::options::ContinuationOptions;
use super::point::PointState;
use crate::linalg::c64;
use std::fmt;

/// An evaluation of the problem failed (outside the domain, a failed inner solve, ...).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ProblemError {
    /// What failed, in words.
    pub message: String,
}

impl ProblemError {
    /// An error with this message.
    pub fn new(message: impl Into<String>) -> Self {
        ProblemError {
            message: message.into(),
        }
    }

    /// `Ok` when every value of `values` is finite; otherwise the error of a model that is not
    /// finite at the point (`what` names the quantity: "model", "Jacobian"), which a singular
    /// mass matrix is the usual cause of. The continuation then shortens its step.
    pub fn unless_finite<'a>(what: &str, values: impl IntoIterator<Item = &'a f64>) -> Result<(), ProblemError> {
        if values.into_iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(ProblemError::new(format!(
                "the {what} is not finite here (singular mass matrix?)"
            )))
        }
    }
}

impl fmt::Display for ProblemError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ProblemError {}

impl From<String> for ProblemError {
    fn from(message: String) -> Self {
        ProblemError { message }
    }
}

impl From<&str> for ProblemError {
    fn from(message: &str) -> Self {
        ProblemError {
            message: message.into(),
        }
    }
}

/// Stability of a solution, as the problem judges it (eigenvalues of an equilibrium, Floquet
/// multipliers of an orbit, ...).
#[derive(Clone, Debug, PartialEq)]
pub struct Stability {
    /// `(re, im)`, in the problem's order.
    pub eigenvalues: Vec<c64>,
    /// Whether the problem judges the solution stable (every eigenvalue in the left half plane,
    /// every multiplier inside the unit circle, ...).
    pub stable: bool,
}

/// A one-parameter family of solutions `H(y) = 0`, `y` in `R^(m+1)` (the state and the
/// continuation parameter, at index [`ContinuationProblem::param_index`]).
pub trait ContinuationProblem {
    /// `m + 1`, the number of unknowns (one more than the number of equations).
    fn dim(&self) -> usize;

    /// Index in `y` of the continuation parameter (folds are folds with respect to it, range
    /// limits apply to it).
    fn param_index(&self) -> usize;

    /// Fill `h` (length `m`) with `H(y)` and `jac` with the row-major `m x (m + 1)` Jacobian
    /// `dH/dy`.
    fn residual_and_jacobian(&mut self, y: &[f64], h: &mut [f64], jac: &mut [f64]) -> Result<(), ProblemError>;

    /// `H(y)` alone (override when the Jacobian is expensive; the default computes both).
    fn residual(&mut self, y: &[f64], h: &mut [f64]) -> Result<(), ProblemError> {
        let m1 = self.dim();
        let mut jac = vec![0.0; h.len() * m1];
        self.residual_and_jacobian(y, h, &mut jac)
    }

    /// Names (labels) of the problem's own test functions, e.g. `"H"` for Hopf points. A zero
    /// of test function `i` between two points is located and reported with label `names[i]`.
    fn test_function_names(&self) -> Vec<String> {
        Vec::new()
    }

    /// Values of the test functions at a solution `y` with unit tangent `tangent` (as many as
    /// [`ContinuationProblem::test_function_names`]). They must be continuous along the branch.
    fn test_functions(&mut self, _y: &[f64], _tangent: &[f64]) -> Result<Vec<f64>, ProblemError> {
        Ok(Vec::new())
    }

    /// Stability of the solution `y` (called on every accepted and special point).
    fn stability(&mut self, _y: &[f64]) -> Result<Option<Stability>, ProblemError> {
        Ok(None)
    }

    /// The level of an unknown on which test function `i` vanishes, if there is one (see
    /// [`hooks`](crate::continuation::TestLevel)).
    fn test_level(&self, _i: usize) -> Option<TestLevel> {
        None
    }

    /// The problem's own location of the zero of test function `i` between the consecutive
    /// points `prev` and `next` (`s_next` apart), tried after the landing on a level and
    /// before the search on the arclength; `None` leaves it to the search.
    fn locate_test(
        &mut self,
        _prev: &PointState,
        _next: &PointState,
        _s_next: f64,
        _i: usize,
        _options: &ContinuationOptions,
    ) -> Option<ProblemLocation> {
        None
    }

    /// Why the branch ends before the corrected point `y`, if it does: `y` solves `H = 0` but
    /// is not of the kind the problem follows. The special points located in the step that
    /// led there are kept; `y` is not.
    fn ends_before(&mut self, _y: &[f64]) -> Option<String> {
        None
    }

    /// The run goes on from the solution `y` (the start of a side, or an accepted point):
    /// update what depends on the current point (bordering vectors). An error ends the side
    /// after `y`, with the message as the end reason.
    fn accept(&mut self, _y: &[f64]) -> Result<(), ProblemError> {
        Ok(())
    }

    /// Take over from `other`, the same problem after the start of a run, what a side begins
    /// with (bordering vectors kept from the start), so that this copy can trace the other
    /// side in parallel ([`continue_branch_parallel`](crate::continuation::continue_branch_parallel)).
    /// Nothing by default: most problems carry nothing from point to point.
    fn adopt(&mut self, _other: &Self)
    where
        Self: Sized,
    {
    }
}

impl<P: ContinuationProblem + ?Sized> ContinuationProblem for &mut P {
    fn dim(&self) -> usize {
        (**self).dim()
    }
    fn param_index(&self) -> usize {
        (**self).param_index()
    }
    fn residual_and_jacobian(&mut self, y: &[f64], h: &mut [f64], jac: &mut [f64]) -> Result<(), ProblemError> {
        (**self).residual_and_jacobian(y, h, jac)
    }
    fn residual(&mut self, y: &[f64], h: &mut [f64]) -> Result<(), ProblemError> {
        (**self).residual(y, h)
    }
    fn test_function_names(&self) -> Vec<String> {
        (**self).test_function_names()
    }
    fn test_functions(&mut self, y: &[f64], tangent: &[f64]) -> Result<Vec<f64>, ProblemError> {
        (**self).test_functions(y, tangent)
    }
    fn stability(&mut self, y: &[f64]) -> Result<Option<Stability>, ProblemError> {
        (**self).stability(y)
    }
    fn test_level(&self, i: usize) -> Option<TestLevel> {
        (**self).test_level(i)
    }
    fn locate_test(
        &mut self,
        prev: &PointState,
        next: &PointState,
        s_next: f64,
        i: usize,
        options: &ContinuationOptions,
    ) -> Option<ProblemLocation> {
        (**self).locate_test(prev, next, s_next, i, options)
    }
    fn ends_before(&mut self, y: &[f64]) -> Option<String> {
        (**self).ends_before(y)
    }
    fn accept(&mut self, y: &[f64]) -> Result<(), ProblemError> {
        (**self).accept(y)
    }
}

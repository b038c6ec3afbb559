//! The corrector: Newton's method on `H(y) = 0` completed by one linear condition
//! `c . y = level`.
//!
//! With `c = t` (the tangent at the last point) and `level = t . y_pred` this is the
//! pseudo-arclength corrector `[H(y); t^T (y - y_pred)] = 0`, whose Jacobian `[dH/dy; t^T]` is
//! regular at folds of the parameter, unlike the natural-parameter one. With `c = e_p` and
//! `level = p_b` it lands on a given parameter value (the end of the range).

use super::problem::ContinuationProblem;
use crate::linalg::dense;
use crate::newton::{NewtonError, NewtonOptions, NewtonSolution, solve};

/// Solve `[H(y); c . y - level] = 0` by Newton from `start`.
pub fn correct<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    start: &[f64],
    c: &[f64],
    level: f64,
    options: &NewtonOptions,
) -> Result<NewtonSolution, NewtonError> {
    let m1 = start.len();
    let m = m1 - 1;
    let eval = |y: &[f64], f: &mut [f64], jac: Option<&mut [f64]>| {
        match jac {
            Some(j) => {
                problem.residual_and_jacobian(y, &mut f[..m], &mut j[..m * m1])?;
                j[m * m1..].copy_from_slice(c);
            }
            None => problem.residual(y, &mut f[..m])?,
        }
        f[m] = dense::dot(y, c) - level;
        Ok::<(), super::problem::ProblemError>(())
    };
    solve(eval, start, options)
}

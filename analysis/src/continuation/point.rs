//! A corrected point with everything the next step and the event tests need: the Jacobian, the
//! oriented tangent, the bordered determinant and the test function values.

use super::events::TestValues;
use super::problem::{ContinuationProblem, ProblemError};
use super::tangent::tangent;

/// A solution `H(y) = 0` evaluated for continuation.
#[derive(Clone, Debug, PartialEq)]
pub struct PointState {
    /// The solution: the unknowns of `H(y) = 0`, the parameter among them.
    pub y: Vec<f64>,
    /// The unit tangent spanning `ker dH/dy`, oriented along the previous one (or forward at a
    /// start).
    pub tangent: Vec<f64>,
    /// `dH/dy` at `y`, `m x (m + 1)` row-major.
    pub jac: Vec<f64>,
    /// `|H(y)|_inf`.
    pub residual: f64,
    /// Every test function's value at the point.
    pub tests: TestValues,
    /// Corrector iterations that produced the point.
    pub iterations: usize,
    /// `d^2 y / ds^2` estimated from the tangent of the previous point of the branch (see
    /// [`super::predictor`]); `None` at a start.
    pub curvature: Option<Vec<f64>>,
}

/// Evaluate the Jacobian, tangent (oriented along `prev_tangent`) and tests at `y`.
pub fn evaluate_point<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    y: Vec<f64>,
    prev_tangent: &[f64],
    iterations: usize,
) -> Result<PointState, ProblemError> {
    let m1 = y.len();
    let m = m1 - 1;
    let mut h = vec![0.0; m];
    let mut jac = vec![0.0; m * m1];
    problem.residual_and_jacobian(&y, &mut h, &mut jac)?;
    let residual = h.iter().fold(0.0, |a: f64, b| a.max(b.abs()));
    if !residual.is_finite() {
        return Err(ProblemError::new("residual not finite at a corrected point"));
    }
    let tan = tangent(&jac, prev_tangent).map_err(|e| ProblemError::new(format!("tangent: {e}")))?;
    let user = problem.test_functions(&y, &tan.t)?;
    let expected = problem.test_function_names().len();
    if user.len() != expected {
        return Err(ProblemError::new(format!(
            "the problem returned {} test function values for {expected} names",
            user.len()
        )));
    }
    let tests = TestValues {
        fold: tan.t[problem.param_index()],
        det_sign: tan.det_sign,
        log_abs_det: tan.log_abs_det,
        user,
    };
    Ok(PointState {
        y,
        tangent: tan.t,
        jac,
        residual,
        tests,
        iterations,
        curvature: None,
    })
}

impl PointState {
    /// The same point traversed the other way (tangent, fold test and determinant flip sign).
    pub fn reversed(&self) -> PointState {
        let mut p = self.clone();
        for v in &mut p.tangent {
            *v = -*v;
        }
        p.tests.fold = -p.tests.fold;
        // det [J; -t^T] = -det [J; t^T]
        p.tests.det_sign = -p.tests.det_sign;
        p
    }
}

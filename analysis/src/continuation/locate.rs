//! Location of a test-function zero between two consecutive points, on the arclength.
//!
//! From the earlier point `(y_0, t_0)`, a trial arclength `s` gives the predictor `y_0 + s t_0`,
//! corrected on the hyperplane `t_0 . (y - y_0) = s` (the parametrization of the step itself, so
//! the end point of the step is `s = ds`); the test function of the corrected point is a
//! continuous function `phi(s)` with a sign change in `(0, ds)`, whose zero is found by the
//! Illinois method ([`crate::newton::illinois`]) to `location_tol` in `s`. Each trial point is a
//! genuine solution of `H = 0`, so a located point is on the branch whatever the tolerance.
//!
//! For a fold, `phi = t_p` vanishes linearly in `s` while the parameter has an extremum there:
//! an error `ds` in `s` is an error `O(ds^2)` in the parameter. Folds are then polished by the
//! minimally augmented system ([`fold`](crate::continuation::fold_test)).

use super::corrector::correct;
use super::events::TestKind;
use super::options::ContinuationOptions;
use super::point::{PointState, evaluate_point};
use super::predictor::predict;
use super::problem::ContinuationProblem;
use crate::linalg::dense;
use crate::newton::illinois;

/// A located zero of a test function.
#[derive(Clone, Debug, PartialEq)]
pub struct Located {
    /// The corrected point where the test vanishes.
    pub point: PointState,
    /// Arclength from the earlier point.
    pub s: f64,
    /// The test function at the located point.
    pub value: f64,
    /// Trial corrections made by the search.
    pub evaluations: usize,
    /// Tolerance met.
    pub converged: bool,
    /// Why the location stopped early, if it did.
    pub note: Option<String>,
}

/// Locate the zero of test `kind` between `prev` (at `s = 0`) and `next` (at `s = s_next`).
pub fn locate<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    prev: &PointState,
    next: &PointState,
    s_next: f64,
    kind: TestKind,
    options: &ContinuationOptions,
) -> Located {
    let reference = prev.tests.log_abs_det;
    let fa = prev.tests.value(kind, reference);
    let fb = next.tests.value(kind, reference);
    let phi = |s: f64| -> Result<(f64, PointState), String> {
        let y_pred = predict(&prev.y, &prev.tangent, None, s);
        let level: f64 = dense::dot(&y_pred, &prev.tangent);
        let sol = correct(problem, &y_pred, &prev.tangent, level, &options.corrector).map_err(|e| e.to_string())?;
        let pt = evaluate_point(problem, sol.x, &prev.tangent, sol.iterations).map_err(|e| e.to_string())?;
        Ok((pt.tests.value(kind, reference), pt))
    };
    let root = illinois(
        phi,
        0.0,
        fa,
        s_next,
        fb,
        options.location_tol,
        options.max_location_evaluations,
    );
    let (point, s, value) = match root.payload {
        Some(p) => (p, root.s, root.value),
        None if root.s == 0.0 => (prev.clone(), 0.0, fa),
        None => (next.clone(), s_next, fb),
    };
    let note = match (&root.failure, root.converged) {
        (Some(f), _) => Some(format!("location stopped: {f}")),
        (None, false) => Some(format!(
            "location did not meet the tolerance in {} evaluations",
            root.evaluations
        )),
        _ => None,
    };
    Located {
        point,
        s,
        value,
        evaluations: root.evaluations,
        converged: root.converged,
        note,
    }
}

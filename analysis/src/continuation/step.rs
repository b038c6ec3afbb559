//! One continuation step: Euler predictor, pseudo-arclength corrector, and the checks that
//! decide whether the new point belongs to the same branch.
//!
//! A step of length `ds` from `(y, t)` predicts `y + ds t` (plus the curvature term of
//! [`super::predictor`] when the point has a predecessor), corrects on the hyperplane
//! `t . (y' - y_pred) = 0`, and is rejected (the driver halves `ds`) when the corrector fails,
//! when the correction exceeds `max_correction ds` (the predictor was far from the branch), or
//! when the new tangent turns by more than `max_tangent_angle` (a jump to another branch or a
//! step too long for the curvature).

use super::corrector::correct;
use super::options::ContinuationOptions;
use super::point::{PointState, evaluate_point};
use super::predictor::predict;
use super::problem::ContinuationProblem;
use crate::linalg::dense;

/// Take one step of length `ds` from `cur`; `Err` says why it was rejected.
pub fn step<P: ContinuationProblem + ?Sized>(
    problem: &mut P,
    cur: &PointState,
    ds: f64,
    options: &ContinuationOptions,
) -> Result<PointState, String> {
    let y_pred = predict(&cur.y, &cur.tangent, cur.curvature.as_deref(), ds);
    let level: f64 = dense::dot(&y_pred, &cur.tangent);
    let sol = correct(problem, &y_pred, &cur.tangent, level, &options.corrector).map_err(|e| e.to_string())?;
    let correction = sol
        .x
        .iter()
        .zip(&y_pred)
        .map(|(a, b)| (a - b) * (a - b))
        .sum::<f64>()
        .sqrt();
    if correction > options.max_correction * ds {
        return Err(format!("correction {correction:.3e} too large for step {ds:.3e}"));
    }
    let next = evaluate_point(problem, sol.x, &cur.tangent, sol.iterations).map_err(|e| e.to_string())?;
    let cos: f64 = dense::dot(&next.tangent, &cur.tangent);
    if cos < options.max_tangent_angle.cos() {
        return Err(format!(
            "tangent turned by {:.3} rad in one step of {ds:.3e}",
            cos.clamp(-1.0, 1.0).acos()
        ));
    }
    Ok(next)
}

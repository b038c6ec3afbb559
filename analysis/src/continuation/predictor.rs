//! The predictor: the tangent line, bent by the curvature of the branch where it is known,
//!
//! ```text
//!     y_pred = y + ds t + (ds^2 / 2) kappa,      kappa ~ (t - t_prev) / ds_prev,
//! ```
//!
//! `kappa` being the finite-difference estimate of `d^2 y / ds^2` from the tangents at the
//! point and at its predecessor on the branch. The Euler predictor misses the branch by
//! `|kappa| ds^2 / 2`; with the curvature term the miss is `O(ds^2 ds_prev)` and the corrector
//! starts one quadratic-convergence iteration closer (on the sleigh's orbit branch at steps of
//! 2 in arclength the first residual drops from about 2e-2 to 1e-3).

/// `y + ds t + (ds^2 / 2) kappa` (Euler when `curvature` is `None`).
pub fn predict(y: &[f64], t: &[f64], curvature: Option<&[f64]>, ds: f64) -> Vec<f64> {
    let mut out: Vec<f64> = y.iter().zip(t).map(|(a, b)| a + ds * b).collect();
    if let Some(k) = curvature {
        let half = 0.5 * ds * ds;
        for (o, c) in out.iter_mut().zip(k) {
            *o += half * c;
        }
    }
    out
}

/// The curvature estimate `(t_next - t) / ds` of the branch between two consecutive points
/// `ds` apart with unit tangents `t`, `t_next` (oriented the same way).
pub fn curvature(t: &[f64], t_next: &[f64], ds: f64) -> Option<Vec<f64>> {
    (ds.is_finite() && ds != 0.0).then(|| t.iter().zip(t_next).map(|(a, b)| (b - a) / ds).collect())
}

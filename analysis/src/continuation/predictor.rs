//! The Euler (tangent) predictor `y_pred = y + ds t`.

/// `y + ds t`.
pub fn predict(y: &[f64], t: &[f64], ds: f64) -> Vec<f64> {
    y.iter().zip(t).map(|(a, b)| a + ds * b).collect()
}

//! The energy gradient and Hessian by central differences of [`Model::energy`]: the defaults of
//! [`Model::energy_gradient`] and [`Model::energy_hessian`] for a model written by hand, and an
//! independent check of the analytic derivatives that generated and interpreted models provide.
//!
//! # The gradient, and why it is accurate
//!
//! The sixth-order central difference
//!
//! ```text
//! dE/dx_i ~ [45 (E_1 - E_-1) - 9 (E_2 - E_-2) + (E_3 - E_-3)] / (60 h),   E_k = E(x + k h e_i)
//! ```
//!
//! has truncation error `h^6 E^(7) / 140` and rounding error about `1.8 eps |E| / h`.
//!
//! - Along a quasi-velocity the energy of a reduced mechanical model is a quadratic polynomial
//!   (`N` is the Hessian of the kinetic energy in the quasi-velocities; the potential depends on
//!   the shape only), so every derivative of order three and more vanishes and the formula is
//!   exact up to rounding: the step is taken large, `h = 1e-2 max(1, |x_i|)`.
//! - Along a shape variable the energy is smooth (trigonometric in angles); with
//!   `h = 1e-2` the truncation term is `1e-12 E^(7) / 140` and the rounding term
//!   `4e-14 |E|`, both near `1e-11` absolute for the two-link sleigh at `E = 300` (`|E^(7)|`
//!   up to about 500).
//!
//! Measured on the two-link sleigh against its hand-written gradient over 2000 states on
//! energy levels 1 to 1000: the largest error is `5.7e-13` relative to `|grad E|_inf` (the test
//! `energy_gradient_accuracy` in `analysis/tests/equilibria_sleigh.rs`). A fourth-order formula
//! at its best step (`1e-3`) is limited by rounding to about `1e-10`; complex steps are
//! impossible through the `f64` contract.
//!
//! # The Hessian
//!
//! Second-order central differences of `E` with the step `h_j = 1e-3 max(1, |x_j|)`:
//! `E_ii = (E(+h_i) - 2 E + E(-h_i)) / h_i^2` and
//! `E_ij = (E(+h_i +h_j) - E(+h_i -h_j) - E(-h_i +h_j) + E(-h_i -h_j)) / (4 h_i h_j)`, an error
//! of about `1e-7` relative (truncation `h^2` and rounding `eps / h^2` balance near there).

use crate::Model;

/// Relative step of the gradient.
const GRADIENT_STEP: f64 = 1e-2;

/// Relative step of the Hessian.
const HESSIAN_STEP: f64 = 1e-3;

/// Sixth-order central difference of a scalar function at 0 with step `h`.
pub fn central6(mut f: impl FnMut(f64) -> f64, h: f64) -> f64 {
    let d1 = f(h) - f(-h);
    let d2 = f(2.0 * h) - f(-2.0 * h);
    let d3 = f(3.0 * h) - f(-3.0 * h);
    (45.0 * d1 - 9.0 * d2 + d3) / (60.0 * h)
}

/// The step of the gradient difference for component `i` at `x_i`: large along declared
/// quasi-velocities (where `E` is quadratic), `1e-2` otherwise.
fn gradient_step<M: Model + ?Sized>(model: &M, i: usize, xi: f64) -> f64 {
    if model.info().velocity_indices.contains(&i) {
        GRADIENT_STEP * xi.abs().max(1.0)
    } else {
        GRADIENT_STEP
    }
}

/// `grad E(x)` into `out` by sixth-order differences (`x` and `out` of the model's dimension).
pub fn energy_gradient<M: Model + ?Sized>(model: &M, x: &[f64], out: &mut [f64]) {
    let n = model.dim();
    let mut probe = x[..n].to_vec();
    for i in 0..n {
        let h = gradient_step(model, i, x[i]);
        out[i] = central6(
            |d| {
                probe[i] = x[i] + d;
                let e = model.energy(&probe);
                probe[i] = x[i];
                e
            },
            h,
        );
    }
}

/// The Hessian of `E` at `x` into `out` (row-major `n x n`, symmetric) by second differences.
pub fn energy_hessian<M: Model + ?Sized>(model: &M, x: &[f64], out: &mut [f64]) {
    let n = model.dim();
    let h: Vec<f64> = x[..n].iter().map(|v| HESSIAN_STEP * v.abs().max(1.0)).collect();
    let mut probe = x[..n].to_vec();
    let e0 = model.energy(&probe);
    let mut at = |i: usize, si: f64, j: usize, sj: f64| {
        probe[i] += si * h[i];
        probe[j] += sj * h[j];
        let e = model.energy(&probe);
        probe[i] = x[i];
        probe[j] = x[j];
        e
    };
    for i in 0..n {
        let (ep, em) = (at(i, 1.0, i, 0.0), at(i, -1.0, i, 0.0));
        out[i * n + i] = (ep - 2.0 * e0 + em) / (h[i] * h[i]);
        for j in 0..i {
            let v = (at(i, 1.0, j, 1.0) - at(i, 1.0, j, -1.0) - at(i, -1.0, j, 1.0) + at(i, -1.0, j, -1.0))
                / (4.0 * h[i] * h[j]);
            out[i * n + j] = v;
            out[j * n + i] = v;
        }
    }
}

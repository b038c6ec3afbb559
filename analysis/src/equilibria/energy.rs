//! Derivatives of the energy `E(xi)` that the [`Model`] contract does not provide: the gradient,
//! the Hessian and the parameter derivative, by central differences.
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
//! Measured on the two-link sleigh against its analytic gradient over 2000 states on energy
//! levels 1 to 1000: the largest error is `5.7e-13` relative to `|grad E|_inf` (the test
//! `energy_gradient_accuracy` in `analysis/tests/equilibria_sleigh.rs`), more than two orders
//! below the `1e-10` the restricted eigenvalues need. A fourth-order formula at its best step (`1e-3`)
//! is limited by rounding to about `1e-10`; complex steps are impossible through the `f64`
//! contract.
//!
//! The gradient only shapes the unfolded system's Jacobian and the energy-level basis: the
//! equilibria themselves satisfy `rhs(xi) = 0` exactly whatever its error (see the module doc
//! of [`super`]).
//!
//! # Hessian and parameter derivatives
//!
//! They multiply the unfolding multiplier `mu`, which vanishes at every solution, or enter only
//! the parameter column of a continuation Jacobian (the direction of the tangent, never the
//! location of solutions or folds): second-order central differences of `E` (step
//! `1e-3 max(1, |x_j|)`, error about `1e-7` relative), a sixth-order difference of `E` in the
//! parameter (step `1e-3 max(1, |p|)`) and a central difference of the gradient in the
//! parameter are ample.

use super::error::EquilibriumError;
use sleigh_generated::Model;

/// Relative step of the gradient.
const GRADIENT_STEP: f64 = 1e-2;

/// Sixth-order central difference of a scalar function at 0 with step `h`.
fn central6(mut f: impl FnMut(f64) -> f64, h: f64) -> f64 {
    let d1 = f(h) - f(-h);
    let d2 = f(2.0 * h) - f(-2.0 * h);
    let d3 = f(3.0 * h) - f(-3.0 * h);
    (45.0 * d1 - 9.0 * d2 + d3) / (60.0 * h)
}

/// The step of the gradient difference for component `i` at `x_i`: large along declared
/// quasi-velocities (where `E` is quadratic), `1e-2` otherwise.
pub fn gradient_step<M: Model + ?Sized>(model: &M, i: usize, xi: f64) -> f64 {
    if model.info().velocity_indices.contains(&i) {
        GRADIENT_STEP * xi.abs().max(1.0)
    } else {
        GRADIENT_STEP
    }
}

fn check_state<M: Model + ?Sized>(model: &M, x: &[f64]) -> Result<(), EquilibriumError> {
    if x.len() != model.dim() || !x.iter().all(|v| v.is_finite()) {
        return Err(EquilibriumError::InvalidInput {
            message: format!("a state must be {} finite numbers, got {:?}", model.dim(), x),
        });
    }
    Ok(())
}

/// `grad E(x)` (see the module doc for the accuracy).
pub fn energy_gradient<M: Model + ?Sized>(model: &M, x: &[f64]) -> Result<Vec<f64>, EquilibriumError> {
    check_state(model, x)?;
    let mut out = vec![0.0; x.len()];
    gradient_into(model, x, &mut out);
    Ok(out)
}

/// The Hessian of `E` (row-major `n x n`, symmetric) by second differences.
pub fn energy_hessian<M: Model + ?Sized>(model: &M, x: &[f64]) -> Result<Vec<f64>, EquilibriumError> {
    check_state(model, x)?;
    let mut out = vec![0.0; x.len() * x.len()];
    hessian_into(model, x, &mut out);
    Ok(out)
}

/// [`energy_gradient`] into `out` (`x` and `out` of the model's dimension).
pub(crate) fn gradient_into<M: Model + ?Sized>(model: &M, x: &[f64], out: &mut [f64]) {
    let mut probe = x.to_vec();
    for i in 0..x.len() {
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

/// [`energy_hessian`] into `out`: `E_ii = (E(+h_i) - 2 E + E(-h_i)) / h_i^2` and
/// `E_ij = (E(+h_i +h_j) - E(+h_i -h_j) - E(-h_i +h_j) + E(-h_i -h_j)) / (4 h_i h_j)`.
pub(crate) fn hessian_into<M: Model + ?Sized>(model: &M, x: &[f64], out: &mut [f64]) {
    let n = x.len();
    let h: Vec<f64> = x.iter().map(|v| 1e-3 * v.abs().max(1.0)).collect();
    let mut probe = x.to_vec();
    let e0 = model.energy(x);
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

/// `dE/dp_k` and `d(grad E)/dp_k` (into `d_grad`) at `x`, by differences in the parameter,
/// which is restored.
pub(crate) fn param_derivatives_into<M: Model + ?Sized>(model: &mut M, k: usize, x: &[f64], d_grad: &mut [f64]) -> f64 {
    let n = x.len();
    let p = model.params()[k];
    let h = 1e-3 * p.abs().max(1.0);
    let de = central6(
        |d| {
            model.set_param(k, p + d);
            model.energy(x)
        },
        h,
    );
    let mut gp = vec![0.0; n];
    let mut gm = vec![0.0; n];
    model.set_param(k, p + h);
    gradient_into(model, x, &mut gp);
    model.set_param(k, p - h);
    gradient_into(model, x, &mut gm);
    model.set_param(k, p);
    for i in 0..n {
        d_grad[i] = (gp[i] - gm[i]) / (2.0 * h);
    }
    de
}

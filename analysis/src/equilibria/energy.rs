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
//! Measured on the two-link sleigh against its analytic gradient over states on energy levels
//! 1 to 1000: the largest error is about `1e-12` relative to `|grad E|` (see the test
//! `energy_gradient_accuracy` in `analysis/tests/equilibria_sleigh.rs`), two orders below the
//! `1e-10` the restricted eigenvalues need. A fourth-order formula at its best step (`1e-3`)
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
//! location of solutions or folds): second-order central differences of the gradient (step
//! `1e-4 max(1, |x_j|)`) and a sixth-order difference of `E` in the parameter (step
//! `1e-3 max(1, |p|)`) are ample.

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

/// Whether state component `i` is a quasi-velocity (the energy is quadratic in it). With no
/// velocity indices declared, nothing is assumed.
fn is_velocity<M: Model + ?Sized>(model: &M, i: usize) -> bool {
    model.info().velocity_indices.contains(&i)
}

/// The step of the gradient difference for component `i` at `x_i`.
pub fn gradient_step<M: Model + ?Sized>(model: &M, i: usize, xi: f64) -> f64 {
    if is_velocity(model, i) { GRADIENT_STEP * xi.abs().max(1.0) } else { GRADIENT_STEP }
}

/// `grad E(x)` into `out` (see the module doc for the accuracy).
pub fn energy_gradient<M: Model + ?Sized>(model: &M, x: &[f64], out: &mut [f64]) {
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

/// The Hessian of `E` (row-major `n x n`, symmetrized) by central differences of the gradient.
pub fn energy_hessian<M: Model + ?Sized>(model: &M, x: &[f64], out: &mut [f64]) {
    let n = x.len();
    let mut probe = x.to_vec();
    let mut gp = vec![0.0; n];
    let mut gm = vec![0.0; n];
    for j in 0..n {
        let h = 1e-4 * x[j].abs().max(1.0);
        probe[j] = x[j] + h;
        energy_gradient(model, &probe, &mut gp);
        probe[j] = x[j] - h;
        energy_gradient(model, &probe, &mut gm);
        probe[j] = x[j];
        for i in 0..n {
            out[i * n + j] = (gp[i] - gm[i]) / (2.0 * h);
        }
    }
    for i in 0..n {
        for j in 0..i {
            let s = 0.5 * (out[i * n + j] + out[j * n + i]);
            out[i * n + j] = s;
            out[j * n + i] = s;
        }
    }
}

/// `dE/dp_k` and `d(grad E)/dp_k` at `x`, by differences in the parameter (which is restored).
pub fn energy_param_derivatives<M: Model + ?Sized>(model: &mut M, k: usize, x: &[f64], d_grad: &mut [f64]) -> f64 {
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
    energy_gradient(model, x, &mut gp);
    model.set_param(k, p - h);
    energy_gradient(model, x, &mut gm);
    model.set_param(k, p);
    for i in 0..n {
        d_grad[i] = (gp[i] - gm[i]) / (2.0 * h);
    }
    de
}

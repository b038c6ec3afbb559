//! Derivatives of the energy `E(xi)`: the gradient and Hessian in the state, which the
//! [`Model`] contract provides ([`Model::energy_gradient`], [`Model::energy_hessian`]: exact for
//! generated and interpreted models, central differences for a model written by hand), and the
//! parameter derivatives, which it does not.
//!
//! # Parameter derivatives
//!
//! They enter only the parameter column of a continuation Jacobian (the direction of the
//! tangent, never the location of solutions or folds), `d(grad E)/dp` multiplied by the
//! unfolding multiplier `mu`, which vanishes at every solution: a sixth-order central difference
//! of `E` in the parameter (step `1e-3 max(1, |p|)`, truncation `h^6 E^(7) / 140`) and a central
//! difference of the model's gradient in the parameter (error `h^2` relative) are ample.

use super::error::EquilibriumError;
use sleigh_generated::Model;
use sleigh_generated::difference::central6;

fn check_state<M: Model + ?Sized>(model: &M, x: &[f64]) -> Result<(), EquilibriumError> {
    if x.len() != model.dim() || !x.iter().all(|v| v.is_finite()) {
        return Err(EquilibriumError::InvalidInput {
            message: format!("a state must be {} finite numbers, got {:?}", model.dim(), x),
        });
    }
    Ok(())
}

/// `grad E(x)` ([`Model::energy_gradient`]), with the state checked.
pub fn energy_gradient<M: Model + ?Sized>(model: &M, x: &[f64]) -> Result<Vec<f64>, EquilibriumError> {
    check_state(model, x)?;
    let mut out = vec![0.0; x.len()];
    model.energy_gradient(x, &mut out);
    Ok(out)
}

/// The Hessian of `E` (row-major `n x n`, symmetric; [`Model::energy_hessian`]), with the state
/// checked.
pub fn energy_hessian<M: Model + ?Sized>(model: &M, x: &[f64]) -> Result<Vec<f64>, EquilibriumError> {
    check_state(model, x)?;
    let mut out = vec![0.0; x.len() * x.len()];
    model.energy_hessian(x, &mut out);
    Ok(out)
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
    model.energy_gradient(x, &mut gp);
    model.set_param(k, p - h);
    model.energy_gradient(x, &mut gm);
    model.set_param(k, p);
    for i in 0..n {
        d_grad[i] = (gp[i] - gm[i]) / (2.0 * h);
    }
    de
}

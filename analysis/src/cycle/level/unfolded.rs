//! The conservative vector field unfolded along the energy gradient, `x' = f(x) + sigma grad E(x)`,
//! as a model with `sigma` as one more parameter (the last).
//!
//! Along its solutions `dE/dt = grad E . f + sigma |grad E|^2 = sigma |grad E|^2` (the model's own
//! field conserves `E`), so a periodic solution has `sigma int_0^T |grad E|^2 dt = 0`: `sigma = 0`
//! on every cycle away from equilibria, and the cycles of the unfolded field are those of the
//! model. What the unfolding buys is the derivative in `sigma`, `d phi_T/d sigma`, whose
//! component along `grad E` is `int_0^T |grad E|^2 dt > 0`: the direction across the energy
//! levels that `Phi - I` lacks (see [`super`]).
//!
//! `grad E` and its Hessian are the central differences of [`crate::equilibria`] (the gradient
//! accurate to about `1e-12` relative; the Hessian only multiplies `sigma`, which vanishes at
//! the solution). The derivative of `sigma grad E` in the model's parameters is left out of
//! [`Model::param_jacobian`] for the same reason: it multiplies `sigma`, so it changes neither
//! the solutions nor Newton's quadratic convergence.

use sleigh_generated::{Model, ModelInfo, Parts};

/// The model's field plus `sigma grad E` (`sigma` the last parameter).
pub(crate) struct Unfolded<'a, M: Model + ?Sized> {
    pub(crate) model: &'a mut M,
    info: ModelInfo,
    params: Vec<f64>,
}

impl<'a, M: Model + ?Sized> Unfolded<'a, M> {
    /// `model` with `sigma = 0`.
    pub fn new(model: &'a mut M) -> Self {
        let mut info = model.info().clone();
        info.parameter_names.push("sigma".into());
        info.parameter_defaults.push(0.0);
        info.parameter_docs
            .push("the unfolding parameter of the energy-level cycles (0 on every cycle)".into());
        let mut params = model.params().to_vec();
        params.push(0.0);
        Unfolded { model, info, params }
    }

    /// The index of `sigma` among the parameters.
    pub fn sigma_index(&self) -> usize {
        self.params.len() - 1
    }

    pub fn sigma(&self) -> f64 {
        self.params[self.sigma_index()]
    }

    fn sigma_grad(&self, state: &[f64]) -> Vec<f64> {
        let mut g = vec![0.0; state.len()];
        self.model.energy_gradient(state, &mut g);
        g
    }

    fn add_field(&self, state: &[f64], out: &mut [f64]) {
        let sigma = self.sigma();
        if sigma != 0.0 {
            for (o, g) in out.iter_mut().zip(self.sigma_grad(state)) {
                *o += sigma * g;
            }
        }
    }

    fn add_jacobian(&self, state: &[f64], jac: &mut [f64]) {
        let sigma = self.sigma();
        if sigma != 0.0 {
            let mut h = vec![0.0; jac.len()];
            self.model.energy_hessian(state, &mut h);
            for (j, h) in jac.iter_mut().zip(h) {
                *j += sigma * h;
            }
        }
    }
}

impl<M: Model + ?Sized> Model for Unfolded<'_, M> {
    fn info(&self) -> &ModelInfo {
        &self.info
    }

    fn params(&self) -> &[f64] {
        &self.params
    }

    fn set_params(&mut self, values: &[f64]) {
        let k = self.sigma_index();
        if self.model.params() != &values[..k] {
            self.model.set_params(&values[..k]);
        }
        self.params.copy_from_slice(values);
    }

    fn parts(&self) -> Parts {
        self.model.parts()
    }

    fn set_parts(&mut self, parts: Parts) {
        self.model.set_parts(parts)
    }

    fn mass_matrix(&self, state: &[f64], out: &mut [f64]) {
        self.model.mass_matrix(state, out)
    }

    /// `g + sigma N grad E`, so that `N^-1 (g + f)` is the unfolded field.
    fn autonomous_force(&self, state: &[f64], out: &mut [f64]) {
        self.model.autonomous_force(state, out);
        let sigma = self.sigma();
        if sigma != 0.0 {
            let n = state.len();
            let mut mass = vec![0.0; n * n];
            self.model.mass_matrix(state, &mut mass);
            let g = self.sigma_grad(state);
            for (i, o) in out.iter_mut().enumerate() {
                *o += sigma * (0..n).map(|j| mass[i * n + j] * g[j]).sum::<f64>();
            }
        }
    }

    fn forcing(&self, t: f64, state: &[f64], out: &mut [f64]) {
        self.model.forcing(t, state, out)
    }

    fn rhs(&self, t: f64, state: &[f64], out: &mut [f64]) {
        self.model.rhs(t, state, out);
        self.add_field(state, out);
    }

    fn jacobian(&self, t: f64, state: &[f64], out: &mut [f64]) {
        self.model.jacobian(t, state, out);
        self.add_jacobian(state, out);
    }

    fn rhs_and_jacobian(&self, t: f64, state: &[f64], rhs: &mut [f64], jac: &mut [f64]) {
        self.model.rhs_and_jacobian(t, state, rhs, jac);
        self.add_field(state, rhs);
        self.add_jacobian(state, jac);
    }

    fn param_jacobian(&self, t: f64, state: &[f64], out: &mut [f64]) {
        let (n, np) = (state.len(), self.params.len());
        let mut inner = vec![0.0; n * (np - 1)];
        self.model.param_jacobian(t, state, &mut inner);
        let g = self.sigma_grad(state);
        for i in 0..n {
            out[i * np..i * np + np - 1].copy_from_slice(&inner[i * (np - 1)..(i + 1) * (np - 1)]);
            out[i * np + np - 1] = g[i];
        }
    }

    fn param_derivative(&self, t: f64, state: &[f64], rhs: &[f64], index: usize, out: &mut [f64]) {
        if index == self.sigma_index() {
            self.model.energy_gradient(state, &mut out[..state.len()]);
        } else {
            self.model.param_derivative(t, state, rhs, index, out);
        }
    }

    fn rhs_jacobian_param(
        &self,
        t: f64,
        state: &[f64],
        index: usize,
        rhs: &mut [f64],
        jac: &mut [f64],
        dfdp: &mut [f64],
    ) {
        if index == self.sigma_index() {
            self.rhs_and_jacobian(t, state, rhs, jac);
            self.model.energy_gradient(state, &mut dfdp[..state.len()]);
        } else {
            self.model.rhs_jacobian_param(t, state, index, rhs, jac, dfdp);
            self.add_field(state, rhs);
            self.add_jacobian(state, jac);
        }
    }

    fn energy(&self, state: &[f64]) -> f64 {
        self.model.energy(state)
    }

    fn power(&self, t: f64, state: &[f64]) -> f64 {
        let sigma = self.sigma();
        let g = self.sigma_grad(state);
        self.model.power(t, state) + sigma * g.iter().map(|v| v * v).sum::<f64>()
    }

    fn group_rates(&self, state: &[f64], group: &[f64], out: &mut [f64]) {
        self.model.group_rates(state, group, out)
    }

    fn outputs(&self, state: &[f64], group: &[f64], out: &mut [f64]) {
        self.model.outputs(state, group, out)
    }
}

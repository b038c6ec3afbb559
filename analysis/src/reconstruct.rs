//! Reconstruction: the reduced state together with the group coordinates.
//!
//! The reduced flow `xi' = rhs(t, xi)` does not see the group coordinates `q_G` (the symmetry),
//! but the motion in the plane needs them: `q_G' = h(xi, q_G)` (the spec's kinematics, e.g.
//! `x' = u cos(theta)`). [`Reconstructed`] is the skew-product system `(xi, q_G)` as a
//! [`Model`] of its own, so every integrator run can carry the path along. Its Jacobian is
//! `[[J, 0], [dh/dxi, dh/dq_G]]`; the trait has no derivatives of `h`, so that lower block is
//! taken by central differences (accurate to about 1e-9 relative; the reduced block is exact).
//! Parameter derivatives of `h` are not available (NaN in `param_jacobian`): paths are
//! integrated, never differentiated with respect to parameters.

use sleigh_generated::{Model, ModelInfo, Parts};

/// A model together with its group coordinates: the state `(xi, q_G)`, the reduced state first,
/// the group coordinates (in the order of `ModelInfo::group_names`) after it.
pub struct Reconstructed<M: Model> {
    /// The reduced model.
    pub inner: M,
    info: ModelInfo,
}

impl<M: Model> Reconstructed<M> {
    /// The skew product of `inner`: its state names extended by the group names.
    pub fn new(inner: M) -> Self {
        let mut info = inner.info().clone();
        info.state_names.extend(info.group_names.iter().cloned());
        Reconstructed { inner, info }
    }

    /// Dimension of the reduced state (the first components of the augmented one).
    pub fn reduced_dim(&self) -> usize {
        self.inner.dim()
    }

    /// The spec's outputs at an augmented state.
    pub fn outputs_at(&self, x: &[f64], out: &mut [f64]) {
        let n = self.inner.dim();
        self.inner.outputs(&x[..n], &x[n..], out);
    }
}

impl<M: Model> Model for Reconstructed<M> {
    fn info(&self) -> &ModelInfo {
        &self.info
    }

    fn params(&self) -> &[f64] {
        self.inner.params()
    }

    fn set_params(&mut self, values: &[f64]) {
        self.inner.set_params(values)
    }

    fn parts(&self) -> Parts {
        self.inner.parts()
    }

    fn set_parts(&mut self, parts: Parts) {
        self.inner.set_parts(parts)
    }

    fn mass_matrix(&self, state: &[f64], out: &mut [f64]) {
        let n = self.inner.dim();
        let d = self.dim();
        let mut block = vec![0.0; n * n];
        self.inner.mass_matrix(&state[..n], &mut block);
        out[..d * d].fill(0.0);
        for i in 0..d {
            out[i * d + i] = 1.0;
        }
        for i in 0..n {
            out[i * d..i * d + n].copy_from_slice(&block[i * n..(i + 1) * n]);
        }
    }

    fn autonomous_force(&self, state: &[f64], out: &mut [f64]) {
        let n = self.inner.dim();
        self.inner.autonomous_force(&state[..n], &mut out[..n]);
        self.inner
            .group_rates(&state[..n], &state[n..], &mut out[n..self.dim()]);
    }

    fn forcing(&self, t: f64, state: &[f64], out: &mut [f64]) {
        let n = self.inner.dim();
        let d = self.dim();
        self.inner.forcing(t, &state[..n], &mut out[..n]);
        // Reconstruction equations that move with time (a belt): their change since t = 0, so
        // that the autonomous part and the forcing add up to the rates at t.
        let mut at_zero = vec![0.0; d - n];
        self.inner.group_rates_at(t, &state[..n], &state[n..], &mut out[n..d]);
        self.inner.group_rates(&state[..n], &state[n..], &mut at_zero);
        out[n..d].iter_mut().zip(&at_zero).for_each(|(o, z)| *o -= z);
    }

    fn rhs(&self, t: f64, state: &[f64], out: &mut [f64]) {
        let n = self.inner.dim();
        self.inner.rhs(t, &state[..n], &mut out[..n]);
        self.inner
            .group_rates_at(t, &state[..n], &state[n..], &mut out[n..self.dim()]);
    }

    fn jacobian(&self, t: f64, state: &[f64], out: &mut [f64]) {
        let mut r = vec![0.0; self.dim()];
        self.rhs_and_jacobian(t, state, &mut r, out);
    }

    fn rhs_and_jacobian(&self, t: f64, state: &[f64], rhs: &mut [f64], jac: &mut [f64]) {
        let n = self.inner.dim();
        let d = self.dim();
        let g = d - n;
        let mut block = vec![0.0; n * n];
        self.inner.rhs_and_jacobian(t, &state[..n], &mut rhs[..n], &mut block);
        self.inner.group_rates_at(t, &state[..n], &state[n..], &mut rhs[n..d]);
        jac[..d * d].fill(0.0);
        for i in 0..n {
            jac[i * d..i * d + n].copy_from_slice(&block[i * n..(i + 1) * n]);
        }
        let mut x = state[..d].to_vec();
        let (mut hp, mut hm) = (vec![0.0; g], vec![0.0; g]);
        for j in 0..d {
            let h = 1e-6 * (1.0 + x[j].abs());
            let x0 = x[j];
            x[j] = x0 + h;
            self.inner.group_rates_at(t, &x[..n], &x[n..], &mut hp);
            x[j] = x0 - h;
            self.inner.group_rates_at(t, &x[..n], &x[n..], &mut hm);
            x[j] = x0;
            for i in 0..g {
                jac[(n + i) * d + j] = (hp[i] - hm[i]) / (2.0 * h);
            }
        }
    }

    fn param_jacobian(&self, t: f64, state: &[f64], out: &mut [f64]) {
        let n = self.inner.dim();
        let np = self.params().len();
        self.inner.param_jacobian(t, &state[..n], &mut out[..n * np]);
        // The trait gives no parameter derivatives of the reconstruction equations, and
        // a silent zero would be wrong (the study form's x1' involves eps): NaN marks the block
        // as unavailable, so a sensitivity run that needs it fails loudly.
        out[n * np..self.dim() * np].fill(f64::NAN);
    }

    fn energy(&self, state: &[f64]) -> f64 {
        self.inner.energy(&state[..self.inner.dim()])
    }

    fn energy_at(&self, t: f64, state: &[f64]) -> f64 {
        self.inner.energy_at(t, &state[..self.inner.dim()])
    }

    // The energy does not depend on the group coordinates: their rows and columns are zero.
    fn energy_gradient(&self, state: &[f64], out: &mut [f64]) {
        let (n, dim) = (self.inner.dim(), self.dim());
        self.inner.energy_gradient(&state[..n], &mut out[..n]);
        out[n..dim].fill(0.0);
    }

    fn energy_hessian(&self, state: &[f64], out: &mut [f64]) {
        let (n, dim) = (self.inner.dim(), self.dim());
        let mut inner = vec![0.0; n * n];
        self.inner.energy_hessian(&state[..n], &mut inner);
        out[..dim * dim].fill(0.0);
        for i in 0..n {
            out[i * dim..i * dim + n].copy_from_slice(&inner[i * n..(i + 1) * n]);
        }
    }

    fn power(&self, t: f64, state: &[f64]) -> f64 {
        self.inner.power(t, &state[..self.inner.dim()])
    }

    fn group_rates(&self, state: &[f64], group: &[f64], out: &mut [f64]) {
        self.inner.group_rates(&state[..self.inner.dim()], group, out)
    }

    fn group_rates_at(&self, t: f64, state: &[f64], group: &[f64], out: &mut [f64]) {
        self.inner.group_rates_at(t, &state[..self.inner.dim()], group, out)
    }

    fn outputs(&self, state: &[f64], group: &[f64], out: &mut [f64]) {
        self.inner.outputs(&state[..self.inner.dim()], group, out)
    }

    fn constraint_forces(&self, t: f64, state: &[f64], group: &[f64], out: &mut [f64]) {
        self.inner.constraint_forces(t, &state[..self.inner.dim()], group, out)
    }
}

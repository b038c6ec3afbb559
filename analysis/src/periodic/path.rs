//! The motion in the plane along an orbit: the reduced state together with the group
//! coordinates, integrated from the reconstruction equations, and the model's outputs.
//!
//! The reduced orbit `xi(t)` does not contain the group coordinates `q_G` (position and heading
//! for the sleigh); they follow from `q_G' = h(xi, q_G)` (`Model::group_rates`). The skew
//! product `(xi, q_G)` is integrated as one system ([`crate::reconstruct::Reconstructed`]) with
//! the same DOP853 and its dense output at the sample times, and `Model::outputs` (e.g. the
//! contact point in the plane) is evaluated at each sample.

use super::error::OrbitError;
use crate::integrate::{Integrator, Options};
use crate::reconstruct::Reconstructed;
use sleigh_generated::{Locomotion, Model, ModelInfo, Parts};

/// A read-only view of a model, so that a borrowed model can be reconstructed without being
/// moved. The reconstruction only evaluates it; it never changes its parameters or parts, so
/// the two setters do nothing.
pub(crate) struct Borrowed<'a, M: Model + ?Sized>(pub &'a M);

impl<M: Model + ?Sized> Model for Borrowed<'_, M> {
    fn info(&self) -> &ModelInfo {
        self.0.info()
    }
    fn params(&self) -> &[f64] {
        self.0.params()
    }
    fn set_params(&mut self, _values: &[f64]) {}
    fn parts(&self) -> Parts {
        self.0.parts()
    }
    fn set_parts(&mut self, _parts: Parts) {}
    fn mass_matrix(&self, state: &[f64], out: &mut [f64]) {
        self.0.mass_matrix(state, out)
    }
    fn autonomous_force(&self, state: &[f64], out: &mut [f64]) {
        self.0.autonomous_force(state, out)
    }
    fn forcing(&self, t: f64, state: &[f64], out: &mut [f64]) {
        self.0.forcing(t, state, out)
    }
    fn rhs(&self, t: f64, state: &[f64], out: &mut [f64]) {
        self.0.rhs(t, state, out)
    }
    fn jacobian(&self, t: f64, state: &[f64], out: &mut [f64]) {
        self.0.jacobian(t, state, out)
    }
    fn rhs_and_jacobian(&self, t: f64, state: &[f64], rhs: &mut [f64], jac: &mut [f64]) {
        self.0.rhs_and_jacobian(t, state, rhs, jac)
    }
    fn param_jacobian(&self, t: f64, state: &[f64], out: &mut [f64]) {
        self.0.param_jacobian(t, state, out)
    }
    fn energy(&self, state: &[f64]) -> f64 {
        self.0.energy(state)
    }
    fn energy_at(&self, t: f64, state: &[f64]) -> f64 {
        self.0.energy_at(t, state)
    }
    fn energy_gradient(&self, state: &[f64], out: &mut [f64]) {
        self.0.energy_gradient(state, out)
    }
    fn energy_hessian(&self, state: &[f64], out: &mut [f64]) {
        self.0.energy_hessian(state, out)
    }
    fn power(&self, t: f64, state: &[f64]) -> f64 {
        self.0.power(t, state)
    }
    fn group_rates(&self, state: &[f64], group: &[f64], out: &mut [f64]) {
        self.0.group_rates(state, group, out)
    }
    fn group_rates_at(&self, t: f64, state: &[f64], group: &[f64], out: &mut [f64]) {
        self.0.group_rates_at(t, state, group, out)
    }
    fn outputs(&self, state: &[f64], group: &[f64], out: &mut [f64]) {
        self.0.outputs(state, group, out)
    }
    fn constraint_forces(&self, t: f64, state: &[f64], group: &[f64], out: &mut [f64]) {
        self.0.constraint_forces(t, state, group, out)
    }
}

/// A sampled motion with its group coordinates and outputs.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    /// The sample times.
    pub t: Vec<f64>,
    /// The reduced state at each time.
    pub state: Vec<Vec<f64>>,
    /// The group coordinates at each time (names: [`Path::group_names`]).
    pub group: Vec<Vec<f64>>,
    /// The model's outputs at each time (names: [`Path::output_names`]).
    pub outputs: Vec<Vec<f64>>,
    /// The names of the group coordinates (the model's `group_names`).
    pub group_names: Vec<String>,
    /// The names of the outputs (the model's `output_names`).
    pub output_names: Vec<String>,
}

impl Path {
    /// The point in the plane that `roles` names as the position (the model's own roles are
    /// [`ModelInfo::locomotion`]) at each sample; `None` when they name none, or outputs this
    /// path does not have.
    pub fn position(&self, roles: &Locomotion) -> Option<Vec<[f64; 2]>> {
        let [x, y] = roles.position.as_ref()?;
        let ix = self.output_names.iter().position(|s| s == x)?;
        let iy = self.output_names.iter().position(|s| s == y)?;
        Some(self.outputs.iter().map(|o| [o[ix], o[iy]]).collect())
    }
}

/// Integrate `(xi, q_G)` from `(t0, state0, group0)` over `duration` and sample it at
/// `samples + 1` equally spaced times (both ends included).
pub fn reconstruct_path<M: Model + ?Sized>(
    model: &M,
    state0: &[f64],
    group0: &[f64],
    t0: f64,
    duration: f64,
    samples: usize,
    options: &Options,
) -> Result<Path, OrbitError> {
    let n = model.dim();
    let info = model.info();
    let ng = info.group_names.len();
    if state0.len() != n || group0.len() != ng {
        return Err(OrbitError::invalid(format!(
            "the path needs {n} state and {ng} group values, got {} and {}",
            state0.len(),
            group0.len()
        )));
    }
    if !(duration.is_finite() && duration > 0.0 && t0.is_finite()) {
        return Err(OrbitError::invalid(format!(
            "the path duration must be positive and the start time finite (t0 = {t0}, duration = {duration})"
        )));
    }
    if samples == 0 || samples > 10_000_000 {
        return Err(OrbitError::invalid(
            "the number of path samples must be between 1 and 1e7",
        ));
    }
    let system = Reconstructed::new(Borrowed(model));
    let times: Vec<f64> = (0..=samples)
        .map(|k| {
            if k == samples {
                t0 + duration
            } else {
                t0 + duration * (k as f64 / samples as f64)
            }
        })
        .collect();
    let mut x0 = state0.to_vec();
    x0.extend_from_slice(group0);
    let nout = info.output_names.len();
    let mut path = Path {
        t: Vec::with_capacity(times.len()),
        state: Vec::with_capacity(times.len()),
        group: Vec::with_capacity(times.len()),
        outputs: Vec::with_capacity(times.len()),
        group_names: info.group_names.clone(),
        output_names: info.output_names.clone(),
    };
    let mut integrator = Integrator::for_model(&system);
    integrator
        .sample(&system, t0, &x0, &times, options, |t, x| {
            let mut out = vec![0.0; nout];
            system.outputs_at(x, &mut out);
            path.t.push(t);
            path.state.push(x[..n].to_vec());
            path.group.push(x[n..].to_vec());
            path.outputs.push(out);
        })
        .map_err(|error| OrbitError::Integration {
            context: "the reconstruction of the path in the plane".into(),
            error,
        })?;
    Ok(path)
}

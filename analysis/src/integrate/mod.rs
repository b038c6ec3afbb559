//! Integration of `x' = f(t, x)` (the reduced model's `N(x)^-1 (g(x) + f(t, x))`) by DOP853, with
//! variational equations on the same steps.
//!
//! # Method
//!
//! DOP853 ([`tableau`]) is the explicit Runge-Kutta pair of order 8 of Dormand and Prince, as
//! given by Hairer, Norsett and Wanner (*Solving ODEs I*, 2nd ed., II.10) and their code
//! `dop853.f`: twelve stages per step, the last evaluation of a step (`f(t + h, x_new)`) reused
//! as the first of the next (FSAL), a local error estimate from embedded fifth- and third-order
//! solutions that behaves like the error of the eighth-order one (`dop853`), the DOP853
//! step-size controller and Hairer's initial step (`control`), and a continuous extension of
//! order 7 from three extra stages (`dense`), used for output at given times (`sample`) and to
//! locate events (`events`).
//!
//! The error is measured on the state alone, component `i` against
//! `atol + rtol max(|x_i|, |x_new,i|)`, in the root-mean-square norm; a step is accepted when
//! the norm is at most 1, so the global error is roughly proportional to the tolerance.
//!
//! # Variational equations
//!
//! [`Integrator::flow_with_variations`] integrates, with the state,
//! `Phi' = J Phi` (`Phi(t0) = I`), optionally `S' = J S + df/dp_k` (`S(t0) = 0`), and the scalar
//! quadrature `tau' = tr J`. Their stages are evaluated at the stage states of the state, on the
//! steps chosen by the error of the state alone:
//!
//! ```text
//!     P_i = Phi + h sum_{j<i} a_ij L_j,   L_i = J(t + c_i h, y_i) P_i,   Phi_new = Phi + h sum_i b_i L_i.
//! ```
//!
//! Differentiating one Runge-Kutta step `x_new = x + h sum_i b_i k_i` with
//! `y_i = x + h sum_{j<i} a_ij k_j`, `k_i = f(t + c_i h, y_i)` with respect to `x` at fixed `h`
//! gives `dy_i/dx = I + h sum_j a_ij dk_j/dx` and `dk_i/dx = J(t + c_i h, y_i) dy_i/dx`: the same
//! recursion. So `Phi` is the exact Jacobian of the numerical flow map of the state for the steps
//! taken (to rounding), not an approximation of it, and Newton's method on a shooting function
//! built from that map sees its true derivative; likewise `S` with
//! `dk_i/dp = J_i dy_i/dp + df/dp(t + c_i h, y_i)`. This needs step sizes that do not depend on
//! `Phi`, hence the state-only error control. `det Phi = exp(tau)` (Liouville) then holds to the
//! accuracy of the integration, a check of the whole run.
//!
//! # Failures
//!
//! No input makes the integrator panic or loop forever: every run ends at its end time, at an
//! event, or with an [`IntegrationError`] that says what happened where and keeps the last good
//! time and state (step size underflow, non-finite values that smaller steps did not cure, the
//! step limit, or invalid input).
//!
//! # Example
//!
//! ```
//! use sleigh_analysis::integrate::{Integrator, Options};
//! # use sleigh_generated::{Model, ModelInfo, Parts};
//! # struct Decay(ModelInfo, Vec<f64>);
//! # impl Model for Decay {
//! #     fn info(&self) -> &ModelInfo { &self.0 }
//! #     fn params(&self) -> &[f64] { &self.1 }
//! #     fn set_params(&mut self, v: &[f64]) { self.1.copy_from_slice(v) }
//! #     fn parts(&self) -> Parts { Parts::ALL }
//! #     fn set_parts(&mut self, _: Parts) {}
//! #     fn mass_matrix(&self, _: &[f64], out: &mut [f64]) { out[0] = 1.0 }
//! #     fn autonomous_force(&self, x: &[f64], out: &mut [f64]) { out[0] = -self.1[0] * x[0] }
//! #     fn forcing(&self, _: f64, _: &[f64], out: &mut [f64]) { out[0] = 0.0 }
//! #     fn rhs(&self, _: f64, x: &[f64], out: &mut [f64]) { out[0] = -self.1[0] * x[0] }
//! #     fn jacobian(&self, _: f64, _: &[f64], out: &mut [f64]) { out[0] = -self.1[0] }
//! #     fn rhs_and_jacobian(&self, t: f64, x: &[f64], f: &mut [f64], j: &mut [f64]) {
//! #         self.rhs(t, x, f); self.jacobian(t, x, j)
//! #     }
//! #     fn param_jacobian(&self, _: f64, x: &[f64], out: &mut [f64]) { out[0] = -x[0] }
//! #     fn energy(&self, x: &[f64]) -> f64 { 0.5 * x[0] * x[0] }
//! #     fn power(&self, _: f64, x: &[f64]) -> f64 { -self.1[0] * x[0] * x[0] }
//! #     fn group_rates(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
//! #     fn outputs(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
//! # }
//! # let info = ModelInfo {
//! #     name: "decay".into(), description: String::new(), state_names: vec!["x".into()],
//! #     velocity_indices: vec![], parameter_names: vec!["k".into()], parameter_defaults: vec![1.0],
//! #     parameter_docs: vec![String::new()], group_names: vec![], output_names: vec![],
//! #     spec_hash: String::new(), ..Default::default()
//! # };
//! // x' = -k x with k = 1: x(1) = e^-1, dx(1)/dx0 = e^-1, dx(1)/dk = -e^-1.
//! let model = Decay(info, vec![1.0]);
//! let mut integrator = Integrator::for_model(&model);
//! let run = integrator.flow_with_variations(&model, 0.0, &[1.0], 1.0, &Options::default(), Some(0))?;
//! let e = (-1.0f64).exp();
//! assert!((run.x[0] - e).abs() < 1e-10);
//! assert!((run.phi[0] - e).abs() < 1e-10);
//! assert!((run.dxdp.as_ref().map_or(f64::NAN, |s| s[0]) + e).abs() < 1e-10);
//! assert!(run.liouville_defect().abs() < 1e-10);
//! # Ok::<(), sleigh_analysis::integrate::IntegrationError>(())
//! ```

mod control;
mod dense;
mod dop853;
mod driver;
mod error;
mod events;
mod integrator;
mod options;
mod sample;
pub mod tableau;
mod variational;

pub use error::{IntegrationError, NonFiniteQuantity};
pub use events::Crossing;
pub use integrator::{EventFlow, Flow, Integrator, VariationalFlow};
pub use options::{Options, Stats, StepControl, Tolerances};

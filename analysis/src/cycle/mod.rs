//! Cycles (isolated periodic orbits) of autonomous models: shooting with the period free and a
//! phase condition, Floquet multipliers with the trivial one identified, continuation in a
//! parameter with LP, BP, PD and NS points, and the start of a cycle branch at a Hopf point.
//!
//! # The mathematics
//!
//! A `T`-periodic solution of `x' = f(x; p)` is a zero of `x -> phi_T(x) - x` with `T` unknown;
//! every point of the cycle is one, so a phase condition picks one ([`shooting`]: the
//! Poincaré-type `f(x_ref) . (x_0 - x_ref) = 0`, through the guess for Newton, through the
//! previous point on a branch). Single and multiple shooting solve the same system, with the
//! monodromy `Phi` of the variational equations on the steps of the state, through
//! [`crate::periodic::Stroboscopic`] over the time `T/M` (the machinery of forced orbits with
//! the return time an unknown instead of `2 pi K / Omega`).
//!
//! `Phi f(x0) = f(x0)`: one multiplier is always 1 ([`floquet`](mod@floquet)). It is identified by its
//! eigenvector, reported with its distance from 1 (an accuracy diagnostic, beside the
//! Liouville defect `|det Phi exp(-int tr J) - 1|`), and left out of stability and of the test
//! functions `psi_PD = prod (mu_i + 1)` and `psi_NS = prod_(i<j) (mu_i mu_j - 1)` over the
//! other `n - 1` ([`problem`], [`branch`]). Folds and branch points are those of the
//! continuation engine ([`crate::continuation`]) on `(x_0, T, p)`.
//!
//! At a period doubling the cycles of twice the period are reached by branch switching
//! ([`switching`]).
//!
//! At a Hopf point of an equilibrium branch, the normal form gives the first cycle's
//! parameter, amplitude and period ([`hopf`]), from which the branch is continued.
//!
//! Conservative models have their cycles in families across the energy levels: those on one
//! level, by an unfolding parameter that makes the system regular, with their multipliers
//! restricted to the level ([`level`]).
//!
//! # Example: the Hopf normal form
//!
//! `x' = mu x - y + s x r^2`, `y' = x + mu y + s y r^2` has, for `mu s < 0`, the cycle
//! `r = sqrt(-mu/s)` of period `2 pi`, stable for `s < 0` (its non-trivial multiplier is
//! `exp(-4 pi mu)`, from `r' = mu r + s r^3` linearized at the cycle: `-2 mu`).
//!
//! ```
//! use sleigh_analysis::cycle::{CycleOptions, find_cycle};
//! # use sleigh_generated::{Model, ModelInfo, Parts};
//! # struct Hopf(ModelInfo, Vec<f64>);
//! # impl Model for Hopf {
//! #     fn info(&self) -> &ModelInfo { &self.0 }
//! #     fn params(&self) -> &[f64] { &self.1 }
//! #     fn set_params(&mut self, v: &[f64]) { self.1.copy_from_slice(v) }
//! #     fn parts(&self) -> Parts { Parts::ALL }
//! #     fn set_parts(&mut self, _: Parts) {}
//! #     fn mass_matrix(&self, _: &[f64], out: &mut [f64]) { out.copy_from_slice(&[1.0, 0.0, 0.0, 1.0]) }
//! #     fn autonomous_force(&self, x: &[f64], out: &mut [f64]) { self.rhs(0.0, x, out) }
//! #     fn forcing(&self, _: f64, _: &[f64], out: &mut [f64]) { out.fill(0.0) }
//! #     fn rhs(&self, _: f64, x: &[f64], out: &mut [f64]) {
//! #         let (mu, s) = (self.1[0], self.1[1]);
//! #         let r2 = x[0] * x[0] + x[1] * x[1];
//! #         out[0] = mu * x[0] - x[1] + s * x[0] * r2;
//! #         out[1] = x[0] + mu * x[1] + s * x[1] * r2;
//! #     }
//! #     fn jacobian(&self, _: f64, x: &[f64], j: &mut [f64]) {
//! #         let (mu, s) = (self.1[0], self.1[1]);
//! #         let r2 = x[0] * x[0] + x[1] * x[1];
//! #         j.copy_from_slice(&[mu + s * (r2 + 2.0 * x[0] * x[0]), -1.0 + 2.0 * s * x[0] * x[1],
//! #             1.0 + 2.0 * s * x[0] * x[1], mu + s * (r2 + 2.0 * x[1] * x[1])]);
//! #     }
//! #     fn rhs_and_jacobian(&self, t: f64, x: &[f64], f: &mut [f64], j: &mut [f64]) {
//! #         self.rhs(t, x, f); self.jacobian(t, x, j)
//! #     }
//! #     fn param_jacobian(&self, _: f64, x: &[f64], out: &mut [f64]) {
//! #         let r2 = x[0] * x[0] + x[1] * x[1];
//! #         out.copy_from_slice(&[x[0], x[0] * r2, x[1], x[1] * r2]);
//! #     }
//! #     fn energy(&self, x: &[f64]) -> f64 { 0.5 * (x[0] * x[0] + x[1] * x[1]) }
//! #     fn power(&self, t: f64, x: &[f64]) -> f64 { let mut f = [0.0; 2]; self.rhs(t, x, &mut f); x[0] * f[0] + x[1] * f[1] }
//! #     fn group_rates(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
//! #     fn outputs(&self, _: &[f64], _: &[f64], _: &mut [f64]) {}
//! # }
//! # let info = ModelInfo {
//! #     name: "hopf".into(), description: String::new(), state_names: vec!["x".into(), "y".into()],
//! #     velocity_indices: vec![], parameter_names: vec!["mu".into(), "s".into()],
//! #     parameter_defaults: vec![0.1, -1.0], parameter_docs: vec![String::new(); 2],
//! #     group_names: vec![], output_names: vec![], spec_hash: String::new(), ..Default::default()
//! # };
//! let (mu, s) = (0.1, -1.0);
//! let model = Hopf(info, vec![mu, s]);
//! let cycle = find_cycle(&model, &[0.2, 0.0], Some(6.0), &CycleOptions::default())?;
//! let r = cycle.state0[0].hypot(cycle.state0[1]);
//! assert!((r - (-mu / s).sqrt()).abs() < 1e-10);
//! assert!((cycle.period - 2.0 * std::f64::consts::PI).abs() < 1e-10);
//! let others = cycle.floquet.nontrivial();
//! assert!((others[0].re - (-4.0 * std::f64::consts::PI * mu).exp()).abs() < 1e-9);
//! assert!(cycle.stable() && cycle.floquet.trivial_defect < 1e-9);
//! # Ok::<(), sleigh_analysis::periodic::OrbitError>(())
//! ```

pub mod branch;
pub mod floquet;
pub mod hopf;
pub mod level;
pub mod options;
pub mod problem;
pub mod shooting;
pub mod switching;

pub use branch::{CycleBranch, CycleContinuationOptions, CyclePoint, CycleSpecialPoint, continue_cycle};
pub use floquet::CycleFloquet;
pub use hopf::{HopfCycle, HopfPoint, cycle_from_hopf};
pub use options::CycleOptions;
pub use problem::CycleProblem;
pub use shooting::{Cycle, find_cycle};
pub use switching::{continue_period_doubled_cycle, switch_at_period_doubling};

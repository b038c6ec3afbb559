//! Dynamics of reduced constrained mechanical models `N(xi) xi' = g(xi) + f(t, xi)`, generic
//! over the runtime contract [`sleigh_generated::Model`] (generated and interpreted models alike).
//!
//! - [`integrate`]: DOP853 with dense output, event location, and variational equations
//!   (monodromy, parameter sensitivity, Liouville trace) on the same steps as the state: the
//!   basis of stroboscopic shooting, Floquet multipliers and continuation.
//! - [`linalg`]: dense linear algebra on row-major slices (LU with a condition estimate,
//!   eigenvalues by the real Schur form of faer or, for small matrices, a Francis iteration of
//!   our own, bases of kernels for restrictions to an energy level).
//! - [`newton`]: damped Newton for `F(x) = 0` with convergence reports, and a bracketing scalar
//!   root finder.
//! - [`continuation`]: the pseudo-arclength engine for branches `H(y) = 0`, with detection and
//!   location of folds, branch points and problem-defined special points.
//! - [`equilibria`]: equilibria of the conservative part of a model on an energy level (a
//!   systematic search), their stability restricted to the level, their families in a parameter
//!   or in the energy.
//! - [`steady`]: equilibria of the full right-hand side of any model: Newton from a guess,
//!   stability from the whole spectrum, continuation in a parameter with LP, BP and Hopf points
//!   (told apart from neutral saddles) and the first Lyapunov coefficient at each Hopf point.
//! - [`normal_form`]: the cubic normal-form coefficient at a critical complex pair, shared by
//!   Hopf points of equilibria and Neimark-Sacker points of orbits.
//! - [`periodic`]: periodic orbits of the forced system as fixed points of the stroboscopic map
//!   (single and multiple shooting), Floquet multipliers, continuation with LP, PD, NS and BP
//!   points, switching at a flip, curves of LP, PD and NS points in two parameters, summaries.
//! - [`cycle`]: cycles of autonomous models: shooting with the period free and a phase
//!   condition, Floquet multipliers with the trivial one identified, continuation with LP, BP,
//!   PD and NS points, and the start of a cycle branch at a Hopf point.
//! - [`lyapunov`]: the Lyapunov spectrum of any trajectory by QR re-orthonormalisation of the
//!   variational equations, with its running convergence and the Liouville check of its sum.
//! - [`ode`]: a plain ODE `x' = f(t, x; p)` written as Rust closures, as a model: the whole
//!   analysis without implementing the model trait by hand (Jacobians by differences unless given).
//! - [`parameter`]: model parameters by name, the one lookup behind every function that takes
//!   a parameter name.
//! - [`reconstruct`]: the reduced state together with the group coordinates, as a model of its
//!   own, for the path in the plane.
//!
//! The user documentation (docs/ of the repository) shows these from the command line;
//! `examples/` in the repository uses them from Rust.
//!
//! # Example
//!
//! `examples/forced_oscillator.rs` of this crate (`cargo run --release -p sleigh-analysis
//! --example forced_oscillator`): a forced linear oscillator written as a closure, its orbit, its
//! multipliers and, unforced, its equilibrium, against their closed forms.
//!
//! ```
#![doc = include_str!("../examples/forced_oscillator.rs")]
//! ```

pub mod integrate;

pub mod continuation;
pub mod cycle;
pub mod equilibria;
pub mod linalg;
pub mod lyapunov;
pub mod newton;
pub mod normal_form;
pub mod ode;
pub mod parameter;
pub mod periodic;
pub mod reconstruct;
pub mod steady;

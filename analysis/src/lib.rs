//! Dynamics of reduced constrained mechanical models `N(xi) xi' = g(xi) + f(t, xi)`, generic
//! over the runtime contract [`sleigh_generated::Model`] (generated and interpreted models alike).
//!
//! - [`integrate`]: DOP853 with dense output, event location, and variational equations
//!   (monodromy, parameter sensitivity, Liouville trace) on the same steps as the state: the
//!   basis of stroboscopic shooting, Floquet multipliers and continuation.

pub mod integrate;

pub mod continuation;
pub mod equilibria;
pub mod linalg;
pub mod newton;
pub mod periodic;
pub mod reconstruct;

//! The runtime contract of a reduced constrained mechanical model.
//!
//! A model is the reduced system
//!
//! ```text
//!     N(xi) xi' = g(xi) + f(t, xi)
//! ```
//!
//! where `xi` is the reduced state (quasi-velocities and shape variables), `N` the
//! (symmetric, block-diagonal) reduced mass matrix, `g` the autonomous generalized force
//! (conservative + dissipative + autonomous applied parts) and `f` the part of the applied
//! forces that depends explicitly on time. Everything the analysis crate does is generic over
//! [`Model`], which both the build-time generated models and the run-time interpreter implement.
//!
//! Layout conventions shared by every method:
//! - matrices are row-major slices, `m[i * cols + j]`;
//! - `jacobian` is `d rhs_i / d xi_j` (dim x dim), `param_jacobian` is `d rhs_i / d p_k`
//!   (dim x parameter count);
//! - `energy_hessian` is `d^2 E / d xi_i d xi_j` (dim x dim);
//! - `group` is the vector of group (symmetry) coordinates, in the order of
//!   [`ModelInfo::group_names`].

pub mod assemble;
pub mod difference;
pub mod linalg;
mod model;
pub mod scalar;
pub mod structured;

pub use model::{Locomotion, Model, ModelInfo, Parts, Symmetry};

/// A state slice as a fixed-size array, for generated code.
///
/// # Panics
/// When `s` is shorter than `N`: a caller passing a slice of the wrong size breaks the
/// contract of [`Model`] (the command line checks every user-given state length first).
#[inline(always)]
pub fn fixed<const N: usize>(s: &[f64]) -> &[f64; N] {
    match s.first_chunk::<N>() {
        Some(x) => x,
        None => panic!("slice of length {} where the model needs {}", s.len(), N),
    }
}

//! Stability of an equilibrium of the conservative part, on its energy level.
//!
//! Differentiating the identity `grad E(xi) . rhs(xi) = 0` (energy is conserved) at an
//! equilibrium (`rhs = 0`) gives `grad E^T J = 0`: `J = d rhs / d xi` maps `R^n` into the tangent
//! space of the level, `ker grad E^T`. With `Q` an orthonormal basis of it
//! ([`crate::linalg::null_space_of_row`]) and `n = grad E / |grad E|`, `J` in the basis `[Q n]`
//! is block upper triangular with blocks `Q^T J Q` and `n^T J n = 0`: the spectrum of `J` is
//! that of the restriction `Q^T J Q` (`n - 1` eigenvalues) plus the trivial zero of the family
//! direction. The restricted eigenvalues are computed directly, so a restricted eigenvalue near
//! zero (at a fold) is never confused with the trivial one.
//!
//! Nonholonomic systems need not preserve volume, so these eigenvalues can have negative real
//! parts without any damping: an equilibrium is *stable* (asymptotically, on its level) when
//! every restricted real part is below `-tol max(1, max |lambda|)`, *unstable* when one is above
//! `+tol max(1, max |lambda|)`, and *neutral* otherwise.

use crate::linalg::c64;
use crate::linalg::{LinalgError, eigenvalues, null_space_of_row};

/// Stability class of an equilibrium on its energy level.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StabilityKind {
    /// Every restricted real part below `-tol max(1, max |lambda|)`: asymptotically stable on the
    /// level.
    Stable,
    /// Neither stable nor unstable: the largest real part lies within the tolerance band around
    /// zero (a centre, or a point at a fold or a Hopf point).
    Neutral,
    /// Some restricted real part above `+tol max(1, max |lambda|)`.
    Unstable,
}

impl StabilityKind {
    /// The word the command line prints and its JSON holds: `"stable"`, `"neutral"` or
    /// `"unstable"`.
    pub fn label(&self) -> &'static str {
        match self {
            StabilityKind::Stable => "stable",
            StabilityKind::Neutral => "neutral",
            StabilityKind::Unstable => "unstable",
        }
    }
}

/// The eigenvalues of `J` (row-major `n x n`) restricted to `ker grad^T`, sorted by decreasing
/// real part.
pub fn restricted_eigenvalues(jac: &[f64], grad: &[f64]) -> Result<Vec<c64>, LinalgError> {
    let rc = null_space_of_row(grad)?;
    let restricted = rc.restrict(jac)?;
    eigenvalues(&restricted, grad.len() - 1)
}

/// Classify restricted eigenvalues with relative tolerance `tol` (see the module doc).
pub fn classify(eigenvalues: &[c64], tol: f64) -> StabilityKind {
    let scale = eigenvalues.iter().map(|l| l.norm()).fold(1.0, f64::max);
    let threshold = tol * scale;
    if eigenvalues.iter().all(|l| l.re < -threshold) {
        StabilityKind::Stable
    } else if eigenvalues.iter().any(|l| l.re > threshold) {
        StabilityKind::Unstable
    } else {
        StabilityKind::Neutral
    }
}

/// `prod_(i<j) (lambda_i + lambda_j)`: real for a real matrix, zero exactly when two eigenvalues
/// sum to zero, i.e. at a Hopf point (a pair `+- i w` on the imaginary axis) or a neutral
/// saddle (`+- r`). The bialternate-product test of Hopf bifurcations.
pub fn hopf_test(eigenvalues: &[c64]) -> f64 {
    let (mut re, mut im) = (1.0, 0.0);
    for i in 0..eigenvalues.len() {
        for j in i + 1..eigenvalues.len() {
            let (a, b) = (
                eigenvalues[i].re + eigenvalues[j].re,
                eigenvalues[i].im + eigenvalues[j].im,
            );
            let r = re * a - im * b;
            im = re * b + im * a;
            re = r;
        }
    }
    re
}

//! The stability of an equilibrium from the whole spectrum of its Jacobian.
//!
//! An eigenvalue counts as on the imaginary axis when `|Re lambda| <= tol max(1, max |lambda|)`
//! (the spectral scale makes the tolerance relative); the others are in the left or the right
//! half plane. The kinds: every eigenvalue on the left is a *stable node* (all real) or a *stable
//! focus* (a complex pair among them); every one on the right an *unstable node* or *unstable
//! focus*; some on each side and none on the axis a *saddle*; any on the axis makes the
//! equilibrium *non-hyperbolic* (linearly neutral) when none is on the right, *unstable*
//! otherwise (a right eigenvalue makes it unstable whatever the axis holds).

use crate::linalg::c64;
use crate::linalg::{LinalgError, eigenvalues};

/// The class of an equilibrium from its spectrum (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SteadyKind {
    /// Every eigenvalue in the left half plane, all real.
    StableNode,
    /// Every eigenvalue in the left half plane, a complex pair among them.
    StableFocus,
    /// Eigenvalues in both half planes, none on the axis.
    Saddle,
    /// Every eigenvalue in the right half plane, all real.
    UnstableNode,
    /// Every eigenvalue in the right half plane, a complex pair among them.
    UnstableFocus,
    /// Eigenvalues on the axis and on the right.
    Unstable,
    /// Eigenvalues on the axis, none on the right.
    NonHyperbolic,
}

impl SteadyKind {
    /// The words of the command line and its JSON: `"stable node"`, `"saddle"`, `"non-hyperbolic"`, ...
    pub fn label(&self) -> &'static str {
        match self {
            SteadyKind::StableNode => "stable node",
            SteadyKind::StableFocus => "stable focus",
            SteadyKind::Saddle => "saddle",
            SteadyKind::UnstableNode => "unstable node",
            SteadyKind::UnstableFocus => "unstable focus",
            SteadyKind::Unstable => "unstable",
            SteadyKind::NonHyperbolic => "non-hyperbolic",
        }
    }

    /// Asymptotically stable: every eigenvalue in the left half plane.
    pub fn is_stable(&self) -> bool {
        matches!(self, SteadyKind::StableNode | SteadyKind::StableFocus)
    }
}

/// The spectrum of an equilibrium and its class.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    /// `(re, im)`, by decreasing real part, then decreasing imaginary part.
    pub eigenvalues: Vec<c64>,
    /// Eigenvalues in the left half plane.
    pub left: usize,
    /// Eigenvalues on the imaginary axis (within the tolerance).
    pub axis: usize,
    /// Eigenvalues in the right half plane.
    pub right: usize,
    /// The class of the equilibrium from the counts (see the module doc).
    pub kind: SteadyKind,
}

impl Spectrum {
    /// Classify sorted eigenvalues with the relative tolerance `tol`.
    pub fn classify(eigenvalues: Vec<c64>, tol: f64) -> Spectrum {
        let scale = eigenvalues.iter().map(|l| l.norm()).fold(1.0, f64::max);
        let threshold = tol * scale;
        let left = eigenvalues.iter().filter(|l| l.re < -threshold).count();
        let right = eigenvalues.iter().filter(|l| l.re > threshold).count();
        let axis = eigenvalues.len() - left - right;
        let complex = eigenvalues.iter().any(|l| l.im != 0.0);
        let kind = match (left, axis, right) {
            (_, 0, 0) if complex => SteadyKind::StableFocus,
            (_, 0, 0) => SteadyKind::StableNode,
            (0, 0, _) if complex => SteadyKind::UnstableFocus,
            (0, 0, _) => SteadyKind::UnstableNode,
            (_, 0, _) => SteadyKind::Saddle,
            (_, _, 0) => SteadyKind::NonHyperbolic,
            _ => SteadyKind::Unstable,
        };
        Spectrum {
            eigenvalues,
            left,
            axis,
            right,
            kind,
        }
    }

    /// The spectrum of the row-major `n x n` Jacobian `jac`.
    pub fn of_jacobian(jac: &[f64], n: usize, tol: f64) -> Result<Spectrum, LinalgError> {
        Ok(Spectrum::classify(eigenvalues(jac, n)?, tol))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_from_the_half_planes() {
        let kind = |ev: &[c64]| Spectrum::classify(ev.to_vec(), 1e-8).kind;
        assert_eq!(
            kind(&[c64::new(-1.0, 0.0), c64::new(-2.0, 0.0)]),
            SteadyKind::StableNode
        );
        assert_eq!(
            kind(&[c64::new(-1.0, 2.0), c64::new(-1.0, -2.0)]),
            SteadyKind::StableFocus
        );
        assert_eq!(kind(&[c64::new(1.0, 0.0), c64::new(-2.0, 0.0)]), SteadyKind::Saddle);
        assert_eq!(
            kind(&[c64::new(1.0, 2.0), c64::new(1.0, -2.0)]),
            SteadyKind::UnstableFocus
        );
        assert_eq!(
            kind(&[c64::new(3.0, 0.0), c64::new(1.0, 0.0)]),
            SteadyKind::UnstableNode
        );
        assert_eq!(
            kind(&[c64::new(0.0, 1.0), c64::new(0.0, -1.0), c64::new(-1.0, 0.0)]),
            SteadyKind::NonHyperbolic
        );
        assert_eq!(kind(&[c64::new(1.0, 0.0), c64::new(0.0, 0.0)]), SteadyKind::Unstable);
        let s = Spectrum::classify(
            vec![
                c64::new(2.0, 0.0),
                c64::new(1e-12, 1.0),
                c64::new(1e-12, -1.0),
                c64::new(-3.0, 0.0),
            ],
            1e-8,
        );
        assert_eq!((s.left, s.axis, s.right), (1, 2, 1));
    }
}

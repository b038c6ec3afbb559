//! Floquet multipliers of a periodic orbit, with accuracy diagnostics.
//!
//! The multipliers `mu_i` are the eigenvalues of the monodromy matrix `Phi = dP/dx` at the
//! fixed point (faer's real Schur form, [`crate::linalg::eigenvalues`]). The orbit is
//! (linearly, asymptotically) stable when every `|mu_i| < 1`. For a forced system none of them
//! is trivially 1.
//!
//! Two diagnostics come with every result, because multipliers that change with a mesh or
//! tolerance setting, silently, are the complaint users have about the incumbents:
//!
//! - the Liouville defect `|det Phi exp(-int tr J dt) - 1|`: `det Phi = prod mu_i` must equal
//!   `exp` of the integral of the divergence over the period (Liouville's formula); the two
//!   sides come from different computations (the matrix ODE and a scalar quadrature on the same
//!   steps), so their agreement measures the accuracy of the variational integration. It is
//!   relative, hence strict: a strongly contracting orbit (the sleigh's smallest multiplier is
//!   `5e-8`) has a determinant of that size, and the relative error of its tiny multiplier,
//!   which does not matter for stability, dominates it. The absolute form
//!   `|det Phi - exp(int tr J dt)|` is reported beside it. The accuracy limit
//!   ([`super::OrbitOptions::liouville_limit`]) applies to the smaller of the two,
//!   `|det Phi - exp(int tr J)| / max(1, exp(int tr J))` ([`checked_liouville_defect`]):
//!   relative for an expanding or neutral orbit, whose multipliers' errors scale with their
//!   size, absolute for a contracting one, where an error `delta` in `det Phi` is an error of
//!   about `delta` in the smallest multipliers (the others being of order one) and so bounds
//!   how far those can be from where the stability verdict is made;
//! - the spread `max |mu| / min |mu|`: single shooting solves with `Phi - I` and integrates
//!   over the whole period, so a perturbation along the most expanding direction is amplified
//!   by `max |mu|` while the most contracting one is resolved only to `eps max |mu|`; above
//!   [`super::OrbitOptions::spread_limit`] (default `1e8`) the small multipliers have few
//!   correct digits and multiple shooting ([`super::multiple`]) is the better method. A warning
//!   says so.
//!
//! Multipliers are listed by decreasing modulus; a conjugate pair has its positive imaginary
//! part first.

use super::error::OrbitError;
use crate::linalg::{c64, eigenvalues};
use std::cmp::Ordering;

/// Floquet multipliers and their diagnostics.
#[derive(Clone, Debug, PartialEq)]
pub struct Floquet {
    /// The multipliers, by decreasing modulus.
    pub multipliers: Vec<c64>,
    /// Every `|mu| < 1`.
    pub stable: bool,
    /// `|det Phi exp(-int tr J) - 1|`.
    pub liouville_defect: f64,
    /// `|det Phi - exp(int tr J)|`, the same agreement in absolute terms.
    pub liouville_defect_absolute: f64,
    /// `max |mu| / min |mu|` (infinite when a multiplier is zero).
    pub spread: f64,
    /// Accuracy warnings (empty when the result is trustworthy).
    pub warnings: Vec<String>,
}

/// Decreasing modulus, then decreasing imaginary part.
fn multiplier_order(a: &c64, b: &c64) -> Ordering {
    b.norm()
        .total_cmp(&a.norm())
        .then(b.im.total_cmp(&a.im))
        .then(b.re.total_cmp(&a.re))
}

/// The multipliers of the row-major `n x n` monodromy `phi`, with the (relative) Liouville
/// defect and the trace integral of its run and the warnings for `spread_limit` and
/// `liouville_limit`.
pub fn floquet(
    phi: &[f64],
    n: usize,
    liouville_defect: f64,
    trace_integral: f64,
    spread_limit: f64,
    liouville_limit: f64,
) -> Result<Floquet, OrbitError> {
    let mut multipliers = eigenvalues(phi, n).map_err(|error| OrbitError::Linalg {
        context: "Floquet multipliers (eigenvalues of the monodromy)".into(),
        error,
    })?;
    multipliers.sort_by(multiplier_order);
    let moduli: Vec<f64> = multipliers.iter().map(|m| m.norm()).collect();
    let max = moduli.iter().copied().fold(0.0, f64::max);
    let min = moduli.iter().copied().fold(f64::INFINITY, f64::min);
    let spread = if n == 0 {
        1.0
    } else if min > 0.0 {
        max / min
    } else {
        f64::INFINITY
    };
    let stable = moduli.iter().all(|&m| m < 1.0);
    let mut warnings = Vec::new();
    if spread > spread_limit {
        warnings.push(format!(
            "the multiplier moduli span a factor {spread:.2e} (> {spread_limit:.0e}): single shooting \
             resolves the smallest multipliers poorly; use multiple shooting for accurate small multipliers"
        ));
    }
    let checked = checked_liouville_defect(liouville_defect, trace_integral);
    if checked.is_nan() || checked > liouville_limit {
        warnings.push(format!(
            "Liouville defect {checked:.2e} (> {liouville_limit:.0e}; relative {liouville_defect:.2e}): \
             the monodromy is inaccurate; tighten the integration tolerance"
        ));
    }
    Ok(Floquet {
        multipliers,
        stable,
        liouville_defect,
        liouville_defect_absolute: liouville_defect * trace_integral.exp(),
        spread,
        warnings,
    })
}

/// The squares of `multipliers`, in the order of [`floquet()`] (decreasing modulus, then
/// decreasing imaginary part): the multipliers of `P^2` from those of `P`, or of `P = G^2`
/// from the eigenvalues of `DG`.
pub(crate) fn squares(multipliers: &[c64]) -> Vec<c64> {
    // (+ 0.0 makes the imaginary part of a squared real multiplier +0, not -0.)
    let mut squared: Vec<c64> = multipliers
        .iter()
        .map(|m| {
            let square = m * m;
            c64::new(square.re, square.im + 0.0)
        })
        .collect();
    squared.sort_by(multiplier_order);
    squared
}

/// The Liouville defect that accuracy limits apply to: the relative defect times
/// `min(1, exp(int tr J))`, i.e. the smaller of the relative and the absolute one (see the
/// module doc). An unknown (NaN) trace integral leaves the relative defect.
pub fn checked_liouville_defect(relative: f64, trace_integral: f64) -> f64 {
    relative * trace_integral.exp().min(1.0)
}

impl Floquet {
    /// `|mu_i|`, in the order of [`Floquet::multipliers`].
    pub fn moduli(&self) -> Vec<f64> {
        self.multipliers.iter().map(|m| m.norm()).collect()
    }

    /// The multipliers as `[re, im]` pairs (the layout of the command line's JSON).
    pub fn pairs(&self) -> Vec<[f64; 2]> {
        crate::linalg::pairs(&self.multipliers)
    }
}

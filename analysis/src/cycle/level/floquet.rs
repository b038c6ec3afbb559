//! Floquet multipliers of a cycle on an energy level, restricted to the level.
//!
//! Differentiating `E(phi_T(x)) = E(x)` at the cycle point `x_0 = phi_T(x_0)` gives
//! `grad E^T Phi = grad E^T`: the row `grad E` is a left eigenvector of the monodromy for the
//! multiplier 1, and `Phi` maps the tangent space of the level, `ker grad E^T`, into itself.
//! With `Q` an orthonormal basis of that space and `n = grad E / |grad E|`
//! ([`crate::linalg::null_space_of_row`]), `Phi` in the basis `[Q n]` is block upper triangular,
//!
//! ```text
//!     [ Q^T Phi Q   Q^T Phi n ]
//!     [ 0           n^T Phi n ]      n^T Phi n = 1,
//! ```
//!
//! so the spectrum of `Phi` is that of the restriction `Q^T Phi Q` (`n - 1` multipliers) plus
//! the multiplier across the levels, `n^T Phi n`. The restriction still has the multiplier 1
//! along the flow (`f(x_0)` lies on the level: `grad E . f = 0`), identified as for any cycle
//! ([`crate::cycle::CycleFloquet`]); the other `n - 2` are the *restricted* multipliers, which
//! decide the stability on the level and the PD and NS points of a family. Computing them from
//! the restriction keeps the two unit multipliers apart: in the full `Phi` they form a Jordan
//! block (the family's derivative in the energy is a generalized eigenvector), whose
//! eigenvalues rounding perturbs by `sqrt(eps)`.
//!
//! Two accuracy diagnostics, both zero for an exact cycle and monodromy: `|mu_flow - 1|` and
//! `|n^T Phi n - 1|` (Muñoz-Almaraz, Freire, Galán, Doedel, Vanderbauwhede, *Continuation of
//! periodic orbits in conservative and Hamiltonian systems*, Physica D 181 (2003) 1-38, sec. 2).

use crate::cycle::floquet::{CycleFloquet, cycle_floquet};
use crate::equilibria::StabilityKind;
use crate::linalg::{c64, null_space_of_row};
use crate::periodic::{OrbitError, OrbitOptions};

/// The multipliers of a cycle on its energy level.
#[derive(Clone, Debug, PartialEq)]
pub struct LevelFloquet {
    /// The `n - 1` multipliers of `Q^T Phi Q`, the flow's trivial one identified; its
    /// `nontrivial()` are the `n - 2` restricted multipliers.
    pub restricted: CycleFloquet,
    /// `n^T Phi n`, the multiplier across the levels (1 for an exact cycle).
    pub level_multiplier: f64,
    /// `|n^T Phi n - 1|`.
    pub level_defect: f64,
    /// From the restricted multipliers, with the tolerance [`NEUTRAL_BAND`]: `Stable` when every
    /// modulus is below `1 - band`, `Unstable` when one is above `1 + band`, else `Neutral` (a
    /// Hamiltonian system's multipliers lie on the unit circle).
    pub stability: StabilityKind,
}

/// The half-width of the band around `|mu| = 1` judged neutral: about the accuracy of the
/// multipliers at the default tolerances.
pub const NEUTRAL_BAND: f64 = 1e-6;

impl LevelFloquet {
    /// The `n - 2` restricted multipliers.
    pub fn nontrivial(&self) -> Vec<c64> {
        self.restricted.nontrivial()
    }
}

/// The restricted analysis of the monodromy `phi` (row-major `n x n`) at a point where the field
/// is `f0` and the energy gradient `grad`, with the Liouville defect and trace integral of its
/// run.
pub(crate) fn level_floquet(
    phi: &[f64],
    f0: &[f64],
    grad: &[f64],
    liouville_defect: f64,
    trace_integral: f64,
    orbit: &OrbitOptions,
) -> Result<LevelFloquet, OrbitError> {
    let n = f0.len();
    let linalg = |context: &str| {
        let context = context.to_string();
        move |error| OrbitError::Linalg { context, error }
    };
    let rc = null_space_of_row(grad).map_err(linalg("the tangent space of the energy level (grad E = 0?)"))?;
    let restricted = rc
        .restrict(phi)
        .map_err(linalg("the monodromy restricted to the level"))?;
    let flow = rc.project(f0).map_err(linalg("the field on the level"))?;
    let restricted = cycle_floquet(&restricted, n - 1, &flow, liouville_defect, trace_integral, orbit)?;
    let nu = &rc.normal;
    let level_multiplier: f64 = (0..n)
        .map(|i| nu[i] * (0..n).map(|j| phi[i * n + j] * nu[j]).sum::<f64>())
        .sum();
    let moduli: Vec<f64> = restricted.nontrivial().iter().map(|m| m.norm()).collect();
    let stability = if moduli.iter().any(|&m| !(m <= 1.0 + NEUTRAL_BAND)) {
        StabilityKind::Unstable
    } else if !moduli.is_empty() && moduli.iter().all(|&m| m < 1.0 - NEUTRAL_BAND) {
        StabilityKind::Stable
    } else {
        StabilityKind::Neutral
    };
    Ok(LevelFloquet {
        restricted,
        level_multiplier,
        level_defect: (level_multiplier - 1.0).abs(),
        stability,
    })
}

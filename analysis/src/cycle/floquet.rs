//! Floquet multipliers of a cycle of an autonomous system, with its trivial multiplier.
//!
//! Differentiating `x(t + s)` (a solution for every shift `s`) at `s = 0` gives
//! `Phi(T) f(x0) = f(x(T)) = f(x0)`: the vector field at the cycle is an eigenvector of the
//! monodromy for the eigenvalue 1, whatever the stability (Kuznetsov, *Elements of Applied
//! Bifurcation Theory*, 3rd ed., sec. 1.5). That trivial multiplier says nothing about
//! stability or bifurcations: the cycle is stable when the other `n - 1` have `|mu| < 1`, and
//! the test functions of [`test_values`](crate::periodic::test_values) are taken over those `n - 1` only.
//!
//! The trivial multiplier is identified as the real one nearest the Rayleigh quotient
//! `rho = f . Phi f / f . f` of `f(x0)` (not merely the one nearest 1, which near a fold or a
//! branch point is ambiguous: there a second multiplier approaches 1). Two diagnostics go with
//! it, beside the Liouville defect of [`floquet`](fn@crate::periodic::floquet):
//! `|mu_trivial - 1|`, zero for an exact cycle and an exact monodromy, so of the order of the
//! shooting residual and the integration error; and `|Phi f - f| / |f|`, how far `f(x0)` is
//! from being its eigenvector.

use crate::linalg::c64;
use crate::periodic::{Floquet, OrbitError, floquet};

/// The multipliers of a cycle, the trivial one identified.
#[derive(Clone, Debug, PartialEq)]
pub struct CycleFloquet {
    /// Every multiplier (the trivial one included) with the diagnostics of the monodromy;
    /// `floquet.stable` judges the non-trivial ones only.
    pub floquet: Floquet,
    /// Index of the trivial multiplier in `floquet.multipliers`.
    pub trivial: usize,
    /// `|mu_trivial - 1|`.
    pub trivial_defect: f64,
    /// `|Phi f(x0) - f(x0)| / |f(x0)|` (Euclidean).
    pub eigenvector_defect: f64,
}

/// `|mu_trivial - 1|` above which a warning says the cycle is inaccurate.
const TRIVIAL_LIMIT: f64 = 1e-6;

impl CycleFloquet {
    /// The `n - 1` non-trivial multipliers, in the order of [`Floquet::multipliers`].
    pub fn nontrivial(&self) -> Vec<c64> {
        let m = &self.floquet.multipliers;
        m.iter()
            .enumerate()
            .filter(|&(i, _)| i != self.trivial)
            .map(|(_, &v)| v)
            .collect()
    }
}

/// The multipliers of the monodromy `phi` (row-major `n x n`) of a cycle through a point where
/// the vector field is `f0`, with the Liouville defect and trace integral of its run.
pub(crate) fn cycle_floquet(
    phi: &[f64],
    n: usize,
    f0: &[f64],
    liouville_defect: f64,
    trace_integral: f64,
    orbit: &crate::periodic::OrbitOptions,
) -> Result<CycleFloquet, OrbitError> {
    let mut fl = floquet(
        phi,
        n,
        liouville_defect,
        trace_integral,
        orbit.spread_limit,
        orbit.liouville_limit,
    )?;
    let pf: Vec<f64> = (0..n).map(|i| (0..n).map(|j| phi[i * n + j] * f0[j]).sum()).collect();
    let ff: f64 = f0.iter().map(|v| v * v).sum();
    let rho = pf.iter().zip(f0).map(|(a, b)| a * b).sum::<f64>() / ff;
    let eigenvector_defect = pf.iter().zip(f0).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt() / ff.sqrt();
    let distance = |m: &c64| (m - rho).norm();
    let trivial = (0..fl.multipliers.len())
        .min_by(|&a, &b| distance(&fl.multipliers[a]).total_cmp(&distance(&fl.multipliers[b])))
        .ok_or_else(|| OrbitError::invalid("a cycle needs a state of dimension at least 1"))?;
    let mu = fl.multipliers[trivial];
    let trivial_defect = (mu - 1.0).norm();
    fl.stable = fl
        .multipliers
        .iter()
        .enumerate()
        .all(|(i, m)| i == trivial || m.norm() < 1.0);
    if !(trivial_defect <= TRIVIAL_LIMIT) {
        fl.warnings.push(format!(
            "the trivial multiplier is {:.6}{:+.6}i, {trivial_defect:.2e} from 1 (> {TRIVIAL_LIMIT:.0e}): the \
             cycle or its monodromy is inaccurate; tighten the integration tolerance",
            mu.re, mu.im
        ));
    }
    Ok(CycleFloquet {
        floquet: fl,
        trivial,
        trivial_defect,
        eigenvector_defect,
    })
}

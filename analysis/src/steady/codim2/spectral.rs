//! The test functions of the zero-Hopf and Hopf-Hopf points, and `kappa` of Hopf curves, from
//! the spectrum of `J`.
//!
//! Each is a symmetric function of the eigenvalues outside the critical set (the zero
//! eigenvalue of a fold, the pair `+- i omega` of a Hopf point), hence real and continuous
//! where that set stays apart from the rest:
//!
//! - on a fold curve, `prod_(i<j) (lambda_i + lambda_j)` over the other eigenvalues vanishes
//!   where two of them sum to zero: a pair `+- i omega` (ZH) or a real pair `+- a` (a neutral
//!   saddle, no bifurcation, told apart at the located point by [`axis_pair`]); it does not
//!   vanish at a Bogdanov-Takens point (the second zero eigenvalue alone sums to zero with none);
//! - on a Hopf curve, `prod lambda_k` over the others vanishes where one of them is zero (ZH),
//!   and `prod_(i<j) (lambda_i + lambda_j)` over the others where a second pair sums to zero
//!   (HH, or a neutral saddle);
//! - `kappa = lambda_i lambda_j` of the critical pair is `omega^2` at a Hopf point and `-a^2` at
//!   the neutral saddle `+- a` the Hopf curve becomes beyond a Bogdanov-Takens point, where
//!   `kappa = 0`.
//!
//! Every factor is divided by `2 max(1, max |lambda|)` (at most 1 in modulus), so the products
//! cannot overflow; the divisor is positive, so the signs and zeros are those of the products.

use super::kind::{SteadyCurveKind, SteadyCurveSpecialKind};
use crate::linalg::c64;
use crate::steady::hopf::{PairKind, critical_pair_kind};

fn scale(eigenvalues: &[c64]) -> f64 {
    2.0 * eigenvalues.iter().map(|l| l.norm()).fold(1.0, f64::max)
}

fn others(eigenvalues: &[c64], critical: &[usize]) -> Vec<c64> {
    (0..eigenvalues.len())
        .filter(|k| !critical.contains(k))
        .map(|k| eigenvalues[k])
        .collect()
}

/// The index of the eigenvalue nearest zero (the fold's).
pub fn nearest_zero(eigenvalues: &[c64]) -> Vec<usize> {
    (0..eigenvalues.len())
        .min_by(|&a, &b| {
            let m = |k: usize| eigenvalues[k].norm();
            m(a).total_cmp(&m(b))
        })
        .into_iter()
        .collect()
}

/// `prod lambda_k` over the eigenvalues not in `critical`, scaled (see the module doc).
pub fn product(eigenvalues: &[c64], critical: &[usize]) -> f64 {
    let s = scale(eigenvalues);
    others(eigenvalues, critical)
        .into_iter()
        .fold(c64::ONE, |acc, l| acc * (l / s))
        .re
}

/// `prod_(i<j) (lambda_i + lambda_j)` over the eigenvalues not in `critical`, scaled.
pub fn pair_sums(eigenvalues: &[c64], critical: &[usize]) -> f64 {
    let s = scale(eigenvalues);
    let rest = others(eigenvalues, critical);
    let mut acc = c64::ONE;
    for i in 0..rest.len() {
        for j in i + 1..rest.len() {
            acc *= (rest[i] + rest[j]) / s;
        }
    }
    acc.re
}

/// `kappa = Re (lambda_i lambda_j)` of the critical pair `(i, j)`.
pub fn kappa(eigenvalues: &[c64], (i, j): (usize, usize)) -> f64 {
    (eigenvalues[i] * eigenvalues[j]).re
}

/// Whether the eigenvalues not in `critical` have a pair `+- i omega`, `omega > 0`, on the axis
/// (the zero of [`pair_sums`] is a Hopf pair, not a neutral saddle): the two with the sum nearest
/// zero are conjugate and their real part is below `tol` of the spectral scale.
pub fn axis_pair(eigenvalues: &[c64], critical: &[usize], tol: f64) -> bool {
    let rest = others(eigenvalues, critical);
    let s = scale(eigenvalues);
    let Some((_, _, kind)) = crate::steady::hopf::critical_pair_kind(&rest) else {
        return false;
    };
    let near_axis = rest.iter().filter(|l| l.im != 0.0).any(|l| l.re.abs() <= tol * s);
    matches!(kind, crate::steady::hopf::PairKind::Hopf { .. }) && near_axis
}

/// The eigenvalues in the critical set of a point of a curve of `kind` with spectrum
/// `eigenvalues`, by index: the zero of a fold, the pair of a Hopf point (with what that pair
/// is).
pub fn critical(kind: SteadyCurveKind, eigenvalues: &[c64]) -> (Vec<usize>, Option<PairKind>) {
    match kind {
        SteadyCurveKind::LP => (nearest_zero(eigenvalues), None),
        SteadyCurveKind::H => match critical_pair_kind(eigenvalues) {
            Some((i, j, pair)) => (vec![i, j], Some(pair)),
            None => (Vec::new(), None),
        },
    }
}

/// Whether a zero of the test of `which` located on a curve of `kind` at a point with spectrum
/// `eigenvalues` is such a point: a zero of a product of pair sums is a ZH or HH point only if
/// the pair is on the imaginary axis (otherwise a neutral saddle, no bifurcation).
pub fn confirmed(kind: SteadyCurveKind, which: SteadyCurveSpecialKind, eigenvalues: &[c64]) -> bool {
    let pair_sum_test = matches!(
        (kind, which),
        (SteadyCurveKind::LP, SteadyCurveSpecialKind::ZH) | (SteadyCurveKind::H, SteadyCurveSpecialKind::HH)
    );
    !pair_sum_test || axis_pair(eigenvalues, &critical(kind, eigenvalues).0, 1e-6)
}

/// `kappa` of the critical pair of a Hopf curve's point (NaN without a pair).
pub fn critical_kappa(eigenvalues: &[c64]) -> f64 {
    match critical(SteadyCurveKind::H, eigenvalues).0[..] {
        [i, j] => kappa(eigenvalues, (i, j)),
        _ => f64::NAN,
    }
}

/// Why a Hopf curve ends before a point with spectrum `eigenvalues`: its critical pair is no
/// longer `+- i omega` (past a Bogdanov-Takens point the system follows neutral saddles).
pub fn hopf_curve_end(eigenvalues: &[c64]) -> Option<String> {
    if matches!(critical(SteadyCurveKind::H, eigenvalues).1, Some(PairKind::Hopf { .. })) {
        return None;
    }
    Some(format!(
        "the critical pair became real (kappa = omega^2 = {:.3e} at the next point): past a \
         Bogdanov-Takens point the system follows neutral saddles, and the Hopf curve ends",
        critical_kappa(eigenvalues)
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_leave_out_the_critical_eigenvalues() {
        // 0, +- 2i, -1, 3: on a fold curve a zero-Hopf point, on a Hopf curve (+- 2i critical) a
        // zero eigenvalue.
        let ev = [
            c64::new(3.0, 0.0),
            c64::new(0.0, 2.0),
            c64::new(0.0, -2.0),
            c64::new(0.0, 0.0),
            c64::new(-1.0, 0.0),
        ];
        let s = 6.0;
        assert_eq!(nearest_zero(&ev), vec![3]);
        assert!(pair_sums(&ev, &[3]).abs() < 1e-15);
        assert!(axis_pair(&ev, &[3], 1e-8));
        assert!(product(&ev, &[1, 2]).abs() < 1e-15);
        assert!((kappa(&ev, (1, 2)) - 4.0).abs() < 1e-15);
        // Without the zero: 3 (-1) / s^2, and the pair sums (3 - 1) / s on their own.
        let ev = [
            c64::new(3.0, 0.0),
            c64::new(0.0, 2.0),
            c64::new(0.0, -2.0),
            c64::new(-1.0, 0.0),
        ];
        assert!((product(&ev, &[1, 2]) + 3.0 / (s * s)).abs() < 1e-15);
        assert!((pair_sums(&ev, &[1, 2]) - 2.0 / s).abs() < 1e-15);
        // A real pair summing to zero is a neutral saddle, not a Hopf pair.
        let ev = [c64::new(2.0, 0.0), c64::new(0.0, 0.0), c64::new(-2.0, 0.0)];
        assert!(pair_sums(&ev, &[1]).abs() < 1e-15);
        assert!(!axis_pair(&ev, &[1], 1e-8));
    }
}

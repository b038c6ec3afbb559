//! Test functions for the bifurcations of forced periodic orbits, and the labels of special
//! points.
//!
//! A multiplier of the monodromy `M` crossing the unit circle is detected by a sign change of
//!
//! ```text
//!     LP:  psi_LP = det(M - I)          = prod_i (mu_i - 1)            (a real mu crosses +1),
//!     PD:  psi_PD = det(M + I)          = prod_i (mu_i + 1)            (a real mu crosses -1),
//!     NS:  psi_NS = det(M (.) M - I)    = prod_(i<j) (mu_i mu_j - 1)   (a pair crosses |mu| = 1),
//! ```
//!
//! where `M (.) M` is the bialternate product (on the second exterior power), whose eigenvalues
//! are the products `mu_i mu_j`, `i < j`. Each is a symmetric polynomial of the multipliers,
//! hence a polynomial of the entries of `M`, real and smooth along the branch; complex factors
//! come in conjugate pairs with positive product (`|mu - 1|^2 > 0`), so only real crossings
//! change the sign. None of them depends on which multiplier is closest to the unit circle: a
//! lightly damped complex pair with `|mu| ~ 1` leaves `psi_LP` and `psi_PD` alone (its factors
//! `|mu -+ 1|^2` stay positive), while a real multiplier crossing `-1` flips `psi_PD` whatever
//! the others do.
//!
//! `psi_NS` also vanishes where two real multipliers have product 1 (a "neutral saddle", no
//! bifurcation): a located zero of `psi_NS` is labelled NS only if the factor closest to zero
//! belongs to a complex-conjugate pair; otherwise it is dropped. A located zero of `psi_LP` is a
//! fold (LP) when the branch turns back there (the parameter component of the tangent
//! vanishes); where the branch passes through transversally, it is a branch point (BP: two
//! families of orbits cross, e.g. a symmetry-breaking pitchfork).

use crate::linalg::c64;
use std::fmt;

/// The label of a special point of a branch of orbits (AUTO's conventions).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum OrbitSpecialKind {
    /// Fold (limit point): a multiplier +1 and the branch turns back in the parameter.
    LP,
    /// Flip (period doubling): a multiplier -1.
    PD,
    /// Neimark-Sacker (torus): a complex pair on the unit circle.
    NS,
    /// Branch point: a multiplier +1 where two branches cross.
    BP,
    /// End point of the computed branch.
    EP,
    /// A user zero: the observable of the `i`-th of the user's tests takes its value
    /// ([`locate_user_zeros`](crate::periodic::locate_user_zeros)).
    UZ(usize),
}

impl OrbitSpecialKind {
    /// The AUTO-07p label: `"LP"`, `"PD"`, `"NS"`, `"BP"`, `"EP"` or `"UZ"`.
    pub fn label(&self) -> &'static str {
        match self {
            OrbitSpecialKind::LP => "LP",
            OrbitSpecialKind::PD => "PD",
            OrbitSpecialKind::NS => "NS",
            OrbitSpecialKind::BP => "BP",
            OrbitSpecialKind::EP => "EP",
            OrbitSpecialKind::UZ(_) => "UZ",
        }
    }
}

impl fmt::Display for OrbitSpecialKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.label())
    }
}

/// The names of the three test functions, in the order of [`test_values`].
pub const TEST_NAMES: [&str; 3] = ["LP", "PD", "NS"];

/// `(psi_LP, psi_PD, psi_NS)` from the multipliers (see the module doc). The imaginary parts of
/// the products cancel between conjugates; the real parts are returned.
pub fn test_values(multipliers: &[c64]) -> [f64; 3] {
    let mut lp = c64::ONE;
    let mut pd = c64::ONE;
    let mut ns = c64::ONE;
    for (i, &mi) in multipliers.iter().enumerate() {
        lp *= mi - 1.0;
        pd *= mi + 1.0;
        for &mj in &multipliers[i + 1..] {
            ns *= mi * mj - 1.0;
        }
    }
    [lp.re, pd.re, ns.re]
}

/// Is the smallest factor `|mu_i mu_j - 1|` that of a complex-conjugate pair (a genuine
/// Neimark-Sacker point rather than a neutral saddle)? `rel_im` is the smallest `|Im mu| / |mu|`
/// that counts as complex.
pub fn is_neimark_sacker(multipliers: &[c64], rel_im: f64) -> bool {
    let mut best = (f64::INFINITY, false);
    for (i, &mi) in multipliers.iter().enumerate() {
        for &mj in &multipliers[i + 1..] {
            let d = (mi * mj - 1.0).norm();
            let conjugate = (mi.re - mj.re).abs() <= 1e-8 * (1.0 + mi.re.abs())
                && (mi.im + mj.im).abs() <= 1e-8 * (1.0 + mi.im.abs())
                && mi.im.abs() > rel_im * mi.norm();
            if d < best.0 {
                best = (d, conjugate);
            }
        }
    }
    best.1
}

/// The multiplier closest to `target` (a real number, +1 or -1), with its distance.
pub fn closest_multiplier(multipliers: &[c64], target: f64) -> Option<(c64, f64)> {
    multipliers
        .iter()
        .map(|&m| (m, (m - target).norm()))
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test_values_see_every_crossing() {
        // A lightly damped complex pair near the unit circle and a real multiplier at -1.1:
        // psi_PD is negative whatever the pair does.
        let m = [
            c64::new(0.0, 0.999),
            c64::new(0.0, -0.999),
            c64::new(-1.1, 0.0),
            c64::new(0.2, 0.0),
        ];
        let [lp, pd, ns] = test_values(&m);
        assert!(pd < 0.0 && lp > 0.0, "{lp} {pd}");
        let m2 = [
            c64::new(0.0, 0.999),
            c64::new(0.0, -0.999),
            c64::new(-0.9, 0.0),
            c64::new(0.2, 0.0),
        ];
        assert!(test_values(&m2)[1] > 0.0);
        // |mu|^2 - 1 for the pair changes sign across 1.
        let m3 = [
            c64::new(0.0, 1.001),
            c64::new(0.0, -1.001),
            c64::new(-0.9, 0.0),
            c64::new(0.2, 0.0),
        ];
        assert!(ns.signum() != test_values(&m3)[2].signum());
        assert!(is_neimark_sacker(
            &[c64::new(0.6, 0.8), c64::new(0.6, -0.8), c64::new(0.1, 0.0)],
            1e-6
        ));
        assert!(!is_neimark_sacker(
            &[
                c64::new(2.0, 0.0),
                c64::new(0.5, 0.0),
                c64::new(0.1, 0.3),
                c64::new(0.1, -0.3)
            ],
            1e-6
        ));
    }
}

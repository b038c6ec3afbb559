//! The symmetry along a branch of forced orbits: which points are symmetric, the test function
//! of the symmetry-breaking pitchfork on the stretches where they are, and where the branch
//! leaves the symmetric family without one.
//!
//! With a half-period symmetry ([`super::symmetric`]) a point `x` of the branch is symmetric
//! when `G(x) = x`, `G` the half-period map composed with the reflection. On a symmetric orbit
//! `DP = DG^2`, and the pitchfork where the asymmetric pair branches off is an eigenvalue `-1`
//! of `DG` (Kuznetsov, *Elements of Applied Bifurcation Theory*, 7.4): it is detected by a sign
//! change of
//!
//! ```text
//!     psi_SB = det(DG + I) = prod_i (lambda_i + 1)       (lambda_i the eigenvalues of DG)
//! ```
//!
//! between two consecutive symmetric points, which the fold test of `P`, `det(DP - I)`, cannot
//! tell from a fold of the symmetric family (an eigenvalue `+1` of `DG`, which leaves
//! `psi_SB` alone). It is located by Newton on the minimally augmented system of a flip of
//! `G` ([`super::locate_symmetry_breaking`]). Complex pairs of `DG` contribute `|lambda + 1|^2
//! > 0`, so only a real eigenvalue through `-1` changes the sign.
//!
//! A step from a symmetric point to an asymmetric one with no pitchfork located in it is a
//! departure from the family (the pseudo-arclength corrector can slide onto the asymmetric
//! branch near a pitchfork): the branch reports it ([`super::OrbitBranch::left_symmetric_family`]).

use super::bifurcation::test_values;
use super::error::OrbitError;
use super::options::OrbitOptions;
use super::stroboscopic::Stroboscopic;
use super::symmetric::{half_map, is_own_image};
use crate::integrate::Tolerances;
use crate::linalg::eigenvalues;
use sleigh_generated::Model;

/// The symmetry of one point of a branch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct PointSymmetry {
    /// `|G(x) - x| <= SYMMETRIC_TOLERANCE (1 + |x|)` (max norms).
    pub symmetric: bool,
    /// `psi_SB = det(DG + I)` at a symmetric point (module doc); `None` at an asymmetric one.
    pub psi: Option<f64>,
}

/// The symmetry of every point `(x, p) = ys[i]` in the parameter at index `param`, with one
/// variational half-period run each at the tolerances `tol`. `model` is left at the last
/// point's parameter.
pub(super) fn classify<M: Model + ?Sized>(
    model: &mut M,
    param: usize,
    ys: &[Vec<f64>],
    options: &OrbitOptions,
    tol: Tolerances,
) -> Result<Vec<PointSymmetry>, OrbitError> {
    let mut strobe = Stroboscopic::new(&*model, &options.clone().with_periods(1))?;
    strobe.set_tolerances(tol);
    ys.iter()
        .map(|y| {
            let n = y.len() - 1;
            model.set_param(param, y[n]);
            let x = &y[..n];
            let g = half_map(&mut strobe, &*model, x, None)?;
            let symmetric = is_own_image(&g.image, x);
            let psi = if symmetric {
                let lambda = eigenvalues(&g.jacobian, n).map_err(|error| OrbitError::Linalg {
                    context: "the eigenvalues of the half-period map".into(),
                    error,
                })?;
                Some(test_values(&lambda)[1])
            } else {
                None
            };
            Ok(PointSymmetry { symmetric, psi })
        })
        .collect()
}

/// The departures from the symmetric family along a branch whose points have the symmetry
/// `sym` (ordered along the branch, the start at `start`): for each step from a symmetric
/// point to an asymmetric one, walking away from the start, with no symmetry-breaking
/// pitchfork located in it (`explained(i)` for the step from point `i` to `i + 1`), the index
/// of the first asymmetric point.
pub(super) fn departures(sym: &[PointSymmetry], start: usize, explained: impl Fn(usize) -> bool) -> Vec<usize> {
    (0..sym.len().saturating_sub(1))
        .filter_map(|i| {
            let (inner, outer) = if i < start { (i + 1, i) } else { (i, i + 1) };
            (sym[inner].symmetric && !sym[outer].symmetric && !explained(i)).then_some(outer)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(symmetric: bool) -> PointSymmetry {
        PointSymmetry { symmetric, psi: None }
    }

    #[test]
    fn departures_are_counted_away_from_the_start() {
        // a s s S s a a: the start (S) at 3; leaving on both sides, at points 0 and 5.
        let sym: Vec<_> = [false, true, true, true, true, false, false].map(point).to_vec();
        assert_eq!(departures(&sym, 3, |_| false), vec![0, 5]);
        // A located pitchfork in the step 4 -> 5 explains that departure.
        assert_eq!(departures(&sym, 3, |i| i == 4), vec![0]);
        // Coming back into the family is no departure.
        let sym: Vec<_> = [true, false, false].map(point).to_vec();
        assert_eq!(departures(&sym, 2, |_| false), Vec::<usize>::new());
    }
}

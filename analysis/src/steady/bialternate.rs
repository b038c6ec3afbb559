//! The bialternate product `2A (.) I` and the Hopf test function `det(2J (.) I)`.
//!
//! On the second exterior power of `R^n` (basis `e_p ^ e_q`, `p > q`, `m = n (n - 1) / 2` of
//! them) the derivation `u ^ v -> A u ^ v + u ^ A v` has the matrix (Govaerts, *Numerical Methods
//! for Bifurcations of Dynamical Equilibria*, 2000, sec. 4.4.4; Kuznetsov, *Elements of Applied
//! Bifurcation Theory*, sec. 10.2)
//!
//! ```text
//!     (2A (.) I)_{(p,q),(r,s)} =  -a_ps          if r = q
//!                                  a_pr          if r != p, s = q
//!                                  a_pp + a_qq   if r = p, s = q
//!                                  a_qs          if r = p, s != q
//!                                 -a_qr          if s = p
//!                                  0             otherwise,
//! ```
//!
//! whose eigenvalues are the sums `lambda_i + lambda_j`, `i < j`, of those of `A`, with
//! eigenvectors `v_i ^ v_j`. Its determinant `prod_(i<j) (lambda_i + lambda_j)` is a polynomial
//! in the entries of `A`, smooth along a branch, and vanishes exactly where two eigenvalues sum
//! to zero: a pair `+- i omega` (a Hopf point) or a real pair `+- a` (a neutral saddle, no
//! bifurcation). Complex factors come in conjugate pairs with a positive product, so the sign
//! changes only where such a sum crosses zero, whichever eigenvalue is nearest the axis.
//!
//! The determinant's magnitude spans `m` factors; [`hopf_test`] returns it divided by
//! `(2 |A|_F)^m`, which bounds every factor by 1 (`|lambda| <= |A|_F`), so it cannot overflow;
//! the divisor is positive and continuous, so the sign and the zeros are those of the
//! determinant.

use crate::linalg::{LinalgError, Lu, c64};

/// The index of `e_p ^ e_q` (`p > q`) in the basis: pairs ordered by `p`, then `q`.
fn pair_index(p: usize, q: usize) -> usize {
    p * (p - 1) / 2 + q
}

/// `2A (.) I` for the row-major `n x n` matrix `a` (row-major `m x m`, `m = n (n - 1) / 2`).
pub fn bialternate(a: &[f64], n: usize) -> Vec<f64> {
    let m = n * n.saturating_sub(1) / 2;
    let mut out = vec![0.0; m * m];
    let at = |i: usize, j: usize| a[i * n + j];
    for p in 1..n {
        for q in 0..p {
            let row = pair_index(p, q) * m;
            for r in 1..n {
                for s in 0..r {
                    let value = if r == q {
                        -at(p, s)
                    } else if r != p && s == q {
                        at(p, r)
                    } else if r == p && s == q {
                        at(p, p) + at(q, q)
                    } else if r == p {
                        at(q, s)
                    } else if s == p {
                        -at(q, r)
                    } else {
                        0.0
                    };
                    out[row + pair_index(r, s)] = value;
                }
            }
        }
    }
    out
}

/// `u ^ v` in the basis of [`bialternate`]: components `u_p v_q - u_q v_p`, `p > q`.
pub fn wedge(u: &[f64], v: &[f64]) -> Vec<f64> {
    let n = u.len();
    let mut out = Vec::with_capacity(n * n.saturating_sub(1) / 2);
    for p in 1..n {
        for q in 0..p {
            out.push(u[p] * v[q] - u[q] * v[p]);
        }
    }
    out
}

/// `det(2J (.) I) / (2 |J|_F)^m` (see the module doc); 1 for `n < 2`, where no pair exists.
pub fn hopf_test(jac: &[f64], n: usize) -> Result<f64, LinalgError> {
    if n < 2 {
        return Ok(1.0);
    }
    let m = n * (n - 1) / 2;
    let lu = Lu::factor(&bialternate(jac, n), m)?;
    if lu.det_sign() == 0.0 {
        return Ok(0.0);
    }
    let norm = jac.iter().map(|v| v * v).sum::<f64>().sqrt();
    let log_scale = if norm > 0.0 { m as f64 * (2.0 * norm).ln() } else { 0.0 };
    // Only a determinant below 1e-308 of its bound underflows; it stays signed and non-zero, so
    // no zero is reported where the determinant has none.
    Ok(lu.det_sign() * (lu.log_abs_det() - log_scale).exp().max(f64::MIN_POSITIVE))
}

/// The Hopf test above the bialternate product's size, from the eigenvalues of `J`: the sign of
/// `prod_(i<j) (lambda_i + lambda_j)` (real: the factors come in conjugate pairs) times the
/// smallest `abs(lambda_i + lambda_j)`. It vanishes, and changes sign, exactly where the product
/// does, is continuous, and near a simple zero is the critical sum itself (up to its sign); the
/// product of `n (n - 1) / 2` factors would underflow or overflow.
pub fn hopf_test_of_eigenvalues(eigenvalues: &[c64]) -> f64 {
    let (mut phase, mut smallest) = (c64::ONE, f64::INFINITY);
    for i in 0..eigenvalues.len() {
        for j in i + 1..eigenvalues.len() {
            let f = eigenvalues[i] + eigenvalues[j];
            let size = f.norm();
            if size == 0.0 {
                return 0.0;
            }
            phase *= f / size;
            smallest = smallest.min(size);
        }
    }
    if smallest.is_finite() {
        phase.re.signum() * smallest
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linalg::{eigen_order, eigenvalues};

    #[test]
    fn the_eigenvalue_test_has_the_determinants_sign_and_its_smallest_sum() {
        // Block triangular, eigenvalues 1 + a +- 2i, 3, -0.5, -(1 + a): the pair crosses the axis
        // at a = -1, and -(1 + a) - 0.5 vanishes at a = -1.5 (a neutral saddle).
        for a in [-1.3, -1.01, -0.99, -0.5, 0.4] {
            let m = [
                1.0 + a,
                -2.0,
                0.3,
                0.1,
                0.2,
                2.0,
                1.0 + a,
                -0.2,
                0.4,
                0.0,
                0.0,
                0.0,
                3.0,
                0.7,
                0.1,
                0.0,
                0.0,
                0.0,
                -0.5,
                0.3,
                0.0,
                0.0,
                0.0,
                0.0,
                -(1.0 + a),
            ];
            let lambda = eigenvalues(&m, 5).unwrap();
            let from_eigenvalues = hopf_test_of_eigenvalues(&lambda);
            assert_eq!(from_eigenvalues.signum(), hopf_test(&m, 5).unwrap().signum(), "a = {a}");
            let smallest = (0..5)
                .flat_map(|i| (i + 1..5).map(move |j| (i, j)))
                .map(|(i, j)| (lambda[i] + lambda[j]).norm())
                .fold(f64::INFINITY, f64::min);
            assert!((from_eigenvalues.abs() - smallest).abs() < 1e-14, "a = {a}");
        }
    }

    #[test]
    fn eigenvalues_are_the_pairwise_sums() {
        // Eigenvalues 1 +- 2i, 3, -0.5 in a non-normal basis.
        let a = [
            1.0, -2.0, 0.3, 0.1, 2.0, 1.0, -0.2, 0.4, 0.0, 0.0, 3.0, 0.7, 0.0, 0.0, 0.0, -0.5,
        ];
        let lambda = eigenvalues(&a, 4).unwrap();
        let mut sums = Vec::new();
        for i in 0..4 {
            for j in i + 1..4 {
                sums.push(lambda[i] + lambda[j]);
            }
        }
        let mut got = eigenvalues(&bialternate(&a, 4), 6).unwrap();
        sums.sort_by(eigen_order);
        got.sort_by(eigen_order);
        for (s, g) in sums.iter().zip(&got) {
            assert!(
                (s.re - g.re).abs() < 1e-12 && (s.im - g.im).abs() < 1e-12,
                "{sums:?} vs {got:?}"
            );
        }
        // The product of the sums, as the determinant.
        let det = hopf_test(&a, 4).unwrap();
        let norm: f64 = a.iter().map(|v| v * v).sum::<f64>().sqrt();
        let prod = sums.iter().fold((1.0, 0.0), |acc, s| {
            (acc.0 * s.re - acc.1 * s.im, acc.0 * s.im + acc.1 * s.re)
        });
        assert!((det - prod.0 / (2.0 * norm).powi(6)).abs() < 1e-12 * det.abs());
    }

    #[test]
    fn the_wedge_of_eigenvectors_is_an_eigenvector() {
        let a = [2.0, 1.0, 0.0, 0.0, -1.0, 0.5, 0.0, 0.0, 4.0];
        // Upper triangular: eigenvectors for 2 and -1.
        let u = [1.0, 0.0, 0.0];
        let v = [1.0, -3.0, 0.0];
        let w = wedge(&u, &v);
        let b = bialternate(&a, 3);
        for i in 0..3 {
            let bw: f64 = (0..3).map(|j| b[i * 3 + j] * w[j]).sum();
            assert!((bw - 1.0 * w[i]).abs() < 1e-14);
        }
    }
}

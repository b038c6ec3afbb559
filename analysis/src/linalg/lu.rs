//! LU factorization with partial pivoting `P A = L U`, with a condition estimate and the
//! determinant, for dense row-major `n x n` systems.
//!
//! The reciprocal condition number `rcond = 1 / (||A||_1 ||A^-1||_1)` is estimated by Hager's
//! method as refined by Higham (the algorithm of LAPACK's `dlacon`): `||A^-1||_1` is the maximum
//! of the convex function `x -> ||A^-1 x||_1` over the unit 1-norm ball, which is attained at a
//! vertex `e_j`; starting from the centre `x = (1/n, ..., 1/n)`, a subgradient `z = A^-T sign(A^-1 x)`
//! names a better vertex `e_j` (`j = argmax |z_j|`) until none improves (at most five rounds).
//! Higham's extra test vector `x_i = (-1)^i (1 + i/(n-1))` guards against the rare matrices where
//! the ascent stops early. Each round costs two triangular solve pairs, `O(n^2)`, next to the
//! `O(n^3)` factorization. The estimate is a lower bound of `||A^-1||_1`, almost always within a
//! factor 3; `rcond < eps` is reported as singular.
//!
//! The determinant is `det A = sign(P) prod U_ii`; its sign and `log |det A|` are kept apart so
//! that neither overflows for large `n` (the sign is what branch-point detection needs).
//!
//! Up to order [`SMALL`] the factors are computed here, on the stack, by the unblocked
//! right-looking elimination of LAPACK's `dgetf2` (Golub and Van Loan, Matrix Computations, 4th
//! ed., Algorithm 3.4.1: at step `k` the row with the largest `|a_ik|`, `i >= k`, the first on
//! ties, is swapped into place): the same pivoting as faer's, whose blocked routine is used above
//! that order. At the sizes of Newton and bordered systems (4 to 8 unknowns) faer's dispatch and
//! workspace cost far more than the `n^3 / 3` multiply-adds.

use super::dense::Work;
use super::error::{LinalgError, check_finite, check_len};
use faer::linalg::solvers::{PartialPivLu, SolveCore};
use faer::{Conj, MatMut, MatRef};

/// Below this estimated reciprocal condition number a matrix is treated as singular.
pub const SINGULAR_RCOND: f64 = f64::EPSILON;

/// The largest order factored on the stack (see the module doc).
pub const SMALL: usize = 8;

/// What the factorization says about the matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LuReport {
    /// Estimated reciprocal 1-norm condition number (0 when a pivot vanished).
    pub rcond: f64,
    /// `rcond < SINGULAR_RCOND`: solves are refused.
    pub singular: bool,
    /// Sign of the determinant: +1, -1, or 0 when a pivot is exactly zero.
    pub det_sign: f64,
    /// `ln |det A|` (`-inf` when a pivot is exactly zero).
    pub log_abs_det: f64,
}

/// An LU factorization of a square matrix, ready for repeated solves.
#[derive(Clone, Debug)]
pub struct Lu {
    n: usize,
    factors: Factors,
    report: LuReport,
}

// The small variant is inline on purpose: boxing it would bring back the allocation it avoids.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
enum Factors {
    /// `n <= SMALL` (`n = 0` included): the unit lower `L` below the diagonal and `U` on and
    /// above it, row-major with stride `n`; step `k` swapped rows `k` and `piv[k]`.
    Small {
        lu: [f64; SMALL * SMALL],
        piv: [u8; SMALL],
    },
    Faer(PartialPivLu<f64>),
}

impl Lu {
    /// Factor the row-major `n x n` matrix `a`.
    ///
    /// Fails only on a wrong length or non-finite entries; a singular matrix factors (its
    /// [`LuReport::singular`] is set) so that the caller can read the determinant sign and decide.
    pub fn factor(a: &[f64], n: usize) -> Result<Lu, LinalgError> {
        check_len("matrix", a, n * n)?;
        check_finite("matrix", a)?;
        let (factors, mut det_sign) = if n <= SMALL {
            factor_small(a, n)
        } else {
            let lu = MatRef::from_row_major_slice(a, n, n).partial_piv_lu();
            let sign = permutation_sign(lu.P().arrays().0);
            (Factors::Faer(lu), sign)
        };
        let mut log_abs_det = 0.0;
        let mut zero_pivot = false;
        for i in 0..n {
            let d = match &factors {
                Factors::Small { lu, .. } => lu[i * n + i],
                Factors::Faer(lu) => lu.U()[(i, i)],
            };
            if d == 0.0 {
                zero_pivot = true;
            }
            det_sign *= d.signum();
            log_abs_det += d.abs().ln();
        }
        let mut lu = Lu {
            n,
            factors,
            report: LuReport {
                rcond: 0.0,
                singular: true,
                det_sign,
                log_abs_det,
            },
        };
        if n == 0 {
            lu.report.rcond = 1.0;
            lu.report.singular = false;
        } else if zero_pivot {
            lu.report.det_sign = 0.0;
            lu.report.log_abs_det = f64::NEG_INFINITY;
        } else {
            let norm = norm1(a, n);
            let inv_norm = lu.inverse_norm1_estimate();
            let rcond = if norm == 0.0 || !inv_norm.is_finite() {
                0.0
            } else {
                1.0 / (norm * inv_norm)
            };
            lu.report.rcond = rcond;
            // NaN counts as singular.
            lu.report.singular = rcond.is_nan() || rcond < SINGULAR_RCOND;
        }
        Ok(lu)
    }

    /// The order `n` of the factored matrix.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// The condition estimate, singularity verdict and determinant of the factored matrix.
    pub fn report(&self) -> LuReport {
        self.report
    }

    /// The estimated reciprocal 1-norm condition number `1 / (||A||_1 ||A^-1||_1)` (0 when a pivot
    /// vanished).
    pub fn rcond(&self) -> f64 {
        self.report.rcond
    }

    /// `rcond < SINGULAR_RCOND`: the solves refuse this matrix.
    pub fn is_singular(&self) -> bool {
        self.report.singular
    }

    /// Sign of the determinant (+1, -1, 0).
    pub fn det_sign(&self) -> f64 {
        self.report.det_sign
    }

    /// `ln |det A|`.
    pub fn log_abs_det(&self) -> f64 {
        self.report.log_abs_det
    }

    /// Solve `A x = b` in place. Refused (with the condition estimate) when `A` is singular to
    /// working precision; a non-finite result is reported too.
    pub fn solve(&self, b: &mut [f64]) -> Result<(), LinalgError> {
        self.checked(b, false)
    }

    /// Solve `A^T x = b` in place, with the same checks as [`Lu::solve`].
    pub fn solve_transpose(&self, b: &mut [f64]) -> Result<(), LinalgError> {
        self.checked(b, true)
    }

    fn checked(&self, b: &mut [f64], transpose: bool) -> Result<(), LinalgError> {
        check_len("right-hand side", b, self.n)?;
        check_finite("right-hand side", b)?;
        if self.report.singular {
            return Err(LinalgError::Singular {
                rcond: self.report.rcond,
            });
        }
        self.raw_solve(b, transpose);
        check_finite("solution", b)
    }

    /// The triangular solves without checks (used by the condition estimate, where the matrix
    /// is known to have non-zero pivots).
    fn raw_solve(&self, b: &mut [f64], transpose: bool) {
        match &self.factors {
            Factors::Small { lu, piv } => solve_small(lu, piv, self.n, b, transpose),
            Factors::Faer(lu) => {
                let rhs = MatMut::from_column_major_slice_mut(b, self.n, 1);
                if transpose {
                    lu.solve_transpose_in_place_with_conj(Conj::No, rhs);
                } else {
                    lu.solve_in_place_with_conj(Conj::No, rhs);
                }
            }
        }
    }

    /// Hager-Higham estimate of `||A^-1||_1` (see the module doc).
    fn inverse_norm1_estimate(&self) -> f64 {
        let n = self.n;
        let mut x = Work::<SMALL>::filled(n, 1.0 / n as f64);
        let mut estimate = 0.0;
        let mut last_j = usize::MAX;
        for round in 0..5 {
            self.raw_solve(&mut x, false);
            let y_norm: f64 = x.iter().map(|v| v.abs()).sum();
            if !y_norm.is_finite() {
                return f64::INFINITY;
            }
            if round > 0 && y_norm <= estimate {
                break;
            }
            estimate = y_norm;
            let mut z = Work::<SMALL>::filled(n, 1.0);
            for (zi, xi) in z.iter_mut().zip(x.iter()) {
                if *xi < 0.0 {
                    *zi = -1.0;
                }
            }
            self.raw_solve(&mut z, true);
            // `z^T x` for the current vertex or centre: the ascent stops when no vertex beats it.
            let (j, zj) = z.iter().enumerate().fold(
                (0, 0.0_f64),
                |best, (i, v)| if v.abs() > best.1 { (i, v.abs()) } else { best },
            );
            let current: f64 = if round == 0 {
                z.iter().sum::<f64>() / n as f64
            } else {
                z[last_j.min(n - 1)]
            };
            if !zj.is_finite() {
                return f64::INFINITY;
            }
            if zj <= current || j == last_j {
                break;
            }
            last_j = j;
            x.fill(0.0);
            x[j] = 1.0;
        }
        // Higham's alternating test vector.
        let mut alt = Work::<SMALL>::filled(n, 0.0);
        for (i, v) in alt.iter_mut().enumerate() {
            let s = if i % 2 == 0 { 1.0 } else { -1.0 };
            *v = s * (1.0 + if n > 1 { i as f64 / (n - 1) as f64 } else { 0.0 });
        }
        self.raw_solve(&mut alt, false);
        let alt_norm: f64 = alt.iter().map(|v| v.abs()).sum::<f64>() * 2.0 / (3.0 * n as f64);
        if alt_norm.is_nan() {
            f64::INFINITY
        } else {
            estimate.max(alt_norm)
        }
    }
}

/// Factor and solve `A x = b` in place in one call.
pub fn solve(a: &[f64], n: usize, b: &mut [f64]) -> Result<LuReport, LinalgError> {
    let lu = Lu::factor(a, n)?;
    lu.solve(b)?;
    Ok(lu.report())
}

/// `P A = L U` of a row-major `n x n` matrix, `n <= SMALL` (see the module doc), with the sign
/// of `P`. A zero pivot (only for an exactly singular column) skips its elimination step, as
/// `dgetf2` does; the caller reports it.
fn factor_small(a: &[f64], n: usize) -> (Factors, f64) {
    let mut lu = [0.0; SMALL * SMALL];
    lu[..n * n].copy_from_slice(a);
    let mut piv = [0u8; SMALL];
    let mut sign = 1.0;
    for k in 0..n {
        let mut p = k;
        let mut best = lu[k * n + k].abs();
        for i in k + 1..n {
            let v = lu[i * n + k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        // `p < n <= SMALL = 8` fits a byte.
        piv[k] = p as u8;
        if p != k {
            for j in 0..n {
                lu.swap(k * n + j, p * n + j);
            }
            sign = -sign;
        }
        let d = lu[k * n + k];
        if d == 0.0 {
            continue;
        }
        for i in k + 1..n {
            let l = lu[i * n + k] / d;
            lu[i * n + k] = l;
            for j in k + 1..n {
                lu[i * n + j] -= l * lu[k * n + j];
            }
        }
    }
    (Factors::Small { lu, piv }, sign)
}

/// Solve with the factors of [`factor_small`]: `A x = b` is `L U x = P b`; `A^T x = b` is
/// `U^T L^T (P x) = b` (`A^T = U^T L^T P`), the interchanges undone in reverse order.
fn solve_small(lu: &[f64], piv: &[u8], n: usize, b: &mut [f64], transpose: bool) {
    if !transpose {
        for k in 0..n {
            b.swap(k, piv[k] as usize);
        }
        for i in 0..n {
            let s = (0..i).fold(b[i], |s, j| s - lu[i * n + j] * b[j]);
            b[i] = s;
        }
        for i in (0..n).rev() {
            let s = (i + 1..n).fold(b[i], |s, j| s - lu[i * n + j] * b[j]);
            b[i] = s / lu[i * n + i];
        }
    } else {
        for i in 0..n {
            let s = (0..i).fold(b[i], |s, j| s - lu[j * n + i] * b[j]);
            b[i] = s / lu[i * n + i];
        }
        for i in (0..n).rev() {
            let s = (i + 1..n).fold(b[i], |s, j| s - lu[j * n + i] * b[j]);
            b[i] = s;
        }
        for k in (0..n).rev() {
            b.swap(k, piv[k] as usize);
        }
    }
}

/// The 1-norm (maximum absolute column sum) of a row-major `n x n` matrix.
fn norm1(a: &[f64], n: usize) -> f64 {
    (0..n)
        .map(|j| (0..n).map(|i| a[i * n + j].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Sign of a permutation given as its forward index array, from its cycle decomposition
/// (a cycle of length `l` is `l - 1` transpositions).
fn permutation_sign(forward: &[usize]) -> f64 {
    let n = forward.len();
    let mut seen = vec![false; n];
    let mut sign = 1.0;
    for start in 0..n {
        if seen[start] {
            continue;
        }
        let mut len = 0;
        let mut i = start;
        while i < n && !seen[i] {
            seen[i] = true;
            i = forward[i];
            len += 1;
        }
        if len % 2 == 0 {
            sign = -sign;
        }
    }
    sign
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_and_reports() {
        let a = [4.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0, 1.0, 2.0];
        let lu = Lu::factor(&a, 3).unwrap_or_else(|e| panic!("{e}"));
        let mut b = [1.0, 2.0, 3.0];
        lu.solve(&mut b).unwrap_or_else(|e| panic!("{e}"));
        let r: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| a[i * 3 + j] * b[j]).sum::<f64>())
            .collect();
        assert!((r[0] - 1.0).abs() < 1e-14 && (r[1] - 2.0).abs() < 1e-14 && (r[2] - 3.0).abs() < 1e-14);
        // det = 4 (6 - 1) - 1 (2 - 0) = 18
        assert_eq!(lu.det_sign(), 1.0);
        assert!((lu.log_abs_det() - 18f64.ln()).abs() < 1e-14);
        assert!(lu.rcond() > 0.1 && lu.rcond() <= 1.0);
    }

    #[test]
    fn permutation_flips_sign() {
        let a = [0.0, 1.0, 1.0, 0.0];
        let lu = Lu::factor(&a, 2).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(lu.det_sign(), -1.0);
    }

    #[test]
    fn singular_is_refused() {
        let a = [1.0, 2.0, 2.0, 4.0];
        let lu = Lu::factor(&a, 2).unwrap_or_else(|e| panic!("{e}"));
        assert!(lu.is_singular());
        let mut b = [1.0, 1.0];
        assert!(matches!(lu.solve(&mut b), Err(LinalgError::Singular { .. })));
        assert!(Lu::factor(&[f64::NAN], 1).is_err());
        assert!(Lu::factor(&[1.0, 2.0], 2).is_err());
    }

    /// A Vandermonde matrix `a_ij = x_i^j` with nodes out of order (so that the elimination
    /// pivots), whose determinant is `prod_{i < j} (x_j - x_i)`.
    fn vandermonde(nodes: &[f64]) -> Vec<f64> {
        let n = nodes.len();
        (0..n * n).map(|k| nodes[k / n].powi((k % n) as i32)).collect()
    }

    fn residual(a: &[f64], n: usize, x: &[f64], b: &[f64], transpose: bool) -> f64 {
        (0..n)
            .map(|i| {
                let ax: f64 = (0..n)
                    .map(|j| if transpose { a[j * n + i] } else { a[i * n + j] } * x[j])
                    .sum();
                (ax - b[i]).abs()
            })
            .fold(0.0, f64::max)
    }

    /// Both paths (the stack one up to `SMALL`, faer's above) against the oracles: the residual
    /// of `A x = b` and `A^T x = b`, the Vandermonde determinant, and the condition estimate
    /// against the exact `1 / (||A||_1 ||A^-1||_1)` from the inverse (it is a lower bound of
    /// `||A^-1||_1`, so `rcond >=` the exact value, and within a factor 3 here).
    #[test]
    fn small_and_large_paths_meet_the_oracles() {
        for nodes in [
            vec![0.3, -1.1, 0.9, -0.2, 1.4],
            vec![0.5, -0.7, 1.2, -1.3, 0.1, 0.8, -0.4, 1.0],
            vec![0.5, -0.7, 1.2, -1.3, 0.1, 0.8, -0.4, 1.0, -0.9],
            vec![0.2, -0.6, 1.1, -1.2, 0.0, 0.7, -0.3, 0.9, -1.0, 1.3],
        ] {
            let n = nodes.len();
            let a = vandermonde(&nodes);
            let lu = Lu::factor(&a, n).unwrap_or_else(|e| panic!("{e}"));
            let mut det = 1.0;
            for i in 0..n {
                for j in i + 1..n {
                    det *= nodes[j] - nodes[i];
                }
            }
            assert_eq!(lu.det_sign(), det.signum(), "n = {n}");
            assert!((lu.log_abs_det() - det.abs().ln()).abs() < 1e-12, "n = {n}");
            let b: Vec<f64> = (0..n).map(|i| 1.0 + i as f64 * 0.25).collect();
            for transpose in [false, true] {
                let mut x = b.clone();
                if transpose {
                    lu.solve_transpose(&mut x)
                } else {
                    lu.solve(&mut x)
                }
                .unwrap_or_else(|e| panic!("{e}"));
                let scale = x.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
                assert!(residual(&a, n, &x, &b, transpose) < 1e-13 * scale, "n = {n}");
            }
            let mut inverse_norm = 0.0_f64;
            for j in 0..n {
                let mut e = vec![0.0; n];
                e[j] = 1.0;
                lu.solve(&mut e).unwrap_or_else(|e| panic!("{e}"));
                inverse_norm = inverse_norm.max(e.iter().map(|v| v.abs()).sum());
            }
            let exact = 1.0 / (norm1(&a, n) * inverse_norm);
            assert!(lu.rcond() >= exact * (1.0 - 1e-10), "n = {n}");
            assert!(lu.rcond() <= 3.0 * exact, "n = {n}");
        }
    }

    /// The determinant sign of permutation matrices, row interchanges only: a 5-cycle is even,
    /// a 4-cycle odd; and a zero column is an exactly zero pivot on both paths.
    #[test]
    fn permutations_and_zero_pivots() {
        for (forward, sign) in [(vec![1, 2, 3, 4, 0], 1.0), (vec![1, 2, 3, 0, 4], -1.0)] {
            let n = forward.len();
            let mut a = vec![0.0; n * n];
            for (i, &j) in forward.iter().enumerate() {
                a[i * n + j] = 1.0;
            }
            let lu = Lu::factor(&a, n).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(lu.det_sign(), sign);
            assert_eq!(lu.log_abs_det(), 0.0);
            assert_eq!(lu.rcond(), 1.0);
        }
        for n in [6, 12] {
            let a: Vec<f64> = (0..n * n)
                .map(|k| if k % n == 2 { 0.0 } else { ((k * 7 % 11) as f64).sin() })
                .collect();
            let lu = Lu::factor(&a, n).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!((lu.det_sign(), lu.rcond()), (0.0, 0.0), "n = {n}");
            assert!(lu.is_singular() && lu.log_abs_det() == f64::NEG_INFINITY);
        }
        let empty = Lu::factor(&[], 0).unwrap_or_else(|e| panic!("{e}"));
        assert!(!empty.is_singular() && empty.det_sign() == 1.0);
    }
}

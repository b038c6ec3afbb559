//! The Householder QR decomposition `A = Q R` of a square matrix, for re-orthonormalising a set
//! of tangent vectors (the columns of `A`) while keeping how much each one grew.
//!
//! faer reduces `A` by `n - 1` Householder reflectors (Golub & Van Loan, *Matrix Computations*,
//! 4th ed., 5.2.2), so `Q` is orthogonal to rounding whatever the conditioning of `A`, unlike
//! Gram-Schmidt, whose loss of orthogonality grows with the condition number: that matters
//! here, because tangent vectors driven by the flow all turn towards the most expanding
//! direction and `A` is as ill-conditioned as the spread of the growth rates over one interval.
//! Column `j` of `Q` spans what column `j` of `A` adds to the span of the columns before it,
//! and `|R_jj|` is the length of that new part: the factor by which the `j`-dimensional volume
//! of the first `j` columns exceeds that of the first `j - 1`.

use super::error::{LinalgError, check_finite, check_len};
use faer::MatRef;

/// `Q` (row-major `n x n`, orthogonal) and the diagonal of `R` of the row-major `n x n` matrix
/// `a` (the signs of `R_jj` are faer's; only `|R_jj|` is meaningful across implementations).
pub fn qr_square(a: &[f64], n: usize) -> Result<(Vec<f64>, Vec<f64>), LinalgError> {
    check_len("matrix", a, n * n)?;
    check_finite("matrix", a)?;
    let qr = MatRef::from_row_major_slice(a, n, n).qr();
    let q = qr.compute_Q();
    let r = qr.R();
    let q_rows: Vec<f64> = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| q[(i, j)])
        .collect();
    let diag = (0..n).map(|i| r[(i, i)]).collect();
    Ok((q_rows, diag))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(a: &[f64], n: usize) -> Vec<f64> {
        let (q, d) = qr_square(a, n).unwrap_or_else(|e| panic!("{e}"));
        for r in 0..n {
            for c in 0..n {
                let dot: f64 = (0..n).map(|i| q[i * n + r] * q[i * n + c]).sum();
                assert!(
                    (dot - if r == c { 1.0 } else { 0.0 }).abs() < 1e-14,
                    "Q^T Q at {r},{c}: {dot}"
                );
            }
        }
        // R_00 is the length of the first column, up to sign.
        let col0 = (0..n).map(|i| a[i * n] * a[i * n]).sum::<f64>().sqrt();
        assert!((d[0].abs() - col0).abs() < 1e-13 * col0);
        d
    }

    #[test]
    fn orthogonal_q_and_the_volumes_of_r() {
        let n = 4;
        let a: Vec<f64> = (0..n * n)
            .map(|k| ((k * k + 3) as f64).sin() + if k % 5 == 0 { 2.0 } else { 0.0 })
            .collect();
        let d = check(&a, n);
        // prod |R_jj| = |det A|, from the LU pivots (an independent factorization).
        let lu = crate::linalg::Lu::factor(&a, n).unwrap_or_else(|e| panic!("{e}"));
        let log_det: f64 = d.iter().map(|v| v.abs().ln()).sum();
        assert!(
            (lu.log_abs_det() - log_det).abs() < 1e-12,
            "{} {log_det}",
            lu.log_abs_det()
        );
        // Nearly parallel columns (what tangent vectors become): Q stays orthogonal.
        let b: Vec<f64> = (0..n * n)
            .map(|k| 1.0 + (k / n) as f64 + 1e-9 * ((k * 7) as f64).cos())
            .collect();
        check(&b, n);
        assert!(qr_square(&[f64::NAN], 1).is_err());
    }
}

//! An orthonormal basis of the kernel of a wide matrix `A` (`rows < cols`), from the Householder
//! QR decomposition of `A^T`.
//!
//! `A^T = Q R` with `Q` orthogonal (`cols x cols`) and `R` upper trapezoidal (`cols x rows`, its
//! last `cols - rows` rows zero), so `range(A^T)` lies in the span of the first `rows` columns of
//! `Q`, and the last `cols - rows` columns are orthogonal to every row of `A`: `A q = 0`. When
//! `A` has full row rank they span the kernel exactly. This is how a continuation starts: the
//! tangent of `H(y) = 0` is the kernel of the `m x (m + 1)` Jacobian, found without guessing a
//! bordering vector.

use super::error::{LinalgError, check_finite, check_len};
use faer::MatRef;

/// The last `cols - rows` columns of `Q` in `A^T = Q R`, each as a unit vector, and the
/// magnitude of the smallest diagonal entry of `R` relative to the largest (a rank indicator:
/// near zero when `A` is rank deficient, where the kernel is larger than returned).
pub fn kernel_of_wide(a: &[f64], rows: usize, cols: usize) -> Result<(Vec<Vec<f64>>, f64), LinalgError> {
    check_len("matrix", a, rows * cols)?;
    check_finite("matrix", a)?;
    if rows >= cols {
        return Err(LinalgError::Dimension {
            what: "wide matrix (columns must exceed rows)",
            expected: rows + 1,
            found: cols,
        });
    }
    if rows == 0 {
        let basis = (0..cols)
            .map(|j| (0..cols).map(|i| if i == j { 1.0 } else { 0.0 }).collect())
            .collect();
        return Ok((basis, 1.0));
    }
    // A^T as a cols x rows matrix: the row-major A read column-major.
    let at = MatRef::from_column_major_slice(a, cols, rows);
    let qr = at.qr();
    let q = qr.compute_Q();
    let r = qr.R();
    let diag: Vec<f64> = (0..rows).map(|i| r[(i, i)].abs()).collect();
    let max = diag.iter().cloned().fold(0.0, f64::max);
    let min = diag.iter().cloned().fold(f64::INFINITY, f64::min);
    let rank_indicator = if max > 0.0 { min / max } else { 0.0 };
    let basis: Vec<Vec<f64>> = (rows..cols).map(|j| (0..cols).map(|i| q[(i, j)]).collect()).collect();
    check_finite("kernel basis", &basis.concat())?;
    Ok((basis, rank_indicator))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kernel_of_two_by_three() {
        let a = [1.0, 2.0, 3.0, 0.0, 1.0, -1.0];
        let (k, rank) = kernel_of_wide(&a, 2, 3).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(k.len(), 1);
        assert!(rank > 0.1);
        for r in 0..2 {
            let d: f64 = (0..3).map(|j| a[r * 3 + j] * k[0][j]).sum();
            assert!(d.abs() < 1e-14);
        }
        let nrm: f64 = k[0].iter().map(|x| x * x).sum();
        assert!((nrm - 1.0).abs() < 1e-14);
    }
}

//! Eigenvalues (and eigenvectors) of a real square matrix, by faer's real Schur decomposition
//! (Hessenberg reduction and the Francis double-shift QR algorithm); eigenvalues alone of small
//! matrices by the same algorithm on the stack ([`super::francis`]).
//!
//! Complex eigenvalues of a real matrix come in conjugate pairs; they are returned as [`c64`]
//! in a deterministic order: decreasing real part, then decreasing imaginary part (so the member
//! of a pair with positive imaginary part comes first). Eigenvectors are normalized to unit
//! Euclidean norm; their complex phase is the solver's.

use super::error::{LinalgError, check_finite, check_len};
use super::francis::eigenvalues_small;
use faer::{MatRef, c64};
use std::cmp::Ordering;

/// Eigenvalues with their right eigenvectors, in the same (sorted) order.
#[derive(Clone, Debug, PartialEq)]
pub struct EigenDecomposition {
    /// The eigenvalues, sorted by [`eigen_order`].
    pub values: Vec<c64>,
    /// `vectors[k]` is the unit right eigenvector of `values[k]`.
    pub vectors: Vec<Vec<c64>>,
}

/// An eigenvalue with its eigenvector, before sorting.
type EigenPair = (c64, Vec<c64>);

/// The order of the returned eigenvalues: decreasing real part, then decreasing imaginary part.
pub fn eigen_order(a: &c64, b: &c64) -> Ordering {
    b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im))
}

/// Eigenvalues of the row-major `n x n` matrix `a` (up to [`super::francis::MAX_DIM`] by the
/// Francis iteration of [`super::francis`], beyond that or if it fails to converge by faer).
pub fn eigenvalues(a: &[f64], n: usize) -> Result<Vec<c64>, LinalgError> {
    check_len("matrix", a, n * n)?;
    check_finite("matrix", a)?;
    if n == 0 {
        return Ok(Vec::new());
    }
    let mut values = match eigenvalues_small(a, n) {
        Some(values) => values,
        None => MatRef::from_row_major_slice(a, n, n)
            .eigenvalues()
            .map_err(|_| LinalgError::NoConvergence { what: "eigenvalues" })?,
    };
    check_finite(
        "eigenvalues",
        &values.iter().flat_map(|v| [v.re, v.im]).collect::<Vec<_>>(),
    )?;
    values.sort_by(eigen_order);
    Ok(values)
}

/// Eigenvalues and unit right eigenvectors of the row-major `n x n` matrix `a`.
pub fn eigen(a: &[f64], n: usize) -> Result<EigenDecomposition, LinalgError> {
    check_len("matrix", a, n * n)?;
    check_finite("matrix", a)?;
    if n == 0 {
        return Ok(EigenDecomposition {
            values: Vec::new(),
            vectors: Vec::new(),
        });
    }
    let evd = MatRef::from_row_major_slice(a, n, n)
        .eigen()
        .map_err(|_| LinalgError::NoConvergence { what: "eigen" })?;
    let s = evd.S();
    let u = evd.U();
    let mut pairs: Vec<EigenPair> = (0..n)
        .map(|k| {
            let lambda = s[k];
            let mut v: Vec<c64> = (0..n).map(|i| u[(i, k)]).collect();
            let norm = v.iter().map(c64::norm_sqr).sum::<f64>().sqrt();
            if norm > 0.0 && norm.is_finite() {
                for c in &mut v {
                    *c /= norm;
                }
            }
            (lambda, v)
        })
        .collect();
    let flat: Vec<f64> = pairs
        .iter()
        .flat_map(|(l, v)| [l.re, l.im].into_iter().chain(v.iter().flat_map(|c| [c.re, c.im])))
        .collect();
    check_finite("eigen decomposition", &flat)?;
    pairs.sort_by(|a, b| eigen_order(&a.0, &b.0));
    let (values, vectors) = pairs.into_iter().unzip();
    Ok(EigenDecomposition { values, vectors })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_and_real() {
        // Block diag(rotation generator with eigenvalues 1 +- 2i, 3, -1).
        let a = [
            1.0, -2.0, 0.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0, 0.0, -1.0,
        ];
        let v = eigenvalues(&a, 4).unwrap_or_else(|e| panic!("{e}"));
        let expected = [
            c64::new(3.0, 0.0),
            c64::new(1.0, 2.0),
            c64::new(1.0, -2.0),
            c64::new(-1.0, 0.0),
        ];
        for (got, want) in v.iter().zip(expected) {
            assert!(
                (got.re - want.re).abs() < 1e-13 && (got.im - want.im).abs() < 1e-13,
                "{v:?}"
            );
        }
        let d = eigen(&a, 4).unwrap_or_else(|e| panic!("{e}"));
        // A v = lambda v for each pair.
        for (l, vec) in d.values.iter().zip(&d.vectors) {
            for i in 0..4 {
                let av: c64 = (0..4).map(|j| vec[j] * a[i * 4 + j]).sum();
                let lv = l * vec[i];
                assert!((av.re - lv.re).abs() < 1e-13 && (av.im - lv.im).abs() < 1e-13);
            }
        }
        assert!(eigenvalues(&[f64::INFINITY], 1).is_err());
    }
}

//! An orthonormal basis of the null space of one row `v^T` (the hyperplane `v . x = 0`) and of its
//! orthogonal complement (the line along `v`), from a single Householder reflector.
//!
//! With `k = argmax |v_i|` and `sigma = sign(v_k) |v|`, the reflector
//! `H = I - 2 w w^T / (w^T w)`, `w = v + sigma e_k`, is symmetric and orthogonal and maps `v` to
//! `-sigma e_k`. Hence column `k` of `H` is `-v / sigma` (the unit normal up to sign) and the other
//! `n - 1` columns are orthonormal and orthogonal to `v`: a basis of `ker v^T`. Choosing the
//! largest entry for `k` keeps `|w_k| >= |v|`, so there is no cancellation; the basis is
//! orthonormal to rounding, whatever `v`.

use super::error::{LinalgError, check_finite, check_len};
use crate::linalg::dense;

/// The splitting `R^n = span(v) + ker(v^T)` into orthonormal bases.
#[derive(Clone, Debug, PartialEq)]
pub struct RowComplement {
    /// The dimension `n` of the space.
    pub n: usize,
    /// `v / |v|`, the unit normal of the hyperplane.
    pub normal: Vec<f64>,
    /// `n x (n - 1)`, row-major: orthonormal columns spanning `{x : v . x = 0}`.
    pub basis: Vec<f64>,
}

impl RowComplement {
    /// `Q^T x` (length `n - 1`): coordinates of `x` in the null-space basis.
    pub fn project(&self, x: &[f64]) -> Result<Vec<f64>, LinalgError> {
        let (n, k) = (self.n, self.n.saturating_sub(1));
        check_len("vector", x, n)?;
        Ok((0..k)
            .map(|j| (0..n).map(|i| self.basis[i * k + j] * x[i]).sum())
            .collect())
    }

    /// `Q z` (length `n`): the vector of the hyperplane with coordinates `z`.
    pub fn lift(&self, z: &[f64]) -> Result<Vec<f64>, LinalgError> {
        let (n, k) = (self.n, self.n.saturating_sub(1));
        check_len("coordinates", z, k)?;
        Ok((0..n)
            .map(|i| (0..k).map(|j| self.basis[i * k + j] * z[j]).sum())
            .collect())
    }

    /// `Q^T A Q` for a row-major `n x n` matrix `A`: `A` restricted to the hyperplane (exactly
    /// the restriction when `A` maps the hyperplane into itself).
    pub fn restrict(&self, a: &[f64]) -> Result<Vec<f64>, LinalgError> {
        let (n, k) = (self.n, self.n.saturating_sub(1));
        check_len("matrix", a, n * n)?;
        // A Q, n x k
        let mut aq = vec![0.0; n * k];
        for i in 0..n {
            for l in 0..n {
                let ail = a[i * n + l];
                if ail != 0.0 {
                    for j in 0..k {
                        aq[i * k + j] += ail * self.basis[l * k + j];
                    }
                }
            }
        }
        let mut out = vec![0.0; k * k];
        for r in 0..k {
            for i in 0..n {
                let q = self.basis[i * k + r];
                if q != 0.0 {
                    for j in 0..k {
                        out[r * k + j] += q * aq[i * k + j];
                    }
                }
            }
        }
        Ok(out)
    }
}

/// The orthonormal bases of `ker v^T` and `span v` (see the module doc).
pub fn null_space_of_row(v: &[f64]) -> Result<RowComplement, LinalgError> {
    check_finite("row vector", v)?;
    let n = v.len();
    let norm = dense::norm(v);
    if n == 0 || norm == 0.0 || !norm.is_finite() {
        return Err(LinalgError::ZeroVector { what: "row vector" });
    }
    let k = (0..n).fold(0, |best, i| if v[i].abs() > v[best].abs() { i } else { best });
    let sigma = if v[k] >= 0.0 { norm } else { -norm };
    let mut w = v.to_vec();
    w[k] += sigma;
    // w^T w = 2 sigma (sigma + v_k), never small because |v_k| >= |v| / sqrt(n) and signs agree.
    let wtw = 2.0 * sigma * (sigma + v[k]);
    let normal: Vec<f64> = v.iter().map(|x| x / norm).collect();
    let cols = n - 1;
    let mut basis = vec![0.0; n * cols];
    for i in 0..n {
        let mut c = 0;
        for j in 0..n {
            if j == k {
                continue;
            }
            let delta = if i == j { 1.0 } else { 0.0 };
            basis[i * cols + c] = delta - 2.0 * w[i] * w[j] / wtw;
            c += 1;
        }
    }
    Ok(RowComplement { n, normal, basis })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orthonormal_and_orthogonal() {
        for v in [
            vec![3.0, -4.0, 1.0, 0.5],
            vec![0.0, 0.0, -2.0],
            vec![1e-300, 1.0],
            vec![5.0],
        ] {
            let rc = null_space_of_row(&v).unwrap_or_else(|e| panic!("{e}"));
            let n = v.len();
            let k = n - 1;
            for a in 0..k {
                let dot_v: f64 = (0..n).map(|i| rc.basis[i * k + a] * v[i]).sum();
                assert!(dot_v.abs() < 1e-14 * (1.0 + v.iter().map(|x| x.abs()).sum::<f64>()));
                for b in 0..k {
                    let d: f64 = (0..n).map(|i| rc.basis[i * k + a] * rc.basis[i * k + b]).sum();
                    assert!((d - if a == b { 1.0 } else { 0.0 }).abs() < 1e-15);
                }
            }
        }
        assert!(null_space_of_row(&[0.0, 0.0]).is_err());
    }
}

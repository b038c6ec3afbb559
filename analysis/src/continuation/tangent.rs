//! The unit tangent of the branch `H(y) = 0`: the kernel of the `m x (m + 1)` Jacobian.
//!
//! At a regular point `J = dH/dy` has rank `m` and a one-dimensional kernel. Given the previous
//! tangent `t_prev`, the bordered system
//!
//! ```text
//! [ J       ] t~ = [ 0 ]
//! [ t_prev^T]      [ 1 ]
//! ```
//!
//! is regular as long as `t_prev` is not orthogonal to the kernel, and `t = t~ / |t~|` is the
//! tangent with `t_prev . t > 0`: the orientation is inherited, never guessed, so the branch is
//! traversed consistently through folds (where the parameter component of `t` changes sign).
//!
//! The same factorization gives the branch-point test: with `M = [J; t_prev^T]` and
//! `[J; t^T] = M + e_(m+1) (t - t_prev)^T`, the matrix determinant lemma gives
//! `det [J; t^T] = det M (1 + (t - t_prev)^T M^-1 e_(m+1)) = det M (t . t~) = det M |t~|`
//! (using `t_prev . t~ = 1`). Its sign is constant along a branch except at a branch point,
//! where the kernel of `J` is two-dimensional and it changes sign; at a fold it does not.
//!
//! Where the bordered matrix is singular to working precision (exactly at a branch point), the
//! tangent is taken from the kernel as for the first one, and the determinant is reported as
//! it is (its sign possibly zero), so that location sees the zero.
//!
//! The first tangent, with no previous one, is the last column of `Q` in `J^T = Q R`
//! ([`crate::linalg::kernel_of_wide`]).

use crate::linalg::dense;
use crate::linalg::{LinalgError, Lu, kernel_of_wide};

/// A unit tangent with the determinant of the bordered Jacobian `[J; t^T]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Tangent {
    /// The unit vector spanning `ker J` (`J` the `m x (m + 1)` Jacobian `dH/dy`).
    pub t: Vec<f64>,
    /// Sign of `det [J; t^T]`.
    pub det_sign: f64,
    /// `ln |det [J; t^T]|`.
    pub log_abs_det: f64,
    /// Estimated reciprocal condition number of the bordered matrix.
    pub rcond: f64,
}

/// `[J; row^T]`, the `(m + 1) x (m + 1)` row-major bordered matrix.
pub fn bordered(jac: &[f64], row: &[f64]) -> Vec<f64> {
    let mut b = Vec::with_capacity(jac.len() + row.len());
    b.extend_from_slice(jac);
    b.extend_from_slice(row);
    b
}

/// The tangent at a point with Jacobian `jac` (`m x (m + 1)`), oriented along `prev`.
pub fn tangent(jac: &[f64], prev: &[f64]) -> Result<Tangent, LinalgError> {
    let m1 = prev.len();
    if m1 == 0 {
        return Err(LinalgError::ZeroVector {
            what: "previous tangent",
        });
    }
    let lu = Lu::factor(&bordered(jac, prev), m1)?;
    if lu.is_singular() {
        // Exactly at a branch point (or with `prev` orthogonal to the kernel): the kernel from
        // QR, oriented along `prev`; the determinant is zero to working precision.
        let (mut t, _) = initial_tangent(jac, m1, 0)?;
        if dense::dot(&t, prev) < 0.0 {
            for v in &mut t {
                *v = -*v;
            }
        }
        return Ok(Tangent {
            t,
            det_sign: lu.det_sign(),
            log_abs_det: lu.log_abs_det(),
            rcond: lu.rcond(),
        });
    }
    let mut t = vec![0.0; m1];
    t[m1 - 1] = 1.0;
    lu.solve(&mut t)?;
    let norm = t.iter().map(|v| v * v).sum::<f64>().sqrt();
    if !(norm > 0.0 && norm.is_finite()) {
        return Err(LinalgError::ZeroVector { what: "tangent" });
    }
    for v in &mut t {
        *v /= norm;
    }
    Ok(Tangent {
        t,
        det_sign: lu.det_sign(),
        log_abs_det: lu.log_abs_det() + norm.ln(),
        rcond: lu.rcond(),
    })
}

/// The first tangent, from the kernel of `jac` (`m x (m + 1)`), oriented so that component
/// `param` is positive (or, if it vanishes, the first component that does not). Also returns
/// the rank indicator of [`kernel_of_wide`] (near zero at a branch point).
pub fn initial_tangent(jac: &[f64], m1: usize, param: usize) -> Result<(Vec<f64>, f64), LinalgError> {
    if m1 == 0 || param >= m1 {
        return Err(LinalgError::Dimension {
            what: "parameter index",
            expected: m1,
            found: param,
        });
    }
    let (kernel, rank) = kernel_of_wide(jac, m1 - 1, m1)?;
    let mut t = kernel
        .into_iter()
        .next()
        .ok_or(LinalgError::ZeroVector { what: "kernel" })?;
    let scale = t.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let tiny = 1e-12 * scale;
    let pivot = if t[param].abs() > tiny {
        param
    } else {
        t.iter().position(|v| v.abs() > tiny).unwrap_or(param)
    };
    if t[pivot] < 0.0 {
        for v in &mut t {
            *v = -*v;
        }
    }
    Ok((t, rank))
}

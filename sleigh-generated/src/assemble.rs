//! Assembly of `rhs`, its Jacobian and parameter derivatives from the generated pieces.
//!
//! Generated kernels evaluate `N`, the force parts and their derivatives straight-line; this
//! module turns them into
//!
//! ```text
//!     r       = N^-1 (g + f)
//!     dr/dxi  = N^-1 ( d(g + f)/dxi - (dN/dxi)[r] ),    (dN/dxi)[r]_ij = sum_k dN_ik/dxi_j r_k
//!     dr/dp   = N^-1 ( d(g + f)/dp  - (dN/dp)[r] )
//! ```
//!
//! without ever forming `N^-1`. Compiled and interpreted models both call these functions, so
//! the two perform the same floating-point operations in the same order. Tensors are dense and
//! row-major: `dn[(i * dim + k) * cols + j] = d N_ik / d z_j`.

use crate::Parts;
use crate::linalg::{lu_factor, lu_solve, lu_solve_columns};

/// The four force parts of a model, each of length `dim` (or `dim x cols` for derivatives).
#[derive(Clone, Copy)]
pub struct ForceParts<'a> {
    pub conservative: &'a [f64],
    pub dissipative: &'a [f64],
    pub applied: &'a [f64],
    pub time: &'a [f64],
}

/// `g = g_con + [dissipation] g_dis + [forcing] g_app`.
#[inline]
pub fn autonomous(parts: Parts, f: ForceParts, out: &mut [f64]) {
    for i in 0..out.len() {
        let mut v = f.conservative[i];
        if parts.dissipation {
            v += f.dissipative[i];
        }
        if parts.forcing {
            v += f.applied[i];
        }
        out[i] = v;
    }
}

/// `f = [forcing] f_time`.
#[inline]
pub fn forcing(parts: Parts, f: ForceParts, out: &mut [f64]) {
    for i in 0..out.len() {
        out[i] = if parts.forcing { f.time[i] } else { 0.0 };
    }
}

/// Sum of all included parts: `g + f`.
#[inline]
fn total(parts: Parts, f: ForceParts, i: usize) -> f64 {
    let mut v = f.conservative[i];
    if parts.dissipation {
        v += f.dissipative[i];
    }
    if parts.forcing {
        v += f.applied[i];
        v += f.time[i];
    }
    v
}

/// Factors `n` in place and solves for the right-hand side into `out`.
#[inline]
pub fn rhs(dim: usize, parts: Parts, n: &mut [f64], piv: &mut [usize], f: ForceParts, out: &mut [f64]) {
    for (i, o) in out.iter_mut().enumerate().take(dim) {
        *o = total(parts, f, i);
    }
    lu_factor(n, dim, piv);
    lu_solve(n, dim, piv, out);
}

/// `N^-1 (d(g+f)/dz - (dN/dz)[r])` for `cols` variables `z`, given the factored `N` and `r`.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn derivative(
    dim: usize,
    cols: usize,
    parts: Parts,
    lu: &[f64],
    piv: &[usize],
    df: ForceParts,
    dn: &[f64],
    r: &[f64],
    out: &mut [f64],
) {
    for i in 0..dim {
        for j in 0..cols {
            out[i * cols + j] = total(parts, df, i * cols + j);
        }
        for k in 0..dim {
            let rk = r[k];
            let base = (i * dim + k) * cols;
            for j in 0..cols {
                out[i * cols + j] -= dn[base + j] * rk;
            }
        }
    }
    lu_solve_columns(lu, dim, piv, out, cols);
}

/// `dE/dt = [dissipation] P_dis + [forcing] (P_app + P_time)`.
#[inline]
pub fn power(parts: Parts, dissipative: f64, applied: f64, time: f64) -> f64 {
    let mut p = 0.0;
    if parts.dissipation {
        p += dissipative;
    }
    if parts.forcing {
        p += applied + time;
    }
    p
}

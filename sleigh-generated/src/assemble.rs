//! Assembly of `rhs`, its Jacobian and parameter derivatives from the generated pieces.
//!
//! The reduced mass matrix is block diagonal: `N = diag(N_vv, I)` with `N_vv` (k x k) on the
//! quasi-velocity rows and unit rows for the shape variables. Generated kernels evaluate `N_vv`,
//! the force parts and their derivatives straight-line; this module turns them into
//!
//! ```text
//!     r       = N^-1 (g + f)
//!     dr/dz   = N^-1 ( d(g + f)/dz - (dN/dz)[r] ),    (dN/dz)[r]_aj = sum_b dN_ab/dz_j r_b
//! ```
//!
//! for `z` the state (Jacobian) or the parameters, without ever forming `N^-1`: an LU of `N_vv`
//! solves the velocity rows and the shape rows need no solve. `dN/dz` is sparse and given as a
//! list of nonzero entries `(a, b, j)` (velocity-block indices, column) with their values.
//! Compiled and interpreted models both call these functions, so the two perform the same
//! floating-point operations in the same order.

use crate::Parts;
use crate::linalg::{lu_factor, lu_solve_mapped};

/// The four force parts of a model, each of length `dim` (or `dim x cols` for derivatives),
/// evaluated at one state; [`Parts`] chooses which of them count.
#[derive(Clone, Copy)]
pub struct ForceParts<'a> {
    /// `g_con`, from the kinetic and potential energies through the kinematics: always included.
    pub conservative: &'a [f64],
    /// `g_dis`, from the Rayleigh function: included with [`Parts::dissipation`].
    pub dissipative: &'a [f64],
    /// `g_app`, the autonomous part of the applied forces: included with [`Parts::forcing`].
    pub applied: &'a [f64],
    /// `f(t, xi)`, every term with an explicit `t` (time-dependent forces, and the terms that
    /// moving constraints bring): included with [`Parts::forcing`].
    pub time: &'a [f64],
}

/// `g = g_con + [dissipation] g_dis + [forcing] g_app`.
#[inline]
pub fn autonomous(parts: Parts, f: ForceParts, out: &mut [f64]) {
    for (i, o) in out.iter_mut().enumerate() {
        let mut v = f.conservative[i];
        if parts.dissipation {
            v += f.dissipative[i];
        }
        if parts.forcing {
            v += f.applied[i];
        }
        *o = v;
    }
}

/// `f = [forcing] f_time`.
#[inline]
pub fn forcing(parts: Parts, f: ForceParts, out: &mut [f64]) {
    for (i, o) in out.iter_mut().enumerate() {
        *o = if parts.forcing { f.time[i] } else { 0.0 };
    }
}

/// Sum of all included parts at flat index `i`: `g + f`.
#[inline(always)]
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

/// Factors `n_vv` (k x k, `k = velocity.len()`) in place and solves for the right-hand side.
#[inline(always)]
pub fn rhs(velocity: &[usize], parts: Parts, n_vv: &mut [f64], piv: &mut [usize], f: ForceParts, out: &mut [f64]) {
    for (i, o) in out.iter_mut().enumerate() {
        *o = total(parts, f, i);
    }
    let k = velocity.len();
    lu_factor(n_vv, k, piv);
    solve_rows(velocity, n_vv, piv, out, 1);
}

/// Factors `n_vv` (k x k, `k = piv.len()`) in place, for [`derivative`] when the right-hand side
/// is known already.
#[inline(always)]
pub fn factor(n_vv: &mut [f64], piv: &mut [usize]) {
    lu_factor(n_vv, piv.len(), piv);
}

/// Solves the velocity rows of `m` (row-major, `cols` columns) in place with the factored `N_vv`.
#[inline(always)]
fn solve_rows(velocity: &[usize], lu: &[f64], piv: &[usize], m: &mut [f64], cols: usize) {
    lu_solve_mapped(lu, velocity.len(), piv, m, cols, |a| velocity[a]);
}

/// `N^-1 (d(g+f)/dz - (dN/dz)[r])` for `cols` variables `z`, given the factored `N_vv`, the
/// nonzero entries of `dN/dz` and `r`; written into `out` (dim x cols).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn derivative(
    velocity: &[usize],
    cols: usize,
    parts: Parts,
    lu: &[f64],
    piv: &[usize],
    df: ForceParts,
    dn_index: &[(usize, usize, usize)],
    dn: &[f64],
    r: &[f64],
    out: &mut [f64],
) {
    for (i, o) in out.iter_mut().enumerate() {
        *o = total(parts, df, i);
    }
    for (&(a, b, j), v) in dn_index.iter().zip(dn) {
        out[velocity[a] * cols + j] -= v * r[velocity[b]];
    }
    solve_rows(velocity, lu, piv, out, cols);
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

/// The power of the constraint forces along the drift of affine kinematics, `c0 + c . rhs`
/// (always included: the constraints are part of every model's conservative part).
#[inline]
pub fn drift_power(c0: f64, c: &[f64], rhs: &[f64]) -> f64 {
    c.iter().zip(rhs).fold(c0, |p, (ci, ri)| p + ci * ri)
}

/// The multipliers of the constraints at the accelerations `rhs` of the right-hand side:
/// `lambda = (W W^T)^-1 (W M S nu' + W (bias + dR/dq_dot - Q))`, from `metric = W W^T`
/// (m x m, factored in place), `rates = W M S` (m x k, `k = velocity.len()`) and the four parts
/// `f` of the rest (m each), chosen by `parts` as the forces are (see
/// `codegen::mechanics::multipliers` for the mathematics).
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn constraint_forces(
    velocity: &[usize],
    parts: Parts,
    metric: &mut [f64],
    piv: &mut [usize],
    rates: &[f64],
    f: ForceParts,
    rhs: &[f64],
    out: &mut [f64],
) {
    let (m, k) = (piv.len(), velocity.len());
    for (i, o) in out[..m].iter_mut().enumerate() {
        *o = velocity
            .iter()
            .enumerate()
            .fold(total(parts, f, i), |acc, (a, &v)| acc + rates[i * k + a] * rhs[v]);
    }
    lu_factor(metric, m, piv);
    lu_solve_mapped(metric, m, piv, out, 1, |a| a);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn block_solve_matches_a_full_solve() {
        // State order (w, s, u): velocities at 0 and 2, a shape at 1.
        let velocity = [0, 2];
        let mut n_vv = [2.0, 0.5, 0.5, 3.0];
        let mut piv = [0; 2];
        let g = [1.0, -2.0, 4.0];
        let zero = [0.0; 3];
        let parts = ForceParts {
            conservative: &g,
            dissipative: &zero,
            applied: &zero,
            time: &zero,
        };
        let mut out = [0.0; 3];
        rhs(&velocity, Parts::ALL, &mut n_vv, &mut piv, parts, &mut out);
        // [2 .5; .5 3] [x0; x2] = [1; 4]
        let det = 2.0 * 3.0 - 0.25;
        assert!((out[0] - (3.0 * 1.0 - 0.5 * 4.0) / det).abs() < 1e-15);
        assert!((out[2] - (2.0 * 4.0 - 0.5 * 1.0) / det).abs() < 1e-15);
        assert_eq!(out[1], -2.0);
    }
}

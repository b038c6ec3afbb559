//! The derivatives the generated code evaluates besides the equations themselves: the Jacobians
//! `d g / d xi` and `d f / d xi` of every force part, the nonzero entries of `d N_vv / d xi_j`,
//! and the same with respect to the parameters (`d / d p`), all exact.
//!
//! They belong to the derivation rather than to lowering because they can grow: differentiating
//! is where nested functions multiply (see [`crate::symbolic::budget`]), so they are computed,
//! and checked, wherever the equations are (`sleigh check` included).

use super::reduction::ReducedEquations;
use crate::symbolic::{Expr, Symbol};

/// Row-major arrays; `dn_index[i] = (a, b, j)` names `dn[i] = d N_vv[a][b] / d xi_j`, and
/// `dn_dp_index` likewise with `p_j`.
pub struct Jacobians {
    /// `dim x dim` each.
    pub dg_conservative: Vec<Expr>,
    pub dg_dissipative: Vec<Expr>,
    pub dg_applied: Vec<Expr>,
    pub df_time: Vec<Expr>,
    pub dn_index: Vec<(usize, usize, usize)>,
    pub dn: Vec<Expr>,
    /// `dim x P` each.
    pub dg_conservative_dp: Vec<Expr>,
    pub dg_dissipative_dp: Vec<Expr>,
    pub dg_applied_dp: Vec<Expr>,
    pub df_time_dp: Vec<Expr>,
    pub dn_dp_index: Vec<(usize, usize, usize)>,
    pub dn_dp: Vec<Expr>,
}

/// `d v_i / d z_j` as a row-major `len(v) x len(z)` array.
pub fn gradient(v: &[Expr], z: &[Symbol]) -> Vec<Expr> {
    v.iter().flat_map(|e| z.iter().map(move |s| e.diff(*s))).collect()
}

/// The nonzero entries of `d n_vv / d z` with their `(a, b, j)` positions.
pub fn block_gradient(n_vv: &[Vec<Expr>], z: &[Symbol]) -> (Vec<(usize, usize, usize)>, Vec<Expr>) {
    let mut index = Vec::new();
    let mut values = Vec::new();
    for (a, row) in n_vv.iter().enumerate() {
        for (b, e) in row.iter().enumerate() {
            for (j, s) in z.iter().enumerate() {
                let d = e.diff(*s);
                if !d.is_zero() {
                    index.push((a, b, j));
                    values.push(d);
                }
            }
        }
    }
    (index, values)
}

/// The velocity block `N_vv` of `N` (the shape rows are unit rows).
pub fn velocity_block(eq: &ReducedEquations) -> Vec<Vec<Expr>> {
    let vel = &eq.velocity_indices;
    vel.iter()
        .map(|&a| vel.iter().map(|&b| eq.n[a][b].clone()).collect())
        .collect()
}

pub fn jacobians(eq: &ReducedEquations, params: &[Symbol]) -> Jacobians {
    let n_vv = velocity_block(eq);
    let dg_conservative = gradient(&eq.g_conservative, &eq.state);
    let dg_dissipative = gradient(&eq.g_dissipative, &eq.state);
    let dg_applied = gradient(&eq.g_applied, &eq.state);
    let df_time = gradient(&eq.f_time, &eq.state);
    let (dn_index, dn) = block_gradient(&n_vv, &eq.state);
    let dg_conservative_dp = gradient(&eq.g_conservative, params);
    let dg_dissipative_dp = gradient(&eq.g_dissipative, params);
    let dg_applied_dp = gradient(&eq.g_applied, params);
    let df_time_dp = gradient(&eq.f_time, params);
    let (dn_dp_index, dn_dp) = block_gradient(&n_vv, params);
    Jacobians {
        dg_conservative,
        dg_dissipative,
        dg_applied,
        df_time,
        dn_index,
        dn,
        dg_conservative_dp,
        dg_dissipative_dp,
        dg_applied_dp,
        df_time_dp,
        dn_dp_index,
        dn_dp,
    }
}

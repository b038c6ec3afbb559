//! The derivatives the generated code evaluates besides the equations themselves: the Jacobians
//! `d g / d xi` and `d f / d xi` of every force part, the nonzero entries of `d N_vv / d xi_j`,
//! and the same with respect to the parameters (`d / d p`), and the gradient and Hessian of
//! the energy in the state, all exact.
//!
//! They belong to the derivation rather than to lowering because they can grow: differentiating
//! is where nested functions multiply (see [`crate::symbolic::budget`]), so they are computed,
//! and checked, wherever the equations are (`sleigh check` included).
//!
//! Each array mixes several spec items (`g_conservative` comes from the kinetic energy, the
//! kinematics and the potential). When one is too large, the items that feed it are
//! differentiated alone, as often as the array needs, under a fresh budget, and the first that
//! is too large by itself is blamed ([`suspects`]); if none is, the item the array is derived
//! from (the kinetic energy, the Rayleigh function, the first force).

use super::convert::Converter;
use super::reduction::ReducedEquations;
use super::too_large::{Subject, Suspect, kinematics_suspects};
use crate::symbolic::{Expr, Symbol};
use model_spec::{Diagnostic, Span};

/// Row-major arrays; `dn_index[i] = (a, b, j)` names `dn[i] = d N_vv[a][b] / d xi_j`, and
/// `dn_dp_index` likewise with `p_j`.
pub struct Jacobians {
    /// `d g_con / d xi`, dim x dim.
    pub dg_conservative: Vec<Expr>,
    /// `d g_dis / d xi`, dim x dim.
    pub dg_dissipative: Vec<Expr>,
    /// `d g_app / d xi`, dim x dim.
    pub dg_applied: Vec<Expr>,
    /// `d f / d xi`, dim x dim.
    pub df_time: Vec<Expr>,
    /// `(a, b, j)` of each entry of `dn`: velocity-block row and column, state index.
    pub dn_index: Vec<(usize, usize, usize)>,
    /// The nonzero derivatives `d N_vv[a][b] / d xi_j`, in the order of `dn_index`.
    pub dn: Vec<Expr>,
    /// `d g_con / d p`, dim x P (P parameters).
    pub dg_conservative_dp: Vec<Expr>,
    /// `d g_dis / d p`, dim x P.
    pub dg_dissipative_dp: Vec<Expr>,
    /// `d g_app / d p`, dim x P.
    pub dg_applied_dp: Vec<Expr>,
    /// `d f / d p`, dim x P.
    pub df_time_dp: Vec<Expr>,
    /// `(a, b, j)` of each entry of `dn_dp`: velocity-block row and column, parameter index.
    pub dn_dp_index: Vec<(usize, usize, usize)>,
    /// The nonzero derivatives `d N_vv[a][b] / d p_j`, in the order of `dn_dp_index`.
    pub dn_dp: Vec<Expr>,
    /// `d E / d xi`, dim.
    pub energy_gradient: Vec<Expr>,
    /// `d^2 E / d xi_i d xi_j`, dim x dim; each entry below the diagonal is the one above it
    /// (the derivatives are taken once, in the order `d/d xi_j` of `d E / d xi_i`, `j >= i`).
    pub energy_hessian: Vec<Expr>,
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

/// Which force part an array differentiates, and with respect to what: what to suspect when it
/// is too large.
#[derive(Clone, Copy)]
enum Part {
    Conservative,
    Dissipative,
    Applied,
    MassMatrix,
    Energy,
}

#[derive(Clone, Copy, PartialEq)]
enum Wrt {
    State,
    Parameters,
}

pub fn jacobians(conv: &Converter, eq: &ReducedEquations) -> Result<Jacobians, Diagnostic> {
    let sym = conv.symbols;
    let params: Vec<Symbol> = (0..sym.param_count()).map(|i| sym.param(i)).collect();
    let fits = |part, wrt| {
        let (span, subject) = derived_from(conv, part);
        conv.fits_blaming(span, subject, || suspects(conv, part, wrt))
    };
    let n_vv = velocity_block(eq);
    let dg_conservative = gradient(&eq.g_conservative, &eq.state);
    fits(Part::Conservative, Wrt::State)?;
    let dg_dissipative = gradient(&eq.g_dissipative, &eq.state);
    fits(Part::Dissipative, Wrt::State)?;
    let dg_applied = gradient(&eq.g_applied, &eq.state);
    let df_time = gradient(&eq.f_time, &eq.state);
    fits(Part::Applied, Wrt::State)?;
    let (dn_index, dn) = block_gradient(&n_vv, &eq.state);
    fits(Part::MassMatrix, Wrt::State)?;
    let dg_conservative_dp = gradient(&eq.g_conservative, &params);
    fits(Part::Conservative, Wrt::Parameters)?;
    let dg_dissipative_dp = gradient(&eq.g_dissipative, &params);
    fits(Part::Dissipative, Wrt::Parameters)?;
    let dg_applied_dp = gradient(&eq.g_applied, &params);
    let df_time_dp = gradient(&eq.f_time, &params);
    fits(Part::Applied, Wrt::Parameters)?;
    let (dn_dp_index, dn_dp) = block_gradient(&n_vv, &params);
    fits(Part::MassMatrix, Wrt::Parameters)?;
    let energy_gradient = gradient(std::slice::from_ref(&eq.energy), &eq.state);
    let energy_hessian = symmetric_hessian(&energy_gradient, &eq.state);
    fits(Part::Energy, Wrt::State)?;
    Ok(Jacobians {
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
        energy_gradient,
        energy_hessian,
    })
}

/// `d grad_i / d z_j` (row-major, `len(z)` square) for the gradient `grad` of one function: the
/// upper triangle differentiated, the lower one its mirror (the derivatives commute, and their
/// canonical forms are equal).
fn symmetric_hessian(grad: &[Expr], z: &[Symbol]) -> Vec<Expr> {
    let n = z.len();
    let mut h = vec![Expr::zero(); n * n];
    for i in 0..n {
        for j in i..n {
            let d = grad[i].diff(z[j]);
            h[j * n + i] = d.clone();
            h[i * n + j] = d;
        }
    }
    h
}

/// The items that feed the Jacobian of `part`, each with the derivatives the Jacobian takes of it.
fn suspects<'s>(conv: &Converter<'s>, part: Part, wrt: Wrt) -> Vec<Suspect<'s>> {
    let spec = conv.spec;
    let sym = conv.symbols;
    let n = spec.coordinates.len();
    let coords: Vec<Symbol> = (0..n).map(|i| sym.coord(i)).collect();
    let rates: Vec<Symbol> = (0..n).map(|i| sym.coord_rate(i)).collect();
    let params: Vec<Symbol> = (0..sym.param_count()).map(|i| sym.param(i)).collect();
    let both: Vec<Symbol> = coords.iter().chain(&rates).copied().collect();
    // The second differentiation: in the state (through q and q_dot) or in the parameters.
    let then = |state: &[Symbol]| match wrt {
        Wrt::State => state.to_vec(),
        Wrt::Parameters => params.clone(),
    };
    let mut suspects = Vec::new();
    match part {
        // The energy's Hessian takes the potential's second derivatives, as g_con's Jacobian does.
        Part::Conservative | Part::Energy => {
            if let Some(e) = &spec.potential {
                suspects.push(Suspect {
                    expr: e,
                    subject: "the second derivatives of this potential",
                    first: coords.clone(),
                    second: then(&coords),
                });
            }
        }
        Part::Dissipative => {
            if let Some(e) = &spec.rayleigh {
                suspects.push(Suspect {
                    expr: e,
                    subject: "the second derivatives of this Rayleigh function",
                    first: rates.clone(),
                    second: then(&both),
                });
            }
        }
        Part::Applied => {
            for force in &spec.forces {
                let mut first = then(&both);
                first.push(sym.time());
                suspects.push(Suspect {
                    expr: &force.expr,
                    subject: "the derivatives of this force",
                    first,
                    second: Vec::new(),
                });
            }
        }
        Part::MassMatrix => {}
    }
    let params_then = (wrt == Wrt::Parameters).then_some(params.as_slice());
    suspects.extend(kinematics_suspects(conv, params_then));
    suspects
}

/// The item the Jacobian of `part` is derived from, blamed when no suspect is too large alone.
fn derived_from(conv: &Converter, part: Part) -> (Span, Subject) {
    let spec = conv.spec;
    let kinetic = (
        super::kinetic_span(spec),
        Subject::Derived("the Jacobian of the equations of motion derived from this kinetic energy"),
    );
    match part {
        Part::Conservative | Part::MassMatrix => kinetic,
        Part::Energy => (
            super::kinetic_span(spec),
            Subject::Derived("the Hessian of the energy derived from this kinetic energy"),
        ),
        Part::Dissipative => spec.rayleigh.as_ref().map_or(kinetic, |e| {
            (
                e.span,
                Subject::Derived("the Jacobian of the dissipative force of this Rayleigh function"),
            )
        }),
        Part::Applied => spec.forces.first().map_or(kinetic, |f| {
            (f.expr.span, Subject::Derived("the Jacobian of the applied forces"))
        }),
    }
}

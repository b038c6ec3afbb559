//! Symmetry reduction: from `(q, nu)` to the reduced state `xi = (nu, shapes)`.
//!
//! The shape variables `s = C q + s0` (affine in `q`, exact rational coefficients `C`, an offset
//! `s0` in the parameters: the extension `r - L0` of a spring) together with
//! the group coordinates must determine `q`: the square system `[E_group; C] q = [g; s - s0]` is
//! solved exactly over the rationals, and `q(g, s)` is substituted everywhere. The declared
//! symmetry is one exactly when no group coordinate survives in `N`, `g`, `f` and `E`: a
//! structural test on canonical forms. Shape rows of the reduced system are `s' = C S nu`, with
//! unit rows in `N`.

use super::convert::Converter;
use super::identity::Dependence;
use super::kinematics::Kinematics;
use super::maggi::Projected;
use super::multipliers::Multipliers;
use super::too_large::Subject;
use crate::symbolic::{Expr, Rational, Symbol};
use model_spec::{Diagnostic, StateEntry};
use num_traits::{One, Zero};
use std::collections::BTreeMap;

/// The reduced equations `N(xi) xi' = g(xi) + f(t, xi)`, every expression in the parameters,
/// the reduced state and `t` (and the group coordinates, for the reconstruction and the
/// outputs). Vectors have one entry per state component, in state order; on a shape row, `N` is
/// a unit row and `g_conservative` holds the shape rate `s' = C S nu` (its terms in `t`, when
/// the kinematics move, in `f_time`).
pub struct ReducedEquations {
    /// Reduced state symbols, in state order.
    pub state: Vec<Symbol>,
    /// The state positions of the quasi-velocities, increasing: the rows of the block `N_vv`.
    pub velocity_indices: Vec<usize>,
    /// `N`, dim x dim, symmetric: `S^T M S` on the velocity rows, unit rows for the shapes.
    pub n: Vec<Vec<Expr>>,
    /// `g_con = -S^T [M a + M_dot q_dot - dT/dq + dV/dq]` without its terms in `t`.
    pub g_conservative: Vec<Expr>,
    /// `g_dis = -S^T dR/dq_dot` without its terms in `t`.
    pub g_dissipative: Vec<Expr>,
    /// `g_app`: the applied forces projected, `S^T Q`, without their terms in `t`.
    pub g_applied: Vec<Expr>,
    /// `f(t, xi)`: every term in `t` explicitly, of the applied forces and (moving
    /// constraints) of the other parts.
    pub f_time: Vec<Expr>,
    /// The total energy `T + V`, which depends on `t` only when the constraints move.
    pub energy: Expr,
    /// The symbols of the group coordinates, in `[reduction] group` order.
    pub group: Vec<Symbol>,
    /// The reconstruction equations: the rate of each group coordinate, in the order of `group`.
    pub group_rates: Vec<Expr>,
    /// The observables of `[outputs]`, in file order.
    pub outputs: Vec<Expr>,
    /// The terms of the conservative and dissipative parts that depend on time explicitly
    /// (constraints that move), moved into `f_time` so that `g` is autonomous; kept apart for
    /// the power, where they are not work of the applied forces.
    pub timed_conservative: Vec<Expr>,
    /// The same for the dissipative part.
    pub timed_dissipative: Vec<Expr>,
    /// The power of the constraint forces along the drift of affine kinematics,
    /// `c_0 + sum_i c_i xi'_i` as `(c_0, c)` with `c` in state order (see the module `maggi`).
    pub drift_power: Option<(Expr, Vec<Expr>)>,
    /// The pieces of the constraint forces in the reduced state and the group coordinates.
    pub multipliers: Multipliers,
}

/// Exact inverse of a square rational matrix, `None` when singular.
fn invert(mut a: Vec<Vec<Rational>>) -> Option<Vec<Vec<Rational>>> {
    let n = a.len();
    let mut inv: Vec<Vec<Rational>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| if i == j { Rational::one() } else { Rational::zero() })
                .collect()
        })
        .collect();
    for col in 0..n {
        let pivot = (col..n).find(|&r| !a[r][col].is_zero())?;
        a.swap(col, pivot);
        inv.swap(col, pivot);
        let p = a[col][col].clone();
        for j in 0..n {
            a[col][j] = &a[col][j] / &p;
            inv[col][j] = &inv[col][j] / &p;
        }
        for r in 0..n {
            if r != col && !a[r][col].is_zero() {
                let f = a[r][col].clone();
                for j in 0..n {
                    let (x, y) = (&a[col][j] * &f, &inv[col][j] * &f);
                    a[r][j] -= x;
                    inv[r][j] -= y;
                }
            }
        }
    }
    Some(inv)
}

/// The coordinates in the group coordinates and the shape variables (the module docs).
pub struct Coordinates {
    /// The rational rows `C` of `s = C q + s0`, one per shape variable.
    pub shape_rows: Vec<Vec<Rational>>,
    /// `q(g, s)`, by coordinate symbol.
    pub q_of: BTreeMap<Symbol, Expr>,
}

/// Solves the shape definitions and the group coordinates for the coordinates.
pub fn coordinates(conv: &Converter) -> Result<Coordinates, Diagnostic> {
    let spec = conv.spec;
    let sym = conv.symbols;
    let red = &spec.reduction;
    let n = spec.coordinates.len();
    if red.group.len() + red.shape.len() != n {
        return Err(spec.diagnostic(
            red.span,
            format!(
                "the group coordinates ({}) and shape variables ({}) must together determine the {n} coordinates",
                red.group.len(),
                red.shape.len()
            ),
            Some("declare one shape variable for every coordinate that is not in the symmetry group".into()),
        ));
    }

    // Rows of the linear system that determines q.
    let zero_q: BTreeMap<Symbol, Expr> = (0..n).map(|i| (sym.coord(i), Expr::zero())).collect();
    let mut rows: Vec<Vec<Rational>> = Vec::with_capacity(n);
    let mut right: Vec<Expr> = Vec::with_capacity(n);
    for (i, _) in &red.group {
        rows.push(
            (0..n)
                .map(|j| if j == *i { Rational::one() } else { Rational::zero() })
                .collect(),
        );
        right.push(Expr::symbol(sym.coord(*i)));
    }
    let mut shape_coefficients = Vec::with_capacity(red.shape.len());
    for (k, shape) in red.shape.iter().enumerate() {
        let sigma = conv.convert(&shape.expr)?;
        let not_linear = || {
            spec.diagnostic(
                shape.expr.span,
                format!(
                    "shape variable `{}` must be an affine function of the coordinates with numeric coefficients (and an offset in the parameters)",
                    shape.name
                ),
                Some("write it as a combination like theta2 - theta1".into()),
            )
        };
        let derivatives: Vec<Expr> = (0..n).map(|j| sigma.diff(sym.coord(j))).collect();
        let offset = sigma.subs(&zero_q);
        conv.fits(
            shape.expr.span,
            Subject::Derived("the derivatives of this shape variable"),
        )?;
        let mut row = Vec::with_capacity(n);
        for d in &derivatives {
            match d.as_constant() {
                Some(c) => row.push(c.clone()),
                None => return Err(not_linear()),
            }
        }
        // The offset may be a parameter (the extension `r - L0` of a spring of rest length L0):
        // the solve for q is over the numeric coefficients only.
        if !offset.free_symbols().into_iter().all(|s| sym.is_param(s)) {
            return Err(not_linear());
        }
        right.push(Expr::symbol(sym.shape(k)).sub(&offset));
        shape_coefficients.push(row.clone());
        rows.push(row);
    }
    let Some(inverse) = invert(rows) else {
        return Err(spec.diagnostic(
            red.span,
            "the shape variables and the group coordinates cannot be solved for the coordinates",
            Some("the shape definitions must be independent of each other and of the group coordinates".into()),
        ));
    };
    let q_of: BTreeMap<Symbol, Expr> = (0..n)
        .map(|i| {
            let e = (0..n).fold(Expr::zero(), |acc, j| acc.add(&right[j].scale(&inverse[i][j])));
            (sym.coord(i), e)
        })
        .collect();
    Ok(Coordinates {
        shape_rows: shape_coefficients,
        q_of,
    })
}

pub fn reduce(conv: &Converter, kinem: &Kinematics, projected: &Projected) -> Result<ReducedEquations, Diagnostic> {
    let spec = conv.spec;
    let sym = conv.symbols;
    let red = &spec.reduction;
    let n = spec.coordinates.len();
    let group: Vec<Symbol> = red.group.iter().map(|(i, _)| sym.coord(*i)).collect();
    let Coordinates {
        shape_rows: shape_coefficients,
        q_of,
    } = coordinates(conv)?;

    let reduce_one = |e: &Expr| e.subs(&q_of);
    let depends_on_group = |e: &Expr| conv.identities.without(e, &group);
    let symmetry_error = |what: &str, dependence: Dependence, span| {
        match dependence {
        Dependence::Depends(g, w) => spec.diagnostic(
            span,
            format!(
                "the declared symmetry is not one: {what} still depends on group coordinate `{}` after reduction (its derivative in `{}`: {w})",
                sym.name(g),
                sym.name(g)
            ),
            Some("remove it from [reduction] group, or make the model independent of it".into()),
        ),
        Dependence::NoRegularValue(g) => spec.diagnostic(
            span,
            format!(
                "{what} does not depend on group coordinate `{}`, but is undefined at every value of it tried (0, 1/2, 1/3, 2/7, pi/2)",
                sym.name(g)
            ),
            Some("write the kinematics so that the reduced equations are defined at generic values of the group coordinates".into()),
        ),
    }
    };
    // Blame the most specific source first.
    if let Some(p) = &spec.potential {
        let reduced = reduce_one(&conv.convert(p)?);
        conv.fits(p.span, Subject::Derived("this potential in the shape variables"))?;
        if let Err(g) = depends_on_group(&reduced) {
            return Err(symmetry_error("the potential", g, p.span));
        }
    }
    let reduced = Subject::Derived("the equations of motion in the shape variables");
    let group_span = red.group.first().map(|(_, s)| *s).unwrap_or(red.span);

    let k = red.velocities.len();
    let dim = k + red.shape.len();
    let mut state = Vec::with_capacity(dim);
    let mut velocity_indices = Vec::new();
    for (pos, (entry, _)) in red.state.iter().enumerate() {
        match entry {
            StateEntry::Velocity(a) => {
                velocity_indices.push(pos);
                state.push(sym.velocity(*a));
            }
            StateEntry::Shape(s) => state.push(sym.shape(*s)),
        }
    }
    // Position in the state of velocity `a` and shape `s`.
    let state_of_velocity: Vec<usize> = (0..k)
        .map(|a| state.iter().position(|x| *x == sym.velocity(a)).unwrap_or(0))
        .collect();
    let state_of_shape: Vec<usize> = (0..red.shape.len())
        .map(|s| state.iter().position(|x| *x == sym.shape(s)).unwrap_or(0))
        .collect();

    let mut nmat = vec![vec![Expr::zero(); dim]; dim];
    let mut vectors = [
        vec![Expr::zero(); dim],
        vec![Expr::zero(); dim],
        vec![Expr::zero(); dim],
        vec![Expr::zero(); dim],
    ];
    let sources = [
        &projected.g_conservative,
        &projected.g_dissipative,
        &projected.g_applied,
        &projected.f_time,
    ];
    let labels = [
        "the conservative force",
        "the dissipative force",
        "the applied force",
        "the time-dependent force",
    ];
    for a in 0..k {
        for b in 0..k {
            let e = reduce_one(&projected.n[a][b]);
            conv.fits(red.span, reduced)?;
            let e = depends_on_group(&e).map_err(|g| symmetry_error("the mass matrix N", g, group_span))?;
            conv.fits(red.span, reduced)?;
            nmat[state_of_velocity[a]][state_of_velocity[b]] = e;
        }
        for (slot, (src, label)) in sources.iter().zip(labels).enumerate() {
            let e = reduce_one(&src[a]);
            conv.fits(red.span, reduced)?;
            let e = depends_on_group(&e).map_err(|g| symmetry_error(label, g, group_span))?;
            conv.fits(red.span, reduced)?;
            vectors[slot][state_of_velocity[a]] = e;
        }
    }
    for (s, coeffs) in shape_coefficients.iter().enumerate() {
        let i = state_of_shape[s];
        nmat[i][i] = Expr::one();
        let rate = (0..n).fold(Expr::zero(), |acc, j| acc.add(&kinem.rates[j].scale(&coeffs[j])));
        let rate = reduce_one(&rate);
        conv.fits(red.span, reduced)?;
        let rate = depends_on_group(&rate)
            .map_err(|g| symmetry_error(&format!("the rate of shape `{}`", red.shape[s].name), g, group_span))?;
        conv.fits(red.span, reduced)?;
        vectors[0][i] = rate;
    }
    // g is autonomous by contract: the terms that constraints moving with time bring into the
    // conservative and dissipative parts (a belt's acceleration) join f(t, xi).
    let time = sym.time();
    let mut timed_parts = [vec![Expr::zero(); dim], vec![Expr::zero(); dim]];
    for (slot, timed_part) in timed_parts.iter_mut().enumerate() {
        for i in 0..dim {
            let timed = vectors[slot][i].filter_terms(&|term| term.depends_on(time));
            if !timed.is_zero() {
                vectors[slot][i] = vectors[slot][i].sub(&timed);
                vectors[3][i] = vectors[3][i].add(&timed);
                timed_part[i] = timed;
            }
        }
    }
    let [timed_conservative, timed_dissipative] = timed_parts;
    let energy = reduce_one(&projected.energy);
    conv.fits(red.span, reduced)?;
    let energy = depends_on_group(&energy).map_err(|g| symmetry_error("the energy", g, group_span))?;
    conv.fits(red.span, reduced)?;
    let drift_power = match &projected.drift_power {
        None => None,
        Some((c0, c)) => {
            let what = "the power of the constraint forces along the drift";
            let c0 = depends_on_group(&reduce_one(c0)).map_err(|g| symmetry_error(what, g, group_span))?;
            let mut in_state = vec![Expr::zero(); dim];
            for (a, ca) in c.iter().enumerate() {
                in_state[state_of_velocity[a]] =
                    depends_on_group(&reduce_one(ca)).map_err(|g| symmetry_error(what, g, group_span))?;
            }
            conv.fits(red.span, reduced)?;
            Some((c0, in_state))
        }
    };
    let group_rates = red.group.iter().map(|(i, _)| reduce_one(&kinem.rates[*i])).collect();
    conv.fits(red.span, reduced)?;
    let mut outputs = Vec::with_capacity(spec.outputs.len());
    for o in &spec.outputs {
        outputs.push(reduce_one(&conv.convert(&o.expr)?));
        conv.fits(o.expr.span, Subject::Derived("this output in the shape variables"))?;
    }
    let column_of: Vec<usize> = state_of_velocity
        .iter()
        .map(|s| velocity_indices.iter().position(|v| v == s).unwrap_or(0))
        .collect();
    let multipliers = projected.multipliers.reduce(&q_of, &column_of);
    conv.fits(red.span, reduced)?;
    let [g_conservative, g_dissipative, g_applied, f_time] = vectors;
    Ok(ReducedEquations {
        multipliers,
        state,
        velocity_indices,
        n: nmat,
        g_conservative,
        g_dissipative,
        g_applied,
        f_time,
        energy,
        group,
        group_rates,
        outputs,
        timed_conservative,
        timed_dissipative,
        drift_power,
    })
}

//! Maggi's equations: Lagrange-d'Alembert projected on the declared kinematics.
//!
//! With `q_dot = S(q) nu`, so `q_ddot = S nu' + a`, `a_j = sum_k (d (S nu)_j / d q_k) (S nu)_k`,
//! the equations of motion are
//!
//! ```text
//!     S^T [ M q_ddot + M_dot q_dot - dT/dq + dV/dq + dR/dq_dot - Q ] = 0     at q_dot = S nu,
//! ```
//!
//! with `M_dot = sum_k (dM/dq_k) q_dot_k` and `dT/dq` taken at fixed `q_dot`. Collecting the `nu'`
//! terms gives `N nu' = g + f`:
//!
//! ```text
//!     N     = S^T M S                                  (the Hessian of T(q, S nu) in nu)
//!     g_con = -S^T [ M a + M_dot q_dot - dT/dq + dV/dq ]
//!     g_dis = -S^T dR/dq_dot,     g_app + f = S^T Q     (f: the terms of Q with explicit t)
//! ```
//!
//! all evaluated at `q_dot = S nu + s`. The constraint forces `W^T lambda` do no work along `S`,
//! so for homogeneous kinematics (`s = 0`) the energy `E = T + V` obeys
//! `dE/dt = nu . (g_dis + g_app + f)`; that is the power emitted, and the tests check it against
//! the derivative of `E` along the generated flow, which makes it a real check on the derivation.
//!
//! With a drift `s` (affine constraints `W q_dot + b = 0`: a turntable, a motor at a constant
//! rate) the constraint forces work along it: `dE/dt = q_dot . (Q + W^T lambda)`, and
//! `Q + W^T lambda = M q_ddot + M_dot q_dot - dT/dq + dV/dq` by the unreduced equations, so
//!
//! ```text
//!     dE/dt = nu . S^T Q  +  s . (M S nu' + bias),     bias = M a + M_dot q_dot - dT/dq + dV/dq,
//! ```
//!
//! the second term being what the constraint supplies (linear in the accelerations `nu'`, which
//! the model knows once it has its right-hand side).

use super::convert::Converter;
use super::identity::Verdict;
use super::kinematics::Kinematics;
use super::kinetic::{KineticEnergy, homogeneity};
use super::multipliers::{self, Multipliers, Sources};
use super::too_large::{Subject, kinematics_suspects};
use crate::symbolic::{Expr, Rational, Symbol};
use model_spec::Diagnostic;
use std::collections::BTreeMap;

/// Equations in `(q, nu, t)`, before the symmetry reduction; `k` quasi-velocities.
pub struct Projected {
    pub n: Vec<Vec<Expr>>,
    pub g_conservative: Vec<Expr>,
    pub g_dissipative: Vec<Expr>,
    pub g_applied: Vec<Expr>,
    pub f_time: Vec<Expr>,
    pub energy: Expr,
    /// The power of the drift, `c_0 + sum_a c_a nu'_a`, as `(c_0, c)`; `None` without drift.
    pub drift_power: Option<(Expr, Vec<Expr>)>,
    /// The pieces of the constraint forces (the module `multipliers`).
    pub multipliers: Multipliers,
}

fn dot(a: &[Expr], b: &[Expr]) -> Expr {
    a.iter().zip(b).fold(Expr::zero(), |acc, (x, y)| acc.add(&x.mul(y)))
}

pub fn project(
    conv: &Converter,
    kin: &KineticEnergy,
    kinem: &Kinematics,
    constraint_rows: &[Vec<Expr>],
) -> Result<Projected, Diagnostic> {
    let spec = conv.spec;
    let sym = conv.symbols;
    let n = spec.coordinates.len();
    let k = spec.reduction.velocities.len();
    let half = Rational::new(1.into(), 2.into());
    let m = &kin.mass;
    let s = &kinem.s;
    let v = &kinem.rates;
    let qdot: Vec<Expr> = (0..n).map(|i| Expr::symbol(sym.coord_rate(i))).collect();
    let at_kinematics: BTreeMap<Symbol, Expr> = (0..n).map(|i| (sym.coord_rate(i), v[i].clone())).collect();

    // Where the equations of motion come from; the kinematics enter them through S and its
    // derivatives, so they are the suspects of every step that combines items.
    let equations = super::kinetic_span(spec);
    let motion = Subject::Derived("the equations of motion derived from this kinetic energy");
    let potential = match &spec.potential {
        Some(e) => conv.convert(e)?,
        None => Expr::zero(),
    };
    // dV/dq first, alone, so that an excess in it is blamed on the potential.
    let potential_gradient: Vec<Expr> = (0..n).map(|i| potential.diff(sym.coord(i))).collect();
    if let Some(e) = &spec.potential {
        conv.fits(e.span, Subject::Derived("the derivatives of this potential"))?;
    }
    let rayleigh = match &spec.rayleigh {
        Some(e) => {
            let r = conv.convert(e)?;
            let homogeneous = homogeneity(conv, &r, 2);
            conv.fits(e.span, Subject::Derived("the derivatives of this Rayleigh function"))?;
            if let Verdict::Fails(w) = homogeneous {
                return Err(spec.diagnostic(
                    e.span,
                    format!(
                        "the Rayleigh function is not quadratic in the velocities (sum q_dot dR/dq_dot - 2 R: {w})"
                    ),
                    Some(
                        "every term of R must be a product of exactly two coordinate velocities times a function of q"
                            .into(),
                    ),
                ));
            }
            r
        }
        None => Expr::zero(),
    };
    let mut q_force = vec![Expr::zero(); n];
    // The first force on each coordinate, blamed for what grows from that coordinate's force.
    let mut force_span = vec![None; n];
    for force in &spec.forces {
        q_force[force.coordinate] = q_force[force.coordinate].add(&conv.convert(&force.expr)?);
        force_span[force.coordinate].get_or_insert(force.expr.span);
    }

    // a_j: the part of q_ddot that does not involve nu' (with dv/dt for kinematics that move).
    let drift: Vec<Expr> = (0..n)
        .map(|j| {
            (0..n).fold(v[j].diff(sym.time()), |acc, l| {
                acc.add(&v[j].diff(sym.coord(l)).mul(&v[l]))
            })
        })
        .collect();
    conv.fits_blaming(
        spec.reduction.kinematics_span,
        Subject::Derived("the accelerations implied by these kinematics"),
        || kinematics_suspects(conv, None),
    )?;
    let kinetic = (0..n)
        .fold(Expr::zero(), |acc, i| acc.add(&qdot[i].mul(&dot(&m[i], &qdot))))
        .scale(&half);
    conv.fits(equations, Subject::Derived("the kinetic energy of this mass matrix"))?;
    // Per coordinate: M a + M_dot q_dot - dT/dq + dV/dq, at q_dot = S nu.
    let bias: Vec<Expr> = (0..n)
        .map(|i| {
            let mdot_qdot = (0..n).fold(Expr::zero(), |acc, j| {
                let mdot_ij = (0..n).fold(Expr::zero(), |acc, l| {
                    acc.add(&m[i][j].diff(sym.coord(l)).mul(&qdot[l]))
                });
                acc.add(&mdot_ij.mul(&qdot[j]))
            });
            let velocity_terms = mdot_qdot.sub(&kinetic.diff(sym.coord(i))).subs(&at_kinematics);
            dot(&m[i], &drift).add(&velocity_terms).add(&potential_gradient[i])
        })
        .collect();
    conv.fits_blaming(equations, motion, || kinematics_suspects(conv, None))?;
    let dissipation: Vec<Expr> = (0..n)
        .map(|i| rayleigh.diff(sym.coord_rate(i)).subs(&at_kinematics))
        .collect();
    if let Some(e) = &spec.rayleigh {
        conv.fits(
            e.span,
            Subject::Derived("the dissipative force of this Rayleigh function"),
        )?;
    }
    let time = sym.time();
    let mut applied = Vec::with_capacity(n);
    let mut timed = Vec::with_capacity(n);
    for (q, span) in q_force.iter().zip(&force_span) {
        let q = q.subs(&at_kinematics);
        let t = q.filter_terms(&|term| term.depends_on(time));
        applied.push(q.sub(&t));
        timed.push(t);
        if let Some(span) = span {
            conv.fits(*span, Subject::Derived("this force at the kinematics"))?;
        }
    }

    let project_vector = |vec: &[Expr], sign: bool| -> Vec<Expr> {
        (0..k)
            .map(|a| {
                let p = (0..n).fold(Expr::zero(), |acc, i| acc.add(&s[i][a].mul(&vec[i])));
                if sign { p.neg() } else { p }
            })
            .collect()
    };
    let g_conservative = project_vector(&bias, true);
    conv.fits_blaming(equations, motion, || kinematics_suspects(conv, None))?;
    let g_dissipative = project_vector(&dissipation, true);
    if let Some(e) = &spec.rayleigh {
        let subject = Subject::Derived("the dissipative force of this Rayleigh function");
        conv.fits_blaming(e.span, subject, || kinematics_suspects(conv, None))?;
    }
    let g_applied = project_vector(&applied, false);
    let f_time = project_vector(&timed, false);
    if let Some(force) = spec.forces.first() {
        let subject = Subject::Derived("the applied forces along the kinematics");
        conv.fits_blaming(force.expr.span, subject, || kinematics_suspects(conv, None))?;
    }
    let mut nmat = vec![vec![Expr::zero(); k]; k];
    let ms: Vec<Vec<Expr>> = (0..n)
        .map(|i| {
            (0..k)
                .map(|b| (0..n).fold(Expr::zero(), |acc, j| acc.add(&m[i][j].mul(&s[j][b]))))
                .collect()
        })
        .collect();
    for a in 0..k {
        for b in a..k {
            let e = (0..n).fold(Expr::zero(), |acc, i| acc.add(&s[i][a].mul(&ms[i][b])));
            nmat[b][a] = e.clone();
            nmat[a][b] = e;
        }
    }
    let drift_power = kinem.drift.iter().any(|d| !d.is_zero()).then(|| {
        let c0 = dot(&kinem.drift, &bias);
        let c = (0..k)
            .map(|a| (0..n).fold(Expr::zero(), |acc, i| acc.add(&kinem.drift[i].mul(&ms[i][a]))))
            .collect();
        (c0, c)
    });
    let multipliers = multipliers::unreduced(
        conv,
        &Sources {
            rows: constraint_rows,
            bias: &bias,
            dissipation: &dissipation,
            applied: &applied,
            timed: &timed,
            ms: &ms,
        },
    )?;
    let energy = kinetic.subs(&at_kinematics).add(&potential);
    conv.fits_blaming(equations, motion, || kinematics_suspects(conv, None))?;
    Ok(Projected {
        multipliers,
        n: nmat,
        g_conservative,
        g_dissipative,
        g_applied,
        f_time,
        energy,
        drift_power,
    })
}

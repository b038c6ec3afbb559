//! The declared kinematics `q_dot = S(q) nu` and the constraints `W(q) q_dot = 0` they must solve.
//!
//! `S_ia = d q_dot_i / d nu_a`; the kinematics must be linear and homogeneous in `nu` (no drift),
//! which Euler's theorem in `nu` decides exactly. A constraint given as an expression is checked
//! homogeneous linear in `q_dot` the same way and its row read off as `W_rj = d c_r / d q_dot_j`.
//! `W S = 0` is then an identity of canonical forms, not a numerical test.

use super::convert::Converter;
use super::identity::Verdict;
use super::kinetic::homogeneity;
use super::too_large::Subject;
use crate::symbolic::Expr;
use model_spec::{ConstraintForm, Diagnostic};

/// The largest size of a nonzero `W S` entry printed in a diagnostic.
const SHOWN_SIZE: u64 = 60;

pub struct Kinematics {
    /// `q_dot_i` as a function of `(q, nu)`.
    pub rates: Vec<Expr>,
    /// `S_ia`, n x k.
    pub s: Vec<Vec<Expr>>,
}

pub fn kinematics(conv: &Converter) -> Result<Kinematics, Diagnostic> {
    let spec = conv.spec;
    let k = spec.reduction.velocities.len();
    let mut rates = Vec::with_capacity(spec.coordinates.len());
    let mut s = Vec::with_capacity(spec.coordinates.len());
    for e in &spec.reduction.kinematics {
        let rate = conv.convert(e)?;
        let row: Vec<Expr> = (0..k).map(|a| rate.diff(conv.symbols.velocity(a))).collect();
        let euler = (0..k).fold(Expr::zero(), |acc, a| {
            acc.add(&Expr::symbol(conv.symbols.velocity(a)).mul(&row[a]))
        });
        conv.fits(e.span, Subject::Derived("the derivatives of this kinematics entry"))?;
        if let Verdict::Fails(w) = conv.identities.decide(&euler.sub(&rate)) {
            return Err(spec.diagnostic(
                e.span,
                format!("the kinematics must be linear in the quasi-velocities (q_dot = S(q) nu; sum nu dq_dot/dnu - q_dot: {w})"),
                Some("each term must contain exactly one quasi-velocity to the first power".into()),
            ));
        }
        rates.push(rate);
        s.push(row);
    }
    Ok(Kinematics { rates, s })
}

/// Checks every constraint: linear in the velocities, and satisfied identically by the
/// kinematics (`W(q) S(q) nu = 0` for all `q`, `nu`). Returns the rows of `W`.
pub fn check_constraints(conv: &Converter, kin: &Kinematics) -> Result<Vec<Vec<Expr>>, Diagnostic> {
    let spec = conv.spec;
    let n = spec.coordinates.len();
    let mut rows = Vec::with_capacity(spec.constraints.len());
    for c in &spec.constraints {
        let row: Vec<Expr> = match &c.form {
            ConstraintForm::Row(entries) => {
                if entries.len() != n {
                    return Err(spec.diagnostic(
                        c.span,
                        format!(
                            "constraint `{}` has {} entries in W, expected {n}",
                            c.name,
                            entries.len()
                        ),
                        Some("give one entry per coordinate, in coordinate order".into()),
                    ));
                }
                entries.iter().map(|e| conv.convert(e)).collect::<Result<_, _>>()?
            }
            ConstraintForm::Expression(e) => {
                let expr = conv.convert(e)?;
                let homogeneous = homogeneity(conv, &expr, 1);
                conv.fits(e.span, Subject::Derived("the derivatives of this constraint"))?;
                if let Verdict::Fails(w) = homogeneous {
                    return Err(spec.diagnostic(
                        e.span,
                        format!("constraint `{}` is not linear in the velocities (sum q_dot dc/dq_dot - c: {w})", c.name),
                        Some("a Pfaffian constraint is W(q) q_dot = 0: every term has exactly one q_dot, to the first power".into()),
                    ));
                }
                let row = (0..n).map(|j| expr.diff(conv.symbols.coord_rate(j))).collect();
                conv.fits(e.span, Subject::Derived("the derivatives of this constraint"))?;
                row
            }
        };
        let k = spec.reduction.velocities.len();
        for a in 0..k {
            let ws = (0..n).fold(Expr::zero(), |acc, j| acc.add(&row[j].mul(&kin.s[j][a])));
            conv.fits(c.span, Subject::Derived("W S for this constraint"))?;
            if let Verdict::Fails(w) = conv.identities.decide(&ws) {
                let nu = &spec.reduction.velocities[a].name;
                // Printed only when short: the message is one line of a terminal.
                let shown = if ws.size() <= SHOWN_SIZE {
                    ws.display(&|s| conv.symbols.name(s).to_string()).to_string()
                } else {
                    format!("a sum of {} terms", ws.len())
                };
                return Err(spec.diagnostic(
                    spec.reduction.kinematics_span,
                    format!(
                        "the kinematics violate constraint `{}`: W S is not zero in the column of `{nu}` (it is {shown}; {w})",
                        c.name,
                    ),
                    Some("choose q_dot = S(q) nu so that every constraint holds for all nu".into()),
                ));
            }
        }
        rows.push(row);
    }
    Ok(rows)
}

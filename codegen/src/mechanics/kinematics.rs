//! The declared kinematics `q_dot = S(q) nu + s(q)` and the constraints `W(q) q_dot + b(q) = 0`
//! they must solve.
//!
//! `S_ia = d q_dot_i / d nu_a` and the drift `s = q_dot(nu = 0)`; the kinematics must be affine
//! in `nu`: `q_dot - sum_a nu_a S_a - s = 0` identically (for a polynomial in `nu` its part of
//! degree `d` contributes `(1 - d)` times itself, so this vanishes exactly for degrees 0 and 1).
//! A constraint given as an expression is checked affine in `q_dot` the same way, its row read
//! off as `W_rj = d c_r / d q_dot_j` and its offset as `b_r = c_r(q_dot = 0)`. The kinematics
//! solve the constraints when `W S = 0` (every quasi-velocity is allowed) and `W s + b = 0` (the
//! drift moves as the constraints prescribe: a turntable, a motor held at a constant rate); both
//! are identities decided by [`super::identity`].

use super::convert::Converter;
use super::identity::Verdict;
use super::too_large::Subject;
use crate::symbolic::{Expr, Symbol};
use model_spec::{ConstraintForm, Diagnostic};
use std::collections::BTreeMap;

/// The largest size of a nonzero `W S` entry printed in a diagnostic.
const SHOWN_SIZE: u64 = 60;

pub struct Kinematics {
    /// `q_dot_i` as a function of `(q, nu)`.
    pub rates: Vec<Expr>,
    /// `S_ia`, n x k.
    pub s: Vec<Vec<Expr>>,
    /// The drift `s_i(q)`, the rates at `nu = 0` (zero for the usual, homogeneous kinematics).
    pub drift: Vec<Expr>,
}

pub fn kinematics(conv: &Converter) -> Result<Kinematics, Diagnostic> {
    let spec = conv.spec;
    let k = spec.reduction.velocities.len();
    let mut rates = Vec::with_capacity(spec.coordinates.len());
    let mut s = Vec::with_capacity(spec.coordinates.len());
    let mut drift = Vec::with_capacity(spec.coordinates.len());
    let at_rest: BTreeMap<Symbol, Expr> = (0..k).map(|a| (conv.symbols.velocity(a), Expr::zero())).collect();
    for e in &spec.reduction.kinematics {
        let rate = conv.convert(e)?;
        let row: Vec<Expr> = (0..k).map(|a| rate.diff(conv.symbols.velocity(a))).collect();
        let euler = (0..k).fold(Expr::zero(), |acc, a| {
            acc.add(&Expr::symbol(conv.symbols.velocity(a)).mul(&row[a]))
        });
        let not_affine = |what: String| {
            spec.diagnostic(
                e.span,
                format!("the kinematics must be affine in the quasi-velocities (q_dot = S(q) nu + s(q); {what})"),
                Some("each term must contain at most one quasi-velocity, to the first power".into()),
            )
        };
        let Ok(rest) = rate.try_subs(&at_rest) else {
            return Err(not_affine("it divides by a quasi-velocity".into()));
        };
        conv.fits(e.span, Subject::Derived("the derivatives of this kinematics entry"))?;
        if let Verdict::Fails(w) = conv.identities.decide(&rate.sub(&euler).sub(&rest)) {
            return Err(not_affine(format!("q_dot - sum nu dq_dot/dnu - q_dot(nu = 0): {w}")));
        }
        rates.push(rate);
        s.push(row);
        drift.push(rest);
    }
    Ok(Kinematics { rates, s, drift })
}

/// Checks every constraint: affine in the velocities, and satisfied identically by the
/// kinematics (`W(q) (S(q) nu + s(q)) + b(q) = 0` for all `q`, `nu`). Returns the rows of `W`.
pub fn check_constraints(conv: &Converter, kin: &Kinematics) -> Result<Vec<Vec<Expr>>, Diagnostic> {
    let spec = conv.spec;
    let n = spec.coordinates.len();
    let at_rest: BTreeMap<Symbol, Expr> = (0..n).map(|j| (conv.symbols.coord_rate(j), Expr::zero())).collect();
    let mut rows = Vec::with_capacity(spec.constraints.len());
    for c in &spec.constraints {
        let (row, offset): (Vec<Expr>, Expr) = match &c.form {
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
                (
                    entries.iter().map(|e| conv.convert(e)).collect::<Result<_, _>>()?,
                    Expr::zero(),
                )
            }
            ConstraintForm::Expression(e) => {
                let expr = conv.convert(e)?;
                let not_affine = |what: String| {
                    spec.diagnostic(
                        e.span,
                        format!("constraint `{}` is not affine in the velocities ({what})", c.name),
                        Some("a constraint is W(q) q_dot + b(q) = 0: every term has at most one q_dot, to the first power".into()),
                    )
                };
                let row: Vec<Expr> = (0..n).map(|j| expr.diff(conv.symbols.coord_rate(j))).collect();
                let Ok(offset) = expr.try_subs(&at_rest) else {
                    return Err(not_affine("it divides by a velocity".into()));
                };
                let linear = (0..n).fold(Expr::zero(), |acc, j| {
                    acc.add(&Expr::symbol(conv.symbols.coord_rate(j)).mul(&row[j]))
                });
                conv.fits(e.span, Subject::Derived("the derivatives of this constraint"))?;
                if let Verdict::Fails(w) = conv.identities.decide(&expr.sub(&linear).sub(&offset)) {
                    return Err(not_affine(format!("c - sum q_dot dc/dq_dot - c(q_dot = 0): {w}")));
                }
                (row, offset)
            }
        };
        let violated = |what: String| {
            spec.diagnostic(
                spec.reduction.kinematics_span,
                format!("the kinematics violate constraint `{}`: {what}", c.name),
                Some("choose q_dot = S(q) nu + s(q) so that every constraint holds for all nu".into()),
            )
        };
        let k = spec.reduction.velocities.len();
        for a in 0..k {
            let ws = (0..n).fold(Expr::zero(), |acc, j| acc.add(&row[j].mul(&kin.s[j][a])));
            conv.fits(c.span, Subject::Derived("W S for this constraint"))?;
            if let Verdict::Fails(w) = conv.identities.decide(&ws) {
                let nu = &spec.reduction.velocities[a].name;
                let shown = shown(conv, &ws);
                return Err(violated(format!(
                    "W S is not zero in the column of `{nu}` (it is {shown}; {w})"
                )));
            }
        }
        let moved = (0..n).fold(offset.clone(), |acc, j| acc.add(&row[j].mul(&kin.drift[j])));
        conv.fits(c.span, Subject::Derived("W s + b for this constraint"))?;
        if let Verdict::Fails(w) = conv.identities.decide(&moved) {
            let shown = shown(conv, &moved);
            return Err(violated(format!(
                "W s + b is not zero: the drift of the kinematics does not move as the constraint prescribes (it is {shown}; {w})"
            )));
        }
        rows.push(row);
    }
    Ok(rows)
}

/// An expression for a one-line message: itself when short, its number of terms otherwise.
pub(super) fn shown(conv: &Converter, e: &Expr) -> String {
    if e.size() <= SHOWN_SIZE {
        e.display(&|s| conv.symbols.name(s).to_string()).to_string()
    } else {
        format!("a sum of {} terms", e.len())
    }
}

//! The constraint forces: the multiplier `lambda` of every constraint as a function of the
//! reduced state.
//!
//! The Lagrange-d'Alembert equations with multipliers (Bloch, *Nonholonomic Mechanics and
//! Control*, sec. 1.4; Neimark & Fufaev, *Dynamics of Nonholonomic Systems*, ch. III) are
//!
//! ```text
//!     M q_ddot + M_dot q_dot - dT/dq + dV/dq + dR/dq_dot - Q = W^T lambda,
//! ```
//!
//! `W` the constraint rows exactly as the spec writes them, so `lambda` has the sign and the
//! scale of the spec's rows. Along the kinematics `q_ddot = S nu' + a`, so the left side is
//! `r = M S nu' + bias + dR/dq_dot - Q` with the `bias` of Maggi's equations (the module
//! `maggi`). Maggi's equations are `S^T r = 0`; since `W S = 0` and the kinematics span every
//! velocity the constraints allow, `r` lies in the range of `W^T` exactly at the accelerations
//! `nu'` of the reduced equations, and there
//!
//! ```text
//!     lambda = (W W^T)^-1 W r = (W W^T)^-1 ( W M S nu' + W bias + W dR/dq_dot - W Q ),
//! ```
//!
//! any left inverse of `W^T` giving the same value. The generator writes the pieces `W W^T`
//! (m x m), `W M S` (m x k) and the four parts of `W (bias + dR/dq_dot - Q)`, split like the
//! forces (conservative, dissipative, applied, and every term in `t`) so that the multipliers
//! follow the model's [`sleigh_generated::Parts`]; the model solves the m x m system at its
//! accelerations (`sleigh_generated::assemble::constraint_forces`), which keeps a symbolic
//! inverse out of the equations.
//!
//! The multipliers depend on the group coordinates when the rows do: a row in the body's frame
//! (the knife edge `-sin(theta) x_dot + cos(theta) y_dot`) is invariant and so is its
//! multiplier, a row in the world's frame (`x_dot - R cos(phi) theta_dot` of a rolling disk)
//! has a multiplier that turns with the heading `phi`. So the pieces are written in the reduced
//! state and the group coordinates, like the reconstruction.

use super::convert::Converter;
use super::too_large::Subject;
use crate::symbolic::{Expr, Symbol};
use model_spec::Diagnostic;
use std::collections::BTreeMap;

/// The pieces of the multipliers, m constraints and k quasi-velocities; row-major matrices.
#[derive(Clone)]
pub struct Multipliers {
    /// `W W^T`, m x m.
    pub metric: Vec<Expr>,
    /// `W M S`, m x k: the coefficients of the accelerations `nu'`.
    pub rates: Vec<Expr>,
    /// `W bias` without its terms in `t` (m).
    pub conservative: Vec<Expr>,
    /// `W dR/dq_dot` without its terms in `t` (m).
    pub dissipative: Vec<Expr>,
    /// `-W Q` of the autonomous applied forces (m).
    pub applied: Vec<Expr>,
    /// Every term in `t` of the three parts above and `-W Q` of the time-dependent forces (m).
    pub time: Vec<Expr>,
}

/// What the multipliers are built from, per coordinate, at the kinematics.
pub struct Sources<'a> {
    /// The constraint rows, m x n.
    pub rows: &'a [Vec<Expr>],
    /// `M a + M_dot q_dot - dT/dq + dV/dq`.
    pub bias: &'a [Expr],
    /// `dR/dq_dot`.
    pub dissipation: &'a [Expr],
    /// The autonomous applied forces.
    pub applied: &'a [Expr],
    /// The applied forces' terms in `t`.
    pub timed: &'a [Expr],
    /// `M S`, n x k.
    pub ms: &'a [Vec<Expr>],
}

fn dot(a: &[Expr], b: &[Expr]) -> Expr {
    a.iter().zip(b).fold(Expr::zero(), |acc, (x, y)| acc.add(&x.mul(y)))
}

/// The pieces in the coordinates (module docs).
pub fn unreduced(conv: &Converter, from: &Sources) -> Result<Multipliers, Diagnostic> {
    let time = conv.symbols.time();
    let k = from.ms.first().map_or(0, Vec::len);
    let mut m = Multipliers {
        metric: Vec::new(),
        rates: Vec::new(),
        conservative: Vec::new(),
        dissipative: Vec::new(),
        applied: Vec::new(),
        time: Vec::new(),
    };
    for row in from.rows {
        m.metric.extend(from.rows.iter().map(|other| dot(row, other)));
        m.rates.extend((0..k).map(|a| {
            row.iter()
                .zip(from.ms)
                .fold(Expr::zero(), |acc, (w, ms)| acc.add(&w.mul(&ms[a])))
        }));
        let mut timed = dot(row, from.timed).neg();
        for (part, source) in [(&mut m.conservative, from.bias), (&mut m.dissipative, from.dissipation)] {
            let all = dot(row, source);
            let in_time = all.filter_terms(&|term| term.depends_on(time));
            timed = timed.add(&in_time);
            part.push(all.sub(&in_time));
        }
        m.applied.push(dot(row, from.applied).neg());
        m.time.push(timed);
    }
    conv.fits(
        super::kinetic_span(conv.spec),
        Subject::Derived("the constraint forces derived from this kinetic energy"),
    )?;
    Ok(m)
}

impl Multipliers {
    fn all_mut(&mut self) -> impl Iterator<Item = &mut Expr> {
        self.metric
            .iter_mut()
            .chain(&mut self.rates)
            .chain(&mut self.conservative)
            .chain(&mut self.dissipative)
            .chain(&mut self.applied)
            .chain(&mut self.time)
    }

    /// The pieces in the reduced state and the group coordinates: `q(g, s)` substituted, and
    /// the columns of `rates` moved from the order of the quasi-velocities to the column
    /// `column_of[a]` (their order in the state).
    pub fn reduce(&self, q_of: &BTreeMap<Symbol, Expr>, column_of: &[usize]) -> Multipliers {
        let mut reduced = self.clone();
        let k = column_of.len();
        for (row, old) in reduced.rates.chunks_mut(k.max(1)).zip(self.rates.chunks(k.max(1))) {
            for (a, e) in old.iter().enumerate() {
                row[column_of[a]] = e.clone();
            }
        }
        for e in reduced.all_mut() {
            *e = e.subs(q_of);
        }
        reduced
    }
}

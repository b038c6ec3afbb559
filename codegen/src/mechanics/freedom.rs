//! Degrees of freedom: the kinematics must give exactly the velocities the constraints allow.
//!
//! At a point `q` the constraints allow the null space of `W(q)`, of dimension `n - rank W`, and
//! the kinematics `q_dot = S(q) nu` give the range of `S(q)`, of dimension `rank S <= k`. With
//! `W S = 0` (checked before, exactly) the range of `S` lies in the null space of `W`, and the two
//! are equal exactly when `rank S = n - rank W`. Two ways to fail:
//!
//! - `rank S < k`: the quasi-velocities are not independent (one of them is a combination of the
//!   others, so `N` is singular);
//! - `rank S < n - rank W`: the kinematics add a constraint of their own (`x_dot = v, y_dot = v`
//!   for a free particle silently imposes `x_dot = y_dot`). The witness is a direction orthogonal
//!   to the rows of `W` and to the columns of `S`: allowed by every constraint, given by no
//!   choice of the quasi-velocities.
//!
//! The ranks are those at generic points: the largest over a few sample points (parameters at
//! their defaults), since a chart singularity (`sin(theta) = 0` for Euler angles) lowers them only
//! on a thin set. They are computed by Gram-Schmidt with a tolerance relative to each vector.

use super::convert::Converter;
use super::kinematics::Kinematics;
use crate::symbolic::{Expr, Symbol};
use model_spec::Diagnostic;

/// Points sampled for the generic ranks.
const SAMPLES: u64 = 6;
/// A vector whose part orthogonal to the others is below this fraction of it is dependent.
const DEPENDENT: f64 = 1e-9;

/// Orthonormalises `v` against `basis`; pushes and returns true if it is independent of it.
fn extend(basis: &mut Vec<Vec<f64>>, v: &[f64]) -> bool {
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if !(norm > 0.0) || !norm.is_finite() {
        return false;
    }
    let mut r = v.to_vec();
    // Twice: one pass of classical Gram-Schmidt loses orthogonality to rounding; two do not.
    for _ in 0..2 {
        for b in basis.iter() {
            let dot: f64 = r.iter().zip(b).map(|(x, y)| x * y).sum();
            r.iter_mut().zip(b).for_each(|(x, y)| *x -= dot * y);
        }
    }
    let rest = r.iter().map(|x| x * x).sum::<f64>().sqrt();
    if rest <= DEPENDENT * norm {
        return false;
    }
    r.iter_mut().for_each(|x| *x /= rest);
    basis.push(r);
    true
}

struct Ranks {
    w: usize,
    s: usize,
    /// A unit direction orthogonal to the rows of W and the columns of S, if there is one.
    missing: Option<Vec<f64>>,
}

fn ranks(w: &[Vec<f64>], s_columns: &[Vec<f64>], n: usize) -> Ranks {
    let mut basis = Vec::new();
    let rank_w = w.iter().filter(|row| extend(&mut basis, row)).count();
    let rank_s = s_columns.iter().filter(|col| extend(&mut basis, col)).count();
    let missing = (0..n).find_map(|j| {
        let mut e = vec![0.0; n];
        e[j] = 1.0;
        let before = basis.len();
        extend(&mut basis, &e).then(|| basis[before].clone())
    });
    Ranks {
        w: rank_w,
        s: rank_s,
        missing,
    }
}

/// Checks that the kinematics span exactly the velocities allowed by the constraint rows `w`.
pub fn check(conv: &Converter, kin: &Kinematics, w: &[Vec<Expr>]) -> Result<(), Diagnostic> {
    let spec = conv.spec;
    let n = spec.coordinates.len();
    let k = spec.reduction.velocities.len();
    let sym = conv.symbols;
    let mut best: Option<(Ranks, u64)> = None;
    for sample in 0..SAMPLES {
        let value = |s: Symbol| conv.identities.at_defaults(s, sample);
        let w_rows: Vec<Vec<f64>> = w
            .iter()
            .map(|row| row.iter().map(|e| e.eval(&value)).collect())
            .collect();
        let s_columns: Vec<Vec<f64>> = (0..k)
            .map(|a| (0..n).map(|i| kin.s[i][a].eval(&value)).collect())
            .collect();
        let r = ranks(&w_rows, &s_columns, n);
        let better = best.as_ref().is_none_or(|(b, _)| r.w + r.s > b.w + b.s);
        if better {
            best = Some((r, sample));
        }
    }
    let Some((r, sample)) = best else {
        return Ok(());
    };
    let span = spec.reduction.kinematics_span;
    if r.s < k {
        return Err(spec.diagnostic(
            span,
            format!("the quasi-velocities are not independent: the kinematics give {} independent velocities for the {k} quasi-velocities", r.s),
            Some("remove a quasi-velocity that is a combination of the others".into()),
        ));
    }
    if let (true, Some(direction)) = (r.w + r.s < n, r.missing) {
        let shown: Vec<String> = (0..n)
            .filter(|&j| direction[j].abs() > 1e-12)
            .map(|j| format!("{} = {:.6}", sym.name(sym.coord_rate(j)), direction[j]))
            .collect();
        let at: Vec<String> = (0..n)
            .map(|j| {
                format!(
                    "{} = {:.6}",
                    sym.name(sym.coord(j)),
                    conv.identities.sample(sym.coord(j), sample)
                )
            })
            .collect();
        return Err(spec.diagnostic(
            span,
            format!(
                "the kinematics add a constraint of their own: the constraints allow {} independent velocities, the kinematics give {}; the velocity {} (at {}) satisfies every constraint but no choice of the quasi-velocities gives it",
                n - r.w,
                r.s,
                shown.join(", "),
                at.join(", ")
            ),
            Some("add a quasi-velocity for that direction, or declare the constraint that removes it in [[constraints]]".into()),
        ));
    }
    Ok(())
}

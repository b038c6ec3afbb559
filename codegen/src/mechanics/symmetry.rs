//! The declared discrete symmetry (`[[symmetry]]`), proved on the reduced equations.
//!
//! A linear map `R` of the reduced state with a time shift `tau` (0, or half a forcing period
//! `pi / Omega`) is a symmetry of `N(xi) xi' = g(xi) + f(t, xi)` when it maps solutions to
//! solutions: if `xi(t)` is one, so is `R xi(t + tau)`. Applying `R` to the equation at
//! `t + tau` shows that this holds when
//!
//! ```text
//!     N(R xi) R = R N(xi),      g(R xi) = R g(xi),      f(t, R xi) = R f(t + tau, xi)
//! ```
//!
//! identically (for the orthogonal maps of a reflection, the first is `N(R xi) = R N(xi) R^T`).
//! These are the identities checked here, entry by entry, with the identity checker of the
//! other contract checks (exact on canonical forms, a witness point otherwise: the module
//! `identity`); the first entry that fails is reported with its defect and the witness. They
//! are sufficient, not necessary: a map under which only `N^-1 (g + f)` commutes, with some
//! other invertible factor in place of `R` on the left, is refused. `R R = I` is required
//! (checked exactly): then the half-period map composed with `R` squares to the period map,
//! which is what the analysis of symmetric orbits uses (Swift & Wiesenfeld, Phys. Rev. Lett.
//! 52, 1984; Kuznetsov, *Elements of Applied Bifurcation Theory*, 7.4).

use super::convert::Converter;
use super::identity::Verdict;
use super::kinematics::shown;
use super::reduction::ReducedEquations;
use crate::symbolic::{Expr, Rational, Symbol};
use model_spec::Diagnostic;
use num_traits::{One, Zero};
use std::collections::BTreeMap;

/// A proved symmetry: `R` (rows in state order) and the shift in forcing periods.
pub struct ProvedSymmetry {
    /// The spec's name for it.
    pub name: String,
    /// `R`, one row per state component, in state order.
    pub matrix: Vec<Vec<Rational>>,
    /// `tau` in forcing periods (`0.5` or `0`).
    pub time_shift: f64,
}

/// Proves the spec's symmetry on `eq` (see the module doc); `None` when it declares none.
pub fn prove(conv: &Converter, eq: &ReducedEquations) -> Result<Option<ProvedSymmetry>, Diagnostic> {
    let spec = conv.spec;
    let Some(declared) = &spec.symmetry else {
        return Ok(None);
    };
    let names = spec.state_names();
    let dim = eq.state.len();
    let label = format!("[[symmetry]] `{}`", declared.name);
    let mut matrix = Vec::with_capacity(dim);
    let mut images = Vec::with_capacity(dim);
    for (i, (e, at)) in declared.map.iter().enumerate() {
        let image = conv.convert(e)?;
        let row: Option<Vec<Rational>> = eq.state.iter().map(|&s| image.diff(s).as_constant()).collect();
        let linear = row.as_ref().map(|row| combination(row, &eq.state));
        let Some((row, linear)) = row.zip(linear).filter(|(_, l)| image.sub(l).is_zero()) else {
            return Err(spec.diagnostic(
                *at,
                format!(
                    "the image of `{}` under {label} is not linear in the state with constant coefficients",
                    names[i]
                ),
                Some("write it as a combination of state components with numbers, e.g. \"-w\" or \"x - y\"".into()),
            ));
        };
        matrix.push(row);
        images.push(linear);
    }
    let square = product(&matrix, &matrix);
    if let Some((i, j)) = first_difference(&square) {
        return Err(spec.diagnostic(
            declared.span,
            format!(
                "{label} is not an involution: applied twice it does not give the identity (entry `{}`, `{}` of R R is {})",
                names[i], names[j], square[i][j]
            ),
            Some("declare a map R with R R = I, such as a reflection or a swap of components".into()),
        ));
    }
    let to_image: BTreeMap<Symbol, Expr> = eq.state.iter().copied().zip(images).collect();
    let mapped = |e: &Expr| e.subs(&to_image);
    let apply = |v: &[Expr], i: usize| (0..dim).fold(Expr::zero(), |acc, k| acc.add(&v[k].scale(&matrix[i][k])));
    // At the image of the row that fails: the map entry to check first.
    let refuse = |row: usize, what: String, defect: &Expr, witness: String| {
        spec.diagnostic(
            declared.map[row].1,
            format!(
                "{label} does not hold: {what} (the defect is {}; {witness})",
                shown(conv, defect)
            ),
            Some("check the map and the time shift against the equations, or remove the symmetry".into()),
        )
    };
    for i in 0..dim {
        for j in 0..dim {
            let left = (0..dim).fold(Expr::zero(), |acc, k| {
                acc.add(&mapped(&eq.n[i][k]).scale(&matrix[k][j]))
            });
            let right = (0..dim).fold(Expr::zero(), |acc, k| acc.add(&eq.n[k][j].scale(&matrix[i][k])));
            let defect = left.sub(&right);
            if let Verdict::Fails(w) = conv.identities.decide(&defect) {
                let what = format!("N(R xi) R != R N(xi) in row `{}`, column `{}`", names[i], names[j]);
                return Err(refuse(i, what, &defect, w.to_string()));
            }
        }
    }
    let parts = [
        ("the conservative force", &eq.g_conservative),
        ("the dissipative force", &eq.g_dissipative),
        ("the applied force", &eq.g_applied),
    ];
    for (part, g) in parts {
        for i in 0..dim {
            let defect = mapped(&g[i]).sub(&apply(g, i));
            if let Verdict::Fails(w) = conv.identities.decide(&defect) {
                let what = format!("{part} g(R xi) != R g(xi) in row `{}`", names[i]);
                return Err(refuse(i, what, &defect, w.to_string()));
            }
        }
    }
    let (shifted, time_shift) = match (&spec.forcing_frequency, declared.half_period) {
        (Some(omega), true) => {
            let omega = spec.parameters.iter().position(|p| p.name == omega.name);
            let Some(omega) = omega else {
                return Err(spec.diagnostic(
                    declared.time_shift_span,
                    "the forcing frequency is not a parameter",
                    None,
                ));
            };
            let shift = Expr::pi().div(&Expr::symbol(conv.symbols.param(omega))).map_err(|e| {
                spec.diagnostic(
                    declared.time_shift_span,
                    format!("cannot shift time by pi / Omega: {e}"),
                    None,
                )
            })?;
            let t = conv.symbols.time();
            let later = BTreeMap::from([(t, Expr::symbol(t).add(&shift))]);
            (eq.f_time.iter().map(|f| f.subs(&later)).collect::<Vec<_>>(), 0.5)
        }
        _ => (eq.f_time.clone(), 0.0),
    };
    for i in 0..dim {
        let defect = mapped(&eq.f_time[i]).sub(&apply(&shifted, i));
        if let Verdict::Fails(w) = conv.identities.decide(&defect) {
            let shift = if time_shift > 0.0 { "t + pi/Omega" } else { "t" };
            let what = format!("the forcing f(t, R xi) != R f({shift}, xi) in row `{}`", names[i]);
            return Err(refuse(i, what, &defect, w.to_string()));
        }
    }
    Ok(Some(ProvedSymmetry {
        name: declared.name.clone(),
        matrix,
        time_shift,
    }))
}

fn combination(row: &[Rational], state: &[Symbol]) -> Expr {
    row.iter()
        .zip(state)
        .fold(Expr::zero(), |acc, (c, &s)| acc.add(&Expr::symbol(s).scale(c)))
}

fn product(a: &[Vec<Rational>], b: &[Vec<Rational>]) -> Vec<Vec<Rational>> {
    let n = a.len();
    (0..n)
        .map(|i| {
            (0..n)
                .map(|j| (0..n).fold(Rational::zero(), |acc, k| acc + &a[i][k] * &b[k][j]))
                .collect()
        })
        .collect()
}

/// The first entry where `m` differs from the identity.
fn first_difference(m: &[Vec<Rational>]) -> Option<(usize, usize)> {
    let n = m.len();
    (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .find(|&(i, j)| m[i][j] != if i == j { Rational::one() } else { Rational::zero() })
}

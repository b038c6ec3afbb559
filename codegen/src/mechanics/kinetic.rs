//! The kinetic energy `T = 1/2 q_dot^T M(q) q_dot` in each of the spec's three forms.
//!
//! - a mass matrix: checked symmetric entry by entry (canonical equality);
//! - an expression: checked homogeneous quadratic in the velocities by Euler's theorem,
//!   `sum_i q_dot_i dT/dq_dot_i = 2 T`, then `M_ij = d^2 T / dq_dot_i dq_dot_j`;
//! - planar rigid bodies: `T = sum 1/2 m |d r/dt|^2 + 1/2 I (d phi/dt)^2`, with
//!   `d r/dt = sum_k (d r/d q_k) q_dot_k`, then as for an expression.

use super::convert::Converter;
use super::identity::{Dependence, Verdict};
use super::too_large::Subject;
use crate::symbolic::{Expr, Rational, Symbol};
use model_spec::{Diagnostic, Kinetic};

pub struct KineticEnergy {
    /// `M(q)`, n x n, symmetric.
    pub mass: Vec<Vec<Expr>>,
}

/// `sum_i q_dot_i d e / d q_dot_i`: equals `k e` exactly when `e` is homogeneous of degree `k`.
pub fn euler_operator(conv: &Converter, e: &Expr) -> Expr {
    let n = conv.spec.coordinates.len();
    (0..n).fold(Expr::zero(), |acc, i| {
        let v = conv.symbols.coord_rate(i);
        acc.add(&Expr::symbol(v).mul(&e.diff(v)))
    })
}

/// Whether `e` is homogeneous of `degree` in the coordinate velocities: Euler's identity
/// `sum_i q_dot_i de/dq_dot_i = degree e`, decided with a witness of its failure.
pub fn homogeneity(conv: &Converter, e: &Expr, degree: i64) -> Verdict {
    let defect = euler_operator(conv, e).sub(&e.scale(&Rational::from_integer(degree.into())));
    conv.identities.decide(&defect)
}

/// `d/dt` of a function of `q` along `q_dot`.
pub fn time_derivative_in_q(conv: &Converter, e: &Expr) -> Expr {
    let n = conv.spec.coordinates.len();
    (0..n).fold(Expr::zero(), |acc, k| {
        let q = conv.symbols.coord(k);
        acc.add(&e.diff(q).mul(&Expr::symbol(conv.symbols.coord_rate(k))))
    })
}

pub fn kinetic_energy(conv: &Converter) -> Result<KineticEnergy, Diagnostic> {
    let spec = conv.spec;
    let n = spec.coordinates.len();
    match &spec.kinetic {
        Kinetic::MassMatrix { rows, span } => {
            if rows.len() != n || rows.iter().any(|r| r.len() != n) {
                return Err(spec.diagnostic(
                    *span,
                    format!("the mass matrix must be {n} x {n} (one row and column per coordinate)"),
                    None,
                ));
            }
            let mut mass = Vec::with_capacity(n);
            for row in rows {
                let mut out = Vec::with_capacity(n);
                for e in row {
                    out.push(conv.convert(e)?);
                }
                mass.push(out);
            }
            for i in 0..n {
                for j in (i + 1)..n {
                    if let Verdict::Fails(w) = conv.identities.decide(&mass[i][j].sub(&mass[j][i])) {
                        return Err(spec.diagnostic(
                            rows[j][i].span,
                            format!(
                                "the mass matrix is not symmetric: entry ({}, {}) differs from entry ({}, {}) (the difference: {w})",
                                j + 1,
                                i + 1,
                                i + 1,
                                j + 1
                            ),
                            Some("a mass matrix is symmetric: make M[j][i] equal to M[i][j]".into()),
                        ));
                    }
                }
            }
            Ok(KineticEnergy { mass })
        }
        Kinetic::Expression(e) => {
            let t = conv.convert(e)?;
            from_energy(conv, &t, e.span)
        }
        Kinetic::Bodies(bodies) => {
            let half = Rational::new(1.into(), 2.into());
            let mut t = Expr::zero();
            for body in bodies {
                let mass = conv.convert(&body.mass)?;
                let inertia = conv.convert(&body.inertia)?;
                let vx = time_derivative_in_q(conv, &conv.convert(&body.position[0])?);
                let vy = time_derivative_in_q(conv, &conv.convert(&body.position[1])?);
                let w = time_derivative_in_q(conv, &conv.convert(&body.angle)?);
                let translational = mass.mul(&vx.mul(&vx).add(&vy.mul(&vy)));
                let rotational = inertia.mul(&w.mul(&w));
                t = t.add(&translational.add(&rotational).scale(&half));
                conv.fits(body.span, Subject::Derived("the kinetic energy of this body"))?;
            }
            let span = bodies.first().map(|b| b.span).unwrap_or_default();
            from_energy(conv, &t, span)
        }
    }
}

fn from_energy(conv: &Converter, t: &Expr, span: model_spec::Span) -> Result<KineticEnergy, Diagnostic> {
    let homogeneous = homogeneity(conv, t, 2);
    conv.fits(span, Subject::Derived("the derivatives of this kinetic energy"))?;
    if let Verdict::Fails(w) = homogeneous {
        return Err(conv.spec.diagnostic(
            span,
            format!("the kinetic energy is not quadratic in the velocities (sum q_dot dT/dq_dot - 2 T: {w})"),
            Some(
                "every term of T must be a product of exactly two coordinate velocities (q_dot) times a function of q"
                    .into(),
            ),
        ));
    }
    let n = conv.spec.coordinates.len();
    let rates: Vec<Symbol> = (0..n).map(|i| conv.symbols.coord_rate(i)).collect();
    let first: Vec<Expr> = rates.iter().map(|v| t.diff(*v)).collect();
    let mut mass = Vec::with_capacity(n);
    for f in &first {
        let mut row = Vec::with_capacity(n);
        for v in &rates {
            // T is quadratic, so its second derivatives do not depend on the velocities; a
            // canonical form may still mention them (T under a radical of a square).
            let entry = conv.identities.without(&f.diff(*v), &rates).map_err(|d| {
                let what = match d {
                    Dependence::Depends(s, w) => format!("depends on `{}` ({w})", conv.symbols.name(s)),
                    Dependence::NoRegularValue(s) => {
                        format!("is undefined at every value of `{}` tried", conv.symbols.name(s))
                    }
                };
                conv.spec.diagnostic(
                    span,
                    format!("the mass matrix of this kinetic energy {what}"),
                    Some("write T as a quadratic form in the velocities".into()),
                )
            })?;
            row.push(entry);
        }
        mass.push(row);
    }
    conv.fits(span, Subject::Derived("the mass matrix of this kinetic energy"))?;
    Ok(KineticEnergy { mass })
}

//! Exact differentiation with respect to a symbol.
//!
//! The derivative is linear over terms and obeys the product rule over the factors of a term
//! `c a_1^e_1 ... a_n^e_n k`:
//!
//! ```text
//! d(a^e)      = e a^(e-1) da
//! d x         = [x = s]
//! d b^r       = r b^(r-1) db
//! d exp(a)    = exp(a) da        d ln(a) = a^-1 da        d tan(a) = (1 + tan(a)^2) da
//! d sin(a)    = cos(a) da        d cos(a) = -sin(a) da
//! ```
//!
//! A kernel's argument is in positive position, so `cos(a)` and `sin(a)` above are canonical
//! kernels as they stand. All contributions are collected unsorted and normalised once; within a
//! [`super::budget`] their total work is metered as they are formed.

use super::budget::{self, Meter};
use super::error::{Flag, raise};
use super::expr::{Term, mul_terms_into};
use super::func::abs_power;
use super::power::{pow_rat_lenient, powi_lenient};
use super::rational::int;
use super::{Atom, Expr, Func, Monomial, Rational, Symbol, SymbolicError, Trig};

impl Expr {
    /// The exact derivative with respect to `s`.
    pub fn diff(&self, s: Symbol) -> Expr {
        let mut out = Vec::new();
        let mut err = None;
        let mut meter = Meter::default();
        for t in self.terms_slice() {
            if budget::poisoned() {
                return Expr::zero();
            }
            if t.depends_on(s) {
                diff_term_into(t, s, &mut out, &mut err, &mut meter);
            }
        }
        Expr::from_raw(out)
    }
}

/// Pushes the terms of `d t / d s` onto `out`, charging `meter` for every product before forming
/// it (the raw terms of the whole derivative are bounded by the work limit, not only each part).
fn diff_term_into(t: &Term, s: Symbol, out: &mut Vec<Term>, err: &mut Flag, meter: &mut Meter) {
    for (idx, (atom, e)) in t.mono.factors().iter().enumerate() {
        match atom {
            Atom::Symbol(x) => {
                if *x == s {
                    // d(x^e) = e x^(e-1): a single term, pushed directly (the hot path).
                    if !meter.charge(t.size()) {
                        return;
                    }
                    let rest = lowered(t, idx, *e, int(i64::from(*e)), err);
                    out.extend(rest.terms_slice().iter().cloned());
                }
            }
            Atom::Pi => {}
            _ if !atom.depends_on(s) => {}
            Atom::Pow(b, r) => {
                let db = b.diff(s);
                let inner = pow_rat_lenient(b, &(r - Rational::from_integer(1.into())), err)
                    .scale(r)
                    .mul_lenient(&db, err);
                multiply_into(&lowered(t, idx, *e, int(i64::from(*e)), err), &inner, out, err, meter);
            }
            Atom::Func(f, a) => {
                let da = a.diff(s);
                let fprime = match f {
                    Func::Exp => Expr::atom_power(atom.clone(), 1),
                    Func::Ln => powi_lenient(a, -1, err),
                    Func::Tan => Expr::one().add(&Expr::atom_power(atom.clone(), 2)),
                    // d|a| = a |a|^-1 da (undefined at a = 0, like |a| is not differentiable).
                    Func::Abs => a.mul_lenient(&abs_power(atom, a, -1, err), err),
                };
                let inner = fprime.mul_lenient(&da, err);
                multiply_into(&lowered(t, idx, *e, int(i64::from(*e)), err), &inner, out, err, meter);
            }
        }
    }
    let (arg, trig, sign) = match &t.trig {
        Trig::One => return,
        Trig::Sin(a) => (a, Trig::Cos(a.clone()), 1),
        Trig::Cos(a) => (a, Trig::Sin(a.clone()), -1),
    };
    if !arg.depends_on(s) {
        return;
    }
    let base = Term {
        mono: t.mono.clone(),
        trig,
        coeff: &t.coeff * int(sign),
    };
    let darg = arg.diff(s);
    if !meter.charge(budget::product_work(1, base.size(), darg.len(), darg.size())) {
        return;
    }
    for td in darg.terms_slice() {
        mul_terms_into(&base, td, out, err);
    }
}

/// `scale * c * m * k` with the exponent of factor `idx` (currently `e`) lowered by one.
fn lowered(t: &Term, idx: usize, e: i32, scale: Rational, err: &mut Flag) -> Expr {
    let factors = t.mono.factors();
    let coeff = &t.coeff * scale;
    let lower = i64::from(e) - 1;
    let mut kept: Vec<(Atom, i32)> = Vec::with_capacity(factors.len());
    let mut marker = None;
    for (j, (a, ea)) in factors.iter().enumerate() {
        if j != idx {
            kept.push((a.clone(), *ea));
        } else if let (Atom::Func(Func::Abs, inner), true) = (a, lower != 0 && lower % 2 == 0) {
            // |a|^-2 is a^-2: the exponent of an abs atom stays 1 or -1.
            marker = Some(powi_lenient(inner, lower, err));
        } else if lower != 0 {
            match i32::try_from(lower) {
                Ok(l) => kept.push((a.clone(), l)),
                Err(_) => {
                    raise(err, SymbolicError::ExponentOverflow);
                    marker = Some(Expr::pow_atom(Expr::atom_power(a.clone(), 1), int(lower)));
                }
            }
        }
    }
    // The order of the factors is unchanged, and exponents stay nonzero.
    let rest = Expr::single(coeff, Monomial::from_sorted(kept), t.trig.clone());
    match marker {
        None => rest,
        Some(m) => rest.mul_lenient(&m, err),
    }
}

fn multiply_into(a: &Expr, b: &Expr, out: &mut Vec<Term>, err: &mut Flag, meter: &mut Meter) {
    if !meter.charge(budget::product_work(a.len(), a.size(), b.len(), b.size())) {
        return;
    }
    for x in a.terms_slice() {
        for y in b.terms_slice() {
            mul_terms_into(x, y, out, err);
        }
    }
}

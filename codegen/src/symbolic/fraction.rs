//! Rational expressions: clearing denominators, the exact half of deciding `e == 0`.
//!
//! The canonical form is not reduced as a rational function: `sin(x)^-1 * sin(x)` stays as it is,
//! since the kernel `sin(x)` and the atom `sin(x)^-1` are different factors, and so does
//! `(x + y)^-1 (x + y)`. An expression with state-dependent denominators can therefore be
//! identically zero without being the empty sum. Clearing the denominators decides it:
//!
//! ```text
//! e = sum_t c_t m_t k_t prod_b b^(-n_tb) = P / prod_b b^(d_b),     d_b = max_t n_tb,
//! P = sum_t c_t m_t k_t prod_b b^(d_b - n_tb),
//! ```
//!
//! where `b` runs over the bases of the atoms `b^-n` with a negative integer exponent (sums, and
//! kernels raised to negative powers). Every such base is a nonzero canonical expression, hence a
//! function that vanishes at most on a nowhere dense set, so `e` vanishes identically exactly when
//! `P` does. `tan(a)` is first written as `sin(a) cos(a)^-1` so that it meets the kernels it is
//! made of. The expansions of the bases may bring denominators of their own (`1 + 1/(1 + x)`), so
//! clearing repeats, a bounded number of times.
//!
//! On the complete fragment (see [`Expr::in_complete_fragment`]: symbols, rational constants,
//! sines and cosines of arguments linear in the symbols) canonical forms are unique, so a
//! numerator there is zero exactly when it is the empty sum. Outside it (radicals, `exp`, `ln`,
//! kernels of nonlinear arguments) a nonzero numerator may still be the zero function; callers
//! decide that case numerically (`mechanics::identity`).

use std::collections::BTreeMap;

use super::rational::exact_i64;
use super::{Atom, Expr, Func, Monomial, Trig};

/// Clearing passes before giving up on nested denominators (each pass removes one level).
const MAX_PASSES: usize = 6;

impl Expr {
    /// The numerator `P` of `e = P / D` with every top-level denominator cleared (see the module
    /// documentation), or `None` when nested denominators did not clear within the passes.
    /// `P` is zero exactly when `e` is (for nonzero denominators, which canonical bases are).
    pub fn numerator(&self) -> Option<Expr> {
        let mut e = self.tan_as_quotient();
        for _ in 0..MAX_PASSES {
            let denominators = denominators(&e);
            if denominators.is_empty() {
                return Some(e);
            }
            e = clear(&e, &denominators);
        }
        None
    }

    /// Whether every atom is a symbol and every kernel argument is linear in the symbols (a sum
    /// of rational multiples of single symbols and a constant): the fragment on which equal
    /// functions have equal canonical forms (see [`crate::symbolic`]).
    pub fn in_complete_fragment(&self) -> bool {
        self.terms_slice().iter().all(|t| {
            t.mono.factors().iter().all(|(a, _)| matches!(a, Atom::Symbol(_)))
                && t.trig.argument().is_none_or(is_linear)
        })
    }

    /// `tan(a)^e` written as `sin(a)^e cos(a)^-e`, everywhere at the top level.
    fn tan_as_quotient(&self) -> Expr {
        let has_tan = self.terms_slice().iter().any(|t| {
            t.mono
                .factors()
                .iter()
                .any(|(a, _)| matches!(a, Atom::Func(Func::Tan, _)))
        });
        if !has_tan {
            return self.clone();
        }
        Expr::sum(self.terms_slice().iter().map(|t| {
            let mut kept = Vec::with_capacity(t.mono.factors().len());
            let mut factor = Expr::one();
            for (a, e) in t.mono.factors() {
                match a {
                    Atom::Func(Func::Tan, arg) => {
                        let quotient = arg.sin().mul(&super::power::powi_lenient(&arg.cos(), -1, &mut None));
                        factor = factor.mul(&super::power::powi_lenient(&quotient, i64::from(*e), &mut None));
                    }
                    _ => kept.push((a.clone(), *e)),
                }
            }
            // A subsequence of a canonical monomial is canonical.
            Expr::single(t.coeff.clone(), Monomial::from_sorted(kept), t.trig.clone()).mul(&factor)
        }))
    }
}

/// A kernel argument linear in the symbols: every term a constant or `c * x` for one symbol `x`.
fn is_linear(a: &Expr) -> bool {
    a.terms_slice()
        .iter()
        .all(|t| t.trig == Trig::One && matches!(t.mono.factors(), [] | [(Atom::Symbol(_), 1)]))
}

/// The negative integer exponent of a denominator atom, as a positive count.
fn denominator_power(atom: &Atom, e: i32) -> Option<(Expr, i64)> {
    match atom {
        Atom::Pow(b, r) => {
            let n = exact_i64(r)? * i64::from(e);
            (n < 0).then(|| (b.clone(), -n))
        }
        Atom::Func(Func::Abs, _) if e < 0 => Some((Expr::atom_power(atom.clone(), 1), -i64::from(e))),
        _ => None,
    }
}

/// The largest power of each denominator base over the terms of `e`.
fn denominators(e: &Expr) -> BTreeMap<Expr, i64> {
    let mut out: BTreeMap<Expr, i64> = BTreeMap::new();
    for t in e.terms_slice() {
        for (a, ex) in t.mono.factors() {
            if let Some((b, n)) = denominator_power(a, *ex) {
                let d = out.entry(b).or_insert(0);
                *d = (*d).max(n);
            }
        }
    }
    out
}

/// `e * prod_b b^(d_b)`, formed term by term so that no denominator atom remains at the top level.
fn clear(e: &Expr, denominators: &BTreeMap<Expr, i64>) -> Expr {
    // Powers of the bases are shared between terms: most terms need the same few.
    let mut powers: BTreeMap<(Expr, i64), Expr> = BTreeMap::new();
    let mut parts = Vec::with_capacity(e.len());
    for t in e.terms_slice() {
        let mut kept = Vec::with_capacity(t.mono.factors().len());
        let mut present: BTreeMap<Expr, i64> = BTreeMap::new();
        for (a, ex) in t.mono.factors() {
            match denominator_power(a, *ex) {
                Some((b, n)) => {
                    present.insert(b, n);
                }
                None => kept.push((a.clone(), *ex)),
            }
        }
        let mut factor = Expr::single(t.coeff.clone(), Monomial::from_sorted(kept), t.trig.clone());
        for (b, d) in denominators {
            let missing = d - present.get(b).copied().unwrap_or(0);
            if missing > 0 {
                let p = powers
                    .entry((b.clone(), missing))
                    .or_insert_with(|| super::power::powi_lenient(b, missing, &mut None))
                    .clone();
                factor = factor.mul(&p);
            }
        }
        parts.push(factor);
    }
    Expr::sum(parts)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbolic::Symbol;

    fn x() -> Expr {
        Expr::symbol(Symbol(0))
    }
    fn y() -> Expr {
        Expr::symbol(Symbol(1))
    }

    #[test]
    fn a_kernel_meets_its_reciprocal() {
        let s = x().sin();
        let e = s.recip().unwrap().mul(&s).sub(&Expr::one());
        assert!(!e.is_zero(), "the canonical form alone does not cancel");
        assert_eq!(e.numerator(), Some(Expr::zero()));
    }

    #[test]
    fn sums_and_nested_denominators_clear() {
        let b = x().add(&y().cos());
        let inv = b.recip().unwrap();
        // (1 + 1/b) b - b - 1 = 0, and 1/(1 + 1/b) - b/(b + 1) = 0 (a nested denominator).
        let e = Expr::one().add(&inv).mul(&b).sub(&b).sub(&Expr::one());
        assert_eq!(e.numerator(), Some(Expr::zero()));
        let nested = Expr::one().add(&inv).recip().unwrap();
        let flat = b.mul(&b.add(&Expr::one()).recip().unwrap());
        assert_eq!(nested.sub(&flat).numerator(), Some(Expr::zero()));
    }

    #[test]
    fn tangent_is_a_quotient_of_its_kernels() {
        // tan(x) cos(x) - sin(x) = 0 and 1 + tan(x)^2 - cos(x)^-2 = 0.
        let e = x().tan().mul(&x().cos()).sub(&x().sin());
        assert_eq!(e.numerator(), Some(Expr::zero()));
        let t2 = x().tan().powi(2).unwrap();
        let sec2 = x().cos().powi(-2).unwrap();
        assert_eq!(Expr::one().add(&t2).sub(&sec2).numerator(), Some(Expr::zero()));
    }

    #[test]
    fn a_nonzero_quotient_keeps_a_nonzero_numerator() {
        let e = x().sin().recip().unwrap().mul(&x().cos()).sub(&Expr::one());
        let p = e.numerator().unwrap();
        assert!(!p.is_zero());
        assert!(p.in_complete_fragment());
        assert!(!x().sqrt().unwrap().in_complete_fragment());
        assert!(!x().mul(&y()).sin().in_complete_fragment());
    }
}

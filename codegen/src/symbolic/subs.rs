//! Simultaneous substitution of expressions for symbols.
//!
//! `e.subs(map)` replaces every occurrence of each key of `map` (also inside atoms and trig
//! arguments) by its value, all at once, and re-canonicalises: the factors of a term that
//! contain no key are kept as they are, the others are rebuilt by the constructors (so kernels
//! are re-normalised and powers re-combined), and the term is the product of both. Hence
//! `cos(theta2 - theta1)` with `theta2 := delta + theta1` is `cos(delta)`.
//!
//! Substitution is total. If it creates a value with no exact meaning (an exact zero substituted
//! into a denominator, a non-positive constant into `ln`), the offending atom is kept as a marker
//! (`0^-1`, `ln(-1)`) that evaluates to inf or NaN; [`Expr::try_subs`] reports such a case as
//! an error instead.

use std::collections::BTreeMap;

use super::budget::{self, Meter};
use super::error::{Flag, checked};
use super::power::{pow_rat_lenient, powi_lenient};
use super::rational::int;
use super::{Atom, Expr, Monomial, Symbol, SymbolicError, Trig};

impl Expr {
    /// Simultaneous substitution, re-canonicalised.
    pub fn subs(&self, map: &BTreeMap<Symbol, Expr>) -> Expr {
        self.subs_lenient(map, &mut None)
    }

    /// Like [`Expr::subs`], but an error if the substitution divides by an exact zero or takes
    /// the logarithm of a non-positive constant.
    pub fn try_subs(&self, map: &BTreeMap<Symbol, Expr>) -> Result<Expr, SymbolicError> {
        let mut err = None;
        let value = self.subs_lenient(map, &mut err);
        checked(value, err)
    }

    pub(crate) fn subs_lenient(&self, map: &BTreeMap<Symbol, Expr>, err: &mut Flag) -> Expr {
        let touched = |s: Symbol| map.contains_key(&s);
        if map.is_empty() || !self.depends_on_any(&touched) {
            return self.clone();
        }
        let mut out = Vec::with_capacity(self.len());
        let mut meter = Meter::default();
        for t in self.terms_slice() {
            if budget::poisoned() {
                return Expr::zero();
            }
            if !t.depends_on_any(&touched) {
                out.push(t.clone());
                continue;
            }
            let mut kept = Vec::with_capacity(t.mono.factors().len());
            let mut factors = Vec::new();
            for (atom, e) in t.mono.factors() {
                if !atom.depends_on_any(&touched) {
                    kept.push((atom.clone(), *e));
                    continue;
                }
                let value = match atom {
                    // Constant atoms were kept above.
                    Atom::Pi => Expr::pi(),
                    Atom::Symbol(x) => match map.get(x) {
                        Some(v) => powi_lenient(v, i64::from(*e), err),
                        None => Expr::atom_power(atom.clone(), *e),
                    },
                    Atom::Pow(b, r) => pow_rat_lenient(&b.subs_lenient(map, err), &(r * int(i64::from(*e))), err),
                    Atom::Func(f, a) => {
                        let v = f.apply_lenient(&a.subs_lenient(map, err), err);
                        powi_lenient(&v, i64::from(*e), err)
                    }
                };
                factors.push(value);
            }
            let trig = match &t.trig {
                Trig::Sin(a) if a.depends_on_any(&touched) => {
                    factors.push(a.subs_lenient(map, err).sin());
                    Trig::One
                }
                Trig::Cos(a) if a.depends_on_any(&touched) => {
                    factors.push(a.subs_lenient(map, err).cos());
                    Trig::One
                }
                k => k.clone(),
            };
            // A subsequence of a canonical monomial is canonical.
            let mut acc = Expr::single(t.coeff.clone(), Monomial::from_sorted(kept), trig);
            for f in &factors {
                acc = acc.mul_lenient(f, err);
            }
            // Each product is bounded by itself; the raw sum of all terms' images by the meter.
            if !meter.charge(acc.size()) {
                return Expr::zero();
            }
            out.extend(acc.terms_slice().iter().cloned());
        }
        Expr::from_raw(out)
    }
}

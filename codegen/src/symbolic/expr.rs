//! The canonical sum of terms and its ring operations.
//!
//! An [`Expr`] is a finite sum `sum_i c_i m_i k_i` of terms with a nonzero rational coefficient
//! `c_i`, a [`Monomial`] `m_i` and a [`Trig`] kernel `k_i`, sorted strictly increasing by the key
//! `(m_i, k_i)`. Like keys are merged and zero coefficients dropped, so the zero expression is the
//! empty sum and equality of canonical forms is structural equality.
//!
//! Addition merges two sorted lists (linear time). Multiplication forms all pairwise products of
//! terms (monomials multiply by merging, kernels by product-to-sum), collects them unsorted, and
//! normalises once: a sort by key and a merge of equal keys, `O(n log n)` in the number of raw
//! products, never a repeated insertion. Terms live behind an `Arc`, so clones are cheap and an
//! expression can be shared by many kernels and atoms.
//!
//! Every expression is built by `Expr::from_canonical`, which records its size and depth and
//! checks them against the [`super::budget`]; a product checks its work before it starts.

use std::cmp::Ordering;
use std::collections::BTreeSet;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

use num_traits::{One, Zero};

use super::budget;
use super::error::Flag;
use super::monomial::mono_mul;
use super::size;
use super::trig::{TrigProduct, cos_kernel, sin_kernel, trig_mul};
use super::{Atom, Monomial, Rational, Symbol, Trig};

/// One term `coeff * mono * trig`. Field order makes the derived order compare the key
/// `(mono, trig)` first.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) struct Term {
    pub(crate) mono: Monomial,
    pub(crate) trig: Trig,
    pub(crate) coeff: Rational,
}

impl Term {
    /// The canonical order of terms within a sum (coefficients are not part of the key).
    pub(crate) fn key_cmp(&self, other: &Term) -> Ordering {
        self.mono.cmp(&other.mono).then_with(|| self.trig.cmp(&other.trig))
    }

    pub(crate) fn depends_on(&self, s: Symbol) -> bool {
        self.mono.depends_on(s) || self.trig.depends_on(s)
    }

    pub(crate) fn depends_on_any(&self, pred: &dyn Fn(Symbol) -> bool) -> bool {
        self.mono.depends_on_any(pred) || self.trig.depends_on_any(pred)
    }

    /// One for the term, the weight of its coefficient, and the sizes of its factors and kernel.
    pub(crate) fn size(&self) -> u64 {
        1 + size::number_weight(&self.coeff) + self.mono.size() + self.trig.size()
    }

    pub(crate) fn depth(&self) -> u32 {
        self.mono.depth().max(self.trig.depth())
    }
}

/// An expression in canonical Fourier-polynomial form (see the module documentation of
/// [`crate::symbolic`]). Cloning is a reference-count increment.
#[derive(Clone, Default)]
pub struct Expr {
    terms: Arc<[Term]>,
    /// Size and nesting depth (see [`super::size`]), computed once at construction; not part of
    /// equality, order or hash, which they are functions of.
    size: u32,
    depth: u32,
}

impl PartialEq for Expr {
    fn eq(&self, other: &Expr) -> bool {
        Arc::ptr_eq(&self.terms, &other.terms) || self.terms[..] == other.terms[..]
    }
}

impl Eq for Expr {}

impl PartialOrd for Expr {
    fn partial_cmp(&self, other: &Expr) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Expr {
    fn cmp(&self, other: &Expr) -> Ordering {
        if Arc::ptr_eq(&self.terms, &other.terms) {
            Ordering::Equal
        } else {
            self.terms[..].cmp(&other.terms[..])
        }
    }
}

impl Hash for Expr {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.terms[..].hash(state);
    }
}

/// Multiplies two terms, pushing the (unsorted, possibly repeated) resulting terms onto `out`.
pub(crate) fn mul_terms_into(a: &Term, b: &Term, out: &mut Vec<Term>, err: &mut Flag) {
    let coeff = &a.coeff * &b.coeff;
    let (mono, extra) = mono_mul(&a.mono, &b.mono, err);
    let product = trig_mul(&a.trig, &b.trig);
    match extra {
        None => push_product(coeff, mono, product, out),
        Some(e) => {
            // Powers of a common base met and produced an ordinary factor `e`, whose terms may
            // again share atoms with `mono`: multiply them in term by term (this recursion only
            // descends into bases, so it terminates).
            let mut partial = Vec::with_capacity(2);
            push_product(coeff, mono, product, &mut partial);
            for p in &partial {
                for t in e.terms.iter() {
                    mul_terms_into(p, t, out, err);
                }
            }
        }
    }
}

fn push_product(coeff: Rational, mono: Monomial, product: TrigProduct, out: &mut Vec<Term>) {
    match product {
        TrigProduct::Single(trig) => out.push(Term { mono, trig, coeff }),
        TrigProduct::Half(parts) => {
            let half = coeff / Rational::from_integer(2.into());
            for (sign, trig) in parts {
                let coeff = match sign {
                    1 => half.clone(),
                    -1 => -half.clone(),
                    _ => continue,
                };
                out.push(Term {
                    mono: mono.clone(),
                    trig,
                    coeff,
                });
            }
        }
    }
}

impl Expr {
    // ----- construction -------------------------------------------------------------------

    /// Wraps terms that are already canonical (sorted by key, distinct keys, nonzero).
    ///
    /// This is the one constructor every operation ends in, so it is where the budget checks
    /// each new expression: over the budget (or in a poisoned scope) the result is the
    /// placeholder zero.
    pub(crate) fn from_canonical(terms: Vec<Term>) -> Expr {
        let mut size = 0u64;
        let mut depth = 0u32;
        let mut bits = 0u64;
        for t in &terms {
            size += t.size();
            depth = depth.max(t.depth());
            bits = bits.max(size::number_bits(&t.coeff));
        }
        if !budget::admit_expr(size, depth, bits) {
            return Expr::zero();
        }
        Expr {
            terms: terms.into(),
            size: size::clamp(size),
            depth,
        }
    }

    /// Normalises an arbitrary list of terms with canonical parts: sort by key, merge like
    /// terms, drop zeros.
    pub(crate) fn from_raw(mut terms: Vec<Term>) -> Expr {
        if budget::poisoned() {
            return Expr::zero();
        }
        terms.sort_unstable_by(Term::key_cmp);
        let mut out: Vec<Term> = Vec::with_capacity(terms.len());
        for t in terms {
            if let Some(last) = out.last_mut() {
                if last.key_cmp(&t) == Ordering::Equal {
                    last.coeff += t.coeff;
                    continue;
                }
                if last.coeff.is_zero() {
                    out.pop();
                }
            }
            out.push(t);
        }
        if out.last().is_some_and(|t| t.coeff.is_zero()) {
            out.pop();
        }
        Expr::from_canonical(out)
    }

    /// The single term `coeff * mono * trig` from canonical parts (zero if `coeff` is zero).
    pub(crate) fn single(coeff: Rational, mono: Monomial, trig: Trig) -> Expr {
        if coeff.is_zero() {
            return Expr::zero();
        }
        Expr::from_canonical(vec![Term { mono, trig, coeff }])
    }

    /// The one-atom term `atom^e` (`e != 0`, atom canonical).
    pub(crate) fn atom_power(atom: Atom, e: i32) -> Expr {
        Expr::single(Rational::one(), Monomial::single(atom, e), Trig::One)
    }

    /// The atom `base^r` as a term, without any normalisation (the caller guarantees the
    /// invariants, or deliberately builds a marker such as `0^-1`).
    pub(crate) fn pow_atom(base: Expr, r: Rational) -> Expr {
        Expr::atom_power(Atom::Pow(base, r), 1)
    }

    /// The kernel `k` as a term with coefficient 1.
    pub(crate) fn kernel(k: Trig) -> Expr {
        Expr::single(Rational::one(), Monomial::one(), k)
    }

    /// The sum of many expressions, normalised once (use instead of repeated `add` in loops).
    pub fn sum<I: IntoIterator<Item = Expr>>(items: I) -> Expr {
        let mut terms = Vec::new();
        let mut meter = budget::Meter::default();
        for e in items {
            if !meter.charge(e.size()) {
                return Expr::zero();
            }
            terms.extend(e.terms.iter().cloned());
        }
        Expr::from_raw(terms)
    }

    /// The canonical form of `c * m * k` for parts read from [`Expr::terms`]; parts built by
    /// hand are re-normalised.
    pub fn from_parts(c: Rational, m: Monomial, k: Trig) -> Expr {
        let mut e = Expr::constant(c);
        for (atom, exp) in m.factors() {
            e = e.mul(&super::power::powi_lenient(&atom.to_expr(), i64::from(*exp), &mut None));
        }
        e.mul(&k.to_expr())
    }

    /// The constant 0.
    pub fn zero() -> Expr {
        Expr::default()
    }

    /// The constant 1.
    pub fn one() -> Expr {
        Expr::constant(Rational::one())
    }

    /// A rational constant.
    pub fn constant(c: Rational) -> Expr {
        Expr::single(c, Monomial::one(), Trig::One)
    }

    /// An integer constant.
    pub fn integer(n: i64) -> Expr {
        Expr::constant(Rational::from_integer(n.into()))
    }

    /// A symbol.
    pub fn symbol(s: Symbol) -> Expr {
        Expr::atom_power(Atom::Symbol(s), 1)
    }

    // ----- ring operations ----------------------------------------------------------------

    /// `self + o`.
    #[allow(clippy::should_implement_trait)] // The named method is the API; the trait is implemented too.
    pub fn add(&self, o: &Expr) -> Expr {
        self.merge(o, false)
    }

    /// `self - o`.
    #[allow(clippy::should_implement_trait)] // As for `add`.
    pub fn sub(&self, o: &Expr) -> Expr {
        self.merge(o, true)
    }

    /// Merges two sorted term lists, negating the second when `negate`.
    fn merge(&self, o: &Expr, negate: bool) -> Expr {
        if o.is_zero() {
            return self.clone();
        }
        if self.is_zero() {
            return if negate { o.neg() } else { o.clone() };
        }
        let (a, b) = (&self.terms[..], &o.terms[..]);
        let mut out = Vec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        let other = |t: &Term| {
            if negate {
                Term {
                    coeff: -t.coeff.clone(),
                    ..t.clone()
                }
            } else {
                t.clone()
            }
        };
        while i < a.len() && j < b.len() {
            match a[i].key_cmp(&b[j]) {
                Ordering::Less => {
                    out.push(a[i].clone());
                    i += 1;
                }
                Ordering::Greater => {
                    out.push(other(&b[j]));
                    j += 1;
                }
                Ordering::Equal => {
                    let coeff = if negate {
                        &a[i].coeff - &b[j].coeff
                    } else {
                        &a[i].coeff + &b[j].coeff
                    };
                    if !coeff.is_zero() {
                        out.push(Term { coeff, ..a[i].clone() });
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        out.extend(a[i..].iter().cloned());
        out.extend(b[j..].iter().map(other));
        Expr::from_canonical(out)
    }

    /// `-self`.
    #[allow(clippy::should_implement_trait)] // As for `add`.
    pub fn neg(&self) -> Expr {
        let terms = self
            .terms
            .iter()
            .map(|t| Term {
                coeff: -t.coeff.clone(),
                ..t.clone()
            })
            .collect();
        Expr::from_canonical(terms)
    }

    /// `c * self`.
    pub fn scale(&self, c: &Rational) -> Expr {
        if c.is_zero() {
            return Expr::zero();
        }
        if c.is_one() {
            return self.clone();
        }
        let terms = self
            .terms
            .iter()
            .map(|t| Term {
                coeff: &t.coeff * c,
                ..t.clone()
            })
            .collect();
        Expr::from_canonical(terms)
    }

    /// `self * o`, expanded and folded into Fourier form.
    #[allow(clippy::should_implement_trait)] // As for `add`.
    pub fn mul(&self, o: &Expr) -> Expr {
        self.mul_lenient(o, &mut None)
    }

    pub(crate) fn mul_lenient(&self, o: &Expr, err: &mut Flag) -> Expr {
        if self.is_zero() || o.is_zero() || budget::poisoned() {
            return Expr::zero();
        }
        if let Some(c) = self.constant_ref() {
            return o.scale(c);
        }
        if let Some(c) = o.constant_ref() {
            return self.scale(c);
        }
        // Checked before anything is allocated: the raw products are what costs.
        if !budget::admit_work(budget::product_work(self.len(), self.size(), o.len(), o.size())) {
            return Expr::zero();
        }
        let mut out = Vec::with_capacity(2 * self.terms.len() * o.terms.len());
        for a in self.terms.iter() {
            for b in o.terms.iter() {
                mul_terms_into(a, b, &mut out, err);
            }
        }
        Expr::from_raw(out)
    }

    /// The product of many expressions.
    pub fn product<I: IntoIterator<Item = Expr>>(items: I) -> Expr {
        items.into_iter().fold(Expr::one(), |acc, e| acc.mul(&e))
    }

    /// `sin(self)`.
    pub fn sin(&self) -> Expr {
        match sin_kernel(self.clone()) {
            (0, _) => Expr::zero(),
            (s, k) => Expr::single(Rational::from_integer(s.into()), Monomial::one(), k),
        }
    }

    /// `cos(self)`.
    pub fn cos(&self) -> Expr {
        let (s, k) = cos_kernel(self.clone());
        Expr::single(Rational::from_integer(s.into()), Monomial::one(), k)
    }

    /// The number pi.
    pub fn pi() -> Expr {
        Expr::atom_power(Atom::Pi, 1)
    }

    // ----- queries ------------------------------------------------------------------------

    pub(crate) fn terms_slice(&self) -> &[Term] {
        &self.terms
    }

    /// Whether this is the zero expression.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// Whether this is the constant 1.
    pub fn is_one(&self) -> bool {
        self.constant_ref().is_some_and(|c| c.is_one())
    }

    /// The value, if the expression is a constant (zero included).
    pub fn as_constant(&self) -> Option<Rational> {
        if self.is_zero() {
            return Some(Rational::zero());
        }
        self.constant_ref().cloned()
    }

    /// The coefficient of a nonzero constant expression.
    pub(crate) fn constant_ref(&self) -> Option<&Rational> {
        match &self.terms[..] {
            [t] if t.mono.is_one() && t.trig == Trig::One => Some(&t.coeff),
            _ => None,
        }
    }

    /// The symbol, if the expression is exactly one symbol.
    pub fn as_symbol(&self) -> Option<Symbol> {
        match &self.terms[..] {
            [t] if t.trig == Trig::One && t.coeff.is_one() => match t.mono.factors() {
                [(Atom::Symbol(s), 1)] => Some(*s),
                _ => None,
            },
            _ => None,
        }
    }

    /// Whether the expression depends on `s`, looking inside atoms and trig arguments.
    pub fn depends_on(&self, s: Symbol) -> bool {
        self.terms.iter().any(|t| t.depends_on(s))
    }

    /// Whether the expression depends on any symbol satisfying `pred`.
    pub fn depends_on_any(&self, pred: &dyn Fn(Symbol) -> bool) -> bool {
        self.terms.iter().any(|t| t.depends_on_any(pred))
    }

    /// All symbols the expression depends on.
    pub fn free_symbols(&self) -> BTreeSet<Symbol> {
        let mut out = BTreeSet::new();
        self.collect_symbols(&mut out);
        out
    }

    pub(crate) fn collect_symbols(&self, out: &mut BTreeSet<Symbol>) {
        for t in self.terms.iter() {
            t.mono.collect_symbols(out);
            t.trig.collect_symbols(out);
        }
    }

    /// The terms `(coefficient, monomial, kernel)` in canonical order.
    pub fn terms(&self) -> impl Iterator<Item = (&Rational, &Monomial, &Trig)> {
        self.terms.iter().map(|t| (&t.coeff, &t.mono, &t.trig))
    }

    /// The number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    /// The size of the expression written out as a tree (see [`super::size`]): terms, factors,
    /// kernels, the weight of exact numbers, and the sizes of every base and argument, counted
    /// as often as they occur.
    pub fn size(&self) -> u64 {
        u64::from(self.size)
    }

    /// The deepest nesting of function arguments and power bases: 0 for a polynomial in the
    /// symbols, 1 for `sin(x)` or `sqrt(x + 1)`, 2 for `sin(sin(x))`.
    pub fn depth(&self) -> u32 {
        self.depth
    }

    /// Whether there are no terms (the same as [`Expr::is_zero`]).
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }
}

impl From<Symbol> for Expr {
    fn from(s: Symbol) -> Expr {
        Expr::symbol(s)
    }
}

impl From<i64> for Expr {
    fn from(n: i64) -> Expr {
        Expr::integer(n)
    }
}

impl From<Rational> for Expr {
    fn from(c: Rational) -> Expr {
        Expr::constant(c)
    }
}

impl std::iter::Sum for Expr {
    fn sum<I: Iterator<Item = Expr>>(iter: I) -> Expr {
        Expr::sum(iter)
    }
}

impl std::iter::Product for Expr {
    fn product<I: Iterator<Item = Expr>>(iter: I) -> Expr {
        Expr::product(iter)
    }
}

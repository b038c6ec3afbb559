//! Collected printing: an expression grouped by its state-dependent part, each coefficient
//! factored in the parameters.
//!
//! # The grouping
//!
//! Let a predicate on symbols say which are *parameters*; every other symbol (coordinates,
//! velocities, time) is a *state* symbol. Each term `c m k` of a canonical sum factors uniquely as
//!
//! ```text
//! c m k = (c m_p k_p) * (m_s k_s)
//! ```
//!
//! where `m_s` collects the atoms of `m` that depend on a state symbol (state symbols, and powers
//! and functions whose base or argument contains one), `m_p` the others, and the kernel goes to
//! `k_s` when its argument contains a state symbol and to `k_p` otherwise (then `k_s = 1`). Both
//! parts of `m` are subsequences of a canonical monomial, hence canonical. Grouping the terms by
//! `(m_s, k_s)` gives
//!
//! ```text
//! e = sum over m_s of m_s * sum over k_s of P(m_s, k_s) * k_s,
//! ```
//!
//! with every `P` a sum of parameter terms `c m_p k_p`. The outer groups (by state monomial, e.g.
//! `w1*w2`) and the inner ones (by kernel, e.g. `cos(delta)`) are ordered as the canonical form
//! orders monomials and kernels, so the output is a function of the expression alone.
//!
//! A state monomial with one kernel prints as `P*m_s*k_s` (`2*(1 - eps)^2*w1*w2*cos(delta)`), one
//! with several as `c*g*m_s*(P_1*k_1 + P_2*k_2 + ...)`, with `c` and `g` the content and the
//! common monomial of all the `P_i` together (as below) and the sign of the majority of the
//! summands in front, and the groups of the monomial 1 (the terms without velocities, a mass matrix entry)
//! are summands of the whole. An entry that does not depend on the state is the single group
//! `(1, 1)`: a constant prints as its factored parameter expression and nothing else.
//!
//! # Factoring a coefficient
//!
//! A coefficient `P = sum_i c_i m_i k_i` is written as `c g Q` with
//!
//! - `g`, the common monomial factor: for each atom, the exponent closest to zero among the
//!   terms when all terms carry the atom with exponents of one sign, and no factor otherwise
//!   (`L1*L2*m3 + L1*L2*m4` has `g = L1*L2`);
//! - `c`, the sign and rational content: the sign of the majority of the terms (the first term
//!   on a tie), times `gcd(numerators) / lcm(denominators)` of the `c_i` when that leaves more
//!   coefficients of `Q` equal to `±1` than there were among the `c_i`, and at least half of them
//!   (so `1/2*a + 1/2*b` is `1/2*(a + b)` but `1/4*m1 + m2 + m3` keeps its quarter inside, and
//!   `1/16*a + 1/32*b + 1/8*c` stays as it is rather than become `1/32*(2*a + b + 4*c)`);
//! - `Q = P / (c g)`, term by term. When `Q` is, up to sign, the square of a sum `R` of at most
//!   [`MAX_ROOT_TERMS`] terms found among its own square terms (`1 - 2*eps + eps^2` is
//!   `(1 - eps)^2`), it prints as `(R)^2`; when it is the product of two sums found by peeling
//!   monomial multiples of one sum off the other terms (`L1*m2 + L1*m3 + L2*m2 + L2*m3` is
//!   `(L1 + L2)*(m2 + m3)`), as `(A)*(B)`. Otherwise, at the outermost level only, `Q` is split
//!   greedily like a multivariate Horner scheme of depth one: the atom that occurs (with one
//!   sign of exponent) in the most terms, if at least two, gathers those terms into one factored
//!   summand (provided each of them keeps a factor of its own besides the common one), and the
//!   rest is split again; the summands inside are printed flat. So the constant part of a
//!   chain's mass matrix reads `L1^2*(1/4*m1 + m2 + ...) + L2^2*(...) + I1 + ...`.
//!
//! Every step is an exact identity of canonical expressions: dividing a term by a factor of its
//! own monomial and multiplying back is the identity, and a root or a pair of factors is accepted
//! only when its canonical square or product equals `Q`. [`Collected::to_expr`] reassembles the
//! expression from the structure, and the printed text parses back to the same canonical
//! expression (tested on the shipped models, the library and a chain).

use std::collections::BTreeMap;
use std::fmt::Write;

use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, Zero};

use super::display::{write_atom, write_kernel, write_rational};
use super::expr::Term;
use super::{Atom, Expr, Monomial, Rational, Symbol, Trig};

/// The largest sum whose square is recognised in a coefficient: the signs of its terms are
/// tried exhaustively, `2^(n-1)` products.
pub const MAX_ROOT_TERMS: usize = 4;

/// An expression grouped by state monomial and kernel (see the module documentation).
#[derive(Clone, Debug)]
pub struct Collected {
    groups: Vec<MonomialGroup>,
}

#[derive(Clone, Debug)]
struct MonomialGroup {
    /// The state-dependent atoms.
    mono: Monomial,
    /// A positive rational and a parameter monomial common to all the kernels' coefficients
    /// (1 and 1 unless there are several kernels and a state monomial to put them behind).
    content: Rational,
    common: Monomial,
    /// By state kernel (`Trig::One` for none), in kernel order, each with its coefficient.
    kernels: Vec<(Trig, Node)>,
}

/// A factored parameter expression `content * common * kernel * inner`.
#[derive(Clone, Debug)]
struct Node {
    /// Signed, nonzero.
    content: Rational,
    common: Monomial,
    /// A parameter-only kernel; `One` whenever `inner` is present (kernels are not factored).
    kernel: Trig,
    inner: Option<Inner>,
}

#[derive(Clone, Debug)]
enum Inner {
    /// A sum of at least two summands.
    Sum(Vec<Node>),
    /// The square of a sum of at least two summands.
    Square(Vec<Node>),
    /// The product of two sums of at least two summands each.
    Product(Vec<Node>, Vec<Node>),
}

impl Expr {
    /// The expression grouped by its state-dependent part and factored in the parameters, the
    /// symbols satisfying `is_parameter` (see [`super::collect`]).
    pub fn collect(&self, is_parameter: &dyn Fn(Symbol) -> bool) -> Collected {
        let is_state = |s: Symbol| !is_parameter(s);
        let mut groups: BTreeMap<Monomial, BTreeMap<Trig, Vec<Term>>> = BTreeMap::new();
        for t in self.terms_slice() {
            let (state, param): (Vec<_>, Vec<_>) = t
                .mono
                .factors()
                .iter()
                .cloned()
                .partition(|(a, _)| a.depends_on_any(&is_state));
            let (state_kernel, param_kernel) = if t.trig.depends_on_any(&is_state) {
                (t.trig.clone(), Trig::One)
            } else {
                (Trig::One, t.trig.clone())
            };
            groups
                .entry(Monomial::from_sorted(state))
                .or_default()
                .entry(state_kernel)
                .or_default()
                .push(Term {
                    mono: Monomial::from_sorted(param),
                    trig: param_kernel,
                    coeff: t.coeff.clone(),
                });
        }
        let groups = groups
            .into_iter()
            .map(|(mono, mut kernels)| {
                let (mut content, mut common) = (Rational::one(), Monomial::one());
                if !mono.is_one() && kernels.len() > 1 {
                    let all: Vec<Term> = kernels.values().flatten().cloned().collect();
                    common = common_monomial(&all);
                    content = shortening_content(&all);
                    for terms in kernels.values_mut() {
                        for t in terms.iter_mut() {
                            *t = divide(t, &common);
                            t.coeff /= &content;
                        }
                    }
                }
                let kernels = kernels
                    .into_iter()
                    .map(|(k, mut terms)| {
                        // The terms of one group come in canonical order of the whole terms,
                        // which need not be the order of their parameter parts.
                        terms.sort_by(Term::key_cmp);
                        (k, factor(&terms, true))
                    })
                    .collect();
                MonomialGroup {
                    mono,
                    content,
                    common,
                    kernels,
                }
            })
            .collect();
        Collected { groups }
    }
}

impl Collected {
    /// The expression the structure stands for, rebuilt by canonical arithmetic: equal to the
    /// collected expression.
    pub fn to_expr(&self) -> Expr {
        Expr::sum(self.groups.iter().map(|g| {
            let kernels = Expr::sum(g.kernels.iter().map(|(k, n)| n.to_expr().mul(&k.to_expr())));
            let factor = Expr::constant(g.content.clone()).mul(&g.common.to_expr());
            factor.mul(&g.mono.to_expr()).mul(&kernels)
        }))
    }

    /// The collected form as text in the spec expression language, symbol names from `names`.
    pub fn display(&self, names: &dyn Fn(Symbol) -> String) -> String {
        let p = Printer { names };
        let mut summands = Vec::new();
        for g in &self.groups {
            let mut inner = Vec::new();
            for (k, n) in &g.kernels {
                if *k == Trig::One {
                    inner.extend(p.summands(n));
                } else {
                    inner.push((n.negative(), p.product(n, &[p.kernel(k)])));
                }
            }
            if g.mono.is_one() {
                summands.extend(inner);
            } else if let [(k, n)] = &g.kernels[..] {
                let mut state = p.monomial(&g.mono);
                if *k != Trig::One {
                    state.push(p.kernel(k));
                }
                summands.push((n.negative(), p.product(n, &state)));
            } else {
                // The sign of the majority goes outside: `-u*w1*(a + b*cos(delta))`.
                let negative = majority_negative(inner.iter().map(|(n, _)| *n));
                if negative {
                    inner.iter_mut().for_each(|(n, _)| *n = !*n);
                }
                let mut factors = Vec::new();
                if !g.content.is_one() {
                    let mut c = String::new();
                    let _ = write_rational(&g.content, &mut c);
                    factors.push(c);
                }
                factors.extend(p.monomial(&g.common));
                factors.extend(p.monomial(&g.mono));
                let mut text = factors.join("*");
                text.push_str("*(");
                text.push_str(&join(&inner));
                text.push(')');
                summands.push((negative, text));
            }
        }
        join(&summands)
    }
}

/// Whether most of the signs are negative, or half of them and the first.
fn majority_negative(signs: impl Iterator<Item = bool>) -> bool {
    let (mut first, mut negative, mut all) = (None, 0, 0);
    for s in signs {
        first.get_or_insert(s);
        negative += usize::from(s);
        all += 1;
    }
    2 * negative > all || (2 * negative == all && first == Some(true))
}

/// Signed summands joined by ` + ` and ` - `, a leading minus written `-`.
fn join(summands: &[(bool, String)]) -> String {
    if summands.is_empty() {
        return "0".to_string();
    }
    let mut out = String::new();
    for (i, (negative, text)) in summands.iter().enumerate() {
        out.push_str(match (i, negative) {
            (0, false) => "",
            (0, true) => "-",
            (_, false) => " + ",
            (_, true) => " - ",
        });
        out.push_str(text);
    }
    out
}

// ----- factoring ------------------------------------------------------------------------------

/// Factors a nonempty list of parameter terms in canonical order; `outer` allows the Horner
/// split (only the outermost level of a coefficient is split).
fn factor(terms: &[Term], outer: bool) -> Node {
    if let [t] = terms {
        return Node {
            content: t.coeff.clone(),
            common: t.mono.clone(),
            kernel: t.trig.clone(),
            inner: None,
        };
    }
    let common = common_monomial(terms);
    let reduced: Vec<Term> = terms.iter().map(|t| divide(t, &common)).collect();
    let primitive = content(&reduced);
    let negative = majority_negative(reduced.iter().map(|t| t.coeff.is_negative()));
    let sign = if negative { -Rational::one() } else { Rational::one() };
    if let Some(root) = square_root(&reduced, &(&primitive * &sign)) {
        return Node {
            content: &primitive * &sign,
            common,
            kernel: Trig::One,
            inner: Some(Inner::Square(
                root.iter().map(|t| factor(std::slice::from_ref(t), false)).collect(),
            )),
        };
    }
    if let Some((a, b)) = two_sums(&reduced, &(&primitive * &sign)) {
        let flat = |ts: &[Term]| ts.iter().map(|t| factor(std::slice::from_ref(t), false)).collect();
        return Node {
            content: &primitive * &sign,
            common,
            kernel: Trig::One,
            inner: Some(Inner::Product(flat(&a), flat(&b))),
        };
    }
    let content = shortening_content(&reduced) * &sign;
    let quotient: Vec<Term> = reduced
        .into_iter()
        .map(|t| Term {
            coeff: &t.coeff / &content,
            ..t
        })
        .collect();
    let summands = if outer {
        horner(quotient)
    } else {
        quotient
            .iter()
            .map(|t| factor(std::slice::from_ref(t), false))
            .collect()
    };
    Node {
        content,
        common,
        kernel: Trig::One,
        inner: Some(Inner::Sum(summands)),
    }
}

/// The summands of the greedy one-level Horner split of `terms` (canonical order, at least two
/// terms), ordered by their first term.
fn horner(terms: Vec<Term>) -> Vec<Node> {
    // Each term with its position, so that the summands can be put back in canonical order.
    let mut rest: Vec<(usize, Term)> = terms.into_iter().enumerate().collect();
    let mut parts: Vec<Vec<(usize, Term)>> = Vec::new();
    while let Some(key) = most_frequent_factor(&rest.iter().map(|(_, t)| t.clone()).collect::<Vec<_>>()) {
        let (taken, kept) = rest.into_iter().partition(|(_, t)| carries(t, &key));
        parts.push(taken);
        rest = kept;
    }
    parts.extend(rest.into_iter().map(|p| vec![p]));
    parts.sort_by_key(|p| p[0].0);
    parts
        .into_iter()
        .map(|p| factor(&p.into_iter().map(|(_, t)| t).collect::<Vec<_>>(), false))
        .collect()
}

/// The atom, with a sign of exponent, carried by the most terms, at least two, each of which
/// keeps a factor once the carriers' common monomial is divided out (the first in atom order on a
/// tie). So `1 + eps + eps^2` is not split into `1 + eps*(1 + eps)`.
fn most_frequent_factor(terms: &[Term]) -> Option<(Atom, bool)> {
    let mut counts: BTreeMap<(Atom, bool), usize> = BTreeMap::new();
    for t in terms {
        for (a, e) in t.mono.factors() {
            *counts.entry((a.clone(), *e > 0)).or_default() += 1;
        }
    }
    let mut candidates: Vec<((Atom, bool), usize)> = counts.into_iter().filter(|(_, n)| *n >= 2).collect();
    // Stable: atom order among equal counts.
    candidates.sort_by_key(|(_, n)| std::cmp::Reverse(*n));
    candidates.into_iter().map(|(k, _)| k).find(|key| {
        let carriers: Vec<Term> = terms.iter().filter(|t| carries(t, key)).cloned().collect();
        let common = common_monomial(&carriers);
        carriers.iter().all(|t| {
            let q = divide(t, &common);
            !q.mono.is_one() || q.trig != Trig::One
        })
    })
}

fn carries(t: &Term, (atom, positive): &(Atom, bool)) -> bool {
    t.mono.factors().iter().any(|(a, e)| a == atom && (*e > 0) == *positive)
}

/// For each atom carried by every term with exponents of one sign, the exponent closest to zero.
fn common_monomial(terms: &[Term]) -> Monomial {
    let mut common: Vec<(Atom, i32)> = terms[0].mono.factors().to_vec();
    for t in &terms[1..] {
        common.retain_mut(|(a, e)| match t.mono.factors().iter().find(|(b, _)| b == a) {
            Some((_, f)) if (*f > 0) == (*e > 0) => {
                *e = if *e > 0 { (*e).min(*f) } else { (*e).max(*f) };
                true
            }
            _ => false,
        });
    }
    Monomial::from_sorted(common)
}

/// `t / m` for a monomial `m` whose every factor divides `t`'s monomial (same atom, exponent of
/// the same sign and no larger magnitude).
fn divide(t: &Term, m: &Monomial) -> Term {
    let factors = t
        .mono
        .factors()
        .iter()
        .filter_map(|(a, e)| {
            let d = m.factors().iter().find(|(b, _)| b == a).map_or(0, |(_, f)| *f);
            (*e != d).then(|| (a.clone(), e - d))
        })
        .collect();
    Term {
        mono: Monomial::from_sorted(factors),
        trig: t.trig.clone(),
        coeff: t.coeff.clone(),
    }
}

/// The content of the terms if dividing it out leaves more coefficients `±1` than there are, and
/// at least half of them; else 1 (see the module documentation).
fn shortening_content(terms: &[Term]) -> Rational {
    let primitive = content(terms);
    let units = |c: &Rational| terms.iter().filter(|t| (&t.coeff / c).abs().is_one()).count();
    let after = units(&primitive);
    if after > units(&Rational::one()) && 2 * after >= terms.len() {
        primitive
    } else {
        Rational::one()
    }
}

/// `gcd(numerators) / lcm(denominators)`, positive.
fn content(terms: &[Term]) -> Rational {
    let mut numer = BigInt::zero();
    let mut denom = BigInt::one();
    for t in terms {
        numer = numer.gcd(t.coeff.numer());
        denom = denom.lcm(t.coeff.denom());
    }
    Rational::new(numer, denom)
}

/// `terms / c` as an expression, when there are at least `min_terms` and no kernels (the
/// polynomials whose factorisations are looked for).
fn polynomial(terms: &[Term], c: &Rational, min_terms: usize) -> Option<Expr> {
    if terms.len() < min_terms || terms.iter().any(|t| t.trig != Trig::One) {
        return None;
    }
    let scaled = terms.iter().map(|t| Term {
        coeff: &t.coeff / c,
        ..t.clone()
    });
    Some(Expr::from_raw(scaled.collect()))
}

/// A sum `R` with `R^2 = terms / c`, its terms in canonical order with a positive first
/// coefficient, when `terms / c` has integer coefficients, no kernels, and `R` is made of its
/// square terms (see the module documentation).
fn square_root(terms: &[Term], c: &Rational) -> Option<Vec<Term>> {
    let target = polynomial(terms, c, 3)?;
    let roots: Vec<Term> = target.terms_slice().iter().filter_map(square_term).collect();
    if roots.len() < 2 || roots.len() > MAX_ROOT_TERMS {
        return None;
    }
    for signs in 0u32..(1 << (roots.len() - 1)) {
        let candidate: Vec<Term> = roots
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let flip = i > 0 && signs & (1 << (i - 1)) != 0;
                Term {
                    coeff: if flip { -t.coeff.clone() } else { t.coeff.clone() },
                    ..t.clone()
                }
            })
            .collect();
        let r = Expr::from_raw(candidate);
        if r.mul(&r) == target {
            return Some(r.terms_slice().to_vec());
        }
    }
    None
}

/// Sums `A`, `B` of at least two terms each with `A B = terms / c`, found as follows when
/// `terms / c` has no kernels: for an atom `x` carried by some of the terms, `B` is their sum
/// divided by the smallest power of `x` among them, and the other terms must be monomial multiples
/// of `B`, peeled off one multiple at a time (so `L1*m2 + L1*m3 + L2*m2 + L2*m3` is
/// `(L1 + L2)*(m2 + m3)`). Accepted only when the canonical product `A B` is `terms / c`.
fn two_sums(terms: &[Term], c: &Rational) -> Option<(Vec<Term>, Vec<Term>)> {
    let target = polynomial(terms, c, 4)?;
    let target_terms = target.terms_slice();
    let mut atoms: Vec<Atom> = target_terms
        .iter()
        .flat_map(|t| t.mono.factors().iter().map(|(a, _)| a.clone()))
        .collect();
    atoms.sort();
    atoms.dedup();
    for x in atoms {
        let key = (x.clone(), true);
        let carriers: Vec<Term> = target_terms.iter().filter(|t| carries(t, &key)).cloned().collect();
        if carriers.len() < 2 || carriers.len() == target_terms.len() {
            continue;
        }
        let exponent = |t: &Term| t.mono.factors().iter().find(|(a, _)| *a == x).map_or(0, |(_, e)| *e);
        let e = carriers.iter().map(exponent).min().unwrap_or(1);
        let power = Monomial::from_sorted(vec![(x.clone(), e)]);
        let b = Expr::from_raw(carriers.iter().map(|t| divide(t, &power)).collect());
        let mut a = vec![Term {
            mono: power,
            trig: Trig::One,
            coeff: Rational::one(),
        }];
        let mut rest = Expr::from_raw(target_terms.iter().filter(|t| !carries(t, &key)).cloned().collect());
        while let Some(first) = rest.terms_slice().first().cloned() {
            let multiple = b.terms_slice().iter().find_map(|q| {
                let m = Term {
                    mono: quotient_monomial(&first.mono, &q.mono)?,
                    trig: Trig::One,
                    coeff: &first.coeff / &q.coeff,
                };
                let shifted = Expr::from_raw(vec![m.clone()]).mul(&b);
                let left = rest.sub(&shifted);
                (left.len() + b.len() == rest.len()).then_some((m, left))
            });
            let (m, left) = multiple?;
            a.push(m);
            rest = left;
        }
        let a = Expr::from_raw(a);
        if a.len() >= 2 && a.mul(&b) == target {
            return Some((a.terms_slice().to_vec(), b.terms_slice().to_vec()));
        }
    }
    None
}

/// `m / q` as a monomial: symbols may end with any exponent, other atoms (powers, functions,
/// whose exponents are not free) must be absent from `q` or divide out exactly.
fn quotient_monomial(m: &Monomial, q: &Monomial) -> Option<Monomial> {
    let mut out: BTreeMap<Atom, i32> = m.factors().iter().cloned().collect();
    for (a, e) in q.factors() {
        let left = out.get(a).copied().unwrap_or(0) - e;
        if left != 0 && !matches!(a, Atom::Symbol(_)) {
            return None;
        }
        if left == 0 {
            out.remove(a);
        } else {
            out.insert(a.clone(), left);
        }
    }
    // The derived order of atoms is the canonical order of a monomial's factors.
    Some(Monomial::from_sorted(out.into_iter().collect()))
}

/// `sqrt(c m)` for a term with a positive square integer coefficient and even exponents.
fn square_term(t: &Term) -> Option<Term> {
    if !t.coeff.is_integer() || !t.coeff.is_positive() {
        return None;
    }
    let n = t.coeff.numer();
    let s = n.sqrt();
    if &(&s * &s) != n {
        return None;
    }
    let mut factors = Vec::with_capacity(t.mono.factors().len());
    for (a, e) in t.mono.factors() {
        if e % 2 != 0 {
            return None;
        }
        factors.push((a.clone(), e / 2));
    }
    Some(Term {
        mono: Monomial::from_sorted(factors),
        trig: Trig::One,
        coeff: Rational::from_integer(s),
    })
}

impl Node {
    fn negative(&self) -> bool {
        self.content.is_negative()
    }

    /// A sum with nothing multiplying it (printed without parentheses where it stands alone).
    fn is_bare_sum(&self) -> bool {
        self.content.abs().is_one()
            && self.common.is_one()
            && self.kernel == Trig::One
            && matches!(self.inner, Some(Inner::Sum(_)))
    }

    fn to_expr(&self) -> Expr {
        let inner = match &self.inner {
            None => Expr::one(),
            Some(Inner::Sum(s)) => Expr::sum(s.iter().map(Node::to_expr)),
            Some(Inner::Square(s)) => {
                let r = Expr::sum(s.iter().map(Node::to_expr));
                r.mul(&r)
            }
            Some(Inner::Product(a, b)) => {
                Expr::sum(a.iter().map(Node::to_expr)).mul(&Expr::sum(b.iter().map(Node::to_expr)))
            }
        };
        Expr::constant(self.content.clone())
            .mul(&self.common.to_expr())
            .mul(&self.kernel.to_expr())
            .mul(&inner)
    }
}

// ----- printing -------------------------------------------------------------------------------

struct Printer<'a> {
    names: &'a dyn Fn(Symbol) -> String,
}

impl Printer<'_> {
    /// A node as signed summands: the summands of a bare sum, else the node itself.
    fn summands(&self, n: &Node) -> Vec<(bool, String)> {
        match &n.inner {
            Some(Inner::Sum(s)) if n.is_bare_sum() => s
                .iter()
                .flat_map(|m| self.summands(m))
                .map(|(neg, text)| (neg != n.negative(), text))
                .collect(),
            _ => vec![(n.negative(), self.product(n, &[]))],
        }
    }

    /// The magnitude of `n` times the factors `after`, joined by `*`; `1` for the empty product.
    fn product(&self, n: &Node, after: &[String]) -> String {
        let mut factors = Vec::new();
        let c = n.content.abs();
        if !c.is_one() {
            let mut s = String::new();
            let _ = write_rational(&c, &mut s);
            factors.push(s);
        }
        factors.extend(self.monomial(&n.common));
        if n.kernel != Trig::One {
            factors.push(self.kernel(&n.kernel));
        }
        match &n.inner {
            None => {}
            Some(Inner::Sum(s)) => {
                let text = join(&s.iter().flat_map(|m| self.summands(m)).collect::<Vec<_>>());
                if factors.is_empty() && after.is_empty() {
                    factors.push(text);
                } else {
                    factors.push(format!("({text})"));
                }
            }
            Some(Inner::Square(s)) => {
                let text = join(&s.iter().flat_map(|m| self.summands(m)).collect::<Vec<_>>());
                factors.push(format!("({text})^2"));
            }
            Some(Inner::Product(a, b)) => {
                for s in [a, b] {
                    let text = join(&s.iter().flat_map(|m| self.summands(m)).collect::<Vec<_>>());
                    factors.push(format!("({text})"));
                }
            }
        }
        factors.extend(after.iter().cloned());
        if factors.is_empty() {
            "1".to_string()
        } else {
            factors.join("*")
        }
    }

    fn monomial(&self, m: &Monomial) -> Vec<String> {
        m.factors()
            .iter()
            .map(|(a, e)| {
                let mut s = String::new();
                let _ = write_atom(a, self.names, &mut s);
                if *e != 1 {
                    let _ = write!(s, "^{e}");
                }
                s
            })
            .collect()
    }

    fn kernel(&self, k: &Trig) -> String {
        let mut s = String::new();
        let _ = write_kernel(k, self.names, &mut s);
        s
    }
}

//! Monomials: sorted products of atoms raised to nonzero integer powers.
//!
//! A monomial `m = a_1^e_1 ... a_n^e_n` has strictly increasing atoms (in the order of
//! `Atom::merge_cmp`, which agrees with the derived order on canonical monomials) and nonzero
//! exponents. The empty product is the monomial 1. Multiplying two monomials merges the sorted
//! lists and adds exponents; two powers `b^r`, `b^s` of the same base meet as one atom and are
//! replaced by the canonical `b^(r+s)`, which may be an ordinary expression (`sqrt(x)^2 = x`), so
//! monomial multiplication returns a monomial together with an optional extra factor.

use std::cmp::Ordering;
use std::collections::BTreeSet;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

use super::error::{Flag, raise};
use super::func::abs_power;
use super::power::pow_rat_lenient;
use super::rational::int;
use super::size;
use super::{Atom, Expr, Func, Symbol, SymbolicError};

/// A product of atoms raised to nonzero integer powers, sorted by atom, each atom at most once.
/// Cloning is a reference-count increment.
#[derive(Clone, Debug, Default)]
pub struct Monomial {
    factors: Arc<[(Atom, i32)]>,
    /// Size and nesting depth of the factors (see [`super::size`]), computed once at construction.
    size: u32,
    depth: u32,
}

impl PartialEq for Monomial {
    fn eq(&self, other: &Monomial) -> bool {
        Arc::ptr_eq(&self.factors, &other.factors) || self.factors[..] == other.factors[..]
    }
}

impl Eq for Monomial {}

impl PartialOrd for Monomial {
    fn partial_cmp(&self, other: &Monomial) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Monomial {
    fn cmp(&self, other: &Monomial) -> Ordering {
        if Arc::ptr_eq(&self.factors, &other.factors) {
            Ordering::Equal
        } else {
            self.factors[..].cmp(&other.factors[..])
        }
    }
}

impl Hash for Monomial {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.factors[..].hash(state);
    }
}

impl Monomial {
    /// The empty product.
    pub fn one() -> Monomial {
        Monomial::default()
    }

    /// The factors `(atom, exponent)` in canonical order.
    pub fn factors(&self) -> &[(Atom, i32)] {
        &self.factors
    }

    /// Whether this is the empty product.
    pub fn is_one(&self) -> bool {
        self.factors.is_empty()
    }

    /// The exponent of the symbol atom `s` (0 if absent; symbols inside other atoms not counted).
    pub fn exponent_of(&self, s: Symbol) -> i32 {
        self.factors
            .iter()
            .find(|(a, _)| *a == Atom::Symbol(s))
            .map_or(0, |(_, e)| *e)
    }

    /// Whether any factor depends on `s`.
    pub fn depends_on(&self, s: Symbol) -> bool {
        self.factors.iter().any(|(a, _)| a.depends_on(s))
    }

    pub(crate) fn depends_on_any(&self, pred: &dyn Fn(Symbol) -> bool) -> bool {
        self.factors.iter().any(|(a, _)| a.depends_on_any(pred))
    }

    pub(crate) fn collect_symbols(&self, out: &mut BTreeSet<Symbol>) {
        for (a, _) in self.factors.iter() {
            a.collect_symbols(out);
        }
    }

    /// The canonical expression of this monomial (with coefficient 1 and no trig factor).
    pub fn to_expr(&self) -> Expr {
        Expr::from_parts(int(1), self.clone(), super::Trig::One)
    }

    /// A monomial from factors already in canonical order with nonzero exponents.
    pub(crate) fn from_sorted(factors: Vec<(Atom, i32)>) -> Monomial {
        let mut size = 0u64;
        let mut depth = 0u32;
        for (atom, _) in &factors {
            size += 1 + atom.size();
            depth = depth.max(atom.depth());
        }
        Monomial {
            factors: factors.into(),
            size: size::clamp(size),
            depth,
        }
    }

    /// The size of the factors: one per factor plus the sizes of the atoms' bases and arguments.
    pub(crate) fn size(&self) -> u64 {
        u64::from(self.size)
    }

    /// The deepest nesting of a base or argument among the factors (0 for symbols only).
    pub(crate) fn depth(&self) -> u32 {
        self.depth
    }

    /// The one-factor monomial `atom^e` (`e != 0`).
    pub(crate) fn single(atom: Atom, e: i32) -> Monomial {
        Monomial::from_sorted(vec![(atom, e)])
    }
}

/// The product `a * b`: a canonical monomial and, when powers of a common base met, the extra
/// factor their combined power contributes (to be multiplied in by the caller).
pub(crate) fn mono_mul(a: &Monomial, b: &Monomial, err: &mut Flag) -> (Monomial, Option<Expr>) {
    if a.is_one() {
        return (b.clone(), None);
    }
    if b.is_one() {
        return (a.clone(), None);
    }
    let (fa, fb) = (a.factors(), b.factors());
    let mut out: Vec<(Atom, i32)> = Vec::with_capacity(fa.len() + fb.len());
    let mut extra: Option<Expr> = None;
    let (mut i, mut j) = (0, 0);
    while i < fa.len() && j < fb.len() {
        let ((x, ex), (y, ey)) = (&fa[i], &fb[j]);
        match x.merge_cmp(y) {
            Ordering::Less => {
                out.push((x.clone(), *ex));
                i += 1;
            }
            Ordering::Greater => {
                out.push((y.clone(), *ey));
                j += 1;
            }
            Ordering::Equal => {
                let factor = match (x, y) {
                    (Atom::Pow(base, r), Atom::Pow(_, s)) => {
                        // Pow atoms carry monomial exponent 1, but honour the exponents anyway.
                        let total = r * int(i64::from(*ex)) + s * int(i64::from(*ey));
                        Some(pow_rat_lenient(base, &total, err))
                    }
                    (Atom::Func(Func::Abs, inner), _) => {
                        let total = i64::from(*ex) + i64::from(*ey);
                        (total != 0).then(|| abs_power(x, inner, total, err))
                    }
                    _ => match ex.checked_add(*ey) {
                        Some(0) => None,
                        Some(e) => {
                            out.push((x.clone(), e));
                            None
                        }
                        None => {
                            raise(err, SymbolicError::ExponentOverflow);
                            let total = int(i64::from(*ex) + i64::from(*ey));
                            Some(Expr::pow_atom(x.to_expr(), total))
                        }
                    },
                };
                if let Some(f) = factor {
                    extra = Some(match extra {
                        None => f,
                        Some(e) => e.mul(&f),
                    });
                }
                i += 1;
                j += 1;
            }
        }
    }
    out.extend(fa[i..].iter().cloned());
    out.extend(fb[j..].iter().cloned());
    (Monomial::from_sorted(out), extra)
}

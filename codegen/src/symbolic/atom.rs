//! Atoms: the multiplicative building blocks of a monomial.
//!
//! An atom is a factor the Fourier form treats as opaque:
//!
//! - a symbol `x` (a monomial may raise it to any nonzero integer power: Laurent monomials);
//! - `b^r`, a power that cannot be expanded: either the base `b` is not a single monomial term
//!   (`(x + y)^-1`) or the exponent is not an integer (`sqrt(x) = x^(1/2)`). Such an atom always
//!   carries monomial exponent 1, and the base is normalised (see [`super::power`]) so that each
//!   base occurs in at most one atom of a monomial: `b^r b^s = b^(r+s)`;
//! - `exp(a)`, `ln(a)`, `tan(a)` of a canonical argument.
//!
//! Atoms are ordered by the derived order (symbols first, by index). When two monomials are
//! multiplied, atoms are matched by `Atom::merge_cmp`, which identifies `b^r` and `b^s`.

use std::cmp::Ordering;
use std::collections::BTreeSet;

use super::error::Flag;
use super::power::pow_rat_lenient;
use super::size;
use super::{Expr, Rational, Symbol, SymbolicError};

/// Opaque elementary functions (no identities beyond those applied at construction).
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Func {
    /// The exponential function.
    Exp,
    /// The natural logarithm.
    Ln,
    /// The tangent.
    Tan,
    /// The absolute value. In a monomial its exponent is always 1 or -1: `|a|^2 = a^2`.
    Abs,
}

impl Func {
    /// The name used when printing.
    pub fn name(&self) -> &'static str {
        match self {
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Tan => "tan",
            Func::Abs => "abs",
        }
    }

    /// The canonical form of this function applied to `arg`.
    pub fn apply(&self, arg: &Expr) -> Result<Expr, SymbolicError> {
        match self {
            Func::Exp => Ok(arg.exp()),
            Func::Ln => arg.ln(),
            Func::Tan => Ok(arg.tan()),
            Func::Abs => Ok(arg.abs()),
        }
    }

    /// Like [`Func::apply`], recording instead of returning an error.
    pub(crate) fn apply_lenient(&self, arg: &Expr, err: &mut Flag) -> Expr {
        match self {
            Func::Exp => arg.exp(),
            Func::Ln => super::func::ln_lenient(arg, err),
            Func::Tan => arg.tan(),
            Func::Abs => arg.abs(),
        }
    }
}

/// A factor of a monomial.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Atom {
    /// A symbol.
    Symbol(Symbol),
    /// `base^exponent`, for a base that is not a single monomial term or a non-integer exponent.
    Pow(Expr, Rational),
    /// An opaque function of a canonical argument.
    Func(Func, Expr),
    /// The number pi: an atom, so that the sines and cosines of its multiples can be reduced
    /// exactly (see [`super::trig`]) while its value stays transcendental.
    Pi,
}

impl Atom {
    /// The order used to merge monomials: like the derived order, except that powers of the same
    /// base compare equal (so that `b^r * b^s` is recognised and combined). Within a canonical
    /// monomial each base occurs once, so the two orders sort its factors identically.
    pub(crate) fn merge_cmp(&self, other: &Atom) -> Ordering {
        match (self, other) {
            (Atom::Pow(a, _), Atom::Pow(b, _)) => a.cmp(b),
            _ => self.cmp(other),
        }
    }

    /// Whether the atom depends on `s`, looking inside bases and arguments.
    pub fn depends_on(&self, s: Symbol) -> bool {
        match self {
            Atom::Symbol(t) => *t == s,
            Atom::Pow(b, _) => b.depends_on(s),
            Atom::Func(_, a) => a.depends_on(s),
            Atom::Pi => false,
        }
    }

    /// Whether the atom depends on any symbol satisfying `pred`.
    pub(crate) fn depends_on_any(&self, pred: &dyn Fn(Symbol) -> bool) -> bool {
        match self {
            Atom::Symbol(t) => pred(*t),
            Atom::Pow(b, _) => b.depends_on_any(pred),
            Atom::Func(_, a) => a.depends_on_any(pred),
            Atom::Pi => false,
        }
    }

    /// The size of what the atom contains (0 for a symbol): its base and exponent, or its argument.
    pub(crate) fn size(&self) -> u64 {
        match self {
            Atom::Symbol(_) | Atom::Pi => 0,
            Atom::Pow(b, r) => b.size() + size::number_weight(r),
            Atom::Func(_, a) => a.size(),
        }
    }

    /// Nesting depth: 0 for a symbol, one more than the base or argument otherwise.
    pub(crate) fn depth(&self) -> u32 {
        match self {
            Atom::Symbol(_) | Atom::Pi => 0,
            Atom::Pow(b, _) | Atom::Func(_, b) => b.depth().saturating_add(1),
        }
    }

    pub(crate) fn collect_symbols(&self, out: &mut BTreeSet<Symbol>) {
        match self {
            Atom::Symbol(t) => {
                out.insert(*t);
            }
            Atom::Pow(b, _) => b.collect_symbols(out),
            Atom::Func(_, a) => a.collect_symbols(out),
            Atom::Pi => {}
        }
    }

    /// The canonical expression this atom denotes. Atoms can be built by hand (the enum is
    /// public), so this re-normalises rather than trusting the fields; errors (such as a
    /// hand-built `0^-1`) leave the marker in place.
    pub fn to_expr(&self) -> Expr {
        match self {
            Atom::Symbol(s) => Expr::symbol(*s),
            Atom::Pow(b, r) => pow_rat_lenient(b, r, &mut None),
            Atom::Func(f, a) => f.apply_lenient(a, &mut None),
            Atom::Pi => Expr::pi(),
        }
    }
}

//! The opaque functions `exp`, `ln`, `tan`, `abs`.
//!
//! They are atoms of a monomial (so `tan(x)^2` is a monomial factor, not a Fourier kernel) and
//! only the identities that need no case analysis are applied at construction:
//! `exp(0) = 1`, `exp(ln a) = a`, `ln(1) = 0`, `ln(exp a) = a` (real arguments),
//! `tan(0) = 0` and the parity `tan(-a) = -tan(a)` (arguments in positive position, as for sin).
//! The logarithm of an exact zero or a negative constant is an error.
//!
//! `abs` is canonical with a base of leading coefficient 1 (`|-2 x| = 2 |x|`), is the identity on
//! squares (`|x^2| = x^2`), and carries exponent 1 or -1 in a monomial: `|a|^2 = a^2`, so
//! `|a|^e` is `a^e` for even `e` and `|a| a^(e-1)` for odd `e` (see `abs_power`).

use num_traits::{One, Signed};

use super::power::powi_lenient;
use super::{Monomial, Rational};

use super::error::{Flag, checked, raise};
use super::trig::negative_position;
use super::{Atom, Expr, Func, SymbolicError, Trig};

impl Expr {
    /// The atom of a term `1 * atom^1` with no kernel.
    pub(crate) fn single_atom(&self) -> Option<&Atom> {
        match self.terms_slice() {
            [t] if t.coeff.is_one() && t.trig == Trig::One => match t.mono.factors() {
                [(a, 1)] => Some(a),
                _ => None,
            },
            _ => None,
        }
    }

    /// `exp(self)`.
    pub fn exp(&self) -> Expr {
        if self.is_zero() {
            return Expr::one();
        }
        if let Some(Atom::Func(Func::Ln, a)) = self.single_atom() {
            return a.clone();
        }
        Expr::atom_power(Atom::Func(Func::Exp, self.clone()), 1)
    }

    /// `ln(self)`; an error for an exact zero or a negative constant.
    pub fn ln(&self) -> Result<Expr, SymbolicError> {
        let mut err = None;
        let value = ln_lenient(self, &mut err);
        checked(value, err)
    }

    /// `|self|`.
    pub fn abs(&self) -> Expr {
        if let Some(c) = self.as_constant() {
            return Expr::constant(c.abs());
        }
        let c = self.terms_slice()[0].coeff.clone();
        let base = if c.is_one() {
            self.clone()
        } else {
            self.scale(&c.recip())
        };
        if let Some(Atom::Func(Func::Abs, _)) = base.single_atom() {
            return base.scale(&c.abs());
        }
        if let [t] = base.terms_slice()
            && t.trig == Trig::One
            && t.mono.factors().iter().all(|(_, e)| e % 2 == 0)
        {
            // A product of even powers of real factors is not negative.
            return base.scale(&c.abs());
        }
        Expr::single(c.abs(), Monomial::single(Atom::Func(Func::Abs, base), 1), Trig::One)
    }

    /// `tan(self)`.
    pub fn tan(&self) -> Expr {
        if self.is_zero() {
            return Expr::zero();
        }
        if negative_position(self) {
            return Expr::atom_power(Atom::Func(Func::Tan, self.neg()), 1).neg();
        }
        Expr::atom_power(Atom::Func(Func::Tan, self.clone()), 1)
    }
}

/// `ln(a)`, total: an invalid argument is kept as the marker atom `ln(a)` and recorded.
pub(crate) fn ln_lenient(a: &Expr, err: &mut Flag) -> Expr {
    if let Some(c) = a.as_constant() {
        if !c.is_positive() {
            raise(err, SymbolicError::LogOfNonPositive);
        } else if c.is_one() {
            return Expr::zero();
        }
    }
    if let Some(Atom::Func(Func::Exp, b)) = a.single_atom() {
        return b.clone();
    }
    Expr::atom_power(Atom::Func(Func::Ln, a.clone()), 1)
}

/// `|a|^e` in canonical form, for the atom `abs = |a|`: `a^e` for even `e`, `|a|^(+-1) a^(e -+ 1)`
/// for odd `e`.
pub(crate) fn abs_power(abs: &Atom, a: &Expr, e: i64, err: &mut Flag) -> Expr {
    if e % 2 == 0 {
        return powi_lenient(a, e, err);
    }
    let unit = e.signum();
    let one_factor = Expr::single(Rational::one(), Monomial::single(abs.clone(), unit as i32), Trig::One);
    one_factor.mul_lenient(&powi_lenient(a, e - unit, err), err)
}

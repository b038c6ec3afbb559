//! Powers, roots and division.
//!
//! Integer powers `b^n`:
//!
//! - `n >= 0`: repeated products by square-and-multiply (so trigonometric powers come out in
//!   Fourier form: `sin(x)^3 = (3 sin x - sin 3x) / 4`);
//! - `n < 0` of a single term `c m k`: distributed exactly, `c^n m^n k^n`, where the monomial
//!   part is a Laurent monomial (`x^-2`) and a kernel `k != 1` becomes the atom `k^n`
//!   (`sin(x)^-1` cannot be a Fourier term);
//! - `n < 0` of a sum: the atom `(b / c)^n` times `c^n`, `c` the leading coefficient, so the base
//!   of the atom has leading coefficient 1 and `(2x + 2y)^-1 = (x + y)^-1 / 2`.
//!
//! Fractional powers `b^r`, `r` not an integer, with `d` the denominator of `r`:
//!
//! - a positive constant is reduced exactly as far as cheap arithmetic allows (see
//!   [`super::rational`]), leaving the atom `t^f` with an integer radicand `t` and `0 < f < 1`;
//! - a single term `c m k` distributes over its factors (the usual identity for positive
//!   reals, the setting of lengths and masses; it also gives `sqrt(x^2) = x`): atoms `a^(e r)`
//!   become `a^floor(e r)` times the atom `a^frac(e r)`, so the fractional part of a power of a
//!   symbol is always in (0, 1) and `sqrt(x)^3 = x sqrt(x)`. A negative coefficient is kept inside
//!   the base when `d` is even (`sqrt(-x)` is the atom `(-x)^(1/2)`) and pulled out as `(-1)^r`
//!   when `d` is odd;
//! - a sum with leading coefficient `c` becomes `|c|^r` times `(b/|c|)^r` (or, for odd `d`,
//!   `c^r (b/c)^r`), and that power of a base with leading coefficient ±1 is the atom `b^r` for
//!   `r < 0` and `b^floor(r)` (expanded) times the atom `b^frac(r)` for `r > 0`.
//!
//! These rules make every power of a given base land in at most one atom per monomial, so the
//! product rule `b^r b^s = b^(r+s)` of monomial multiplication applies (see [`super::monomial`]).
//! Powers are not simplified against expanded polynomials: `(x + y)^-1 (x + y)` is not 1 (that
//! would be rational-function simplification, which this layer deliberately does not do).

use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, ToPrimitive, Zero};

use super::budget;
use super::error::{Flag, checked, raise};
use super::expr::Term;
use super::func::abs_power;
use super::rational::{MAX_ROOT_DEGREE, exact_i64, exact_root, floor_frac, int, pow_i32, split_perfect_power};
use super::{Atom, Expr, Func, Monomial, Rational, SymbolicError, Trig};

/// `base^n` for an integer `n`; total, recording errors in `err`.
pub(crate) fn powi_lenient(base: &Expr, n: i64, err: &mut Flag) -> Expr {
    if n == 0 {
        return Expr::one();
    }
    if base.is_zero() {
        if n > 0 {
            return Expr::zero();
        }
        raise(err, SymbolicError::DivisionByZero);
        return Expr::pow_atom(Expr::zero(), int(n));
    }
    let Ok(n32) = i32::try_from(n) else {
        raise(err, SymbolicError::ExponentOverflow);
        return Expr::pow_atom(base.clone(), int(n));
    };
    if let [t] = base.terms_slice() {
        return powi_term(t, n32, err);
    }
    if n32 > 0 {
        return repeated_square(base, n32.unsigned_abs(), err);
    }
    // A negative power of a sum: normalise the base to leading coefficient 1.
    let c = &base.terms_slice()[0].coeff;
    match (pow_i32(c, -1), pow_i32(c, n32)) {
        (Some(inv), Some(cn)) => Expr::single(cn, Monomial::single(Atom::Pow(base.scale(&inv), int(n)), 1), Trig::One),
        // The leading coefficient is nonzero, so only a power too large to hold exactly ends
        // here; the marker keeps the value correct.
        _ => {
            raise(err, SymbolicError::ExponentOverflow);
            Expr::pow_atom(base.clone(), int(n))
        }
    }
}

/// `base^n`, `n >= 1`, by square-and-multiply.
fn repeated_square(base: &Expr, n: u32, err: &mut Flag) -> Expr {
    let mut result: Option<Expr> = None;
    let mut square = base.clone();
    let mut k = n;
    loop {
        if k & 1 == 1 {
            result = Some(match result {
                None => square.clone(),
                Some(r) => r.mul_lenient(&square, err),
            });
        }
        k >>= 1;
        if k == 0 {
            break;
        }
        square = square.mul_lenient(&square, err);
    }
    result.unwrap_or_else(Expr::one)
}

/// `(c m k)^n`, distributed over the factors.
fn powi_term(t: &Term, n: i32, err: &mut Flag) -> Expr {
    let Some(coeff) = pow_i32(&t.coeff, n) else {
        // Canonical coefficients are nonzero, so the power is too large to hold exactly.
        raise(err, SymbolicError::ExponentOverflow);
        return Expr::pow_atom(Expr::from_canonical(vec![t.clone()]), int(i64::from(n)));
    };
    let mut kept = Vec::with_capacity(t.mono.factors().len());
    let mut extras = Vec::new();
    for (atom, e) in t.mono.factors() {
        let total = i64::from(*e) * i64::from(n);
        match atom {
            Atom::Pow(b, r) => extras.push(pow_rat_lenient(b, &(r * int(total)), err)),
            Atom::Func(Func::Abs, inner) => extras.push(abs_power(atom, inner, total, err)),
            _ => match i32::try_from(total) {
                Ok(en) => kept.push((atom.clone(), en)),
                Err(_) => {
                    raise(err, SymbolicError::ExponentOverflow);
                    extras.push(Expr::pow_atom(Expr::atom_power(atom.clone(), 1), int(total)));
                }
            },
        }
    }
    // Dropping the Pow atoms keeps the remaining factors sorted, and e*n != 0.
    let mut result = Expr::single(coeff, Monomial::from_sorted(kept), Trig::One);
    for x in &extras {
        result = result.mul_lenient(x, err);
    }
    match &t.trig {
        Trig::One => result,
        k => {
            let kernel = Expr::kernel(k.clone());
            let kp = if n > 0 {
                repeated_square(&kernel, n.unsigned_abs(), err)
            } else {
                Expr::pow_atom(kernel, int(i64::from(n)))
            };
            result.mul_lenient(&kp, err)
        }
    }
}

/// `base^r` for a rational `r`; total, recording errors in `err`.
pub(crate) fn pow_rat_lenient(base: &Expr, r: &Rational, err: &mut Flag) -> Expr {
    if let Some(n) = exact_i64(r) {
        return powi_lenient(base, n, err);
    }
    let (fl, _) = floor_frac(r);
    if r.is_integer() || fl.to_i32().is_none() {
        raise(err, SymbolicError::ExponentOverflow);
        return Expr::pow_atom(base.clone(), r.clone());
    }
    if base.is_zero() {
        if r.is_positive() {
            return Expr::zero();
        }
        raise(err, SymbolicError::DivisionByZero);
        return Expr::pow_atom(Expr::zero(), r.clone());
    }
    if let [t] = base.terms_slice() {
        return pow_rat_term(t, r, err);
    }
    let c_abs = base.terms_slice()[0].coeff.abs();
    // The sign stays inside the base: a fractional power is computed as `powf`, defined for a
    // non-negative base, and pulling `(-1)^r` out would define it where the base is negative.
    let Some(inv) = pow_i32(&c_abs, -1) else {
        // Leading coefficients are nonzero; the marker keeps the value regardless.
        return Expr::pow_atom(base.clone(), r.clone());
    };
    let outer = const_pow(&c_abs, r, err);
    outer.mul_lenient(&opaque_pow(&base.scale(&inv), r, err), err)
}

/// `(c m k)^r` for a non-integer `r`.
///
/// Only rewrites that keep the value wherever the power is defined (a non-negative base): the
/// positive constant `|c|^r` comes out; a single factor `(a^s)^r` is `a^(s r)` for odd or
/// fractional `s` (where `a^s >= 0`, so is `a`) and `|a|^(s r)` for even `s` (`sqrt(x^2) = |x|`);
/// a product of several factors, a kernel or a negative sign stays inside one atom
/// (`sqrt(k x)` is not `sqrt(k) sqrt(x)`, which is undefined where both are negative).
fn pow_rat_term(t: &Term, r: &Rational, err: &mut Flag) -> Expr {
    let c = &t.coeff;
    if t.mono.is_one() && t.trig == Trig::One {
        return const_power(c, r, err);
    }
    let outer = const_pow(&c.abs(), r, err);
    let unit = if c.is_negative() {
        -Rational::one()
    } else {
        Rational::one()
    };
    let inner = match (t.mono.factors(), &t.trig) {
        ([(atom, e)], Trig::One) if !c.is_negative() => factor_pow_rat(atom, *e, r, err),
        _ => opaque_pow(&Expr::single(unit, t.mono.clone(), t.trig.clone()), r, err),
    };
    outer.mul_lenient(&inner, err)
}

/// `c^r` for a nonzero constant: exact for positive `c`; for negative `c` the real odd root
/// (`(-8)^(1/3) = -2`), and an error for an even root.
fn const_power(c: &Rational, r: &Rational, err: &mut Flag) -> Expr {
    if c.is_negative() && r.denom().is_even() {
        raise(err, SymbolicError::FractionalPowerOfNegative);
        return Expr::pow_atom(Expr::constant(c.clone()), r.clone());
    }
    let magnitude = const_pow(&c.abs(), r, err);
    if c.is_negative() && r.numer().is_odd() {
        magnitude.neg()
    } else {
        magnitude
    }
}

/// `(a^e)^r` for one factor of a monomial (see [`pow_rat_term`]).
fn factor_pow_rat(atom: &Atom, e: i32, r: &Rational, err: &mut Flag) -> Expr {
    let q = r * int(i64::from(e));
    match atom {
        // A power atom carries exponent 1: (b^s)^r = b^(s r), unless s is an even integer.
        Atom::Pow(b, s) if !(s.is_integer() && s.to_integer().is_even()) => pow_rat_lenient(b, &(s * r), err),
        Atom::Pow(b, s) => abs_pow_rat(&b.abs(), &(s * r), err),
        _ if e % 2 == 0 => abs_pow_rat(&Expr::atom_power(atom.clone(), 1).abs(), &q, err),
        _ => atom_pow_rat(atom, &q, err),
    }
}

/// `|a|^q` for the canonical `abs = |a|`: an integer power normalised by [`abs_power`], a
/// fractional one as the power of the absolute value.
fn abs_pow_rat(abs: &Expr, q: &Rational, err: &mut Flag) -> Expr {
    if let Some(n) = exact_i64(q) {
        return powi_lenient(abs, n, err);
    }
    match abs.single_atom() {
        Some(Atom::Func(Func::Abs, _)) => opaque_pow(abs, q, err),
        // |a| was simplified away (a square, a constant): an ordinary power of it.
        _ => pow_rat_lenient(abs, q, err),
    }
}

/// `a^q` for a symbol or function atom: Laurent part `a^floor(q)` times the atom `a^frac(q)`.
fn atom_pow_rat(atom: &Atom, q: &Rational, err: &mut Flag) -> Expr {
    let (fl, frac) = floor_frac(q);
    let Some(fl) = fl.to_i32() else {
        raise(err, SymbolicError::ExponentOverflow);
        return Expr::pow_atom(Expr::atom_power(atom.clone(), 1), q.clone());
    };
    let whole = if fl == 0 {
        Expr::one()
    } else {
        Expr::atom_power(atom.clone(), fl)
    };
    if frac.is_zero() {
        return whole;
    }
    let root = Expr::pow_atom(Expr::atom_power(atom.clone(), 1), frac);
    whole.mul_lenient(&root, err)
}

/// `b^r`, `r` not an integer, for a base with leading coefficient ±1 that is kept whole.
fn opaque_pow(b: &Expr, r: &Rational, err: &mut Flag) -> Expr {
    let (fl, frac) = floor_frac(r);
    match fl.to_i32() {
        Some(n) if n >= 0 => {
            let whole = powi_lenient(b, i64::from(n), err);
            whole.mul_lenient(&Expr::pow_atom(b.clone(), frac), err)
        }
        _ => Expr::pow_atom(b.clone(), r.clone()),
    }
}

/// `c^r` for a positive constant `c` and any rational `r` whose floor fits an `i32`.
fn const_pow(c: &Rational, r: &Rational, err: &mut Flag) -> Expr {
    if c.is_one() {
        return Expr::one();
    }
    let (fl, frac) = floor_frac(r);
    let Some(fl) = fl.to_i32() else {
        raise(err, SymbolicError::ExponentOverflow);
        return Expr::pow_atom(Expr::constant(c.clone()), r.clone());
    };
    let Some(whole) = pow_i32(c, fl) else {
        // c > 0, so c^fl is only missing when too large to hold exactly.
        raise(err, SymbolicError::ExponentOverflow);
        return Expr::pow_atom(Expr::constant(c.clone()), r.clone());
    };
    if frac.is_zero() {
        return Expr::constant(whole);
    }
    let degree = frac.denom().to_u32().filter(|d| *d <= MAX_ROOT_DEGREE);
    // The radicand p q^(d-1) below has about this many bits; within a budget, one beyond its number
    // limit is not worth the trial divisions and root tests (the budget bounds them instead).
    let radicand_fits = |d: u32| {
        let bits = c.numer().bits() + u64::from(d.saturating_sub(1)) * c.denom().bits();
        budget::number_limit().is_none_or(|limit| bits <= limit)
    };
    let (Some(d), Some(b)) = (degree.filter(|d| radicand_fits(*d)), frac.numer().to_u32()) else {
        // A root too deep or a radicand too large to analyse: keep the radicand as it is.
        return Expr::single(
            whole,
            Monomial::single(Atom::Pow(Expr::constant(c.clone()), frac), 1),
            Trig::One,
        );
    };
    // c^(b/d) = s^b t^(b/d) / q^b with p q^(d-1) = s^d t (see `rational`).
    let (p, q) = (c.numer(), c.denom());
    let radicand = p * q.pow(d - 1);
    let (s, t) = split_perfect_power(&radicand, d);
    let coeff = whole * Rational::new(s.pow(b), q.pow(b));
    if t.is_one() {
        return Expr::constant(coeff);
    }
    // t may still be a perfect g-th power for a divisor g of d: t^(b/d) = u^(b g / d).
    for g in 2..=d {
        if d % g == 0
            && let Some(u) = exact_root(&t, g)
        {
            let inner = const_pow(&Rational::from_integer(u), &(&frac * int(i64::from(g))), err);
            return inner.scale(&coeff);
        }
    }
    Expr::single(
        coeff,
        Monomial::single(Atom::Pow(Expr::constant(Rational::from_integer(t)), frac), 1),
        Trig::One,
    )
}

/// `1/2`.
fn one_half() -> Rational {
    Rational::new(BigInt::one(), BigInt::from(2))
}

impl Expr {
    /// `self^n`. `n >= 0`: repeated product; `n < 0`: exact for a single term (Laurent
    /// monomial), otherwise an atom. A negative power of zero is an error.
    pub fn powi(&self, n: i32) -> Result<Expr, SymbolicError> {
        let mut err = None;
        let value = powi_lenient(self, i64::from(n), &mut err);
        checked(value, err)
    }

    /// `self^e` for a constant rational exponent `e`.
    pub fn pow(&self, e: &Expr) -> Result<Expr, SymbolicError> {
        match e.as_constant() {
            Some(r) => self.pow_rational(&r),
            None => Err(SymbolicError::NonRationalExponent),
        }
    }

    /// `self^r`.
    pub fn pow_rational(&self, r: &Rational) -> Result<Expr, SymbolicError> {
        let mut err = None;
        let value = pow_rat_lenient(self, r, &mut err);
        checked(value, err)
    }

    /// `sqrt(self) = self^(1/2)`.
    pub fn sqrt(&self) -> Result<Expr, SymbolicError> {
        self.pow_rational(&one_half())
    }

    /// `1 / self`.
    pub fn recip(&self) -> Result<Expr, SymbolicError> {
        self.powi(-1)
    }

    /// `self / o`: by a constant, a scaling; by a single monomial term, a Laurent monomial;
    /// otherwise a product with the atom `o^-1`. Division by an exact zero is an error.
    #[allow(clippy::should_implement_trait)] // Fallible, so not `std::ops::Div`.
    pub fn div(&self, o: &Expr) -> Result<Expr, SymbolicError> {
        if o.is_zero() {
            return Err(SymbolicError::DivisionByZero);
        }
        if let Some(c) = o.constant_ref() {
            return match pow_i32(c, -1) {
                Some(inv) => Ok(self.scale(&inv)),
                None => Err(SymbolicError::DivisionByZero),
            };
        }
        let mut err = None;
        let inv = powi_lenient(o, -1, &mut err);
        let value = self.mul_lenient(&inv, &mut err);
        checked(value, err)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> Rational {
        Rational::new(n.into(), d.into())
    }

    #[test]
    fn constant_roots_reduce() {
        let sqrt = |n: i64, d: i64| Expr::constant(q(n, d)).sqrt().ok();
        assert_eq!(sqrt(4, 9), Some(Expr::constant(q(2, 3))));
        let s2 = sqrt(2, 1);
        assert_eq!(sqrt(8, 1), s2.as_ref().map(|s| s.scale(&q(2, 1))));
        assert_eq!(sqrt(1, 2), s2.as_ref().map(|s| s.scale(&q(1, 2))));
        let root4 = Expr::integer(4).pow_rational(&q(1, 4)).ok();
        assert_eq!(root4, s2);
        let s2 = s2.unwrap_or_default();
        assert_eq!(s2.mul(&s2), Expr::integer(2));
        assert_eq!(Expr::integer(-8).pow_rational(&q(1, 3)), Ok(Expr::integer(-2)));
        assert_eq!(Expr::integer(-4).sqrt(), Err(SymbolicError::FractionalPowerOfNegative));
    }
}

//! Exact rational helpers: integer powers, floor/fraction splits and exact roots.
//!
//! Coefficients are `BigRational`s, so every identity the canonical form relies on holds exactly.
//! Constant fractional powers `c^(b/d)` (with `0 < b < d`) are reduced as far as cheap exact
//! arithmetic allows: writing `c = p/q`,
//!
//! ```text
//! (p/q)^(b/d) = (p q^(d-1))^(b/d) / q^b,      p q^(d-1) = s^d t,      so  c^(b/d) = s^b t^(b/d) / q^b
//! ```
//!
//! where `s^d` collects the `d`-th powers found by trial division by small integers (and a final
//! perfect-power test of the cofactor). The remaining radicand `t` is an integer, so `sqrt(1/2)`
//! becomes `sqrt(2)/2` and `sqrt(12)` becomes `2 sqrt(3)`. Radicands with large repeated prime
//! factors are not fully reduced (that would need integer factorisation), and products of
//! different radicals (`sqrt(2) sqrt(3)` versus `sqrt(6)`) are not merged: constant algebraic
//! numbers are outside the fragment in which the canonical form is unique.

use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, ToPrimitive, Zero};

use super::Rational;
use super::budget;

/// Trial divisors used when extracting perfect powers from a radicand.
const TRIAL_LIMIT: u32 = 1000;

/// Largest root degree analysed exactly; deeper roots keep their radicand unreduced.
pub(crate) const MAX_ROOT_DEGREE: u32 = 64;

/// `n` as a rational.
pub(crate) fn int(n: i64) -> Rational {
    Rational::from_integer(BigInt::from(n))
}

/// `r` as an `i64` when it is an integer that fits.
pub(crate) fn exact_i64(r: &Rational) -> Option<i64> {
    if r.is_integer() { r.numer().to_i64() } else { None }
}

/// Nearest `f64` (NaN only if the conversion is impossible, which the caller then propagates).
pub(crate) fn to_f64(r: &Rational) -> f64 {
    r.to_f64().unwrap_or(f64::NAN)
}

/// Largest size, in bits of numerator plus denominator, of an exact constant power. Beyond it
/// (`2^(2^31)` would take 256 MiB) a power is reported as an exponent overflow instead.
const MAX_POWER_BITS: u64 = 1 << 24;

/// `r^n` exactly, or `None` for `0^n` with `n < 0` and for results beyond `MAX_POWER_BITS` or the
/// number limit of the current [`budget`] (which is then poisoned).
pub(crate) fn pow_i32(r: &Rational, n: i32) -> Option<Rational> {
    if n == 0 {
        return Some(Rational::one());
    }
    if r.is_zero() {
        return if n > 0 { Some(Rational::zero()) } else { None };
    }
    let k = n.unsigned_abs();
    // Bits of |p|^k and q^k are at most k times the bits of p and q; 1 and -1 never grow.
    let bits = r.numer().bits().saturating_sub(1) + r.denom().bits().saturating_sub(1);
    let estimate = bits.saturating_mul(u64::from(k));
    // Within a budget its number limit applies, before anything is computed.
    if estimate > MAX_POWER_BITS || !budget::admit_number(estimate) {
        return None;
    }
    // Powers of coprime integers are coprime, so the result is already in lowest terms; only the
    // sign has to be moved to the numerator when the fraction is inverted.
    let num = r.numer().pow(k);
    let den = r.denom().pow(k);
    Some(if n > 0 {
        Rational::new_raw(num, den)
    } else if num.is_negative() {
        Rational::new_raw(-den, -num)
    } else {
        Rational::new_raw(den, num)
    })
}

/// `(floor(r), r - floor(r))`, the fraction in `[0, 1)`.
pub(crate) fn floor_frac(r: &Rational) -> (BigInt, Rational) {
    let fl = r.floor();
    let frac = r - &fl;
    (fl.to_integer(), frac)
}

/// The exact `d`-th root of a positive integer, if it is a perfect power.
pub(crate) fn exact_root(n: &BigInt, d: u32) -> Option<BigInt> {
    if !n.is_positive() || d == 0 {
        return None;
    }
    // `nth_root` is only called on a positive number, where it cannot fail.
    let root = n.nth_root(d);
    if &root.pow(d) == n { Some(root) } else { None }
}

/// Writes a positive integer `n` as `s^d * t`, moving every `d`-th power of a small factor (and
/// the cofactor itself, when it is a perfect `d`-th power) into `s`.
pub(crate) fn split_perfect_power(n: &BigInt, d: u32) -> (BigInt, BigInt) {
    let mut s = BigInt::one();
    let mut t = BigInt::one();
    let mut rem = n.clone();
    let mut k: u32 = 2;
    while k <= TRIAL_LIMIT {
        let kb = BigInt::from(k);
        // Once k^d exceeds what is left, no d-th power of a factor >= k can divide it.
        if kb.pow(d) > rem {
            break;
        }
        let mut count = 0u32;
        loop {
            let (q, r) = rem.div_rem(&kb);
            if !r.is_zero() {
                break;
            }
            rem = q;
            count += 1;
        }
        if count > 0 {
            s *= kb.pow(count / d);
            t *= kb.pow(count % d);
        }
        k += 1;
    }
    match exact_root(&rem, d) {
        Some(root) => s *= root,
        None => t *= rem,
    }
    (s, t)
}

//! Exact decimal literals: their text to a `BigRational`, and a rational back to the shortest
//! exact decimal text when one exists.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

/// The largest decimal exponent a literal may carry. Literals stay exact, so an exponent of a
/// billion would mean a billion-digit integer: refuse it instead.
pub(crate) const MAX_EXPONENT: u32 = 1000;

/// The most digits (before and after the point together) a literal may have. Reading decimal
/// digits into a big integer takes time quadratic in their number (a million digits: a second),
/// and 1000 digits already hold far more than any `f64`, into which every value ends up.
pub(crate) const MAX_DIGITS: usize = 1000;

/// `int_digits.frac_digits e exponent` exactly. `None` when the digits are empty or the scale
/// is beyond any representable size.
pub(crate) fn decimal(int_digits: &str, frac_digits: &str, exponent: i64) -> Option<BigRational> {
    let digits = format!("{int_digits}{frac_digits}");
    let mantissa = BigInt::parse_bytes(digits.as_bytes(), 10)?;
    let scale = exponent.checked_sub(i64::try_from(frac_digits.len()).ok()?)?;
    let ten = BigInt::from(10u32);
    if scale >= 0 {
        let power = ten.pow(u32::try_from(scale).ok()?);
        Some(BigRational::from_integer(mantissa * power))
    } else {
        let power = ten.pow(u32::try_from(scale.checked_neg()?).ok()?);
        // The denominator is a power of ten, never zero.
        Some(BigRational::new(mantissa, power))
    }
}

/// The exact decimal text of a non-negative rational whose denominator has no prime factors
/// other than 2 and 5 (`3/20` is "0.15"); `None` otherwise.
pub(crate) fn to_decimal(r: &BigRational) -> Option<String> {
    if r.is_negative() {
        return None;
    }
    let denominator = r.denom();
    let mut rest = denominator.clone();
    let (two, five) = (BigInt::from(2u32), BigInt::from(5u32));
    let mut twos = 0u32;
    while !rest.is_zero() && (&rest % &two).is_zero() {
        rest /= &two;
        twos += 1;
    }
    let mut fives = 0u32;
    while !rest.is_zero() && (&rest % &five).is_zero() {
        rest /= &five;
        fives += 1;
    }
    if !rest.is_one() {
        return None;
    }
    // The fewest decimal places that make the value an integer, so no trailing zeros appear.
    let places = twos.max(fives);
    let scaled = r.numer() * BigInt::from(10u32).pow(places) / denominator;
    let mut digits = scaled.to_string();
    let places = places as usize;
    if places == 0 {
        return Some(digits);
    }
    if digits.len() <= places {
        digits = format!("{}{digits}", "0".repeat(places + 1 - digits.len()));
    }
    // The padding above makes `digits` longer than `places`, and it is ASCII.
    let (whole, fraction) = digits.split_at(digits.len() - places);
    Some(format!("{whole}.{fraction}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn literals_are_exact() {
        assert_eq!(decimal("0", "15", 0), Some(q(3, 20)));
        assert_eq!(decimal("1", "", -3), Some(q(1, 1000)));
        assert_eq!(decimal("2", "5", 2), Some(q(250, 1)));
        assert_eq!(decimal("", "", 0), None);
    }

    #[test]
    fn decimals_print_exactly() {
        assert_eq!(to_decimal(&q(3, 20)).as_deref(), Some("0.15"));
        assert_eq!(to_decimal(&q(1, 1000)).as_deref(), Some("0.001"));
        assert_eq!(to_decimal(&q(250, 1)).as_deref(), Some("250"));
        assert_eq!(to_decimal(&q(5, 2)).as_deref(), Some("2.5"));
        assert_eq!(to_decimal(&q(1, 3)), None);
        assert_eq!(to_decimal(&q(-1, 2)), None);
    }
}

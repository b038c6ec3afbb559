//! The size and nesting depth of an expression, the measures the [`super::budget`] bounds.
//!
//! The *size* of an expression is the size of its tree written out in full, every shared base or
//! argument counted as often as it occurs:
//!
//! ```text
//! size(sum of terms)     = sum of size(term)
//! size(c m k)            = 1 + weight(c) + size(m) + size(k)
//! size(a_1^e_1 ... )     = sum over factors of 1 + size(inside of a_i)
//! inside of x            = nothing;  of b^r: b and r;  of exp(a), ln(a), tan(a): a
//! size(1) = 0,           size(sin a) = size(cos a) = 1 + size(a)
//! weight(p/q)            = (bits(p) + bits(q)) / 4
//! ```
//!
//! Everything that walks an expression without memoisation (comparison, hashing, evaluation,
//! printing, differentiation, lowering) takes time proportional to this size, and so does
//! exact arithmetic on it: the weight of a number makes a 4096-bit coefficient count as much as a
//! thousand small terms, roughly what it costs (`BigRational` products and sums reduce by a binary
//! gcd, whose time grows about linearly with the bits at these lengths; a product measured 0.5 us
//! for a small coefficient, 2.7 us at 64 bits, 53 us at 1024 bits and 280 us at 4096 bits, where
//! the product of two small terms, monomials and kernels included, takes a few microseconds).
//! Small numbers (1, -1/2, 3) weigh nothing.
//!
//! The *depth* is the deepest nesting of power bases and function arguments: 0 for a polynomial
//! in the symbols, 1 for `sin(x)` or `(x + y)^-1`, 2 for `sin(sin(x))`. Recursive walks use one
//! stack frame (or a few) per level, so the depth is what bounds their stack.
//!
//! Both are computed once, when an expression or monomial is built, from the cached values of
//! their parts, so they cost a constant per term and never a walk. They are stored as `u32`,
//! saturating; every limit of the budget is far below that.

use num_traits::ToPrimitive;

use super::Rational;

/// The weight of an exact number: a quarter of its bits, numerator and denominator together.
pub(crate) fn number_weight(r: &Rational) -> u64 {
    number_bits(r) / 4
}

/// The bits of numerator and denominator together.
pub(crate) fn number_bits(r: &Rational) -> u64 {
    r.numer().bits() + r.denom().bits()
}

/// A size as stored (`u32`), saturating.
pub(crate) fn clamp(size: u64) -> u32 {
    size.to_u32().unwrap_or(u32::MAX)
}

#[cfg(test)]
mod tests {
    use crate::symbolic::{Expr, Rational, Symbol};

    fn x() -> Expr {
        Expr::symbol(Symbol(0))
    }

    #[test]
    fn size_counts_terms_factors_kernels_and_arguments() {
        assert_eq!(Expr::zero().size(), 0);
        assert_eq!(Expr::one().size(), 1);
        // x: one term with one factor.
        assert_eq!(x().size(), 2);
        // x + 1: two terms, one of them with one factor.
        assert_eq!(x().add(&Expr::one()).size(), 3);
        // sin(x): one term with a kernel whose argument has size 2.
        assert_eq!(x().sin().size(), 4);
        assert_eq!(x().sin().sin().size(), 6);
        // exp(x + 1): one term, one factor, argument of size 3.
        assert_eq!(x().add(&Expr::one()).exp().size(), 5);
    }

    #[test]
    fn big_numbers_weigh_a_unit_per_four_bits() {
        let big = Rational::from_integer(num_bigint::BigInt::from(1u8) << 400u32);
        // 401 bits of numerator and 1 of denominator.
        assert_eq!(Expr::constant(big).size(), 1 + 402 / 4);
        assert_eq!(Expr::constant(Rational::new(1.into(), 2.into())).size(), 1);
    }

    #[test]
    fn depth_is_the_nesting_of_arguments_and_bases() {
        assert_eq!(Expr::integer(3).depth(), 0);
        assert_eq!(x().mul(&x()).depth(), 0);
        assert_eq!(x().sin().depth(), 1);
        assert_eq!(x().sin().exp().cos().depth(), 3);
        let inverse = x().add(&Expr::one()).recip().unwrap_or_default();
        assert_eq!(inverse.depth(), 1);
        // Sharing does not hide size: both occurrences of the argument count.
        let s = x().add(&Expr::one()).sin();
        let doubled = s.add(&s.cos());
        assert_eq!(doubled.size(), s.size() + s.cos().size());
    }
}

//! Exact symbolic expressions in a canonical Fourier-polynomial normal form.
//!
//! # The normal form
//!
//! An [`Expr`] is a finite sum
//!
//! ```text
//! e = sum_i  c_i * m_i * k_i
//! ```
//!
//! - `c_i` is a nonzero exact rational ([`Rational`]);
//! - `m_i` is a [`Monomial`], a product of [`Atom`]s raised to nonzero integer powers, sorted
//!   by atom with each atom at most once. Atoms are symbols (Laurent: negative powers allowed),
//!   powers `b^r` that cannot be expanded (`(x + y)^-1`, `sqrt(x)`; see [`power`]) and the
//!   opaque functions `exp`, `ln`, `tan` of a canonical argument;
//! - `k_i` is a [`Trig`] kernel, `1`, `sin(a)` or `cos(a)`: at most one trigonometric factor per
//!   term. Products of kernels are folded into sums by the product-to-sum identities, and the
//!   argument `a` (any canonical expression) is brought into positive position by the parities
//!   of sine and cosine (see [`trig`]).
//!
//! The terms are sorted strictly by the key `(m_i, k_i)` in a derived total order (no hash
//! order anywhere), like terms are merged and zero coefficients dropped.
//!
//! # Why the Fourier form
//!
//! The kinetic energy of a chain is a quadratic form in velocities whose coefficients are
//! products of sines and cosines of the joint angles. Expanding `cos(theta_1 + theta_2)` into
//! products grows as 2^N for N links; the Fourier form goes the other way and turns products into
//! sines and cosines of *sums* of angles, so the coefficients are short sums of
//! `cos(theta_i - theta_j)`-like kernels, and "`theta` dropped out" is simply
//! `!e.depends_on(theta)`.
//!
//! # Uniqueness
//!
//! On the polynomial-trigonometric fragment (symbols, rational constants, `+ - *`, integer powers
//! of monomials, sin and cos) equal functions have structurally equal canonical forms:
//! `sin(x)^2 + cos(x)^2` *is* the constant 1 and `cos(a + b) - (cos a cos b - sin a sin b)` *is*
//! zero. For arguments that are linear in the symbols this is the linear independence of the
//! characters `exp(i a)` over the Laurent polynomials; constant phase differences cannot be
//! absorbed into rational coefficients (Lindemann-Weierstrass). Outside the fragment the form is
//! still canonical as a data structure but not complete: rational functions are not simplified
//! (`(x + y)^-1 (x + y)` stays as it is), radicals of different constants are not merged, and
//! `exp`, `ln`, `tan` are opaque apart from the identities listed in [`func`].
//!
//! # Cost
//!
//! Addition merges sorted lists; multiplication forms all pairwise term products and normalises
//! once by sorting, so its cost is `O(n m log(n m))` in the sizes of the factors and never more
//! than the size of the expanded result. There is no general-purpose simplifier. Expressions,
//! monomials and kernels share their contents through `Arc`, so cloning is cheap.
//!
//! # Layout
//!
//! One concept per module: [`symbol`], [`atom`], [`monomial`], [`trig`] (kernels and
//! product-to-sum), [`expr`] (the canonical sum and its ring operations), [`power`], [`func`],
//! [`diff`], [`subs`], [`eval`], [`display`], [`collect`] (printing grouped by state part and
//! factored in the parameters), [`read`] (printed text back to the canonical form), [`split`],
//! [`ops`], [`rational`] (exact helpers), [`size`] (the size and depth every expression carries),
//! [`budget`] (their limits), [`error`].
//! The types are re-exported here.
//!
//! # Size
//!
//! Expanding can make an expression exponentially larger than its input (powers of sums,
//! derivatives of nested functions). Run inside [`budget::within`], every operation is bounded in
//! time and memory, and an excess is reported instead of computed; see [`budget`].
//!
//! # Errors
//!
//! Operations without an exact result (division by an exact zero, `ln` of a non-positive
//! constant, an even root of a negative constant, a non-constant exponent) return a
//! [`SymbolicError`]; nothing panics.
//!
//! ```
//! use codegen::symbolic::{Expr, Symbol};
//! let x = Expr::symbol(Symbol(0));
//! let one = x.sin().mul(&x.sin()).add(&x.cos().mul(&x.cos()));
//! assert_eq!(one, Expr::one());
//! ```

pub mod atom;
pub mod budget;
pub mod collect;
pub mod diff;
pub mod display;
pub mod error;
pub mod eval;
pub mod expr;
pub mod fraction;
pub mod func;
pub mod monomial;
pub mod ops;
pub mod power;
pub mod rational;
pub mod read;
pub mod size;
pub mod split;
pub mod subs;
pub mod symbol;
pub mod trig;

pub use num_rational::BigRational as Rational;

pub use atom::{Atom, Func};
pub use collect::Collected;
pub use display::ExprDisplay;
pub use error::SymbolicError;
pub use expr::Expr;
pub use monomial::Monomial;
pub use symbol::Symbol;
pub use trig::Trig;

#[cfg(test)]
mod tests;

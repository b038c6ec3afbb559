//! The size budget: limits on what the expanding operations may build, so that no input can make
//! the symbolic core run without bound in time or memory.
//!
//! # What grows
//!
//! The canonical form is expanded, so some operations produce far more than they are given:
//!
//! - products of sums: `n` terms times `m` terms form `n m` (twice that for two kernels) raw
//!   products before like terms merge;
//! - integer powers of sums, by repeated squaring: `(x + 1)^1000` has 1001 terms whose binomial
//!   coefficients have up to 995 bits, and a sum of 7 terms to the 60th power has about
//!   9 * 10^7 terms;
//! - powers of kernels, the same way: `sin(x)^100000` is a Fourier sum of 50001 kernels;
//! - derivatives of nested functions: by the chain rule `d sin(sin(x)) = cos(sin x) cos(x)`, and
//!   product-to-sum turns that into two kernels, so the derivative of `sin` nested `d` deep has
//!   `2^(d-1)` terms and each further derivative multiplies again (the same for `tan`, whose
//!   derivative `1 + tan^2` is a sum);
//! - sharing: `a_k = sin(a_(k-1)) + a_(k-1)` doubles the tree at every step while the stored
//!   graph only grows by a constant, and every walk over an expression (comparison, hashing,
//!   evaluation, printing, lowering) pays for the tree;
//! - nesting: a chain of definitions `a_k = sin(a_(k-1))` nests without limit, and every recursive
//!   walk needs stack in proportion;
//! - exact numbers: coefficients are `BigRational`s, `10^4000000` has 13 million bits and a
//!   binary gcd over it runs for hours.
//!
//! `exp`, `ln` and `sqrt` are atoms and their nesting grows only linearly, derivatives
//! included; big integer exponents of monomials (`x^100000000`) are a single `i32`.
//!
//! # The limits
//!
//! A [`Budget`] bounds four quantities (the measures are defined in [`super::size`]):
//!
//! - the *size* of every expression built ([`Budget::max_size`]);
//! - the *work* of one expanding operation, estimated before any of it is done
//!   ([`Budget::max_work`]): for a product of `n` and `m` terms of sizes `S` and `T`, `n T + m S`,
//!   the total size of the raw products; for a derivative or a substitution, the same estimate
//!   summed over the products it forms;
//! - the *depth* of every expression built ([`Budget::max_depth`]);
//! - the bits of every exact number ([`Budget::max_number_bits`]), checked before a power of a
//!   constant is computed and on every coefficient built.
//!
//! Size and work bound memory and time per operation; depth bounds the stack; the number of
//! operations a derivation performs is fixed by the spec's structure (a polynomial in its numbers
//! of coordinates, parameters and expressions), so the whole derivation is bounded.
//!
//! # How it is enforced: a scoped, poisoning budget
//!
//! [`within`] runs a closure with a budget installed for the current thread. Inside it, every
//! operation that can grow checks the budget *before* doing the work, and every expression is
//! checked as it is built (the one constructor all operations share). The first excess
//! *poisons* the scope: it is recorded, the offending operation returns zero instead, and from
//! then on every operation returns zero at once, so a poisoned computation finishes in
//! negligible time. [`check`] reports a recorded excess, and [`within`] returns it as `Err`
//! whatever the closure returned, so a value computed after poisoning can never be mistaken for
//! a result. Fallible operations (`powi`, `div`, `ln`, ...) report a poisoned scope as
//! [`super::SymbolicError::TooLarge`].
//!
//! Why not a `Result` on every operation: `add`, `mul`, `diff`, `subs`, `sin` are total and used
//! as such throughout the mechanics and lowering (and by the operator traits), and the growth
//! happens deep inside them (a derivative multiplies inside its product rule; a power squares
//! inside a substitution). A fallible variant of each would have to be used at every call site,
//! and a single call site left on the total variant would be unbounded again. A scope bounds
//! everything inside it, whatever is called. The price is that the error surfaces at the next
//! check rather than at the operation: callers that want a location check at their own
//! granularity (the spec converter after every syntax node, the mechanics after every step),
//! and the first check after the excess names the place where it happened.
//!
//! Outside any scope nothing is limited, as before: library users of [`super::Expr`] get exact
//! results of any size, and opt in with [`within`]. Scopes nest; an inner scope has its own
//! budget and verdict and leaves the outer one untouched.
//!
//! ```
//! use codegen::symbolic::budget::{self, Budget, Exceeded};
//! use codegen::symbolic::{Expr, Symbol};
//! let x = Expr::symbol(Symbol(0));
//! let sum = x.add(&Expr::one());
//! let small = budget::within(Budget::DEFAULT, || sum.powi(10));
//! assert!(matches!(small, Ok(Ok(_))));
//! let huge = budget::within(Budget::DEFAULT, || sum.powi(100_000));
//! assert!(matches!(huge, Err(Exceeded::Work(_))));
//! ```

use std::cell::Cell;
use std::fmt;

/// Limits on the expressions and operations of one computation (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// Largest size of an expression ([`super::Expr::size`]).
    pub max_size: u64,
    /// Largest estimated work of one expanding operation, in the same units as the size.
    pub max_work: u64,
    /// Deepest nesting of arguments and bases ([`super::Expr::depth`]).
    pub max_depth: u32,
    /// Most bits, numerator and denominator together, of an exact number.
    pub max_number_bits: u64,
}

impl Budget {
    /// The budget of every derivation from a spec.
    ///
    /// Measured on the chains of `sleigh new chain --links N`, the largest models the project
    /// generates: the largest expression of a whole derivation (Jacobians included) has size
    /// 5.0e3 at N = 6, 4.7e4 at N = 10, 1.2e5 at N = 12, 2.6e5 at N = 14 and 5.2e5 at N = 16,
    /// and the largest single operation does work 1.2e4, 1.1e5, 2.6e5, 5.2e5 and 9.7e5; the
    /// shipped models stay below 330 and 730. So N = 10 has a margin of 20 in size and 9 in work,
    /// and chains up to 16 links (46 s and 2 GB to generate) still fit (checked at 16). On the other side, one
    /// operation at the work limit takes 0.2 to 0.4 s (measured: a product of two sums of 250
    /// kernels, work 1.0e6, 0.4 s; `(x + 1)^128` squared, work 8.0e5, 0.16 s), and a blow-up
    /// grows geometrically, so it passes the limit within one or two such operations.
    ///
    /// Depth: the shipped models and the chains nest 1 deep (`cos(theta + delta)`); a recursive
    /// walk needs a few hundred bytes of stack per level, so 64 levels fit a 2 MiB thread many
    /// times over, and leave room for nesting far beyond what a model needs.
    ///
    /// Numbers: 4096 bits hold every literal of the spec syntax's range (`1e1000` has 3322) and
    /// far more than `f64`, into which every coefficient is rounded in the end (its range ends
    /// near 2^1024); arithmetic at 4096 bits takes about 0.3 ms per operation.
    pub const DEFAULT: Budget = Budget {
        max_size: 1_000_000,
        max_work: 1_000_000,
        max_depth: 64,
        max_number_bits: 4096,
    };
}

impl Default for Budget {
    fn default() -> Budget {
        Budget::DEFAULT
    }
}

/// Which limit was exceeded, with its value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exceeded {
    /// An expression larger than [`Budget::max_size`].
    Size(u64),
    /// An operation estimated to do more than [`Budget::max_work`].
    Work(u64),
    /// An expression nested deeper than [`Budget::max_depth`].
    Depth(u32),
    /// An exact number of more than [`Budget::max_number_bits`] bits.
    Number(u64),
}

impl fmt::Display for Exceeded {
    /// A clause that completes "the expression ..." (or any subject, singular or plural).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Exceeded::Size(limit) => write!(
                f,
                "would grow beyond the size limit of {limit} (terms, factors and nested arguments written out)"
            ),
            Exceeded::Work(limit) => write!(f, "would take more than {limit} steps of term arithmetic to expand"),
            Exceeded::Depth(limit) => write!(f, "would nest functions and powers more than {limit} deep"),
            Exceeded::Number(limit) => write!(f, "would need an exact number of more than {limit} bits"),
        }
    }
}

#[derive(Clone, Copy)]
struct Scope {
    budget: Budget,
    exceeded: Option<Exceeded>,
}

thread_local! {
    static SCOPE: Cell<Option<Scope>> = const { Cell::new(None) };
    /// The work admitted on this thread so far, in every scope ([`work_admitted`]).
    static ADMITTED: Cell<u64> = const { Cell::new(0) };
}

/// The work admitted on this thread so far, in every scope and in the units of
/// [`Budget::max_work`]: the term arithmetic the expanding operations were allowed to do. The
/// difference across a computation measures what it did before it finished or was stopped,
/// independently of the machine's speed and load (the tests bound the work of a rejected
/// blow-up by it, where a wall-clock limit would depend on the machine).
pub fn work_admitted() -> u64 {
    ADMITTED.with(Cell::get)
}

/// Runs `f` with `budget` installed on this thread. `Err` when any operation inside exceeded it
/// (the first excess); the value `f` returned is then dropped, since it was computed from
/// placeholders.
pub fn within<T>(budget: Budget, f: impl FnOnce() -> T) -> Result<T, Exceeded> {
    /// Puts the outer scope back, also when `f` unwinds.
    struct Restore(Option<Scope>);
    impl Drop for Restore {
        fn drop(&mut self) {
            SCOPE.with(|s| s.set(self.0));
        }
    }
    let outer = SCOPE.with(|s| s.replace(Some(Scope { budget, exceeded: None })));
    let restore = Restore(outer);
    let value = f();
    let exceeded = SCOPE.with(Cell::get).and_then(|s| s.exceeded);
    drop(restore);
    match exceeded {
        None => Ok(value),
        Some(x) => Err(x),
    }
}

/// The excess recorded so far in the current scope, if any (always `Ok` outside a scope).
pub fn check() -> Result<(), Exceeded> {
    match SCOPE.with(Cell::get).and_then(|s| s.exceeded) {
        Some(x) => Err(x),
        None => Ok(()),
    }
}

/// Whether the current scope is poisoned: every operation should return a placeholder at once.
pub(crate) fn poisoned() -> bool {
    SCOPE.with(Cell::get).is_some_and(|s| s.exceeded.is_some())
}

/// Applies `test` to the current scope's budget: `None` admits, `Some(x)` poisons with `x`.
/// Outside a scope everything is admitted; in a poisoned scope nothing is.
fn admit(test: impl FnOnce(&Budget) -> Option<Exceeded>) -> bool {
    SCOPE.with(|cell| match cell.get() {
        None => true,
        Some(scope) if scope.exceeded.is_some() => false,
        Some(scope) => match test(&scope.budget) {
            None => true,
            Some(x) => {
                cell.set(Some(Scope {
                    exceeded: Some(x),
                    ..scope
                }));
                false
            }
        },
    })
}

/// Admits an operation estimated to do `units` of work.
pub(crate) fn admit_work(units: u64) -> bool {
    admit_work_total(units, units)
}

/// Admits an operation whose work so far is `total`, of which `increment` is new.
fn admit_work_total(total: u64, increment: u64) -> bool {
    let admitted = admit(|b| (total > b.max_work).then_some(Exceeded::Work(b.max_work)));
    if admitted {
        ADMITTED.with(|a| a.set(a.get().saturating_add(increment)));
    }
    admitted
}

/// Admits a new expression of the given size and depth whose largest number has `bits`.
pub(crate) fn admit_expr(size: u64, depth: u32, bits: u64) -> bool {
    admit(|b| {
        if bits > b.max_number_bits {
            Some(Exceeded::Number(b.max_number_bits))
        } else if depth > b.max_depth {
            Some(Exceeded::Depth(b.max_depth))
        } else if size > b.max_size {
            Some(Exceeded::Size(b.max_size))
        } else {
            None
        }
    })
}

/// Admits computing an exact number of about `bits` bits.
pub(crate) fn admit_number(bits: u64) -> bool {
    admit(|b| (bits > b.max_number_bits).then_some(Exceeded::Number(b.max_number_bits)))
}

/// The number limit of the current scope, if any (for work that can fall back to an unreduced
/// form instead of failing).
pub(crate) fn number_limit() -> Option<u64> {
    SCOPE.with(Cell::get).map(|s| s.budget.max_number_bits)
}

/// The work of one operation that forms many products, charged as it goes.
#[derive(Default)]
pub(crate) struct Meter {
    spent: u64,
}

impl Meter {
    /// Adds `units`; `false` (and the scope poisoned) once the total is over the limit.
    pub(crate) fn charge(&mut self, units: u64) -> bool {
        self.spent = self.spent.saturating_add(units);
        admit_work_total(self.spent, units)
    }
}

/// The work of multiplying two sums: `n T + m S` for `n` terms of total size `S` and `m` terms of
/// total size `T`, the total size of the raw products (before like terms merge).
pub(crate) fn product_work(n: usize, size_a: u64, m: usize, size_b: u64) -> u64 {
    (n as u64)
        .saturating_mul(size_b)
        .saturating_add((m as u64).saturating_mul(size_a))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbolic::{Expr, Symbol, SymbolicError};

    fn x() -> Expr {
        Expr::symbol(Symbol(0))
    }

    fn tiny() -> Budget {
        Budget {
            max_size: 50,
            max_work: 200,
            max_depth: 3,
            max_number_bits: 64,
        }
    }

    #[test]
    fn nothing_is_limited_outside_a_scope() {
        assert!(check().is_ok());
        let p = x().add(&Expr::one()).powi(40);
        assert_eq!(p.map(|p| p.len()), Ok(41));
    }

    #[test]
    fn each_limit_poisons_the_scope_and_within_reports_the_first() {
        let sum = x().add(&Expr::one());
        assert_eq!(within(tiny(), || sum.mul(&sum).mul(&sum)).map(|e| e.len()), Ok(4));
        assert_eq!(within(tiny(), || sum.powi(30)), Err(Exceeded::Work(200)));
        assert_eq!(within(tiny(), || x().sin().sin().sin().sin()), Err(Exceeded::Depth(3)));
        assert_eq!(within(tiny(), || Expr::integer(3).powi(100)), Err(Exceeded::Number(64)));
        let wide = Expr::sum((0..30).map(|i| Expr::symbol(Symbol(i))));
        assert_eq!(within(tiny(), || wide.clone()).map(|e| e.len()), Ok(30));
        assert_eq!(within(tiny(), || wide.add(&x().sin())), Err(Exceeded::Size(50)));
    }

    #[test]
    fn a_poisoned_scope_computes_only_placeholders() {
        let r = within(tiny(), || {
            let _ = x().add(&Expr::one()).powi(30);
            assert_eq!(check(), Err(Exceeded::Work(200)));
            // Everything built afterwards is a placeholder, and fallible operations say why.
            assert!(x().is_zero());
            assert_eq!(
                Expr::integer(2).powi(3),
                Err(SymbolicError::TooLarge(Exceeded::Work(200)))
            );
        });
        assert_eq!(r, Err(Exceeded::Work(200)));
        // The scope is gone: the thread is unlimited again.
        assert!(check().is_ok());
        assert_eq!(x().len(), 1);
    }

    #[test]
    fn scopes_nest_with_their_own_verdicts() {
        let r = within(Budget::DEFAULT, || {
            let inner = within(tiny(), || x().add(&Expr::one()).powi(30));
            assert_eq!(inner, Err(Exceeded::Work(200)));
            // The outer scope is untouched by the inner excess.
            assert!(check().is_ok());
            x().add(&Expr::one()).powi(30).map(|p| p.len())
        });
        assert_eq!(r, Ok(Ok(31)));
    }

    #[test]
    fn the_scope_is_restored_when_the_closure_unwinds() {
        let r = std::panic::catch_unwind(|| {
            let _ = within(tiny(), || -> () { panic!("unwinding through a scope") });
        });
        assert!(r.is_err());
        assert!(SCOPE.with(Cell::get).is_none());
    }
}

//! Identities of the spec contract, decided soundly and refused only with a witness.
//!
//! Every check that an expression vanishes identically (`W S = 0`, the homogeneity of `T` and `R`,
//! linear constraints and kinematics, a symmetric mass matrix, group coordinates that drop out)
//! asks [`Identities::decide`], which answers in four steps:
//!
//! 1. the empty sum is zero: canonical forms of the polynomial-trigonometric fragment are unique,
//!    so for the common case this is the whole decision (and costs nothing);
//! 2. otherwise the denominators are cleared exactly ([`crate::symbolic::fraction`]); a zero
//!    numerator proves the identity (`sin(theta)^-1 sin(theta) = 1`);
//! 3. otherwise the expression is evaluated at pseudo-random points of the domain (parameters near
//!    their defaults and of the same sign, coordinates and velocities spread over a few units): a
//!    point where it is nonzero beyond the rounding of its terms is a *witness*, and the check fails
//!    with it;
//! 4. a nonzero numerator in the complete fragment is nonzero as a function whatever the samples
//!    say, and fails with the point where the expression was largest relative to its terms; outside
//!    the fragment (radicals, `exp`, `ln`, arguments that are not linear), an expression that
//!    vanishes at every sample to rounding is accepted: no exact procedure decides that class, and
//!    a nonzero analytic function cannot vanish at generic points.
//!
//! The points are fixed (a hash of the symbol and the sample index), so every verdict and witness
//! is deterministic.

use std::fmt;

use super::symbols::SymbolTable;
use crate::symbolic::budget::{self, Budget};
use crate::symbolic::{Expr, Rational, Symbol};
use std::collections::BTreeMap;

/// Sample points tried for a witness.
const SAMPLES: u64 = 24;
/// A value below this fraction of the magnitude of its terms is rounding, not a witness.
const ROUNDING: f64 = 1e-9;
/// A value this far above rounding is a witness at a single sample.
const FAR_BEYOND_ROUNDING: f64 = 1e-4;
/// Symbols named in a witness before the list is cut short.
const SHOWN_SYMBOLS: usize = 8;

/// The verdict on `e == 0`.
#[derive(Clone, Debug)]
pub enum Verdict {
    /// The identity holds: exactly, or at every sample where no exact decision exists.
    Holds,
    /// It fails; the witness shows where.
    Fails(Witness),
}

/// A point where an expression that should vanish does not, and its value there.
#[derive(Clone, Debug)]
pub struct Witness {
    pub point: Vec<(String, f64)>,
    pub value: f64,
}

impl fmt::Display for Witness {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.point.is_empty() {
            return write!(f, "it is {:.6e}", self.value);
        }
        write!(f, "it is {:.6e} at ", self.value)?;
        for (i, (name, v)) in self.point.iter().enumerate() {
            if i == SHOWN_SYMBOLS {
                return write!(f, ", ...");
            }
            if i > 0 {
                write!(f, ", ")?;
            }
            write!(f, "{name} = {v:.6}")?;
        }
        Ok(())
    }
}

/// Why an expression could not be written without some symbols.
pub enum Dependence {
    /// It depends on this one: its derivative there is the witness.
    Depends(Symbol, Witness),
    /// It does not depend on it, but has a zero denominator at every value tried.
    NoRegularValue(Symbol),
}

/// The values a symbol is set to when an expression is independent of it, simplest first: 0
/// makes sines vanish and cosines one, pi/2 the other way round (the nutation angle of Euler
/// angles, whose sine divides); the rational ones avoid the zeros of sines and cosines of every
/// rational multiple of the symbol.
fn regular_values() -> Vec<Expr> {
    let q = |n: i64, d: i64| Expr::constant(Rational::new(n.into(), d.into()));
    vec![
        Expr::zero(),
        Expr::pi().scale(&Rational::new(1.into(), 2.into())),
        q(1, 2),
        q(1, 3),
        q(2, 7),
    ]
}

/// The identity checker of one derivation: the symbols and where to sample them.
pub struct Identities<'a> {
    symbols: &'a SymbolTable,
    defaults: Vec<f64>,
}

impl<'a> Identities<'a> {
    pub fn new(symbols: &'a SymbolTable, defaults: Vec<f64>) -> Self {
        Identities { symbols, defaults }
    }

    /// Whether `e` vanishes identically (see the module documentation).
    pub fn decide(&self, e: &Expr) -> Verdict {
        if e.is_zero() {
            return Verdict::Holds;
        }
        // The numerator is computed under a budget of its own: clearing can expand, and an
        // excess here means "no exact answer", not a spec too large to derive.
        let numerator = budget::within(Budget::DEFAULT, || e.numerator()).ok().flatten();
        if numerator.as_ref().is_some_and(Expr::is_zero) {
            return Verdict::Holds;
        }
        let (best, clear) = self.search(e);
        let exact_nonzero = numerator.is_some_and(|p| p.in_complete_fragment());
        match best {
            Some(w) if clear || exact_nonzero => Verdict::Fails(w),
            _ => Verdict::Holds,
        }
    }

    /// `e` written without `symbols`, when it does not depend on them.
    ///
    /// The canonical form may keep a symbol in an expression that does not depend on it
    /// (`sin(theta)^-1 sin(theta) u`; the mass matrix of a body on SO(3) in Euler angles with body
    /// velocities; the second derivatives of `sqrt((x_dot^2 + y_dot^2)^2)`). Then every
    /// derivative `de/ds` vanishes identically (decided with a witness), and `e` equals its value
    /// at any point where it is defined: the symbols are set, one by one, to the first of a few
    /// simple values at which no denominator becomes exactly zero.
    pub fn without(&self, e: &Expr, symbols: &[Symbol]) -> Result<Expr, Dependence> {
        let present: Vec<Symbol> = symbols.iter().copied().filter(|s| e.depends_on(*s)).collect();
        for &s in &present {
            if let Verdict::Fails(w) = self.decide(&e.diff(s)) {
                return Err(Dependence::Depends(s, w));
            }
        }
        let mut out = e.clone();
        for &s in &present {
            let regular = regular_values()
                .into_iter()
                .find_map(|value| out.try_subs(&BTreeMap::from([(s, value)])).ok());
            match regular {
                Some(v) => out = v,
                None => return Err(Dependence::NoRegularValue(s)),
            }
        }
        Ok(out)
    }

    /// A value of symbol `s` at sample `k`, the parameters at their defaults: the points where
    /// the numerical checks of a model as specified (its ranks, its mass matrix) look.
    pub fn at_defaults(&self, s: Symbol, k: u64) -> f64 {
        if self.symbols.is_param(s) {
            self.defaults.get(s.0 as usize).copied().unwrap_or(1.0)
        } else {
            self.sample(s, k)
        }
    }

    /// A value of symbol `s` at sample `k`.
    pub fn sample(&self, s: Symbol, k: u64) -> f64 {
        let u = unit(s.0, k);
        let sym = self.symbols;
        if sym.is_param(s) {
            let d = self.defaults.get(s.0 as usize).copied().unwrap_or(1.0);
            // Near the default and of its sign: parameters are lengths, masses and rates whose
            // sign the model may rely on (a square root of a length).
            return if d == 0.0 { 0.1 + 0.9 * u } else { d * (0.5 + u) };
        }
        if s == sym.time() {
            return 10.0 * u;
        }
        // Angles and positions over more than a period; velocities likewise.
        3.5 * (2.0 * u - 1.0)
    }

    /// The best witness over the samples (the largest value relative to the magnitude of its
    /// terms) and whether it is clear: beyond rounding at two samples at least, or far beyond it
    /// at one. One sample is not enough when it is near: a point close to a zero of a
    /// denominator loses digits to cancellation inside the terms that the magnitude of the terms
    /// does not show, while a nonzero function is nonzero at almost every point.
    fn search(&self, e: &Expr) -> (Option<Witness>, bool) {
        let free: Vec<Symbol> = e.free_symbols().into_iter().collect();
        let mut best: Option<(f64, Witness)> = None;
        let mut beyond_rounding = 0;
        for k in 0..SAMPLES {
            let value_of = |s: Symbol| self.sample(s, k);
            let (value, magnitude) = e.eval_with_magnitude(&value_of);
            if !value.is_finite() || !magnitude.is_finite() || value == 0.0 {
                continue;
            }
            let relative = if magnitude > 0.0 { value.abs() / magnitude } else { 1.0 };
            if relative > ROUNDING {
                beyond_rounding += 1;
            }
            if best.as_ref().is_none_or(|(r, _)| relative > *r) {
                let point = free
                    .iter()
                    .map(|s| (self.symbols.name(*s).to_string(), value_of(*s)))
                    .collect();
                best = Some((relative, Witness { point, value }));
            }
        }
        let clear = beyond_rounding >= 2 || best.as_ref().is_some_and(|(r, _)| *r > FAR_BEYOND_ROUNDING);
        (best.map(|(_, w)| w), clear)
    }
}

/// A deterministic number in [0, 1) for symbol `s` at sample `k` (splitmix64 of both).
fn unit(s: u32, k: u64) -> f64 {
    let mut z = (u64::from(s) << 32 ^ k).wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

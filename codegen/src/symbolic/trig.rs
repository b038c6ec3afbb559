//! Trigonometric kernels: the Fourier factor of a term, argument normalisation, product-to-sum.
//!
//! Every term carries at most one trigonometric factor, its *kernel*: `1`, `sin(a)` or `cos(a)`.
//! A product of two kernels is folded back into a sum of kernels by
//!
//! ```text
//! sin a sin b = (cos(a - b) - cos(a + b)) / 2
//! cos a cos b = (cos(a - b) + cos(a + b)) / 2
//! sin a cos b = (sin(a + b) + sin(a - b)) / 2
//! ```
//!
//! so powers of trigonometric sums become sums of sines and cosines of sums of angles (the
//! Fourier form). Angle sums are never expanded back: for an N-link chain the kernels are
//! `cos(theta_i - theta_j)` and friends, O(N^2) of them, instead of the 2^N products the
//! expanded form produces.
//!
//! The argument `a` of a kernel is a canonical [`Expr`] in *positive* position: its leading term
//! (the first in canonical term order) has a positive coefficient. Any argument is brought there
//! by the parities `sin(-a) = -sin(a)`, `cos(-a) = cos(a)`; the zero argument gives `sin 0 = 0`,
//! `cos 0 = 1`. A constant argument (`cos(1)`) stays a kernel. Together with the canonical order
//! of terms this makes the representation unique: for linear arguments with rational
//! coefficients the functions `sin(a)`, `cos(a)` over positive `a` are linearly independent over
//! the Laurent polynomials (a constant phase difference `cos(x + 1)` versus `cos(x)` cannot be
//! absorbed into rational coefficients, by Lindemann-Weierstrass).

use std::collections::BTreeSet;

use num_traits::{Signed, ToPrimitive};

use super::{Atom, Expr, Rational, Symbol};

/// The trigonometric factor of a term.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Trig {
    /// No trigonometric factor.
    One,
    /// `sin(a)`, `a` canonical with a positive leading coefficient.
    Sin(Expr),
    /// `cos(a)`, `a` canonical with a positive leading coefficient.
    Cos(Expr),
}

impl Trig {
    /// The argument, if any.
    pub fn argument(&self) -> Option<&Expr> {
        match self {
            Trig::One => None,
            Trig::Sin(a) | Trig::Cos(a) => Some(a),
        }
    }

    /// Whether the kernel depends on `s` (through its argument).
    pub fn depends_on(&self, s: Symbol) -> bool {
        self.argument().is_some_and(|a| a.depends_on(s))
    }

    /// The size of the kernel: 0 for `One`, one plus the size of the argument otherwise.
    pub(crate) fn size(&self) -> u64 {
        self.argument().map_or(0, |a| 1 + a.size())
    }

    /// Nesting depth: 0 for `One`, one more than the argument otherwise.
    pub(crate) fn depth(&self) -> u32 {
        self.argument().map_or(0, |a| a.depth().saturating_add(1))
    }

    pub(crate) fn depends_on_any(&self, pred: &dyn Fn(Symbol) -> bool) -> bool {
        self.argument().is_some_and(|a| a.depends_on_any(pred))
    }

    pub(crate) fn collect_symbols(&self, out: &mut BTreeSet<Symbol>) {
        if let Some(a) = self.argument() {
            a.collect_symbols(out);
        }
    }

    /// The canonical expression of this kernel. The enum is public, so a hand-built kernel with
    /// an argument in negative position is re-normalised here.
    pub fn to_expr(&self) -> Expr {
        match self {
            Trig::One => Expr::one(),
            Trig::Sin(a) => a.sin(),
            Trig::Cos(a) => a.cos(),
        }
    }
}

/// Whether the leading term of `a` has a negative coefficient.
pub(crate) fn negative_position(a: &Expr) -> bool {
    a.terms_slice().first().is_some_and(|t| t.coeff.is_negative())
}

/// `sin(a)` as `(sign, kernel)` with `sign` in {-1, 0, 1}; sign 0 means `sin(0) = 0`.
pub(crate) fn sin_kernel(a: Expr) -> (i8, Trig) {
    kernel(a, false)
}

/// `cos(a)` as `(sign, kernel)` with `sign` in {-1, 1} (`cos(0)` is the kernel `One`).
pub(crate) fn cos_kernel(a: Expr) -> (i8, Trig) {
    kernel(a, true)
}

/// `sin(a)` or `cos(a)` in canonical form: whole quarter turns of `pi` in the argument turned
/// into signs and a swap of sine and cosine (`sin(x + pi/2) = cos(x)`, `cos(x + pi) = -cos(x)`),
/// other multiples of `pi` reduced into `[0, 2 pi)`, the argument brought into positive position
/// by parity.
fn kernel(a: Expr, cosine: bool) -> (i8, Trig) {
    let (mut a, quarter_turns) = reduce_pi(a);
    let (mut sign, mut is_cos) = (1i8, cosine);
    for _ in 0..quarter_turns {
        // sin(x + pi/2) = cos(x), cos(x + pi/2) = -sin(x).
        if is_cos {
            sign = -sign;
        }
        is_cos = !is_cos;
    }
    if a.is_zero() {
        return if is_cos { (sign, Trig::One) } else { (0, Trig::One) };
    }
    if negative_position(&a) {
        // The pi coefficient was in [0, 2) and may now be in (-2, 0]: reduce it again (no whole
        // quarter turns can appear, and the leading term is not the pi term, whose coefficient
        // was positive).
        a = reduce_pi(a.neg()).0;
        if !is_cos {
            sign = -sign;
        }
    }
    (sign, if is_cos { Trig::Cos(a) } else { Trig::Sin(a) })
}

/// Splits `a = rest + c pi` (`c` rational) into `rest + c' pi` with `c'` in `[0, 2)` and not a
/// multiple of 1/2, and the number of quarter turns `c - c'` holds modulo 4.
fn reduce_pi(a: Expr) -> (Expr, u8) {
    let pi_term = a
        .terms_slice()
        .iter()
        .find(|t| t.trig == Trig::One && matches!(t.mono.factors(), [(Atom::Pi, 1)]));
    let Some(t) = pi_term else {
        return (a, 0);
    };
    let c = t.coeff.clone();
    let two = Rational::from_integer(2.into());
    // c mod 2 in [0, 2).
    let reduced = &c - (&c / &two).floor() * &two;
    let doubled = &reduced * &two;
    let pi = Expr::pi();
    let rest = a.sub(&pi.scale(&c));
    if doubled.is_integer() {
        let quarter_turns = doubled.to_integer().to_u8().unwrap_or(0);
        (rest, quarter_turns)
    } else {
        (rest.add(&pi.scale(&reduced)), 0)
    }
}

/// A product of two kernels.
pub(crate) enum TrigProduct {
    /// A single kernel with coefficient 1.
    Single(Trig),
    /// `(s1 k1 + s2 k2) / 2` with signs in {-1, 0, 1} (0 marks a vanished `sin 0`).
    Half([(i8, Trig); 2]),
}

/// Product-to-sum for two kernels.
pub(crate) fn trig_mul(x: &Trig, y: &Trig) -> TrigProduct {
    let negated = |(s, k): (i8, Trig)| (-s, k);
    match (x, y) {
        (Trig::One, k) | (k, Trig::One) => TrigProduct::Single(k.clone()),
        (Trig::Sin(a), Trig::Sin(b)) => TrigProduct::Half([cos_kernel(a.sub(b)), negated(cos_kernel(a.add(b)))]),
        (Trig::Cos(a), Trig::Cos(b)) => TrigProduct::Half([cos_kernel(a.sub(b)), cos_kernel(a.add(b))]),
        (Trig::Sin(a), Trig::Cos(b)) => TrigProduct::Half([sin_kernel(a.add(b)), sin_kernel(a.sub(b))]),
        (Trig::Cos(a), Trig::Sin(b)) => {
            // cos a sin b = (sin(a + b) - sin(a - b)) / 2
            TrigProduct::Half([sin_kernel(a.add(b)), negated(sin_kernel(a.sub(b)))])
        }
    }
}

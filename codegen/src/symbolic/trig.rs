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

use num_traits::Signed;

use super::{Expr, Symbol};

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
    if a.is_zero() {
        (0, Trig::One)
    } else if negative_position(&a) {
        (-1, Trig::Sin(a.neg()))
    } else {
        (1, Trig::Sin(a))
    }
}

/// `cos(a)` as a kernel (`cos(0)` is the kernel `One`).
pub(crate) fn cos_kernel(a: Expr) -> Trig {
    if a.is_zero() {
        Trig::One
    } else if negative_position(&a) {
        Trig::Cos(a.neg())
    } else {
        Trig::Cos(a)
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
    match (x, y) {
        (Trig::One, k) | (k, Trig::One) => TrigProduct::Single(k.clone()),
        (Trig::Sin(a), Trig::Sin(b)) => TrigProduct::Half([(1, cos_kernel(a.sub(b))), (-1, cos_kernel(a.add(b)))]),
        (Trig::Cos(a), Trig::Cos(b)) => TrigProduct::Half([(1, cos_kernel(a.sub(b))), (1, cos_kernel(a.add(b)))]),
        (Trig::Sin(a), Trig::Cos(b)) => TrigProduct::Half([sin_kernel(a.add(b)), sin_kernel(a.sub(b))]),
        (Trig::Cos(a), Trig::Sin(b)) => {
            // cos a sin b = (sin(a + b) - sin(a - b)) / 2
            let (s, k) = sin_kernel(a.sub(b));
            TrigProduct::Half([sin_kernel(a.add(b)), (-s, k)])
        }
    }
}

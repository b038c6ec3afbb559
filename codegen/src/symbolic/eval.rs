//! Numeric evaluation in `f64`, for checks and tests.
//!
//! Each term is evaluated as `c * prod a_i^e_i * k` directly from the canonical form: no common
//! subexpressions are shared and no care is taken over cancellation, so this is a reference
//! evaluator, not the generated code. Markers of invalid operations (`0^-1`, `ln(-1)`) evaluate
//! to inf or NaN.

use super::expr::Term;
use super::rational::{exact_i64, to_f64};
use super::{Atom, Expr, Func, Symbol, Trig};

impl Expr {
    /// The value with every symbol `s` replaced by `value(s)`.
    pub fn eval(&self, value: &dyn Fn(Symbol) -> f64) -> f64 {
        self.terms_slice()
            .iter()
            .map(|t| eval_term(t, value))
            // Not `sum()`: it starts from -0.0, which would make the empty sum (zero) -0.0.
            .fold(0.0, |acc, v| acc + v)
    }

    /// The value and the sum of the absolute values of the terms: the magnitude against which
    /// the rounding error of the value is measured (a sum that cancels to 1e-16 of its terms is
    /// zero to rounding).
    pub fn eval_with_magnitude(&self, value: &dyn Fn(Symbol) -> f64) -> (f64, f64) {
        self.terms_slice().iter().fold((0.0, 0.0), |(sum, magnitude), t| {
            let v = eval_term(t, value);
            (sum + v, magnitude + v.abs())
        })
    }
}

fn eval_term(t: &Term, value: &dyn Fn(Symbol) -> f64) -> f64 {
    let mut v = to_f64(&t.coeff);
    for (a, e) in t.mono.factors() {
        v *= eval_atom(a, value).powi(*e);
    }
    v * match &t.trig {
        Trig::One => 1.0,
        Trig::Sin(a) => a.eval(value).sin(),
        Trig::Cos(a) => a.eval(value).cos(),
    }
}

fn eval_atom(a: &Atom, value: &dyn Fn(Symbol) -> f64) -> f64 {
    match a {
        Atom::Symbol(s) => value(*s),
        Atom::Pow(b, r) => {
            let x = b.eval(value);
            if let Some(n) = exact_i64(r) {
                // Integer exponents only occur for negative powers of sums; powf is exact
                // enough and avoids an i32 conversion.
                x.powf(n as f64)
            } else if *r.numer() == 1.into() && *r.denom() == 2.into() {
                x.sqrt()
            } else {
                x.powf(to_f64(r))
            }
        }
        Atom::Pi => std::f64::consts::PI,
        Atom::Func(f, arg) => {
            let x = arg.eval(value);
            match f {
                Func::Exp => x.exp(),
                Func::Ln => x.ln(),
                Func::Tan => x.tan(),
                Func::Abs => x.abs(),
            }
        }
    }
}

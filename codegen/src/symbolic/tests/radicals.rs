//! Soundness of the rewrite rules on the whole real domain: random trees with fractional powers of
//! products, powers and sums, absolute values and kernels shifted by multiples of pi, evaluated at
//! points of either sign. Wherever the tree has a value (`powf` of a non-negative base), the
//! canonical form must have the same value: no rule may assume its symbols positive.

use proptest::prelude::*;

use crate::symbolic::{Expr, Rational, Symbol};

const NSYM: u32 = 3;

/// The exponents of the fractional powers tried.
const EXPONENTS: [(i64, i64); 7] = [(1, 2), (3, 2), (1, 3), (1, 4), (-1, 2), (2, 3), (5, 4)];

#[derive(Clone, Debug)]
enum Rad {
    Sym(u32),
    Int(i64),
    Add(Box<Rad>, Box<Rad>),
    Mul(Box<Rad>, Box<Rad>),
    Neg(Box<Rad>),
    Powi(Box<Rad>, i32),
    /// `a^(p/q)` with `(p, q)` from [`EXPONENTS`].
    Pow(Box<Rad>, usize),
    Abs(Box<Rad>),
    /// `sin(a + k pi/4)`, `cos(a + k pi/4)`.
    Sin(Box<Rad>, i64),
    Cos(Box<Rad>, i64),
}

fn quarter_pi(k: i64) -> Expr {
    Expr::pi().scale(&Rational::new(k.into(), 4.into()))
}

impl Rad {
    fn expr(&self) -> Expr {
        match self {
            Rad::Sym(i) => Expr::symbol(Symbol(*i)),
            Rad::Int(n) => Expr::integer(*n),
            Rad::Add(a, b) => a.expr() + b.expr(),
            Rad::Mul(a, b) => a.expr() * b.expr(),
            Rad::Neg(a) => -a.expr(),
            Rad::Powi(a, n) => a.expr().powi(*n).unwrap_or_default(),
            Rad::Pow(a, k) => {
                let (p, q) = EXPONENTS[*k];
                a.expr()
                    .pow_rational(&Rational::new(p.into(), q.into()))
                    .unwrap_or_default()
            }
            Rad::Abs(a) => a.expr().abs(),
            Rad::Sin(a, k) => (a.expr() + quarter_pi(*k)).sin(),
            Rad::Cos(a, k) => (a.expr() + quarter_pi(*k)).cos(),
        }
    }

    /// The value as written, with `powf` for fractional powers (as the generated code computes
    /// them): NaN outside the domain.
    fn value(&self, v: &[f64]) -> f64 {
        let quarter = std::f64::consts::FRAC_PI_4;
        match self {
            Rad::Sym(i) => v[*i as usize],
            Rad::Int(n) => *n as f64,
            Rad::Add(a, b) => a.value(v) + b.value(v),
            Rad::Mul(a, b) => a.value(v) * b.value(v),
            Rad::Neg(a) => -a.value(v),
            Rad::Powi(a, n) => a.value(v).powi(*n),
            Rad::Pow(a, k) => {
                let (p, q) = EXPONENTS[*k];
                a.value(v).powf(p as f64 / q as f64)
            }
            Rad::Abs(a) => a.value(v).abs(),
            Rad::Sin(a, k) => (a.value(v) + *k as f64 * quarter).sin(),
            Rad::Cos(a, k) => (a.value(v) + *k as f64 * quarter).cos(),
        }
    }

    /// Whether an operation of the tree raises an exact error (a fractional power of a negative
    /// constant, a negative power of zero): those are refused, not rewritten.
    fn exact_error(&self) -> bool {
        match self {
            Rad::Sym(_) | Rad::Int(_) => false,
            Rad::Add(a, b) | Rad::Mul(a, b) => a.exact_error() || b.exact_error(),
            Rad::Neg(a) | Rad::Abs(a) | Rad::Sin(a, _) | Rad::Cos(a, _) => a.exact_error(),
            Rad::Powi(a, n) => a.exact_error() || a.expr().powi(*n).is_err(),
            Rad::Pow(a, k) => {
                let (p, q) = EXPONENTS[*k];
                a.exact_error() || a.expr().pow_rational(&Rational::new(p.into(), q.into())).is_err()
            }
        }
    }
}

impl Rad {
    /// Whether every base of a fractional power is away from zero at `v`: there `powf` turns the
    /// rounding of a base that is exactly zero (`cos(-pi/2)` is 6e-17 in floating point) into a
    /// large value (`(6e-17)^(1/3)` is 4e-6), so the tree's own value is not an oracle.
    fn well_conditioned(&self, v: &[f64]) -> bool {
        match self {
            Rad::Sym(_) | Rad::Int(_) => true,
            Rad::Add(a, b) | Rad::Mul(a, b) => a.well_conditioned(v) && b.well_conditioned(v),
            Rad::Neg(a) | Rad::Abs(a) | Rad::Sin(a, _) | Rad::Cos(a, _) | Rad::Powi(a, _) => a.well_conditioned(v),
            Rad::Pow(a, _) => a.well_conditioned(v) && a.value(v).abs() > 1e-6,
        }
    }
}

fn rad() -> impl Strategy<Value = Rad> {
    let leaf = prop_oneof![(0..NSYM).prop_map(Rad::Sym), (-2i64..=3).prop_map(Rad::Int)];
    leaf.prop_recursive(4, 16, 2, |inner| {
        prop_oneof![
            2 => (inner.clone(), inner.clone()).prop_map(|(a, b)| Rad::Add(Box::new(a), Box::new(b))),
            3 => (inner.clone(), inner.clone()).prop_map(|(a, b)| Rad::Mul(Box::new(a), Box::new(b))),
            1 => inner.clone().prop_map(|a| Rad::Neg(Box::new(a))),
            2 => (inner.clone(), -2i32..=4).prop_map(|(a, n)| Rad::Powi(Box::new(a), n)),
            4 => (inner.clone(), 0..EXPONENTS.len()).prop_map(|(a, k)| Rad::Pow(Box::new(a), k)),
            2 => inner.clone().prop_map(|a| Rad::Abs(Box::new(a))),
            1 => (inner.clone(), -9i64..=9).prop_map(|(a, k)| Rad::Sin(Box::new(a), k)),
            1 => (inner, -9i64..=9).prop_map(|(a, k)| Rad::Cos(Box::new(a), k)),
        ]
    })
}

fn signed_point() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-2.0f64..2.0, NSYM as usize)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2048))]

    #[test]
    fn rewrites_keep_the_value_wherever_it_is_defined(t in rad(), v in signed_point()) {
        prop_assume!(!t.exact_error());
        let direct = t.value(&v);
        prop_assume!(direct.is_finite() && direct.abs() < 1e8 && t.well_conditioned(&v));
        let e = t.expr();
        let (canonical, magnitude) = e.eval_with_magnitude(&|s: Symbol| v[s.0 as usize]);
        let tol = 1e-9 * (1.0 + magnitude + direct.abs());
        prop_assert!((canonical - direct).abs() <= tol, "{direct} vs {canonical} at {v:?} for {t:?} = {e}");
    }
}

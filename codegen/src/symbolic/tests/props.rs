//! Property tests: random expression trees over three symbols built with `+ - *`, squares and
//! sin/cos of small integer combinations (and occasionally of a subtree), checked against direct
//! `f64` evaluation of the same tree.

use std::collections::BTreeMap;

use proptest::prelude::*;

use crate::symbolic::{Expr, Symbol};

const NSYM: u32 = 3;

#[derive(Clone, Debug)]
enum Tree {
    Sym(u32),
    Int(i64),
    /// sin(k . x + c)
    Sin(Vec<i64>, i64),
    /// cos(k . x + c)
    Cos(Vec<i64>, i64),
    Add(Box<Tree>, Box<Tree>),
    Sub(Box<Tree>, Box<Tree>),
    Mul(Box<Tree>, Box<Tree>),
    Neg(Box<Tree>),
    Square(Box<Tree>),
    SinOf(Box<Tree>),
    CosOf(Box<Tree>),
}

fn linear(k: &[i64], c: i64) -> Expr {
    let mut e = Expr::integer(c);
    for (i, ki) in k.iter().enumerate() {
        e = e + Expr::integer(*ki) * Expr::symbol(Symbol(i as u32));
    }
    e
}

fn linear_value(k: &[i64], c: i64, v: &[f64]) -> f64 {
    k.iter().zip(v).map(|(ki, vi)| *ki as f64 * vi).sum::<f64>() + c as f64
}

impl Tree {
    fn expr(&self) -> Expr {
        match self {
            Tree::Sym(i) => Expr::symbol(Symbol(*i)),
            Tree::Int(n) => Expr::integer(*n),
            Tree::Sin(k, c) => linear(k, *c).sin(),
            Tree::Cos(k, c) => linear(k, *c).cos(),
            Tree::Add(a, b) => a.expr() + b.expr(),
            Tree::Sub(a, b) => a.expr() - b.expr(),
            Tree::Mul(a, b) => a.expr() * b.expr(),
            Tree::Neg(a) => -a.expr(),
            Tree::Square(a) => a.expr().powi(2).unwrap(),
            Tree::SinOf(a) => a.expr().sin(),
            Tree::CosOf(a) => a.expr().cos(),
        }
    }

    fn value(&self, v: &[f64]) -> f64 {
        match self {
            Tree::Sym(i) => v[*i as usize],
            Tree::Int(n) => *n as f64,
            Tree::Sin(k, c) => linear_value(k, *c, v).sin(),
            Tree::Cos(k, c) => linear_value(k, *c, v).cos(),
            Tree::Add(a, b) => a.value(v) + b.value(v),
            Tree::Sub(a, b) => a.value(v) - b.value(v),
            Tree::Mul(a, b) => a.value(v) * b.value(v),
            Tree::Neg(a) => -a.value(v),
            Tree::Square(a) => a.value(v).powi(2),
            Tree::SinOf(a) => a.value(v).sin(),
            Tree::CosOf(a) => a.value(v).cos(),
        }
    }
}

fn tree() -> impl Strategy<Value = Tree> {
    let leaf = prop_oneof![
        (0..NSYM).prop_map(Tree::Sym),
        (-3i64..=3).prop_map(Tree::Int),
        (prop::collection::vec(-2i64..=2, NSYM as usize), -1i64..=1).prop_map(|(k, c)| Tree::Sin(k, c)),
        (prop::collection::vec(-2i64..=2, NSYM as usize), -1i64..=1).prop_map(|(k, c)| Tree::Cos(k, c)),
    ];
    leaf.prop_recursive(4, 24, 2, |inner| {
        prop_oneof![
            3 => (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::Add(Box::new(a), Box::new(b))),
            2 => (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::Sub(Box::new(a), Box::new(b))),
            4 => (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::Mul(Box::new(a), Box::new(b))),
            1 => inner.clone().prop_map(|a| Tree::Neg(Box::new(a))),
            1 => inner.clone().prop_map(|a| Tree::Square(Box::new(a))),
            1 => inner.clone().prop_map(|a| Tree::SinOf(Box::new(a))),
            1 => inner.prop_map(|a| Tree::CosOf(Box::new(a))),
        ]
    })
}

fn point() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-1.5f64..1.5, NSYM as usize)
}

fn at(v: &[f64]) -> impl Fn(Symbol) -> f64 + '_ {
    move |s: Symbol| v[s.0 as usize]
}

/// The sum of the absolute values of the terms: the scale of the rounding error of `eval`.
fn magnitude(e: &Expr, v: &[f64]) -> f64 {
    let f = at(v);
    e.terms()
        .map(|(c, m, k)| Expr::from_parts(c.clone(), m.clone(), k.clone()).eval(&f).abs())
        .sum::<f64>()
}

fn close(a: f64, b: f64, tol: f64, scale: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + scale + a.abs().max(b.abs()))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn canonical_form_evaluates_like_the_tree(t in tree(), v in point()) {
        let e = t.expr();
        let (direct, canonical) = (t.value(&v), e.eval(&at(&v)));
        prop_assert!(close(direct, canonical, 1e-9, magnitude(&e, &v)), "{direct} vs {canonical} for {e}");
    }

    #[test]
    fn ring_laws_hold_structurally(a in tree(), b in tree(), c in tree()) {
        let (a, b, c) = (a.expr(), b.expr(), c.expr());
        prop_assert!((&a - &a).is_zero());
        prop_assert_eq!(&a * &b, &b * &a);
        prop_assert_eq!(&a * &(&b + &c), &a * &b + &a * &c);
        prop_assert_eq!(&(&a * &b) * &c, &a * &(&b * &c));
        prop_assert_eq!(&(&a + &b) + &c, &a + &(&b + &c));
    }

    #[test]
    fn diff_agrees_with_central_differences(t in tree(), v in point(), i in 0..NSYM) {
        let e = t.expr();
        let d = e.diff(Symbol(i));
        let h = 1e-5;
        let shifted = |delta: f64| {
            let mut w = v.clone();
            w[i as usize] += delta;
            e.eval(&at(&w))
        };
        let numeric = (shifted(h) - shifted(-h)) / (2.0 * h);
        let exact = d.eval(&at(&v));
        let scale = magnitude(&d, &v) + magnitude(&e, &v);
        prop_assert!(close(numeric, exact, 1e-5, scale), "{numeric} vs {exact} for d/ds{i} {e}");
    }

    #[test]
    fn subs_agrees_with_evaluation(t in tree(), s in tree(), v in point()) {
        // x0 := s, evaluated at v, against the tree evaluated with x0 = s(v).
        let e = t.expr();
        let sub = s.expr();
        let substituted = e.subs(&BTreeMap::from([(Symbol(0), sub.clone())]));
        let mut w = v.clone();
        w[0] = s.value(&v);
        let (direct, canonical) = (t.value(&w), substituted.eval(&at(&v)));
        let scale = magnitude(&substituted, &v) + magnitude(&e, &w);
        prop_assert!(close(direct, canonical, 1e-9, scale), "{direct} vs {canonical}");
    }

    #[test]
    fn subs_commutes_with_diff_when_constant_in_the_variable(t in tree(), s in tree()) {
        // Substitute x1 := s(x1, x2) with x0 removed from s: d/dx0 commutes with it.
        let zero_x0 = BTreeMap::from([(Symbol(0), Expr::symbol(Symbol(2)) + Expr::integer(1))]);
        let sub = s.expr().subs(&zero_x0);
        let map = BTreeMap::from([(Symbol(1), sub)]);
        let e = t.expr();
        prop_assert_eq!(e.subs(&map).diff(Symbol(0)), e.diff(Symbol(0)).subs(&map));
    }
}

/// `sin(sum)` / `cos(sum)` rebuilt from the addition theorems down to sines and cosines of single
/// symbols and of 1: a structurally different route to the same function.
fn expanded_sin_cos(k: &[i64], c: i64) -> (Expr, Expr) {
    // Summands of unit size: each k_i x_i as |k_i| copies of ±x_i, and c as |c| copies of ±1.
    let mut units: Vec<Expr> = Vec::new();
    for (i, ki) in k.iter().enumerate() {
        let x = Expr::symbol(Symbol(i as u32));
        let u = if *ki < 0 { x.neg() } else { x };
        units.extend(std::iter::repeat_n(u, ki.unsigned_abs() as usize));
    }
    let one = if c < 0 { Expr::integer(-1) } else { Expr::one() };
    units.extend(std::iter::repeat_n(one, c.unsigned_abs() as usize));
    // sin(u + rest) = sin u cos rest + cos u sin rest, cos(u + rest) = cos u cos rest - sin u sin rest.
    units.iter().fold((Expr::zero(), Expr::one()), |(s, co), u| {
        let (su, cu) = (u.sin(), u.cos());
        (&su * &co + &cu * &s, &cu * &co - &su * &s)
    })
}

#[derive(Clone, Debug)]
enum Alg {
    Sym(u32),
    Int(i64),
    SqrtSym(u32),
    InvSym(u32),
    /// 1 / (x_i + x_j + 1)
    InvSum(u32, u32),
    /// sqrt(x_i + 2 x_j + 1)
    SqrtSum(u32, u32),
    Exp(u32),
    Ln(u32),
    /// tan(x_i / 4)
    Tan(u32),
    Sin(Box<Alg>),
    Add(Box<Alg>, Box<Alg>),
    Sub(Box<Alg>, Box<Alg>),
    Mul(Box<Alg>, Box<Alg>),
    Powi(Box<Alg>, i32),
    /// a / (x_i^2 + 1)
    DivPositive(Box<Alg>, u32),
}

impl Alg {
    fn expr(&self) -> Expr {
        let s = |i: &u32| Expr::symbol(Symbol(*i));
        match self {
            Alg::Sym(i) => s(i),
            Alg::Int(n) => Expr::integer(*n),
            Alg::SqrtSym(i) => s(i).sqrt().unwrap(),
            Alg::InvSym(i) => s(i).powi(-1).unwrap(),
            Alg::InvSum(i, j) => (s(i) + s(j) + Expr::one()).powi(-1).unwrap(),
            Alg::SqrtSum(i, j) => (s(i) + Expr::integer(2) * s(j) + Expr::one()).sqrt().unwrap(),
            Alg::Exp(i) => s(i).exp(),
            Alg::Ln(i) => s(i).ln().unwrap(),
            Alg::Tan(i) => s(i).scale(&crate::symbolic::Rational::new(1.into(), 4.into())).tan(),
            Alg::Sin(a) => a.expr().sin(),
            Alg::Add(a, b) => a.expr() + b.expr(),
            Alg::Sub(a, b) => a.expr() - b.expr(),
            Alg::Mul(a, b) => a.expr() * b.expr(),
            Alg::Powi(a, n) => a.expr().powi(*n).unwrap(),
            Alg::DivPositive(a, i) => a.expr().div(&(s(i) * s(i) + Expr::one())).unwrap(),
        }
    }

    fn value(&self, v: &[f64]) -> f64 {
        let s = |i: &u32| v[*i as usize];
        match self {
            Alg::Sym(i) => s(i),
            Alg::Int(n) => *n as f64,
            Alg::SqrtSym(i) => s(i).sqrt(),
            Alg::InvSym(i) => 1.0 / s(i),
            Alg::InvSum(i, j) => 1.0 / (s(i) + s(j) + 1.0),
            Alg::SqrtSum(i, j) => (s(i) + 2.0 * s(j) + 1.0).sqrt(),
            Alg::Exp(i) => s(i).exp(),
            Alg::Ln(i) => s(i).ln(),
            Alg::Tan(i) => (s(i) / 4.0).tan(),
            Alg::Sin(a) => a.value(v).sin(),
            Alg::Add(a, b) => a.value(v) + b.value(v),
            Alg::Sub(a, b) => a.value(v) - b.value(v),
            Alg::Mul(a, b) => a.value(v) * b.value(v),
            Alg::Powi(a, n) => a.value(v).powi(*n),
            Alg::DivPositive(a, i) => a.value(v) / (s(i) * s(i) + 1.0),
        }
    }
}

fn alg() -> impl Strategy<Value = Alg> {
    let sym = || 0..NSYM;
    let leaf = prop_oneof![
        sym().prop_map(Alg::Sym),
        (-3i64..=3).prop_map(Alg::Int),
        sym().prop_map(Alg::SqrtSym),
        sym().prop_map(Alg::InvSym),
        (sym(), sym()).prop_map(|(i, j)| Alg::InvSum(i, j)),
        (sym(), sym()).prop_map(|(i, j)| Alg::SqrtSum(i, j)),
        sym().prop_map(Alg::Exp),
        sym().prop_map(Alg::Ln),
        sym().prop_map(Alg::Tan),
    ];
    leaf.prop_recursive(4, 20, 2, |inner| {
        prop_oneof![
            3 => (inner.clone(), inner.clone()).prop_map(|(a, b)| Alg::Add(Box::new(a), Box::new(b))),
            2 => (inner.clone(), inner.clone()).prop_map(|(a, b)| Alg::Sub(Box::new(a), Box::new(b))),
            4 => (inner.clone(), inner.clone()).prop_map(|(a, b)| Alg::Mul(Box::new(a), Box::new(b))),
            1 => (inner.clone(), 0i32..=3).prop_map(|(a, n)| Alg::Powi(Box::new(a), n)),
            1 => inner.clone().prop_map(|a| Alg::Sin(Box::new(a))),
            1 => (inner, 0..NSYM).prop_map(|(a, i)| Alg::DivPositive(Box::new(a), i)),
        ]
    })
}

fn positive_point() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(0.5f64..2.0, NSYM as usize)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn kernels_equal_their_addition_theorem_expansion(
        k in prop::collection::vec(-2i64..=2, NSYM as usize),
        c in -2i64..=2,
    ) {
        let arg = linear(&k, c);
        let (s, co) = expanded_sin_cos(&k, c);
        prop_assert_eq!(arg.sin(), s);
        prop_assert_eq!(arg.cos(), co);
    }

    #[test]
    fn algebraic_canonical_form_evaluates_like_the_tree(t in alg(), v in positive_point()) {
        let e = t.expr();
        let (direct, canonical) = (t.value(&v), e.eval(&at(&v)));
        prop_assert!(close(direct, canonical, 1e-9, magnitude(&e, &v)), "{direct} vs {canonical} for {e}");
    }

    #[test]
    fn algebraic_diff_agrees_with_central_differences(t in alg(), v in positive_point(), i in 0..NSYM) {
        let e = t.expr();
        let d = e.diff(Symbol(i));
        let h = 1e-5;
        let shifted = |delta: f64| {
            let mut w = v.clone();
            w[i as usize] += delta;
            t.value(&w)
        };
        let numeric = (shifted(h) - shifted(-h)) / (2.0 * h);
        let exact = d.eval(&at(&v));
        let scale = magnitude(&d, &v) + magnitude(&e, &v);
        prop_assert!(close(numeric, exact, 1e-5, scale), "{numeric} vs {exact} for d/ds{i} {e}");
    }
}

/// `s0`, `s1`, ... back to their symbols, as [`Expr`]'s `Display` names them.
fn default_symbol(name: &str) -> Option<Symbol> {
    name.strip_prefix('s')?.parse().ok().map(Symbol)
}

/// The collected form, with the symbols below `params` as parameters, reassembles and reads back
/// to the expression itself (and so does the plain printing, the reference it is measured by).
fn collected_is_exact(e: &Expr, params: u32) -> Result<(), TestCaseError> {
    let c = e.collect(&|s: Symbol| s.0 < params);
    prop_assert_eq!(&c.to_expr(), e);
    let text = c.display(&|s: Symbol| format!("s{}", s.0));
    let back = Expr::parse(&text, &default_symbol).map_err(TestCaseError::fail)?;
    prop_assert_eq!(&back, e, "collected: {}", text);
    let plain = Expr::parse(&e.to_string(), &default_symbol).map_err(TestCaseError::fail)?;
    prop_assert_eq!(&plain, e);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn collected_printing_is_exact(t in tree(), params in 0..=NSYM) {
        collected_is_exact(&t.expr(), params)?;
    }

    #[test]
    fn collected_printing_is_exact_on_algebraic_expressions(t in alg(), params in 0..=NSYM) {
        collected_is_exact(&t.expr(), params)?;
    }
}

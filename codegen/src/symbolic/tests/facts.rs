//! One-line algebraic facts, each a test (in the style of egg's rewrite tests).

use std::collections::BTreeMap;

use crate::symbolic::{Atom, Expr, Rational, Symbol, SymbolicError, Trig};

const X: Symbol = Symbol(0);
const Y: Symbol = Symbol(1);
const A: Symbol = Symbol(2);
const B: Symbol = Symbol(3);
const TH1: Symbol = Symbol(4);
const TH2: Symbol = Symbol(5);
const DELTA: Symbol = Symbol(6);
const Z: Symbol = Symbol(7);

fn x() -> Expr {
    Expr::symbol(X)
}
fn y() -> Expr {
    Expr::symbol(Y)
}
fn a() -> Expr {
    Expr::symbol(A)
}
fn b() -> Expr {
    Expr::symbol(B)
}
fn z() -> Expr {
    Expr::symbol(Z)
}
fn n(v: i64) -> Expr {
    Expr::integer(v)
}
fn q(num: i64, den: i64) -> Rational {
    Rational::new(num.into(), den.into())
}
fn frac(num: i64, den: i64) -> Expr {
    Expr::constant(q(num, den))
}
fn sq(e: &Expr) -> Expr {
    e * e
}
fn sqrt(e: &Expr) -> Expr {
    e.sqrt().unwrap()
}
fn subs1(e: &Expr, s: Symbol, v: Expr) -> Expr {
    e.subs(&BTreeMap::from([(s, v)]))
}

macro_rules! facts {
    ($($name:ident : $lhs:expr => $rhs:expr;)*) => {
        $(
            #[test]
            fn $name() {
                assert_eq!($lhs, $rhs);
            }
        )*
    };
}

facts! {
    // --- trigonometric identities are structural equalities in the Fourier form
    pythagoras: sq(&x().sin()) + sq(&x().cos()) => Expr::one();
    double_angle_sin: (n(2) * x()).sin() => n(2) * x().sin() * x().cos();
    double_angle_cos: (n(2) * x()).cos() => sq(&x().cos()) - sq(&x().sin());
    cos_of_sum: (a() + b()).cos() => a().cos() * b().cos() - a().sin() * b().sin();
    sin_of_sum: (a() + b()).sin() => a().sin() * b().cos() + a().cos() * b().sin();
    sin_of_difference: (a() - b()).sin() => a().sin() * b().cos() - a().cos() * b().sin();
    cos_of_difference: (a() - b()).cos() => a().cos() * b().cos() + a().sin() * b().sin();
    cos_is_even: x().neg().cos() => x().cos();
    sin_is_odd: x().neg().sin() => x().sin().neg();
    sin_odd_in_leading_term: (y() - x()).sin() => (x() - y()).sin().neg();
    sin_zero: Expr::zero().sin() => Expr::zero();
    cos_zero: Expr::zero().cos() => Expr::one();
    sin_cubed: x().sin().powi(3).unwrap() => (n(3) * x().sin() - (n(3) * x()).sin()).scale(&q(1, 4));
    cos_squared: x().cos().powi(2).unwrap() => (n(1) + (n(2) * x()).cos()).scale(&q(1, 2));
    sin_cos_product: x().sin() * x().cos() => (n(2) * x()).sin().scale(&q(1, 2));
    constant_phase_folds: x().cos() * n(1).cos() - x().sin() * n(1).sin() => (x() + n(1)).cos();
    cos_of_constant_is_a_kernel: n(1).cos().as_constant() => None;
    angle_sum_stays_one_kernel: (Expr::symbol(TH1) + Expr::symbol(DELTA)).sin().len() => 1;
    nested_sin_is_a_kernel: x().sin().sin().terms().next().map(|(_, _, k)| k.clone())
        => Some(Trig::Sin(x().sin()));

    // --- polynomial arithmetic
    square_of_sum: (a() + b()).powi(2).unwrap() => a() * a() + n(2) * a() * b() + b() * b();
    difference_of_squares: (a() + b()) * (a() - b()) => sq(&a()) - sq(&b());
    self_cancels: (x() * y().sin() + n(3)) - (x() * y().sin() + n(3)) => Expr::zero();
    powi_zero: (x() + y()).powi(0).unwrap() => Expr::one();
    laurent_cancel: x().powi(-1).unwrap() * x() => Expr::one();
    laurent_power: (n(2) * x() * y().powi(2).unwrap()).powi(-2).unwrap()
        => x().powi(-2).unwrap() * y().powi(-4).unwrap() * frac(1, 4);
    divide_by_monomial: (x() * x() * y()).div(&(x() * y() * y() * y())).unwrap()
        => x() * y().powi(-2).unwrap();
    divide_by_constant: x().div(&n(4)).unwrap() => x().scale(&q(1, 4));
    divide_by_sum_is_an_atom: x().div(&(x() + y())).unwrap() => x() * (x() + y()).powi(-1).unwrap();
    sum_base_is_normalised: (n(2) * x() + n(2) * y()).powi(-1).unwrap()
        => (x() + y()).powi(-1).unwrap().scale(&q(1, 2));
    negative_sum_base_is_normalised: (x().neg() - y()).powi(-1).unwrap()
        => (x() + y()).powi(-1).unwrap().neg();
    inverse_powers_combine: (x() + y()).powi(-1).unwrap() * (x() + y()).powi(-2).unwrap()
        => (x() + y()).powi(-3).unwrap();
    inverse_of_inverse: (x() + y()).powi(-1).unwrap().powi(-1).unwrap() => x() + y();

    // --- fractional powers
    sqrt_squared: sq(&sqrt(&x())) => x();
    sqrt_cubed: sqrt(&x()) * sqrt(&x()) * sqrt(&x()) => x() * sqrt(&x());
    three_halves: x().pow(&frac(3, 2)).unwrap() => x() * sqrt(&x());
    minus_one_half: x().pow(&frac(-1, 2)).unwrap() * x() => sqrt(&x());
    // sqrt(x) sqrt(y) is undefined where x, y < 0 and sqrt(x y) is not: the product stays whole.
    sqrt_of_product_squared: sq(&sqrt(&(x() * y()))) => x() * y();
    sqrt_of_square: sqrt(&(n(4) * x() * x())) => n(2) * x().abs();
    fourth_root_of_fourth_power: (x() * x() * x() * x()).pow(&frac(1, 4)).unwrap() => x().abs();
    three_halves_of_square: (x() * x()).pow(&frac(3, 2)).unwrap() => x() * x() * x().abs();
    cube_root_of_cube: (x() * x() * x()).pow(&frac(1, 3)).unwrap() => x();
    sqrt_of_inverse_square_of_sum: (x() + y()).powi(-2).unwrap().sqrt().unwrap() => (x() + y()).abs().powi(-1).unwrap();
    abs_squared: sq(&x().abs()) => x() * x();
    abs_cubed: x().abs().powi(3).unwrap() => x() * x() * x().abs();
    abs_times_inverse: x().abs() * x().abs().powi(-1).unwrap() => Expr::one();
    abs_of_scaled_negative: (n(-2) * x()).abs() => n(2) * x().abs();
    abs_of_square: (x() * x()).abs() => x() * x();
    abs_of_abs: x().abs().abs() => x().abs();
    abs_derivative: x().abs().diff(X) => x() * x().abs().powi(-1).unwrap();
    abs_of_constant: n(-3).abs() => n(3);
    sin_of_half_pi: (Expr::pi() * frac(1, 2)).sin() => Expr::one();
    cos_of_pi: Expr::pi().cos() => n(-1);
    sin_of_two_pi: (Expr::pi() * n(2)).sin() => Expr::zero();
    sin_shifted_by_pi: (x() + Expr::pi()).sin() => x().sin().neg();
    cos_shifted_by_half_pi: (x() + Expr::pi() * frac(1, 2)).cos() => x().sin().neg();
    sin_shifted_by_five_half_pi: (x() + Expr::pi() * frac(5, 2)).sin() => x().cos();
    cos_shifted_back_by_half_pi: (x() - Expr::pi() * frac(1, 2)).cos() => x().sin();
    pi_thirds_reduced_mod_two_pi: (x() + Expr::pi() * frac(7, 3)).cos() => (x() + Expr::pi() * frac(1, 3)).cos();
    pi_in_negative_position: (Expr::pi() * frac(-1, 3)).sin() => (Expr::pi() * frac(5, 3)).sin();
    pi_derivative_free: (x() * Expr::pi()).diff(X) => Expr::pi();
    sqrt_of_sum_squared: sq(&sqrt(&(x() + y()))) => x() + y();
    sqrt_of_sum_cancels: sqrt(&(x() + y())) * (x() + y()).pow(&frac(-1, 2)).unwrap() => Expr::one();
    sqrt_of_scaled_sum: sqrt(&(n(4) * x() + n(4) * y())) => n(2) * sqrt(&(x() + y()));
    sqrt_of_negative_symbol_squared: sq(&sqrt(&x().neg())) => x().neg();
    cube_root_of_minus_eight: n(-8).pow(&frac(1, 3)).unwrap() => n(-2);
    sqrt_two_squared: sq(&sqrt(&n(2))) => n(2);
    sqrt_eight: sqrt(&n(8)) => n(2) * sqrt(&n(2));
    sqrt_half: sqrt(&frac(1, 2)) => sqrt(&n(2)).scale(&q(1, 2));

    // --- opaque functions
    exp_zero: Expr::zero().exp() => Expr::one();
    ln_one: Expr::one().ln().unwrap() => Expr::zero();
    exp_ln: x().ln().unwrap().exp() => x();
    ln_exp: x().exp().ln().unwrap() => x();
    tan_is_odd: x().neg().tan() => x().tan().neg();
    tan_zero: Expr::zero().tan() => Expr::zero();

    // --- substitution
    relative_angle: subs1(&(Expr::symbol(TH2) - Expr::symbol(TH1)).cos(), TH2,
        Expr::symbol(DELTA) + Expr::symbol(TH1)) => Expr::symbol(DELTA).cos();
    subs_is_simultaneous: (x() - y()).subs(&BTreeMap::from([(X, y()), (Y, x())])) => y() - x();
    subs_inside_atoms: subs1(&(x() + y()).powi(-1).unwrap().exp(), Y, x()) => (n(2) * x()).powi(-1).unwrap().exp();
    subs_recombines_powers: subs1(&(sqrt(&x()) * sqrt(&y())), Y, x()) => x();
    subs_zero_sin: subs1(&(x() - y()).sin(), Y, x()) => Expr::zero();

    // --- differentiation
    d_constant: n(5).diff(X) => Expr::zero();
    d_other_symbol: (y() * y().sin()).diff(X) => Expr::zero();
    d_power: x().powi(3).unwrap().diff(X) => n(3) * x() * x();
    d_inverse_square: x().powi(-2).unwrap().diff(X) => n(-2) * x().powi(-3).unwrap();
    d_product: (x() * x().sin()).diff(X) => x().sin() + x() * x().cos();
    d_sin_chain: (x() * x()).sin().diff(X) => n(2) * x() * (x() * x()).cos();
    d_cos_chain: (n(3) * x()).cos().diff(X) => n(-3) * (n(3) * x()).sin();
    d_cos_negative_position: (y() - x()).cos().diff(X) => (x() - y()).sin().neg();
    d_exp_chain: (x() * x()).exp().diff(X) => n(2) * x() * (x() * x()).exp();
    d_ln_chain: (x() * x() + n(1)).ln().unwrap().diff(X) => n(2) * x() * (x() * x() + n(1)).powi(-1).unwrap();
    d_ln_symbol: x().ln().unwrap().diff(X) => x().powi(-1).unwrap();
    d_tan: x().tan().diff(X) => n(1) + sq(&x().tan());
    d_tan_chain: (n(2) * x()).tan().diff(X) => n(2) + n(2) * sq(&(n(2) * x()).tan());
    d_sqrt: sqrt(&x()).diff(X) => x().powi(-1).unwrap() * sqrt(&x()) * frac(1, 2);
    d_sqrt_of_sum: sqrt(&(x() * x() + n(1))).diff(X) => x() * (x() * x() + n(1)).pow(&frac(-1, 2)).unwrap();
    d_inverse_sum: (x() + y()).powi(-1).unwrap().diff(X) => (x() + y()).powi(-2).unwrap().neg();
    d_nested_sin: x().sin().sin().diff(X) => x().sin().cos() * x().cos();

    // --- errors instead of panics
    divide_by_zero: x().div(&Expr::zero()) => Err(SymbolicError::DivisionByZero);
    negative_power_of_zero: Expr::zero().powi(-1) => Err(SymbolicError::DivisionByZero);
    negative_fractional_power_of_zero: Expr::zero().pow(&frac(-1, 2)) => Err(SymbolicError::DivisionByZero);
    sqrt_of_zero: Expr::zero().sqrt() => Ok(Expr::zero());
    ln_of_zero: Expr::zero().ln() => Err(SymbolicError::LogOfNonPositive);
    ln_of_negative: n(-2).ln() => Err(SymbolicError::LogOfNonPositive);
    sqrt_of_negative_constant: n(-2).sqrt() => Err(SymbolicError::FractionalPowerOfNegative);
    symbolic_exponent: x().pow(&y()) => Err(SymbolicError::NonRationalExponent);
    exponent_overflow: x().powi(i32::MAX).unwrap().powi(2) => Err(SymbolicError::ExponentOverflow);
    huge_constant_power: n(3).powi(i32::MAX) => Err(SymbolicError::ExponentOverflow);
    huge_constant_root_power: n(3).pow(&frac(i32::MAX as i64, 2)) => Err(SymbolicError::ExponentOverflow);
    unit_constant_power: n(-1).powi(i32::MAX) => Ok(n(-1));
    subs_into_denominator: x().powi(-1).unwrap().try_subs(&BTreeMap::from([(X, Expr::zero())]))
        => Err(SymbolicError::DivisionByZero);
    subs_into_sum_denominator: (x() - y()).powi(-1).unwrap().try_subs(&BTreeMap::from([(X, y())]))
        => Err(SymbolicError::DivisionByZero);
    subs_into_ln: x().ln().unwrap().try_subs(&BTreeMap::from([(X, n(-1))]))
        => Err(SymbolicError::LogOfNonPositive);
    subs_into_denominator_is_total: subs1(&x().powi(-1).unwrap(), X, Expr::zero()).eval(&|_| 0.0).is_infinite() => true;
    divide_by_zero_expression: x().div(&(y() - y())) => Err(SymbolicError::DivisionByZero);

    // --- queries
    depends_inside_atoms: (x() + y()).powi(-1).unwrap().depends_on(Y) => true;
    depends_inside_kernels: (x() * y().sin()).depends_on(Y) => true;
    free_symbols: (x() * (y() + z()).cos() + a().exp()).free_symbols().into_iter().collect::<Vec<_>>()
        => vec![X, Y, A, Z];
    as_constant_zero: Expr::zero().as_constant() => Some(q(0, 1));
    as_constant: frac(3, 7).as_constant() => Some(q(3, 7));
    as_symbol: y().as_symbol() => Some(Y);
    monomial_exponent: (x() * x() * y()).terms().next().map(|(_, m, _)| m.exponent_of(X)) => Some(2);
    leading_position_is_first_term: (x() - y()).terms().next().map(|(c, m, _)| (c.clone(), m.factors()[0].0.clone()))
        => Some((q(1, 1), Atom::Symbol(X)));

    // --- printing
    display_polynomial: format!("{}", (x() - n(2) * y()).powi(2).unwrap())
        => "-4*s0*s1 + s0^2 + 4*s1^2";
    display_fourier: format!("{}", (x() - y()).cos().scale(&q(-1, 2)) + n(3))
        => "3 - 1/2*cos(s0 - s1)";
    display_atoms: format!("{}", sqrt(&x()) * (x() + y()).powi(-1).unwrap() * x().tan())
        => "sqrt(s0)*(s0 + s1)^(-1)*tan(s0)";
    display_names: format!("{}", (Expr::symbol(TH1) * Expr::symbol(TH2).sin()).display(&|s| match s {
        TH1 => "theta1".to_string(), _ => format!("q{}", s.0) })) => "theta1*sin(q5)";
    display_zero: format!("{}", Expr::zero()) => "0";
}

#[test]
fn coefficient_split_gives_the_quadratic_form() {
    // T = 1/2 (v1^2 + 2 cos(q) v1 v2 + v2^2) + v1 sin(q)
    let (v1, v2, qq) = (x(), y(), a());
    let t = (sq(&v1) + n(2) * qq.cos() * &v1 * &v2 + sq(&v2)).scale(&q(1, 2)) + &v1 * qq.sin();
    let split = t.coefficient_split(&|s| s == X || s == Y);
    assert_eq!(split.len(), 4);
    let rebuilt = Expr::sum(split.iter().map(|(m, c)| m.to_expr() * c));
    assert_eq!(rebuilt, t);
    let v1v2 = (&v1 * &v2).terms().next().map(|(_, m, _)| m.clone()).unwrap();
    assert_eq!(split.get(&v1v2), Some(&qq.cos()));
}

#[test]
fn subs_then_diff_commutes_with_diff_then_subs() {
    // The substitution y := z^2 + 1 does not involve x, so d/dx commutes with it.
    let e = (x() * y()).sin() * y().exp()
        + x() * x() * y()
        + (x() + y()).powi(-1).unwrap()
        + sqrt(&(x() * y())) * (y() - x()).cos();
    let map = BTreeMap::from([(Y, z() * z() + n(1))]);
    assert_eq!(e.subs(&map).diff(X), e.diff(X).subs(&map));
}

#[test]
fn from_parts_rebuilds_every_term() {
    let e = (x() + y().sin()).powi(3).unwrap() * sqrt(&(x() + n(2))) - x().tan();
    let rebuilt = Expr::sum(
        e.terms()
            .map(|(c, m, k)| Expr::from_parts(c.clone(), m.clone(), k.clone())),
    );
    assert_eq!(rebuilt, e);
}

#[test]
fn hand_built_atoms_and_kernels_are_renormalised() {
    assert_eq!(Trig::Sin(x().neg()).to_expr(), x().sin().neg());
    assert_eq!(Atom::Pow(x(), q(2, 1)).to_expr(), x() * x());
    assert_eq!(
        Atom::Pow(Expr::zero(), q(-1, 1)).to_expr().eval(&|_| 1.0),
        f64::INFINITY
    );
}

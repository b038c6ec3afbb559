//! The collected form on hand-written cases: what it groups, what it factors out, and that a
//! constant prints as a constant.

use crate::symbolic::{Expr, Symbol};

/// Parameters first, then states (the order of a derivation's symbol table).
const NAMES: [&str; 12] = ["L1", "L2", "m3", "m4", "eps", "alpha", "I1", "I2", "u", "w", "d", "t"];
const PARAMS: u32 = 8;

fn symbol(name: &str) -> Option<Symbol> {
    NAMES.iter().position(|n| *n == name).map(|i| Symbol(i as u32))
}

fn name(s: Symbol) -> String {
    NAMES[s.0 as usize].to_string()
}

/// The collected printing of `text` with the first `PARAMS` names as parameters; checks that it
/// reads back to the same canonical expression.
fn collected(text: &str) -> String {
    let e = Expr::parse(text, &symbol).unwrap();
    let printed = e.collect(&|s: Symbol| s.0 < PARAMS).display(&name);
    assert_eq!(Expr::parse(&printed, &symbol).unwrap(), e, "{printed}");
    printed
}

#[test]
fn repeated_parameter_products_are_factored_out_of_a_kernel() {
    assert_eq!(
        collected("L1*L2*m3*cos(d) + L1*L2*m4*cos(d) + 2*L1*L2*m4*cos(d)"),
        "L1*L2*(m3 + 3*m4)*cos(d)"
    );
}

#[test]
fn a_constant_prints_as_a_constant() {
    assert_eq!(
        collected("I1*(sin(d)^2 + cos(d)^2) + I2*(sin(2*d) - 2*sin(d)*cos(d))"),
        "I1"
    );
    assert_eq!(collected("m3 + m4"), "m3 + m4");
    assert_eq!(collected("3/2"), "3/2");
    assert_eq!(collected("u - u"), "0");
}

#[test]
fn rational_content_comes_out_only_where_it_shortens() {
    assert_eq!(collected("1/2*m3*u + 1/2*m4*u"), "1/2*(m3 + m4)*u");
    assert_eq!(collected("1/4*m3*u + m4*u"), "(1/4*m3 + m4)*u");
    assert_eq!(collected("-2*m3*u - 4*m4*u"), "-2*(m3 + 2*m4)*u");
}

#[test]
fn perfect_squares_are_recognised() {
    assert_eq!(
        collected("-sin(d) + 2*eps*sin(d) - eps^2*sin(d)"),
        "-(1 - eps)^2*sin(d)"
    );
    assert_eq!(collected("(L1 + 2*L2)^2*u^2"), "(L1 + 2*L2)^2*u^2");
    assert_eq!(collected("(1 + eps - eps^2)*u"), "(1 + eps - eps^2)*u");
}

#[test]
fn products_of_two_sums_are_recognised() {
    assert_eq!(collected("(L1 + L2)*(m3 + m4)*u"), "(L1 + L2)*(m3 + m4)*u");
    assert_eq!(
        collected("-(L1 + 2*L2)*(m3 - eps + I1)*cos(d)"),
        "-(L1 + 2*L2)*(m3 - eps + I1)*cos(d)"
    );
    assert_eq!(collected("(L1^2 + L2*m3)*(eps + 1)"), "(L1^2 + L2*m3)*(1 + eps)");
    // Not a product.
    assert_eq!(
        collected("L1*m3 + L1*m4 + L2*m3 + 2*L2*m4"),
        "L1*(m3 + m4) + L2*(m3 + 2*m4)"
    );
}

#[test]
fn terms_are_grouped_by_state_monomial_then_by_kernel() {
    assert_eq!(
        collected("L1*u*w + L1*u*w*cos(d) + L2*u*w*cos(d) + m3*w^2"),
        "u*w*(L1 + (L1 + L2)*cos(d)) + m3*w^2"
    );
    // The majority sign of a group goes in front of it.
    assert_eq!(collected("-eps*u*w - m3*u*w*cos(d)"), "-u*w*(eps + m3*cos(d))");
}

#[test]
fn the_common_factor_of_a_state_monomial_with_several_kernels_comes_first() {
    // With the sign of the majority of the summands (kernels in canonical order, sines first).
    assert_eq!(
        collected("1/6*L1^2*m3*u^2 - 1/6*L1^2*m3*u^2*cos(d) - 1/6*L1^2*m4*u^2*sin(d)"),
        "-1/6*L1^2*u^2*(-m3 + m4*sin(d) + m3*cos(d))"
    );
    // Not a content that would leave most coefficients fractions or larger integers.
    assert_eq!(
        collected("1/16*m3*u + 1/32*m4*u*cos(d) + 1/8*I1*u*sin(d)"),
        "u*(1/16*m3 + 1/8*I1*sin(d) + 1/32*m4*cos(d))"
    );
}

#[test]
fn parameter_kernels_stay_in_the_coefficient_and_time_is_a_state() {
    assert_eq!(collected("m3*sin(alpha)*u + m4*u"), "(m3*sin(alpha) + m4)*u");
    assert_eq!(
        collected("L1*m3*sin(eps*t) + L1*m4*sin(eps*t)"),
        "L1*(m3 + m4)*sin(eps*t)"
    );
}

#[test]
fn the_outer_coefficient_is_split_by_its_most_frequent_factor() {
    assert_eq!(
        collected("L1^2*m3 + L1^2*m4 + 1/4*L1^2*I1 + I1 + I2 + L2^2*m4"),
        "L1^2*(m3 + m4 + 1/4*I1) + L2^2*m4 + I1 + I2"
    );
    // Not where a term would be left without a factor of its own.
    assert_eq!(collected("(1 + eps + eps^2)*u"), "(1 + eps + eps^2)*u");
    assert_eq!(collected("eps*u + eps*m3*u + L1*u"), "(L1 + m3*eps + eps)*u");
}

#[test]
fn the_printing_is_a_function_of_the_expression() {
    let a = collected("m3*cos(d) + L1*u + eps*u^2*sin(d) + I1");
    let b = collected("I1 + eps*sin(d)*u^2 + u*L1 + cos(d)*m3");
    assert_eq!(a, b);
}

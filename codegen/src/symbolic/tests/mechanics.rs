//! Mechanics-shaped cases: kinetic energies of chains built in different ways, the symmetry
//! "the first angle dropped out", and the timing of a stress case.

use std::collections::BTreeMap;
use std::time::Instant;

use crate::symbolic::{Expr, Rational, Symbol};

/// `d/dt f` for coordinates `q` with rates `qdot` (the chain rule; no explicit time).
fn time_derivative(f: &Expr, q: &[Symbol], qdot: &[Symbol]) -> Expr {
    Expr::sum(q.iter().zip(qdot).map(|(qi, vi)| f.diff(*qi) * Expr::symbol(*vi)))
}

fn half() -> Rational {
    Rational::new(1.into(), 2.into())
}

/// Angles and rates of an N-link chain: angles are symbols 0..n, rates n..2n.
fn chain_symbols(n: u32) -> (Vec<Symbol>, Vec<Symbol>) {
    ((0..n).map(Symbol).collect(), (n..2 * n).map(Symbol).collect())
}

/// Joint positions of a chain of unit links in relative angles: phi_k = theta_1 + ... + theta_k.
fn relative_chain_points(th: &[Symbol]) -> Vec<(Expr, Expr)> {
    let mut points = Vec::new();
    let (mut x, mut y, mut phi) = (Expr::zero(), Expr::zero(), Expr::zero());
    for t in th {
        phi = phi + Expr::symbol(*t);
        x = x + phi.cos();
        y = y + phi.sin();
        points.push((x.clone(), y.clone()));
    }
    points
}

fn squared_speed(p: &(Expr, Expr), q: &[Symbol], qdot: &[Symbol]) -> Expr {
    let vx = time_derivative(&p.0, q, qdot);
    let vy = time_derivative(&p.1, q, qdot);
    &vx * &vx + &vy * &vy
}

#[test]
fn cart_double_pendulum_energy_by_products_equals_by_hand() {
    // Cart at x, links l1, l2 at absolute angle th1 and relative angle th2.
    let s = |i| Expr::symbol(Symbol(i));
    let (x, th1, th2, xd, w1, w2, l1, l2, m) = (s(0), s(1), s(2), s(3), s(4), s(5), s(6), s(7), s(8));
    let q = [Symbol(0), Symbol(1), Symbol(2)];
    let qd = [Symbol(3), Symbol(4), Symbol(5)];
    let px = &x + &l1 * th1.cos() + &l2 * (&th1 + &th2).cos();
    let py = &l1 * th1.sin() + &l2 * (&th1 + &th2).sin();
    let by_products = squared_speed(&(px, py), &q, &qd).scale(&half()) * &m;

    // By hand: v^2 = xd^2 + l1^2 w1^2 + l2^2 (w1 + w2)^2 + 2 l1 l2 cos(th2) w1 (w1 + w2)
    //                - 2 xd (l1 sin(th1) w1 + l2 sin(th1 + th2) (w1 + w2)).
    let w12 = &w1 + &w2;
    let two = Expr::integer(2);
    let v2 = &xd * &xd + &l1 * &l1 * &w1 * &w1 + &l2 * &l2 * &w12 * &w12 + &two * &l1 * &l2 * th2.cos() * &w1 * &w12
        - &two * &xd * (&l1 * th1.sin() * &w1 + &l2 * (&th1 + &th2).sin() * &w12);
    let by_hand = v2.scale(&half()) * &m;
    assert_eq!(by_products, by_hand);
    // The kernel of the relative angle stays folded: no expansion of sin(th1 + th2).
    assert!(
        by_hand
            .terms()
            .all(|(_, _, k)| k.argument().is_none_or(|a| a.len() <= 2))
    );
}

#[test]
fn absolute_and_relative_angles_give_the_same_energy() {
    // Relative angles theta_k versus absolute angles phi_k = theta_1 + ... + theta_k, related by
    // substitution: the canonical forms agree.
    let n = 4;
    let (th, w) = chain_symbols(n);
    let abs: Vec<Symbol> = (2 * n..3 * n).map(Symbol).collect();
    let absd: Vec<Symbol> = (3 * n..4 * n).map(Symbol).collect();
    let relative = squared_speed(&relative_chain_points(&th)[n as usize - 1], &th, &w);
    let (mut x, mut y) = (Expr::zero(), Expr::zero());
    for p in &abs {
        x = x + Expr::symbol(*p).cos();
        y = y + Expr::symbol(*p).sin();
    }
    let absolute = squared_speed(&(x, y), &abs, &absd);
    let mut map = BTreeMap::new();
    let (mut phi, mut phid) = (Expr::zero(), Expr::zero());
    for k in 0..n as usize {
        phi = phi + Expr::symbol(th[k]);
        phid = phid + Expr::symbol(w[k]);
        map.insert(abs[k], phi.clone());
        map.insert(absd[k], phid.clone());
    }
    assert_eq!(absolute.subs(&map), relative);
    // Rotating the whole chain changes nothing: the first angle drops out.
    assert!(!relative.depends_on(th[0]));
    assert!(relative.diff(th[0]).is_zero());
}

#[test]
fn chain_energy_is_compact() {
    // In the Fourier form the tip speed of an N-link chain has O(N^2) kernels, not 2^N products.
    let n = 6;
    let (th, w) = chain_symbols(n);
    let v2 = squared_speed(&relative_chain_points(&th)[n as usize - 1], &th, &w);
    let kernels: std::collections::BTreeSet<_> = v2.terms().map(|(_, _, k)| k.clone()).collect();
    assert!(kernels.len() <= (n * n) as usize, "{} kernels", kernels.len());
    let values: Vec<f64> = (0..2 * n).map(|i| 0.3 + 0.1 * i as f64).collect();
    // Numeric cross-check of v^2 against the tip velocity computed directly.
    let (mut vx, mut vy, mut phi, mut phid) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..n as usize {
        phi += values[k];
        phid += values[n as usize + k];
        vx -= phi.sin() * phid;
        vy += phi.cos() * phid;
    }
    let exact = vx * vx + vy * vy;
    let got = v2.eval(&|s| values[s.0 as usize]);
    assert!((exact - got).abs() < 1e-9 * (1.0 + exact.abs()), "{exact} vs {got}");
}

/// Builds the tip speed squared of an n-link chain in relative angles, differentiates it once
/// with respect to every angle, and returns (terms of v^2, total terms of the derivatives).
fn chain_stress(n: u32) -> (usize, usize) {
    let (th, w) = chain_symbols(n);
    let v2 = squared_speed(&relative_chain_points(&th)[n as usize - 1], &th, &w);
    let derivative_terms = th.iter().map(|t| v2.diff(*t).len()).sum();
    (v2.len(), derivative_terms)
}

/// Full kinetic energy (unit point masses at every joint) and its Lagrangian pieces dT/dq and
/// d/dt dT/dw, the shape of the work the mechanics layer does.
fn chain_lagrangian_stress(n: u32) -> usize {
    let (th, w) = chain_symbols(n);
    let points = relative_chain_points(&th);
    let t = Expr::sum(points.iter().map(|p| squared_speed(p, &th, &w))).scale(&half());
    let mut total = t.len();
    for (qi, wi) in th.iter().zip(&w) {
        let p = t.diff(*wi);
        total += t.diff(*qi).len() + time_derivative(&p, &th, &w).len();
    }
    total
}

#[test]
fn stress_chain_timing() {
    for n in [2u32, 4, 8, 10] {
        let start = Instant::now();
        let (terms, dterms) = chain_stress(n);
        let elapsed = start.elapsed();
        eprintln!("tip speed^2, {n} links: {terms} terms, derivatives {dterms} terms, {elapsed:?}");
        assert!(terms > 0 && dterms > 0);
    }
    for n in [2u32, 4, 8] {
        let start = Instant::now();
        let total = chain_lagrangian_stress(n);
        eprintln!("T, dT/dq, d/dt dT/dw, {n} links: {total} terms, {:?}", start.elapsed());
    }
}

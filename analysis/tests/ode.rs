//! The public adapter of a plain ODE: its central differences against the analytic
//! derivatives of the same field, an orbit found through differences alone against the closed
//! form, and the errors of bad names.

mod common_periodic;

use common_periodic::{Duffing, Field, Oscillator, max_abs_diff, ode};
use sleigh_analysis::ode::{Ode, OdeError};
use sleigh_analysis::periodic::{OrbitOptions, find_orbit};
use sleigh_generated::Model;

/// The Duffing field of the tests with nothing but its right-hand side and energy.
fn duffing_by_differences(p: &[f64]) -> Ode {
    let params: Vec<(&str, f64)> = Duffing.params().iter().copied().zip(p.iter().copied()).collect();
    Ode::new("duffing", Duffing.states(), &params, |t, x, p, out| {
        Duffing.rhs(p, t, x, out)
    })
    .unwrap()
    .with_energy(|x, p| Duffing.energy(p, x))
    .with_forcing_frequency("Omega")
    .unwrap()
}

#[test]
fn differences_agree_with_the_analytic_derivatives() {
    let p = [0.1, 1.0, 1.0, 0.3, 0.6];
    let (fd, exact) = (duffing_by_differences(&p), ode(Duffing, &p));
    for (t, x) in [(0.0, [0.3, -0.2]), (1.7, [-1.4, 2.5]), (4.0, [12.0, -30.0])] {
        let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
        fd.jacobian(t, &x, &mut a);
        exact.jacobian(t, &x, &mut b);
        let scale = b.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        // eps^(2/3) ~ 4e-11 relative, times the size of the third derivative.
        assert!(max_abs_diff(&a, &b) < 1e-8 * scale, "df/dx {a:?} vs {b:?}");
        let (mut a, mut b) = ([0.0; 10], [0.0; 10]);
        fd.param_jacobian(t, &x, &mut a);
        exact.param_jacobian(t, &x, &mut b);
        let scale = b.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        assert!(max_abs_diff(&a, &b) < 1e-8 * scale, "df/dp {a:?} vs {b:?}");
        let mut rhs = [0.0; 2];
        fd.rhs(t, &x, &mut rhs);
        for k in 0..5 {
            let mut column = [0.0; 2];
            fd.param_derivative(t, &x, &rhs, k, &mut column);
            assert_eq!(column, [a[k], a[5 + k]], "column {k} of df/dp");
        }
        // The difference is of E itself: its error scales with the terms of grad E . f, which
        // cancel to the (much smaller) power far out on the cubic.
        let grad = [p[1] * x[0] + p[2] * x[0].powi(3), x[1]];
        let terms = (grad[0] * rhs[0]).abs() + (grad[1] * rhs[1]).abs();
        let (e, de) = (fd.power(t, &x), exact.power(t, &x));
        assert!((e - de).abs() < 1e-9 * terms.max(1.0), "power {e} vs {de}");
    }
}

#[test]
fn an_orbit_by_differences_is_the_closed_form() {
    let p = [0.3, 1.0, 0.7, 1.3];
    let params: Vec<(&str, f64)> = Oscillator.params().iter().copied().zip(p).collect();
    let model = Ode::new("oscillator", Oscillator.states(), &params, |t, x, p, out| {
        Oscillator.rhs(p, t, x, out)
    })
    .unwrap()
    .with_forcing_frequency("Omega")
    .unwrap();
    let orbit = find_orbit(&model, &[0.0, 0.0], &OrbitOptions::default()).unwrap();
    assert!(
        max_abs_diff(&orbit.state0, &Oscillator::orbit(&p)) < 1e-10,
        "{:?}",
        orbit.state0
    );
    let period = 2.0 * std::f64::consts::PI / p[3];
    for m in orbit.floquet.moduli() {
        assert!((m - (-p[0] * period / 2.0).exp()).abs() < 1e-9, "|mu| = {m}");
    }
    // No energy given: NaN, not a number that looks like one.
    assert!(model.energy(&orbit.state0).is_nan() && model.power(0.0, &orbit.state0).is_nan());
    // The split at t = 0: g + f is the right-hand side, and f vanishes at t = 0.
    let (mut g, mut f, mut rhs) = ([0.0; 2], [0.0; 2], [0.0; 2]);
    model.autonomous_force(&[0.4, 0.1], &mut g);
    model.forcing(0.9, &[0.4, 0.1], &mut f);
    model.rhs(0.9, &[0.4, 0.1], &mut rhs);
    assert!(max_abs_diff(&[g[0] + f[0], g[1] + f[1]], &rhs) < 1e-15);
    model.forcing(0.0, &[0.4, 0.1], &mut f);
    assert_eq!(f, [0.0, 0.0]);
}

#[test]
fn bad_names_are_errors_that_say_which() {
    let rhs = |_t: f64, _x: &[f64], _p: &[f64], _out: &mut [f64]| {};
    let err = |r: Result<Ode, OdeError>| r.err().expect("an error").to_string();
    assert_eq!(
        err(Ode::new("e", &[], &[], rhs)),
        "an ODE needs at least one state name"
    );
    let twice = err(Ode::new("e", &["x", "x"], &[], rhs));
    assert!(twice.contains("state name `x` is given twice"), "{twice}");
    let empty = err(Ode::new("e", &["x"], &[("", 1.0)], rhs));
    assert!(empty.contains("a parameter name is empty"), "{empty}");
    let unknown = err(Ode::new("e", &["x"], &[("a", 1.0)], rhs)
        .unwrap()
        .with_forcing_frequency("w"));
    assert!(
        unknown.contains("`w` is none of the parameters (they are: a)"),
        "{unknown}"
    );
}

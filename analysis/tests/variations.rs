//! The variational equations: monodromy against `exp(A T)`, against finite differences of the
//! (discrete) flow map, parameter sensitivities, and Liouville's formula.

mod common;

use common::{Kepler, Linear, Oscillator, VanDerPol, expm, max_abs, max_abs_diff};
use proptest::prelude::*;
use sleigh_analysis::integrate::{Integrator, Options};
use sleigh_generated::Model;

/// Central differences of the flow map `x0 -> x(t1)`, as a row-major `n x n` matrix.
fn fd_flow_jacobian<M: Model>(m: &M, t0: f64, x0: &[f64], t1: f64, opts: &Options, delta: f64) -> Vec<f64> {
    let n = x0.len();
    let mut integ = Integrator::for_model(m);
    let mut jac = vec![0.0; n * n];
    for j in 0..n {
        let mut xp = x0.to_vec();
        let mut xm = x0.to_vec();
        xp[j] += delta;
        xm[j] -= delta;
        let fp = integ.flow(m, t0, &xp, t1, opts).expect("perturbed flow");
        let fm = integ.flow(m, t0, &xm, t1, opts).expect("perturbed flow");
        for i in 0..n {
            jac[i * n + j] = (fp.x[i] - fm.x[i]) / (2.0 * delta);
        }
    }
    jac
}

/// Central differences of `p_k -> x(t1)`.
fn fd_param_derivative<M: Model>(
    m: &mut M,
    k: usize,
    t0: f64,
    x0: &[f64],
    t1: f64,
    opts: &Options,
    delta: f64,
) -> Vec<f64> {
    let p = m.params()[k];
    let mut integ = Integrator::for_model(m);
    m.set_param(k, p + delta);
    let fp = integ.flow(m, t0, x0, t1, opts).expect("perturbed flow");
    m.set_param(k, p - delta);
    let fm = integ.flow(m, t0, x0, t1, opts).expect("perturbed flow");
    m.set_param(k, p);
    fp.x.iter().zip(&fm.x).map(|(a, b)| (a - b) / (2.0 * delta)).collect()
}

#[test]
fn monodromy_of_a_linear_system_is_the_matrix_exponential() {
    // The forcing does not change the monodromy of a linear system.
    let model = Linear::general4();
    let mut integ = Integrator::for_model(&model);
    let x0 = [1.0, 0.5, -0.3, 0.1];
    for &t in &[1.0, 4.0, -3.0] {
        let run = integ
            .flow_with_variations(&model, 0.0, &x0, t, &Options::with_tol(1e-12, 1e-14), None)
            .expect("linear");
        let at: Vec<f64> = model.a.iter().map(|v| v * t).collect();
        let exact = expm(&at, 4);
        let err = max_abs_diff(&run.phi, &exact) / max_abs(&exact);
        eprintln!("T = {t}: relative monodromy error {err:.2e}, {:?}", run.stats);
        assert!(err < 1e-10, "T = {t}: relative error {err}");
    }
}

#[test]
fn variations_do_not_change_the_steps_or_the_state() {
    let model = VanDerPol::new(2.0, 0.8, 1.1);
    let mut integ = Integrator::for_model(&model);
    let opts = Options::default();
    let plain = integ.flow(&model, 0.0, &[1.0, 0.5], 12.0, &opts).expect("vdp");
    let var = integ
        .flow_with_variations(&model, 0.0, &[1.0, 0.5], 12.0, &opts, Some(2))
        .expect("vdp");
    assert_eq!(plain.x, var.x);
    assert_eq!(plain.stats.accepted_steps, var.stats.accepted_steps);
    assert_eq!(plain.stats.rejected_steps, var.stats.rejected_steps);
    assert_eq!(
        var.stats.jacobian_evals,
        var.stats.rhs_evals - 1,
        "all but the initial-step probe share the Jacobian"
    );
    assert_eq!(
        var.stats.param_derivative_evals, var.stats.jacobian_evals,
        "the parameter column comes with every stage Jacobian"
    );
}

#[test]
fn monodromy_is_the_exact_derivative_of_the_fixed_step_flow_map() {
    // On a fixed step sequence the discrete flow map is smooth, and Phi is its Jacobian: central
    // differences agree up to their own O(delta^2) and rounding errors.
    let model = VanDerPol::new(1.5, 0.6, 1.3);
    let x0 = [0.8, -0.4];
    let opts = Options::fixed(25); // coarse on purpose: the map is far from the exact flow
    let mut integ = Integrator::for_model(&model);
    let run = integ
        .flow_with_variations(&model, 0.0, &x0, 6.0, &opts, None)
        .expect("vdp");
    let exact_flow = integ
        .flow_with_variations(&model, 0.0, &x0, 6.0, &Options::with_tol(1e-13, 1e-15), None)
        .expect("vdp");
    let fd = fd_flow_jacobian(&model, 0.0, &x0, 6.0, &opts, 1e-5);
    let err = max_abs_diff(&run.phi, &fd) / max_abs(&fd);
    let discretisation = max_abs_diff(&run.phi, &exact_flow.phi) / max_abs(&fd);
    eprintln!("fixed steps: |Phi - FD| = {err:.2e}, |Phi - Phi_exact| = {discretisation:.2e}");
    assert!(err < 1e-9, "relative difference {err}");
    // The check is meaningful: the coarse map's Jacobian differs from the exact one by much more.
    assert!(discretisation > 100.0 * err);
}

#[test]
fn monodromy_matches_finite_differences_of_the_adaptive_flow() {
    let model = VanDerPol::new(1.0, 0.5, 0.9);
    let x0 = [2.0, 0.0];
    let opts = Options::with_tol(1e-12, 1e-14);
    let mut integ = Integrator::for_model(&model);
    let run = integ
        .flow_with_variations(&model, 0.0, &x0, 8.0, &opts, None)
        .expect("vdp");
    let fd = fd_flow_jacobian(&model, 0.0, &x0, 8.0, &opts, 1e-5);
    let err = max_abs_diff(&run.phi, &fd) / max_abs(&fd);
    eprintln!("adaptive steps: |Phi - FD| = {err:.2e}");
    assert!(err < 1e-7, "relative difference {err}");
}

#[test]
fn parameter_sensitivities_match_finite_differences() {
    let mut model = VanDerPol::new(1.2, 0.7, 1.4);
    let x0 = [0.5, 0.5];
    let mut integ = Integrator::for_model(&model);
    for k in 0..3 {
        // Fixed steps: exact derivative of the discrete map.
        let opts = Options::fixed(30);
        let run = integ
            .flow_with_variations(&model, 0.0, &x0, 5.0, &opts, Some(k))
            .expect("vdp");
        let s = run.dxdp.expect("requested");
        let fd = fd_param_derivative(&mut model, k, 0.0, &x0, 5.0, &opts, 1e-5);
        let err = max_abs_diff(&s, &fd) / max_abs(&fd);
        assert!(err < 1e-8, "parameter {k}, fixed steps: relative difference {err}");
        // Adaptive steps.
        let opts = Options::with_tol(1e-12, 1e-14);
        let run = integ
            .flow_with_variations(&model, 0.0, &x0, 5.0, &opts, Some(k))
            .expect("vdp");
        let s = run.dxdp.expect("requested");
        let fd = fd_param_derivative(&mut model, k, 0.0, &x0, 5.0, &opts, 1e-5);
        let err = max_abs_diff(&s, &fd) / max_abs(&fd);
        eprintln!("parameter {k}: dx/dp = {s:?}, adaptive |S - FD| = {err:.2e}");
        assert!(err < 1e-7, "parameter {k}, adaptive: relative difference {err}");
    }
}

#[test]
fn sensitivity_to_the_spring_constant_is_analytic() {
    // m q'' = -k q, q(0) = 1, v(0) = 0: q = cos(w t), w = sqrt(k/m), dw/dk = 1 / (2 sqrt(k m)).
    let (m, k, t) = (1.5, 6.0, 7.0);
    let model = Oscillator::new(m, k);
    let mut integ = Integrator::for_model(&model);
    let run = integ
        .flow_with_variations(&model, 0.0, &[1.0, 0.0], t, &Options::with_tol(1e-12, 1e-14), Some(1))
        .expect("oscillator");
    let w = (k / m).sqrt();
    let dw = 1.0 / (2.0 * (k * m).sqrt());
    let exact = [
        -t * (w * t).sin() * dw,
        -(w * t).sin() * dw - w * t * (w * t).cos() * dw,
    ];
    let s = run.dxdp.clone().expect("requested");
    assert!(max_abs_diff(&s, &exact) < 1e-10, "{s:?} vs {exact:?}");
    // Phi = [[cos, sin / w], [-w sin, cos]]
    let (c, sn) = ((w * t).cos(), (w * t).sin());
    assert!(max_abs_diff(&run.phi, &[c, sn / w, -w * sn, c]) < 1e-10);
    // A conservative linear system preserves volume: tr J = 0, det Phi = 1.
    assert_eq!(run.trace_integral, 0.0);
    assert!((run.det_phi() - 1.0).abs() < 1e-11);
}

#[test]
fn liouville_formula_holds_on_a_forced_van_der_pol_oscillator() {
    // The defect is an accuracy diagnostic: it scales with the tolerance (about 5e-11 at
    // rtol = 1e-12 for mu = 1 over t = 10, where det Phi = 2e-5) and is at the 1e-12 level for
    // moderately contracting runs.
    for &(mu, t1, bound) in &[(1.0, 2.0, 1e-12), (0.2, 10.0, 1e-12), (0.5, 10.0, 5e-12)] {
        let model = VanDerPol::new(mu, 0.5, 1.1);
        let mut integ = Integrator::for_model(&model);
        let run = integ
            .flow_with_variations(&model, 0.0, &[0.5, 1.0], t1, &Options::with_tol(1e-12, 1e-14), None)
            .expect("vdp");
        let det = common::det(&run.phi, 2);
        // Two eliminations agree to the conditioning of the determinant (|Phi|^2 eps / |det|).
        let cond = max_abs(&run.phi).powi(2) / det.abs();
        assert!((det - run.det_phi()).abs() <= 10.0 * f64::EPSILON * cond * det.abs());
        let defect = det / run.trace_integral.exp() - 1.0;
        eprintln!(
            "van der Pol mu = {mu}, t = {t1}: det Phi = {det:.6e}, exp(int tr J) = {:.6e}, relative defect {defect:.2e}",
            run.trace_integral.exp()
        );
        assert!(defect.abs() < bound, "Liouville defect {defect}");
        assert!((run.liouville_defect() - defect).abs() <= 10.0 * f64::EPSILON * cond);
        // The trace varies along the orbit, so this is not a constant-trace triviality.
        assert!(run.trace_integral.abs() > 0.1);
        let loose = integ
            .flow_with_variations(&model, 0.0, &[0.5, 1.0], t1, &Options::with_tol(1e-8, 1e-10), None)
            .expect("vdp");
        assert!(loose.liouville_defect().abs() > 10.0 * defect.abs());
    }
}

#[test]
fn kepler_flow_preserves_volume() {
    let model = Kepler::new(1.0);
    let mut integ = Integrator::for_model(&model);
    let x0 = Kepler::pericentre(0.5);
    let run = integ
        .flow_with_variations(
            &model,
            0.0,
            &x0,
            2.0 * std::f64::consts::TAU,
            &Options::with_tol(1e-12, 1e-14),
            Some(0),
        )
        .expect("kepler");
    assert_eq!(run.trace_integral, 0.0);
    assert!((run.det_phi() - 1.0).abs() < 1e-9, "det {}", run.det_phi());
}

#[test]
fn backward_monodromy_is_the_inverse_exponential() {
    let model = Linear::general4();
    let mut integ = Integrator::for_model(&model);
    let run = integ
        .flow_with_variations(&model, 2.0, &[0.0; 4], -1.0, &Options::with_tol(1e-12, 1e-14), Some(0))
        .expect("linear");
    let at: Vec<f64> = model.a.iter().map(|v| -3.0 * v).collect();
    let exact = expm(&at, 4);
    assert!(max_abs_diff(&run.phi, &exact) / max_abs(&exact) < 1e-10);
    assert!(
        (run.trace_integral - (-0.9 * -3.0)).abs() < 1e-13,
        "{}",
        run.trace_integral
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_linear_systems_have_exponential_monodromy(
        entries in prop::collection::vec(-1.0f64..1.0, 9),
        x0 in prop::collection::vec(-2.0f64..2.0, 3),
        t in 0.1f64..3.0,
    ) {
        let model = Linear::new(entries.clone(), vec![0.0; 3], 0.0, 1.0);
        let mut integ = Integrator::for_model(&model);
        let run = integ.flow_with_variations(&model, 0.0, &x0, t, &Options::with_tol(1e-12, 1e-14), Some(0));
        prop_assert!(run.is_ok(), "{run:?}");
        let run = run.unwrap_or_else(|_| unreachable!());
        let at: Vec<f64> = entries.iter().map(|v| v * t).collect();
        let e = expm(&at, 3);
        let scale = max_abs(&e).max(1.0);
        prop_assert!(max_abs_diff(&run.phi, &e) < 1e-10 * scale);
        let x: Vec<f64> = (0..3).map(|i| (0..3).map(|j| e[i * 3 + j] * x0[j]).sum()).collect();
        prop_assert!(max_abs_diff(&run.x, &x) < 1e-10 * scale * max_abs(&x0).max(1.0));
        // No forcing: the sensitivity to its amplitude vanishes identically.
        prop_assert_eq!(run.dxdp.clone(), Some(vec![0.0; 3]));
        let trace = entries[0] + entries[4] + entries[8];
        prop_assert!((run.trace_integral - trace * t).abs() < 1e-12 * (1.0 + (trace * t).abs()));
        // Liouville, in the accuracy Phi has: the step control follows the state, and a start
        // along a smooth direction lets it take steps (6 over t = 1.4 for one drawn system) that
        // leave Phi accurate to 1e-10 of its size but not better, so det Phi is accurate to
        // about n 1e-10 |Phi|^(n-1) absolutely. Relative to a small det (a contracting system:
        // det = 0.05 there) that is more than 1e-10, so the absolute defect is what is bounded.
        let det = (trace * t).exp();
        let absolute = run.liouville_defect().abs() * det;
        prop_assert!(absolute < 3.0 * 1e-10 * scale.powi(2), "{absolute:e}");
    }
}

//! Accuracy of the state integration against analytic solutions: order of convergence,
//! tolerance proportionality, forced right-hand sides, backward time, invariants, dense output.

mod common;

use common::{Kepler, Linear, Oscillator, Pendulum, Quadrature, expm, max_abs_diff};
use sleigh_analysis::integrate::{Integrator, Options};
use sleigh_generated::Model;
use std::f64::consts::{PI, TAU};

fn sci(v: &[f64]) -> String {
    v.iter().map(|x| format!("{x:.3e}")).collect::<Vec<_>>().join(" ")
}

/// Least-squares slope of `log y` against `log x`.
fn loglog_slope(x: &[f64], y: &[f64]) -> f64 {
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let n = lx.len() as f64;
    let mx = lx.iter().sum::<f64>() / n;
    let my = ly.iter().sum::<f64>() / n;
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// Errors of fixed-step runs with `steps` steps over `[0, t1]`, and the observed order.
fn observed_order<M: Model>(model: &M, x0: &[f64], t1: f64, exact: &[f64], steps: &[usize]) -> (Vec<f64>, f64) {
    let mut integ = Integrator::for_model(model);
    let mut hs = vec![];
    let mut errs = vec![];
    for &n in steps {
        let run = integ
            .flow(model, 0.0, x0, t1, &Options::fixed(n))
            .expect("fixed steps on a smooth solution");
        assert_eq!(run.stats.accepted_steps, n);
        assert_eq!(run.stats.rhs_evals, 12 * n + 1);
        hs.push(t1 / n as f64);
        errs.push(
            run.x
                .iter()
                .zip(exact)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt(),
        );
    }
    let slope = loglog_slope(&hs, &errs);
    (errs, slope)
}

#[test]
fn fixed_steps_converge_with_order_eight() {
    // A circular Kepler orbit (nonlinear: every elementary differential is present) returns to
    // its start after one period. (Eccentric orbits reach the asymptotic regime only at step
    // counts where the error is near rounding.)
    let x0 = Kepler::pericentre(0.0);
    let (errs, slope) = observed_order(&Kepler::new(1.0), &x0, TAU, &x0, &[12, 16, 20, 25, 32, 40, 50]);
    eprintln!("kepler fixed-step errors {}, observed order {slope:.3}", sci(&errs));
    assert!(
        errs.iter().all(|&e| e > 1e-13),
        "errors too close to rounding to measure an order"
    );
    assert!((7.5..8.5).contains(&slope), "observed order {slope}");
    // x' = x^2, x(0) = 1: x(1/2) = 2.
    let (errs, slope) = observed_order(
        &common::Riccati::new(1.0),
        &[1.0],
        0.5,
        &[2.0],
        &[3, 4, 5, 6, 8, 10, 12],
    );
    eprintln!("riccati fixed-step errors {}, observed order {slope:.3}", sci(&errs));
    assert!(errs.iter().all(|&e| e > 1e-13));
    assert!((7.5..8.5).contains(&slope), "observed order {slope}");
}

#[test]
fn global_error_is_proportional_to_the_tolerance() {
    let model = Kepler::new(1.0);
    let x0 = Kepler::pericentre(0.5);
    let mut integ = Integrator::for_model(&model);
    let rtols = [1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11];
    let mut errs = vec![];
    for &rtol in &rtols {
        let run = integ
            .flow(&model, 0.0, &x0, 2.0 * TAU, &Options::with_tol(rtol, rtol * 1e-2))
            .expect("kepler");
        errs.push(max_abs_diff(&run.x, &x0));
    }
    let slope = loglog_slope(&rtols, &errs);
    let ratios: Vec<f64> = errs.iter().zip(&rtols).map(|(e, r)| e / r).collect();
    eprintln!(
        "kepler errors {}, error/rtol {ratios:.3?}, slope {slope:.3}",
        sci(&errs)
    );
    assert!((0.85..1.15).contains(&slope), "error ~ rtol^{slope}");
    let (lo, hi) = ratios
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), &r| (l.min(r), h.max(r)));
    assert!(hi / lo < 10.0, "error/rtol varies from {lo} to {hi}");
}

#[test]
fn pure_forcing_is_integrated_at_the_right_stage_times() {
    // x' = cos t: any stage evaluated at a wrong time shows up at order h^2 at most.
    let model = Quadrature::new(1.0);
    let mut integ = Integrator::for_model(&model);
    let times: Vec<f64> = (1..=400).map(|i| i as f64 * 0.05).collect();
    let mut worst = 0.0f64;
    let opts = Options::with_tol(1e-12, 1e-14);
    let end = integ
        .sample(&model, 0.0, &[0.0], &times, &opts, |t, x| {
            worst = worst.max((x[0] - t.sin()).abs())
        })
        .expect("quadrature");
    eprintln!("x' = cos t: worst sampled error {worst:.2e}, {:?}", end.stats);
    assert!(worst < 1e-12, "worst error {worst}");
    assert!((end.x[0] - 20.0f64.sin()).abs() < 1e-12);
    // Fixed steps too: the quadrature of a smooth function by an order-8 rule.
    let run = integ
        .flow(&model, 0.0, &[0.0], 3.0, &Options::fixed(30))
        .expect("quadrature");
    assert!((run.x[0] - 3.0f64.sin()).abs() < 1e-12, "{}", run.x[0] - 3.0f64.sin());
}

/// The particular solution `P sin(w t) + Q cos(w t)` of `x' = A x + amp b sin(w t)`:
/// `(A^2 + w^2) Q = -w amp b`, `P = A Q / w`.
fn forced_linear_particular(model: &Linear) -> (Vec<f64>, Vec<f64>) {
    let n = model.b.len();
    let (amp, w) = (model.p[0], model.p[1]);
    let a2 = common::matmul(&model.a, &model.a, n);
    // Gaussian elimination with partial pivoting on [A^2 + w^2 I | -w amp b].
    let mut m: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            let mut row: Vec<f64> = (0..n)
                .map(|j| a2[i * n + j] + if i == j { w * w } else { 0.0 })
                .collect();
            row.push(-w * amp * model.b[i]);
            row
        })
        .collect();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| m[i][k].abs().total_cmp(&m[j][k].abs()))
            .unwrap_or(k);
        m.swap(k, p);
        let pivot_row = m[k].clone();
        for row in m.iter_mut().skip(k + 1) {
            let l = row[k] / pivot_row[k];
            for (rj, pj) in row.iter_mut().zip(&pivot_row).skip(k) {
                *rj -= l * pj;
            }
        }
    }
    let mut q = vec![0.0; n];
    for i in (0..n).rev() {
        q[i] = (m[i][n] - (i + 1..n).map(|j| m[i][j] * q[j]).sum::<f64>()) / m[i][i];
    }
    let p = (0..n)
        .map(|i| (0..n).map(|j| model.a[i * n + j] * q[j]).sum::<f64>() / w)
        .collect();
    (p, q)
}

#[test]
fn forced_linear_system_matches_its_closed_form_solution() {
    let model = Linear::general4();
    let n = 4;
    let (p, q) = forced_linear_particular(&model);
    let w = model.p[1];
    let x0 = [0.3, -1.0, 0.5, 0.2];
    let mut integ = Integrator::for_model(&model);
    for &t1 in &[0.7, 3.0, -2.5, 8.0] {
        let run = integ
            .flow(&model, 0.0, &x0, t1, &Options::with_tol(1e-12, 1e-14))
            .expect("linear");
        // x(t) = e^{At} (x0 - Q) + P sin(w t) + Q cos(w t)
        let at: Vec<f64> = model.a.iter().map(|v| v * t1).collect();
        let e = expm(&at, n);
        let exact: Vec<f64> = (0..n)
            .map(|i| {
                (0..n).map(|j| e[i * n + j] * (x0[j] - q[j])).sum::<f64>()
                    + p[i] * (w * t1).sin()
                    + q[i] * (w * t1).cos()
            })
            .collect();
        let err = max_abs_diff(&run.x, &exact);
        assert!(err < 1e-11 * common::max_abs(&exact).max(1.0), "t1 = {t1}: error {err}");
        assert_eq!(run.t, t1);
    }
}

#[test]
fn backward_integration_follows_the_exact_oscillation() {
    // m q'' = -k q with m = 2, k = 8: omega = 2.
    let model = Oscillator::new(2.0, 8.0);
    let mut integ = Integrator::for_model(&model);
    let opts = Options::with_tol(1e-12, 1e-14);
    let run = integ.flow(&model, 1.0, &[1.0, 0.0], -9.0, &opts).expect("oscillator");
    // q = cos(2 (t - 1)), v = -2 sin(2 (t - 1))
    let exact = [(-20.0f64).cos(), -2.0 * (-20.0f64).sin()];
    assert!(max_abs_diff(&run.x, &exact) < 1e-11, "{:?} vs {exact:?}", run.x);
    assert_eq!(run.t, -9.0);
    // And back again.
    let back = integ.flow(&model, -9.0, &run.x, 1.0, &opts).expect("oscillator");
    assert!(max_abs_diff(&back.x, &[1.0, 0.0]) < 1e-11);
}

#[test]
fn pendulum_energy_is_kept_over_a_thousand_time_units() {
    let model = Pendulum::new(1.0);
    let x0 = [2.5, 0.0]; // a large swing, far from the linear regime
    let e0 = model.energy(&x0);
    let mut integ = Integrator::for_model(&model);
    let times: Vec<f64> = (1..=100).map(|i| i as f64 * 10.0).collect();
    let mut worst = 0.0f64;
    let opts = Options::with_tol(1e-12, 1e-14);
    let end = integ
        .sample(&model, 0.0, &x0, &times, &opts, |_, x| {
            worst = worst.max((model.energy(x) / e0 - 1.0).abs())
        })
        .expect("pendulum");
    eprintln!(
        "pendulum: worst relative energy error over t = 1000: {worst:.2e}, {:?}",
        end.stats
    );
    assert!(worst < 1e-10, "relative energy drift {worst}");
}

#[test]
fn kepler_invariants_are_kept_over_a_thousand_time_units() {
    let model = Kepler::new(1.0);
    let x0 = Kepler::pericentre(0.5);
    let (e0, l0) = (model.energy(&x0), x0[0] * x0[3] - x0[1] * x0[2]);
    let mut integ = Integrator::for_model(&model);
    let run = integ
        .flow(&model, 0.0, &x0, 1000.0, &Options::with_tol(1e-12, 1e-14))
        .expect("kepler");
    let mut l = [0.0];
    model.outputs(&run.x, &[], &mut l);
    let de = (model.energy(&run.x) / e0 - 1.0).abs();
    let dl = (l[0] / l0 - 1.0).abs();
    eprintln!(
        "kepler e = 0.5, t = 1000: relative energy error {de:.2e}, angular momentum {dl:.2e}, {:?}",
        run.stats
    );
    assert!(de < 1e-9 && dl < 1e-9, "energy {de}, angular momentum {dl}");
}

#[test]
fn dense_output_is_as_accurate_as_the_steps() {
    let model = Oscillator::new(1.0, 1.0);
    let mut integ = Integrator::for_model(&model);
    let opts = Options::with_tol(1e-12, 1e-14);
    // Irregularly spaced times, most of them inside steps.
    let times: Vec<f64> = (0..997).map(|i| 20.0 * (i as f64 / 996.0).powf(1.3)).collect();
    let mut worst = 0.0f64;
    let mut count = 0;
    let sampled = integ
        .sample(&model, 0.0, &[1.0, 0.0], &times, &opts, |t, x| {
            count += 1;
            worst = worst.max(max_abs_diff(x, &[t.cos(), -t.sin()]));
        })
        .expect("oscillator");
    assert_eq!(count, times.len());
    eprintln!(
        "dense output: worst error {worst:.2e} over {count} samples, {:?}",
        sampled.stats
    );
    assert!(worst < 1e-11, "worst dense-output error {worst}");
    // Sampling does not change the steps: the end state is bit-identical to a plain flow.
    let plain = integ.flow(&model, 0.0, &[1.0, 0.0], 20.0, &opts).expect("oscillator");
    assert_eq!(plain.x, sampled.x);
    assert_eq!(plain.stats.accepted_steps, sampled.stats.accepted_steps);
    assert_eq!(
        sampled.stats.rhs_evals - plain.stats.rhs_evals,
        3 * plain.stats.accepted_steps
    );
}

#[test]
fn reaches_the_end_time_exactly_and_handles_degenerate_intervals() {
    let model = Oscillator::new(1.0, 1.0);
    let mut integ = Integrator::for_model(&model);
    let run = integ
        .flow(&model, 0.1, &[1.0, 0.0], 0.1 + PI / 3.0, &Options::default())
        .expect("oscillator");
    assert_eq!(run.t, 0.1 + PI / 3.0);
    // An empty interval is the identity with no work.
    let run = integ
        .flow(&model, 2.0, &[0.3, 0.4], 2.0, &Options::default())
        .expect("oscillator");
    assert_eq!(run.x, vec![0.3, 0.4]);
    assert_eq!(run.stats.rhs_evals, 0);
    // A tiny interval (one short step) and a huge h_max-limited one.
    let run = integ
        .flow(&model, 0.0, &[1.0, 0.0], 1e-9, &Options::default())
        .expect("oscillator");
    assert!(max_abs_diff(&run.x, &[(1e-9f64).cos(), -(1e-9f64).sin()]) < 1e-15);
    let opts = Options {
        h_max: 0.01,
        ..Options::default()
    };
    let run = integ.flow(&model, 0.0, &[1.0, 0.0], 1.0, &opts).expect("oscillator");
    assert!(run.stats.accepted_steps >= 100);
    // A model of another dimension resizes the workspace.
    let kepler = Kepler::new(1.0);
    let run = integ
        .flow(&kepler, 0.0, &Kepler::pericentre(0.0), TAU, &Options::default())
        .expect("kepler");
    assert!(max_abs_diff(&run.x, &Kepler::pericentre(0.0)) < 1e-9);
}

#[test]
fn a_given_initial_step_and_the_pi_controller_work_too() {
    let model = Kepler::new(1.0);
    let x0 = Kepler::pericentre(0.5);
    let mut integ = Integrator::for_model(&model);
    let mut opts = Options::with_tol(1e-10, 1e-12);
    opts.h0 = Some(-0.5); // the sign is ignored
    let run = integ.flow(&model, 0.0, &x0, TAU, &opts).expect("kepler");
    assert!(max_abs_diff(&run.x, &x0) < 1e-8);
    opts.h0 = None;
    opts.control.beta = 0.04;
    let run = integ.flow(&model, 0.0, &x0, TAU, &opts).expect("kepler");
    assert!(max_abs_diff(&run.x, &x0) < 1e-8);
}

//! Event location on the dense output and sampling at output times.

mod common;

use common::{Kepler, Oscillator, max_abs_diff};
use sleigh_analysis::integrate::{Crossing, IntegrationError, Integrator, NonFiniteQuantity, Options};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

#[test]
fn first_zero_of_the_harmonic_oscillator_is_at_half_pi() {
    let model = Oscillator::new(1.0, 1.0);
    let mut integ = Integrator::for_model(&model);
    for (opts, tol) in [(Options::with_tol(1e-12, 1e-14), 1e-12), (Options::default(), 1e-10)] {
        let hit = integ
            .flow_until_event(&model, 0.0, &[1.0, 0.0], 10.0, &opts, Crossing::Either, |_, x| x[0])
            .expect("oscillator");
        assert!(hit.event);
        eprintln!(
            "event at {:.17}, error {:.2e} (rtol {:e})",
            hit.t,
            hit.t - FRAC_PI_2,
            opts.tol.rtol
        );
        assert!(
            (hit.t - FRAC_PI_2).abs() < tol,
            "event at {}, off by {}",
            hit.t,
            hit.t - FRAC_PI_2
        );
        assert!(max_abs_diff(&hit.x, &[0.0, -1.0]) < tol);
    }
}

#[test]
fn directions_select_the_crossing() {
    let model = Oscillator::new(1.0, 1.0);
    let mut integ = Integrator::for_model(&model);
    let opts = Options::with_tol(1e-12, 1e-14);
    let rising = integ
        .flow_until_event(&model, 0.0, &[1.0, 0.0], 10.0, &opts, Crossing::Rising, |_, x| x[0])
        .expect("oscillator");
    assert!(rising.event && (rising.t - 1.5 * PI).abs() < 1e-12, "{}", rising.t);
    let falling = integ
        .flow_until_event(&model, 0.0, &[1.0, 0.0], 10.0, &opts, Crossing::Falling, |_, x| x[0])
        .expect("oscillator");
    assert!(falling.event && (falling.t - FRAC_PI_2).abs() < 1e-12);
}

#[test]
fn events_backward_in_time() {
    let model = Oscillator::new(1.0, 1.0);
    let mut integ = Integrator::for_model(&model);
    let hit = integ
        .flow_until_event(
            &model,
            0.0,
            &[1.0, 0.0],
            -10.0,
            &Options::with_tol(1e-12, 1e-14),
            Crossing::Either,
            |_, x| x[0],
        )
        .expect("oscillator");
    assert!(hit.event && (hit.t + FRAC_PI_2).abs() < 1e-12, "{}", hit.t);
}

#[test]
fn a_start_on_the_event_surface_is_not_an_event() {
    // v = -sin t vanishes at t = 0 (the start) and next at pi.
    let model = Oscillator::new(1.0, 1.0);
    let mut integ = Integrator::for_model(&model);
    let hit = integ
        .flow_until_event(
            &model,
            0.0,
            &[1.0, 0.0],
            10.0,
            &Options::with_tol(1e-12, 1e-14),
            Crossing::Either,
            |_, x| x[1],
        )
        .expect("oscillator");
    assert!(hit.event && (hit.t - PI).abs() < 1e-12, "{}", hit.t);
}

#[test]
fn no_event_runs_to_the_end() {
    let model = Oscillator::new(1.0, 1.0);
    let mut integ = Integrator::for_model(&model);
    let opts = Options::default();
    let hit = integ
        .flow_until_event(&model, 0.0, &[1.0, 0.0], 1.0, &opts, Crossing::Either, |_, x| {
            x[0] + 2.0
        })
        .expect("oscillator");
    assert!(!hit.event);
    assert_eq!(hit.t, 1.0);
    let plain = integ.flow(&model, 0.0, &[1.0, 0.0], 1.0, &opts).expect("oscillator");
    assert_eq!(plain.x, hit.x);
    // No dense output was needed.
    assert_eq!(plain.stats, hit.stats);
}

#[test]
fn time_events_and_events_at_step_ends_are_exact() {
    let model = Oscillator::new(1.0, 1.0);
    let mut integ = Integrator::for_model(&model);
    let hit = integ
        .flow_until_event(
            &model,
            0.0,
            &[1.0, 0.0],
            10.0,
            &Options::default(),
            Crossing::Rising,
            |t, _| t - 1.2345,
        )
        .expect("oscillator");
    assert!((hit.t - 1.2345).abs() < 1e-15, "{}", hit.t);
    // With fixed steps of 0.5 an event at t = 1 falls on a step end: g = 0 there.
    let hit = integ
        .flow_until_event(
            &model,
            0.0,
            &[1.0, 0.0],
            2.0,
            &Options::fixed(4),
            Crossing::Rising,
            |t, _| t - 1.0,
        )
        .expect("oscillator");
    assert_eq!(hit.t, 1.0);
}

#[test]
fn kepler_returns_to_its_pericentre_after_one_period() {
    let model = Kepler::new(1.0);
    let x0 = Kepler::pericentre(0.5);
    let mut integ = Integrator::for_model(&model);
    // q2 rises through zero at the pericentre; the start (q2 = 0) does not count.
    let hit = integ
        .flow_until_event(
            &model,
            0.0,
            &x0,
            10.0,
            &Options::with_tol(1e-12, 1e-14),
            Crossing::Rising,
            |_, x| x[1],
        )
        .expect("kepler");
    assert!(hit.event && (hit.t - TAU).abs() < 1e-10, "period {}", hit.t);
    assert!(max_abs_diff(&hit.x, &x0) < 1e-10);
}

#[test]
fn a_non_finite_event_function_is_an_error() {
    let model = Oscillator::new(1.0, 1.0);
    let mut integ = Integrator::for_model(&model);
    let err = integ
        .flow_until_event(
            &model,
            0.0,
            &[1.0, 0.0],
            10.0,
            &Options::default(),
            Crossing::Either,
            |_, x| x[0].ln(),
        )
        .expect_err("ln of a negative number");
    match &err {
        IntegrationError::NonFinite {
            t,
            what: NonFiniteQuantity::EventFunction,
            ..
        } => {
            assert!(*t > FRAC_PI_2 && *t < PI, "{t}")
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("event function"));
}

#[test]
fn sampling_reports_every_time_in_order_in_both_directions() {
    let model = Oscillator::new(1.0, 1.0);
    let mut integ = Integrator::for_model(&model);
    let opts = Options::with_tol(1e-12, 1e-14);
    for times in [
        vec![0.0, 0.0, 0.3, 0.3, 1.0, 7.5, 7.5],
        vec![-0.1, -2.0, -2.0, -9.0],
        vec![0.0],
    ] {
        let mut seen = vec![];
        let end = integ
            .sample(&model, 0.0, &[1.0, 0.0], &times, &opts, |t, x| {
                seen.push(t);
                assert!(max_abs_diff(x, &[t.cos(), -t.sin()]) < 1e-11, "t = {t}");
            })
            .expect("oscillator");
        assert_eq!(seen, times);
        assert_eq!(end.t, times[times.len() - 1]);
    }
    // No times: nothing to do.
    let end = integ
        .sample(&model, 0.0, &[1.0, 0.0], &[], &opts, |_, _| unreachable!())
        .expect("empty");
    assert_eq!(end.x, vec![1.0, 0.0]);
}

#[test]
fn sampling_rejects_unordered_or_non_finite_times() {
    let model = Oscillator::new(1.0, 1.0);
    let mut integ = Integrator::for_model(&model);
    for times in [
        vec![1.0, 0.5, 2.0],
        vec![0.5, f64::NAN],
        vec![-1.0, 1.0],
        vec![1.0, f64::INFINITY],
    ] {
        let err = integ
            .sample(&model, 0.0, &[1.0, 0.0], &times, &Options::default(), |_, _| {})
            .expect_err("bad times");
        assert!(matches!(err, IntegrationError::InvalidInput { .. }), "{err:?}");
    }
}

/// Evenly spaced samples computed on the fly are those of the same list of times, bit for bit;
/// the observer can stop the run, and bad spacings are refused.
#[test]
fn even_sampling_matches_the_list_and_can_stop() {
    let model = Oscillator::new(1.0, 1.0);
    let mut integ = Integrator::for_model(&model);
    let opts = Options::with_tol(1e-10, 1e-12);
    let (t1, n) = (7.0, 50);
    let times: Vec<f64> = (0..=n).map(|k| 0.0 + (t1 - 0.0) * k as f64 / n as f64).collect();
    let mut listed = Vec::new();
    let a = integ
        .sample(&model, 0.0, &[1.0, 0.0], &times, &opts, |t, x| {
            listed.push((t, x.to_vec()))
        })
        .unwrap();
    let mut even = Vec::new();
    let b = integ
        .sample_evenly(&model, 0.0, &[1.0, 0.0], t1, n, &opts, |t, x| {
            even.push((t, x.to_vec()));
            true
        })
        .unwrap();
    assert_eq!(listed, even);
    assert_eq!((a.t, a.x), (b.t, b.x));
    let mut seen = 0;
    let stopped = integ
        .sample_evenly(&model, 0.0, &[1.0, 0.0], t1, n, &opts, |_, _| {
            seen += 1;
            seen < 10
        })
        .unwrap();
    assert_eq!(seen, 10);
    assert!(stopped.t < t1 / 2.0, "stopped at {}", stopped.t);
    for (t1, n) in [(1.0, 0), (f64::MAX, usize::MAX), (f64::NAN, 3)] {
        let err = integ
            .sample_evenly(&model, 0.0, &[1.0, 0.0], t1, n, &opts, |_, _| true)
            .expect_err("bad spacing");
        assert!(matches!(err, IntegrationError::InvalidInput { .. }), "{err:?}");
    }
}

//! Failures end cleanly: a typed error with the last good point and a useful message, never a
//! panic or a hang, whatever the input.

mod common;

use common::{Cliff, Kepler, Oscillator, Riccati};
use proptest::prelude::*;
use sleigh_analysis::integrate::{Crossing, IntegrationError, Integrator, NonFiniteQuantity, Options};
use std::time::Instant;

#[test]
fn a_blow_up_stops_at_the_singularity() {
    // x' = x^2, x(1) = 1: x = 1 / (2 - t). The numerical solution has its pole within the
    // integration error of t = 2 (a little after it, so that reaching t = 2 itself may succeed),
    // and the run stops there with a step size underflow.
    let model = Riccati::new(1.0);
    let mut integ = Integrator::for_model(&model);
    let start = Instant::now();
    for t_end in [2.5, 3.0, 100.0] {
        for variations in [false, true] {
            let result = if variations {
                integ
                    .flow_with_variations(&model, 1.0, &[1.0], t_end, &Options::default(), Some(0))
                    .map(|r| r.x)
            } else {
                integ.flow(&model, 1.0, &[1.0], t_end, &Options::default()).map(|r| r.x)
            };
            let err = result.expect_err("the solution blows up at t = 2");
            let (t, x) = err.last_good().expect("a run-time failure keeps the last point");
            assert!((t - 2.0).abs() < 1e-9, "stopped at t = {t}");
            assert!(x[0] > 1e9, "x = {} at t = {t}", x[0]);
            assert!(matches!(err, IntegrationError::StepSizeUnderflow { .. }), "{err:?}");
            assert!(err.to_string().contains(&format!("t = {t}")), "{err}");
        }
    }
    eprintln!(
        "{}",
        integ
            .flow(&model, 1.0, &[1.0], 3.0, &Options::default())
            .expect_err("blow-up")
    );
    assert!(start.elapsed().as_secs_f64() < 5.0);
}

#[test]
fn a_non_finite_right_hand_side_is_reported_where_it_starts() {
    // x' = 1 with a right-hand side that is NaN past x = 1 (as a singular mass matrix makes it).
    let model = Cliff::new(1.0);
    let mut integ = Integrator::for_model(&model);
    let err = integ
        .flow(&model, 0.0, &[0.0], 5.0, &Options::default())
        .expect_err("NaN past x = 1");
    match &err {
        IntegrationError::NonFinite { t, x, what } => {
            assert_eq!(*what, NonFiniteQuantity::Rhs);
            assert!(*t <= 1.0 && *t > 1.0 - 1e-9, "last good t = {t}");
            assert!((x[0] - t).abs() < 1e-12);
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("NaN"));
    // With variations the Jacobian turns NaN at the same place.
    let err = integ
        .flow_with_variations(&model, 0.0, &[0.0], 5.0, &Options::default(), Some(0))
        .expect_err("NaN past x = 1");
    assert!(
        matches!(err, IntegrationError::NonFinite { t, .. } if t > 1.0 - 1e-9 && t <= 1.0),
        "{err:?}"
    );
    // With fixed steps there is no retry: the first bad step (here from 1 to 1.5 with the limit at
    // 1.25) stops the run.
    let cliff = Cliff::new(1.25);
    let err = integ
        .flow(&cliff, 0.0, &[0.0], 5.0, &Options::fixed(10))
        .expect_err("NaN past x = 1.25");
    assert!(
        matches!(err, IntegrationError::NonFinite { t, .. } if t == 1.0),
        "{err:?}"
    );
    // NaN from the very start.
    let err = integ
        .flow(&model, 0.0, &[2.0], 5.0, &Options::default())
        .expect_err("NaN at x0");
    assert!(matches!(err, IntegrationError::NonFinite { t, what: NonFiniteQuantity::Rhs, .. } if t == 0.0));
}

#[test]
fn a_zero_dimensional_model_is_fine() {
    let model = common::Linear::new(vec![], vec![], 0.0, 1.0);
    let mut integ = Integrator::for_model(&model);
    let run = integ
        .flow_with_variations(&model, 0.0, &[], 10.0, &Options::default(), Some(1))
        .expect("empty");
    assert!(run.x.is_empty() && run.phi.is_empty() && run.dxdp == Some(vec![]));
    assert_eq!(run.det_phi(), 1.0);
    let hit = integ
        .flow_until_event(&model, 0.0, &[], 10.0, &Options::default(), Crossing::Either, |t, _| {
            t - 5.0
        })
        .expect("empty");
    assert!(hit.event && (hit.t - 5.0).abs() < 1e-12);
}

#[test]
fn the_step_limit_is_honoured() {
    let model = Kepler::new(1.0);
    let mut integ = Integrator::for_model(&model);
    let opts = Options {
        max_steps: 10,
        ..Options::with_tol(1e-12, 1e-14)
    };
    let err = integ
        .flow(&model, 0.0, &Kepler::pericentre(0.5), 100.0, &opts)
        .expect_err("too few steps");
    match &err {
        IntegrationError::MaxStepsExceeded { t, max_steps, x } => {
            assert_eq!(*max_steps, 10);
            assert!(*t > 0.0 && *t < 100.0 && x.len() == 4);
        }
        other => panic!("unexpected {other:?}"),
    }
    assert!(err.to_string().contains("max_steps"));
}

#[test]
fn invalid_calls_are_rejected_with_a_reason() {
    let model = Oscillator::new(1.0, 1.0);
    let mut integ = Integrator::for_model(&model);
    let ok = Options::default();
    let invalid = |r: Result<sleigh_analysis::integrate::Flow, IntegrationError>| match r {
        Err(IntegrationError::InvalidInput { reason }) => reason,
        other => panic!("expected invalid input, got {other:?}"),
    };
    let x0 = [1.0, 0.0];
    assert!(invalid(integ.flow(&model, 0.0, &[1.0], 1.0, &ok)).contains("entries"));
    assert!(invalid(integ.flow(&model, f64::NAN, &x0, 1.0, &ok)).contains("finite"));
    assert!(invalid(integ.flow(&model, 0.0, &x0, f64::INFINITY, &ok)).contains("finite"));
    for bad in [
        Options::with_tol(-1.0, 1e-12),
        Options::with_tol(f64::NAN, 1e-12),
        Options::with_tol(0.0, 0.0),
        Options { h_max: 0.0, ..ok },
        Options { h_max: f64::NAN, ..ok },
        Options { h0: Some(0.0), ..ok },
        Options {
            h0: Some(f64::INFINITY),
            ..ok
        },
        Options::fixed(0),
        Options {
            max_steps: 10,
            ..Options::fixed(11)
        },
        Options {
            control: sleigh_analysis::integrate::StepControl {
                safety: 2.0,
                ..Default::default()
            },
            ..ok
        },
    ] {
        invalid(integ.flow(&model, 0.0, &x0, 1.0, &bad));
    }
    let err = integ
        .flow_with_variations(&model, 0.0, &x0, 1.0, &ok, Some(2))
        .expect_err("two parameters");
    assert!(matches!(err, IntegrationError::InvalidInput { .. }) && err.to_string().contains("parameter index 2"));
    let err = integ
        .flow(&model, 0.0, &[f64::NAN, 0.0], 1.0, &ok)
        .expect_err("NaN state");
    assert!(matches!(
        err,
        IntegrationError::NonFinite {
            what: NonFiniteQuantity::InitialState,
            ..
        }
    ));
}

#[test]
fn a_pure_relative_tolerance_on_a_zero_state_does_not_hang() {
    // atol = 0 and a state through zero: the error test demands exactness near the zero.
    let model = Oscillator::new(1.0, 1.0);
    let mut integ = Integrator::for_model(&model);
    let start = Instant::now();
    let r = integ.flow(&model, 0.0, &[1.0, 0.0], 10.0, &Options::with_tol(1e-8, 0.0));
    // Either outcome is fine as long as it is clean and quick.
    if let Ok(run) = &r {
        assert!((run.x[0] - 10.0f64.cos()).abs() < 1e-6);
    }
    assert!(start.elapsed().as_secs_f64() < 5.0);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    /// Arbitrary, including absurd, inputs end in a result or an error: never a panic, never a
    /// hang.
    #[test]
    fn arbitrary_inputs_never_panic(
        t0 in prop_oneof![-1e3f64..1e3, Just(f64::NAN), Just(0.0), Just(1e300)],
        t1 in prop_oneof![-1e3f64..1e3, Just(f64::NEG_INFINITY), Just(0.0)],
        x in prop::collection::vec(prop_oneof![-1e3f64..1e3, Just(f64::NAN), Just(1e200)], 1..3),
        rtol in prop_oneof![1e-14f64..1e-2, Just(0.0), Just(-1.0)],
        atol in prop_oneof![1e-16f64..1e-2, Just(0.0)],
        h0 in prop::option::of(prop_oneof![-10.0f64..10.0, Just(1e-300)]),
        h_max in prop_oneof![1e-3f64..1e3, Just(f64::INFINITY)],
        c in -2.0f64..2.0,
        which in 0usize..4,
    ) {
        let opts = Options { h0, h_max, max_steps: 5_000, ..Options::with_tol(rtol, atol) };
        let riccati = Riccati::new(c);
        let oscillator = Oscillator::new(1.0, c);
        let mut integ = Integrator::new(1, 1);
        let x1 = &x[..1];
        let outcome = match which {
            0 => integ.flow(&riccati, t0, x1, t1, &opts).map(|r| r.x),
            1 => integ.flow_with_variations(&riccati, t0, x1, t1, &opts, Some(0)).map(|r| r.phi),
            2 => integ.flow(&oscillator, t0, &x, t1, &opts).map(|r| r.x),
            _ => integ
                .flow_until_event(&oscillator, t0, &x, t1, &opts, Crossing::Either, |_, x| x[0])
                .map(|r| r.x),
        };
        if let Err(e) = outcome {
            prop_assert!(!e.to_string().is_empty());
        }
    }
}

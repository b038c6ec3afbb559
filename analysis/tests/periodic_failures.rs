//! Failures are errors with a message, or branches that end with an explained EP point; no
//! input panics or hangs.

mod common_periodic;

use common_periodic::{Blowup, Bounded, Duffing, Oscillator, ode};
use sleigh_analysis::newton::NewtonOptions;
use sleigh_analysis::periodic::{
    CurveKind, CurveOptions, CurveStart, OrbitContinuationOptions, OrbitError, OrbitOptions, OrbitSpecialKind,
    continue_bifurcation, continue_orbit, find_orbit, find_orbit_multiple, switch_at_flip,
};
use sleigh_generated::Model;

#[test]
fn bad_inputs_are_reported() {
    let m = ode(Oscillator, &[0.3, 1.0, 0.7, 1.3]);
    let e = find_orbit(&m, &[0.0], &OrbitOptions::default()).err();
    assert!(matches!(e, Some(OrbitError::InvalidInput { .. })), "{e:?}");
    let e = find_orbit(&m, &[f64::NAN, 0.0], &OrbitOptions::default()).err();
    assert!(e.is_some_and(|e| !e.to_string().is_empty()));
    let e = find_orbit(&m, &[0.0, 0.0], &OrbitOptions::default().with_forcing_param("w")).err();
    match e {
        Some(OrbitError::UnknownParameter { name, available }) => {
            assert_eq!(name, "w");
            assert!(available.contains(&"Omega".to_string()));
        }
        other => panic!("{other:?}"),
    }
    let e = find_orbit(&m, &[0.0, 0.0], &OrbitOptions::default().with_periods(0)).err();
    assert!(e.is_some_and(|e| e.to_string().contains("at least 1")));
    let zero = ode(Oscillator, &[0.3, 1.0, 0.7, 0.0]);
    let e = find_orbit(&zero, &[0.0, 0.0], &OrbitOptions::default()).err();
    assert!(e.is_some_and(|e| e.to_string().contains("positive")));
    assert!(find_orbit_multiple(&m, &[0.0, 0.0], 0, &OrbitOptions::default()).is_err());
    let mut mm = ode(Oscillator, &[0.3, 1.0, 0.7, 1.3]);
    let e = continue_orbit(
        &mut mm,
        &[0.0, 0.0],
        "Omega",
        &OrbitContinuationOptions::default().with_range(2.0, 3.0),
    )
    .err();
    assert!(e.is_some_and(|e| e.to_string().contains("outside the range")));
    let e = switch_at_flip(&mut mm, &[0.0, 0.0], 1.3, "Omega", &OrbitOptions::default(), 1e-3).err();
    assert!(matches!(e, Some(OrbitError::Switching { .. })), "not a flip: {e:?}");
    let start = CurveStart {
        kind: CurveKind::LP,
        param: "Omega".into(),
        value: 1.3,
        state0: vec![0.0, 0.0],
    };
    let e = continue_bifurcation(&mut mm, &start, "Omega", &CurveOptions::default()).err();
    assert!(e.is_some());
}

#[test]
fn blow_up_is_an_error_not_a_hang() {
    // Every solution of x' = 1 + x^2 + ... blows up within about pi < T = 2 pi.
    let m = ode(Blowup, &[1.0]);
    let e = find_orbit(&m, &[0.0], &OrbitOptions::default()).err();
    let msg = e.map(|e| e.to_string()).unwrap_or_default();
    assert!(msg.contains("left the region") || msg.contains("integration"), "{msg}");
}

#[test]
fn newton_failure_says_what_happened() {
    let m = ode(Duffing, &[0.1, 1.0, 1.0, 0.3, 0.5]);
    let options = OrbitOptions {
        newton: NewtonOptions::default().with_max_iterations(1),
        ..OrbitOptions::default()
    };
    let e = find_orbit(&m, &[2.0, 0.0], &options).err();
    match e {
        Some(OrbitError::Newton { error, .. }) => assert!(error.to_string().contains("iterations")),
        other => panic!("{other:?}"),
    }
}

#[test]
fn leaving_the_domain_ends_the_branch_with_an_explained_end_point() {
    // The orbit's amplitude A / sqrt(1 + Omega^2) reaches the edge |x| = 1 of the model's
    // domain at A = sqrt(2) for Omega = 1.
    let mut m = ode(Bounded, &[0.5, 1.0]);
    let mut options = OrbitContinuationOptions::default().with_range(0.0, 5.0);
    options.orbit.integration.max_steps = 5_000;
    let branch = continue_orbit(&mut m, &[0.0], "A", &options).unwrap_or_else(|e| panic!("{e}"));
    let ends: Vec<_> = branch.special(OrbitSpecialKind::EP).collect();
    assert_eq!(ends.len(), 2);
    let last = ends
        .iter()
        .max_by(|a, b| a.param.total_cmp(&b.param))
        .unwrap_or_else(|| panic!("no end"));
    // (A stage of the integration must land where |x| >= 1 to see the edge: the last orbit
    // may overshoot it by a hair.)
    assert!((last.param - 2f64.sqrt()).abs() < 1e-3, "{last:?}");
    let note = last.note.clone().unwrap_or_default();
    assert!(
        note.contains("step size underflow") && (note.contains("NaN") || note.contains("integration stopped")),
        "{note}"
    );
    // The other side reaches its range end.
    assert!(ends.iter().any(|e| e.param == 0.0));
}

#[test]
fn a_branch_never_runs_past_its_point_limit() {
    let mut m = ode(Oscillator, &[0.3, 1.0, 0.7, 1.3]);
    let mut options = OrbitContinuationOptions::default().with_range(0.5, 3.0);
    options.continuation.max_points = 5;
    options = options.with_steps(0.005, 1e-7, 0.01);
    let branch = continue_orbit(&mut m, &[0.0, 0.0], "Omega", &options).unwrap_or_else(|e| panic!("{e}"));
    assert!(branch.points.len() <= 11);
    assert!(branch.special(OrbitSpecialKind::EP).all(|e| {
        e.note
            .as_deref()
            .is_some_and(|n| n.contains("maximum number of points"))
    }));
    assert_eq!(m.params()[3], 1.3);
}

//! The two-link sleigh in body form and in the study's mass-matrix form must reduce to the same
//! canonical equations, term for term (both specs list parameters and the reduced state in the
//! same order, so their symbols coincide).

use codegen::mechanics::derive;
use std::path::Path;

fn derived(name: &str) -> codegen::mechanics::Derived {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models").join(name);
    let spec = model_spec::Spec::from_path(&path).unwrap();
    derive(&spec).unwrap()
}

#[test]
fn body_form_and_study_form_are_identical() {
    let a = derived("two_link_sleigh.toml");
    let b = derived("two_link_sleigh_study.toml");
    let (ea, eb) = (&a.equations, &b.equations);
    assert_eq!(ea.state, eb.state);
    assert_eq!(ea.n, eb.n, "N differs");
    assert_eq!(ea.g_conservative, eb.g_conservative, "conservative forces differ");
    assert_eq!(ea.g_dissipative, eb.g_dissipative, "dissipative forces differ");
    assert_eq!(ea.g_applied, eb.g_applied, "autonomous applied forces differ");
    assert_eq!(ea.f_time, eb.f_time, "time-dependent forces differ");
    assert_eq!(ea.energy, eb.energy, "energy differs");
    assert_eq!(a.power_dissipative, b.power_dissipative);
    assert_eq!(a.power_time, b.power_time);
}

#[test]
fn group_coordinates_drop_out_and_the_forcing_is_explicit_in_time() {
    let a = derived("two_link_sleigh.toml");
    let eq = &a.equations;
    let everything =
        eq.n.iter()
            .flatten()
            .chain(&eq.g_conservative)
            .chain(&eq.g_dissipative)
            .chain(&eq.f_time);
    for e in everything.chain(std::iter::once(&eq.energy)) {
        for g in &eq.group {
            assert!(!e.depends_on(*g));
        }
    }
    let t = a.symbols.time();
    assert!(eq.f_time.iter().any(|e| e.depends_on(t)));
    assert!(
        eq.g_conservative
            .iter()
            .chain(&eq.g_dissipative)
            .all(|e| !e.depends_on(t))
    );
    // Row and column of delta in N are (0, 0, 0, 1).
    assert!(
        eq.n[3][3]
            .as_constant()
            .is_some_and(|c| c == codegen::symbolic::Rational::from_integer(1.into()))
    );
    assert!((0..3).all(|i| eq.n[3][i].is_zero() && eq.n[i][3].is_zero()));
}

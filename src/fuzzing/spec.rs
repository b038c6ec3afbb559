//! The robustness property of the spec pipeline, shared by the cargo-fuzz target
//! (fuzz/fuzz_targets/spec_to_code.rs) and by the corpus replay that CI runs on stable
//! (tests/fuzz_corpus.rs), so that both check exactly the same thing.
//!
//! For any bytes: parsing, code generation and interpretation end in code, a model or a located
//! error, and never panic; every error names the file and fits on one line (the command line
//! prints it as its one-line error); the interpreted model can be evaluated at a finite state
//! without panicking (its numbers may be NaN: a singular `N` is reported that way, not by a panic).

use sleigh_generated::{Model, Parts};

/// The file name the inputs are parsed under; every error must start with it and a colon.
pub const FILE: &str = "fuzz.toml";

/// Runs the whole check on raw bytes (read as UTF-8, invalid sequences replaced). Panics, with
/// the reason, when the property fails.
pub fn check_spec_bytes(bytes: &[u8]) {
    check_spec_text(&String::from_utf8_lossy(bytes));
}

/// Runs the whole check on spec text.
pub fn check_spec_text(text: &str) {
    let spec = match model_spec::Spec::parse(FILE, text) {
        Ok(spec) => spec,
        Err(d) => {
            check_error("parse", &d.to_string());
            return;
        }
    };
    // Both paths derive the same program; they must agree on whether the spec is good, and on
    // the error when it is not (derivation is deterministic).
    let generated = codegen::generate(&spec);
    let interpreted = codegen::interpret(&spec);
    match (&generated, &interpreted) {
        (Ok(code), Ok(_)) => assert!(code.starts_with("// @generated"), "generated code without its header"),
        (Err(codegen::GenerateError::Emit(e)), _) => panic!("the emitter failed on a derived program: {e}"),
        (Err(e), Err(d)) => {
            check_error("generate", &e.to_string());
            check_error("interpret", &d.to_string());
            assert_eq!(
                e.to_string(),
                d.to_string(),
                "generate and interpret disagree on the error"
            );
        }
        (Ok(_), Err(d)) => panic!("generate succeeded but interpret failed: {d}"),
        (Err(e), Ok(_)) => panic!("interpret succeeded but generate failed: {e}"),
    }
    if let Ok(mut model) = interpreted {
        exercise(&mut model);
    }
}

fn check_error(phase: &str, message: &str) {
    assert!(
        message.starts_with(&format!("{FILE}:")),
        "{phase} error does not name the file: {message}"
    );
    assert!(
        !message.contains('\n') && !message.contains('\r'),
        "{phase} error is not one line: {message:?}"
    );
}

/// Every evaluation of the [`Model`] contract at one finite state, with all parts and with the
/// conservative part only. Values are not checked: only that nothing panics.
fn exercise(model: &mut dyn Model) {
    let info = model.info().clone();
    let dim = info.dim();
    let np = info.parameter_names.len();
    let ng = info.group_names.len();
    let no = info.output_names.len();
    assert_eq!(model.params().len(), np, "params() length");
    // Small, distinct, nonzero values: away from the symmetric points where terms cancel.
    let state: Vec<f64> = (0..dim).map(|i| 0.3 + 0.17 * i as f64).collect();
    let group: Vec<f64> = (0..ng).map(|i| 0.1 - 0.05 * i as f64).collect();
    let defaults = info.parameter_defaults.clone();
    model.set_params(&defaults);
    if np > 0 {
        model.set_param(0, defaults[0] * 1.5 + 0.25);
    }
    for parts in [Parts::ALL, Parts::CONSERVATIVE] {
        model.set_parts(parts);
        let mut n = vec![0.0; dim * dim];
        let mut v = vec![0.0; dim];
        let mut jac = vec![0.0; dim * dim];
        let mut pj = vec![0.0; dim * np];
        model.mass_matrix(&state, &mut n);
        model.autonomous_force(&state, &mut v);
        model.forcing(0.7, &state, &mut v);
        model.rhs(0.7, &state, &mut v);
        model.jacobian(0.7, &state, &mut jac);
        model.rhs_and_jacobian(0.7, &state, &mut v, &mut jac);
        model.param_jacobian(0.7, &state, &mut pj);
        let _ = model.energy(&state);
        let _ = model.power(0.7, &state);
        let mut rates = vec![0.0; ng];
        model.group_rates(&state, &group, &mut rates);
        let mut outputs = vec![0.0; no];
        model.outputs(&state, &group, &mut outputs);
    }
}

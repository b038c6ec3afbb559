//! The generated code of the two-link sleigh, kept as a golden file (tests/golden/) that is also
//! compiled here. Re-bless after an intended change with `SLEIGH_BLESS=1 cargo test --test golden`
//! (or, when the old file no longer compiles, e.g. after a change of the `Model` trait, with
//! `cargo run --release -- codegen models/two_link_sleigh.toml -o tests/golden/two_link_sleigh.rs`).

mod common;

// The golden file is prettyplease output, byte for byte: rustfmt must leave it alone.
#[path = "golden/two_link_sleigh.rs"]
// Generated items the test does not call (parameter names, constants) are part of the file.
#[allow(clippy::all, dead_code)]
#[rustfmt::skip]
mod golden;

use common::{all_outputs, assert_close};
use std::path::Path;

fn generate() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let source = std::fs::read_to_string(root.join("models/two_link_sleigh.toml")).unwrap();
    let spec = model_spec::Spec::parse("models/two_link_sleigh.toml", &source).unwrap();
    codegen::generate(&spec).unwrap()
}

#[test]
fn generated_code_matches_the_golden_file() {
    let code = generate();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/two_link_sleigh.rs");
    if std::env::var_os("SLEIGH_BLESS").is_some() {
        std::fs::write(&path, &code).unwrap();
    }
    let golden = std::fs::read_to_string(&path).unwrap();
    assert!(
        code == golden,
        "generated code differs from {}: re-bless if intended",
        path.display()
    );
    assert!(code.starts_with("// @generated"));
}

#[test]
fn generation_is_byte_stable() {
    assert_eq!(generate(), generate());
}

#[test]
fn the_compiled_golden_model_equals_the_build_generated_one() {
    let a = golden::TwoLinkSleigh::default();
    let b = sleigh::models::two_link_sleigh::TwoLinkSleigh::default();
    let x = [0.7, -0.3, 0.2, 0.4];
    for ((what, va), (_, vb)) in
        all_outputs(&a, 0.3, &x, &[0.1, 0.2, 0.3])
            .iter()
            .zip(&all_outputs(&b, 0.3, &x, &[0.1, 0.2, 0.3]))
    {
        assert_close(what, va, vb, 0.0);
    }
}

//! No spec text makes the generator panic: random edits of the shipped specs go through parsing,
//! derivation, lowering and emission, and must come out as code or as a located diagnostic.

use proptest::prelude::*;
use std::path::Path;

const SPECS: [&str; 4] = [
    "two_link_sleigh.toml",
    "two_link_sleigh_study.toml",
    "chaplygin_sleigh.toml",
    "duffing.toml",
];

fn shipped(name: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../models").join(name)).unwrap()
}

/// Replacements that keep the TOML mostly valid, so that the edits reach the mechanics.
const EDITS: [&str; 16] = [
    "0",
    "1",
    "x",
    "theta",
    "delta",
    "u",
    "t",
    "sin(theta)",
    "cos(delta)^2",
    "x_dot",
    "-",
    "*",
    "^",
    "(",
    "1/0",
    "eps",
];

fn mutate(text: &str, cuts: &[(usize, usize, usize)]) -> String {
    let mut s = text.to_string();
    for &(at, len, edit) in cuts {
        if s.is_empty() {
            break;
        }
        let start = at % s.len();
        let end = (start + len % 8).min(s.len());
        if !s.is_char_boundary(start) || !s.is_char_boundary(end) {
            continue;
        }
        s.replace_range(start..end, EDITS[edit % EDITS.len()]);
    }
    s
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn edited_specs_never_panic(which in 0usize..4, cuts in proptest::collection::vec((0usize..10_000, 0usize..8, 0usize..16), 1..4)) {
        let text = mutate(&shipped(SPECS[which]), &cuts);
        let outcome = std::panic::catch_unwind(|| {
            match model_spec::Spec::parse("edited.toml", &text) {
                Ok(spec) => match codegen::generate(&spec) {
                    Ok(code) => assert!(code.starts_with("// @generated")),
                    Err(e) => assert!(e.to_string().starts_with("edited.toml:"), "unlocated error: {e}"),
                },
                Err(d) => assert!(d.to_string().starts_with("edited.toml:")),
            }
        });
        prop_assert!(outcome.is_ok(), "panicked on:\n{}", text);
    }
}

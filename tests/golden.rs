//! The generated code of every shipped model, kept in tests/golden/ as golden files and compiled
//! here: one `NAME.rs` per spec of models/ and the index `models.rs`, exactly what
//! `codegen::Config` writes (with the repository as the display root, as build.rs uses it). Compiling
//! the index from tests/golden/ is also the proof that an index works outside `OUT_DIR`.
//!
//! A change of the generated code shows here as a diff of the golden files, to be read before
//! blessing. Bless an intended change with
//!
//! ```text
//! SLEIGH_BLESS=1 cargo test --release --test golden
//! ```
//!
//! which rewrites tests/golden/ through `Config` (removing the golden files of specs that no
//! longer exist) before comparing. When the old files no longer compile (after a change of the
//! `Model` trait, say), first copy the build's own output, the same bytes:
//! `cp $(ls -td target/release/build/sleigh-*/out | head -1)/*.rs tests/golden/` after a
//! `cargo build --release`, then bless.

mod common;

// The golden files are prettyplease and codegen output, byte for byte: rustfmt must leave them
// alone.
#[path = "golden/models.rs"]
// Generated items the test does not call (parameter names, constants) are part of the files.
#[allow(clippy::all, dead_code)]
#[rustfmt::skip]
mod golden;

use common::{all_outputs, assert_close};
use sleigh_generated::Model;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn specs() -> Vec<PathBuf> {
    let mut specs: Vec<PathBuf> = std::fs::read_dir(root().join("models"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    specs.sort();
    specs
}

/// The `.rs` files of a directory, by name.
fn rust_files(dir: &Path) -> BTreeMap<String, String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "rs"))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read_to_string(&p).unwrap())
        })
        .collect()
}

/// What `Config` writes for the shipped specs into `dir`.
fn generate_into(dir: &Path) -> Vec<PathBuf> {
    codegen::Config::new()
        .out_dir(dir)
        .display_root(root())
        .emit_rerun_if_changed(false)
        .compile_specs(&specs())
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_golden_files_are_what_config_generates() {
    let golden_dir = root().join("tests/golden");
    if std::env::var_os("SLEIGH_BLESS").is_some() {
        let written = generate_into(&golden_dir);
        for stale in rust_files(&golden_dir).keys().map(|n| golden_dir.join(n)) {
            if !written.contains(&stale) {
                std::fs::remove_file(&stale).unwrap();
            }
        }
    }
    let fresh_dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("golden-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&fresh_dir);
    generate_into(&fresh_dir);
    let fresh = rust_files(&fresh_dir);
    std::fs::remove_dir_all(&fresh_dir).unwrap();
    let golden = rust_files(&golden_dir);
    assert_eq!(
        golden.keys().collect::<Vec<_>>(),
        fresh.keys().collect::<Vec<_>>(),
        "tests/golden/ must hold one file per spec of models/ and the index: re-bless (see tests/golden.rs)"
    );
    for (name, code) in &fresh {
        assert!(
            golden[name] == *code,
            "generated code differs from tests/golden/{name}: read the diff, re-bless if intended (see tests/golden.rs)"
        );
    }
}

#[test]
fn generation_is_byte_stable() {
    for path in specs() {
        let spec = model_spec::Spec::from_path(&path).unwrap();
        assert_eq!(
            codegen::generate(&spec).unwrap(),
            codegen::generate(&spec).unwrap(),
            "{}",
            path.display()
        );
    }
}

#[test]
fn the_golden_index_lists_the_shipped_models() {
    assert_eq!(golden::NAMES, sleigh::models::NAMES);
}

/// Each compiled golden model against its spec interpreted at run time, at a few states, times
/// and parameter values: the same kernels evaluated another way, so every trait output agrees
/// far below the contract's 1e-12 (as in tests/compiled_vs_interpreted.rs).
#[test]
fn every_compiled_golden_model_equals_its_interpreted_spec() {
    let mut seed = 11u64;
    let mut next = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for name in golden::NAMES {
        let mut compiled = golden::by_name(name).unwrap();
        let spec = model_spec::Spec::from_path(&root().join(format!("models/{name}.toml"))).unwrap();
        let mut interpreted = codegen::interpret(&spec).unwrap();
        assert_eq!(compiled.info(), interpreted.info(), "{name}: model info differs");
        for case in 0..4 {
            if case > 0 {
                let params: Vec<f64> = compiled.params().iter().map(|p| p * (1.0 + 0.1 * next())).collect();
                compiled.set_params(&params);
                interpreted.set_params(&params);
            }
            let x: Vec<f64> = (0..compiled.dim()).map(|_| next()).collect();
            let group: Vec<f64> = compiled.info().group_names.iter().map(|_| next()).collect();
            let t = 3.0 * next();
            let a = all_outputs(&*compiled, t, &x, &group);
            let b = all_outputs(&interpreted, t, &x, &group);
            for ((what, va), (_, vb)) in a.iter().zip(&b) {
                assert_close(&format!("{name} {what}, case {case}"), va, vb, 1e-12);
            }
        }
    }
}

//! The fuzzers' saved corpora, replayed on stable: every input in fuzz/corpus/spec_to_code/ and
//! fuzz/regressions/, and the seeds it grew from (the shipped models and the bad-spec suites),
//! goes through the same check as the cargo-fuzz target (`sleigh::fuzzing::check_spec_bytes`);
//! every command line in fuzz/corpus/cli_args/ through `sleigh::fuzzing::check_cli_bytes`; so CI
//! keeps what fuzzing found without nightly.

use std::path::{Path, PathBuf};

fn inputs(dirs: &[&str]) -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in dirs {
        let Ok(entries) = std::fs::read_dir(root.join(dir)) else {
            continue;
        };
        for entry in entries {
            let path = entry.unwrap().path();
            if path.is_file() {
                files.push(path);
            }
        }
    }
    // A fixed order, so that a failure report is the same run to run.
    files.sort();
    files
}

#[test]
fn spec_corpus_never_panics() {
    replay(
        &[
            "fuzz/corpus/spec_to_code",
            "fuzz/regressions",
            "models",
            "model-spec/tests/bad",
            "codegen/tests/bad",
        ],
        sleigh::fuzzing::check_spec_bytes,
    );
}

#[test]
fn cli_corpus_never_panics() {
    replay(&["fuzz/corpus/cli_args"], sleigh::fuzzing::check_cli_bytes);
}

fn replay(dirs: &[&str], check: fn(&[u8])) {
    let files = inputs(dirs);
    let corpus = files
        .iter()
        .filter(|p| p.starts_with(Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz")))
        .count();
    assert!(corpus > 0, "the fuzz corpus is missing");
    // The fuzzer runs the check on the main thread (8 MiB of stack); a test thread has 2 MiB by
    // default, so give each check the fuzzer's stack to replay the same conditions.
    let failures = std::thread::Builder::new()
        .stack_size(8 << 20)
        .spawn(move || {
            let mut failures = Vec::new();
            for path in &files {
                let bytes = std::fs::read(path).unwrap();
                if let Err(cause) = std::panic::catch_unwind(|| check(&bytes)) {
                    let cause = cause
                        .downcast_ref::<String>()
                        .cloned()
                        .or_else(|| cause.downcast_ref::<&str>().map(|s| s.to_string()))
                        .unwrap_or_default();
                    failures.push(format!("{}: {cause}", path.display()));
                }
            }
            failures
        })
        .unwrap()
        .join()
        .unwrap();
    assert!(
        failures.is_empty(),
        "inputs that fail the fuzz check:\n{}",
        failures.join("\n")
    );
}

/// The check itself catches what it should: a spec error that names the file passes, and the
/// shipped models go all the way through evaluation.
#[test]
fn check_accepts_good_and_located_bad_specs() {
    sleigh::fuzzing::check_spec_bytes(b"");
    sleigh::fuzzing::check_spec_bytes(b"\xff\xfe not utf-8 [model");
    let spec = std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("models/duffing.toml")).unwrap();
    sleigh::fuzzing::check_spec_bytes(&spec);
}

/// The command-line check passes good and refused command lines alike (a refusal is fine when
/// it is one line naming its flag), a NUL byte and a 20,000-character name included.
#[test]
fn cli_check_accepts_good_and_refused_command_lines() {
    for line in [
        "",
        "--help",
        "eval\nduffing\n--state\n1,2",
        "eval\nduffing\n--state\n1,nan",
        "eval\nduffing\n--state\n1,2\n--set\nk=1,,c=2",
        "continue-orbit\ntwo_link_sleigh\n--guess\n1,2,3,4\n--param\nOmega\n--range\n27:17",
        "basin\nduffing\n--base\n0,0\n--x\nx=-1e308:1e308:3\n--y\nv=0:1:2",
        "eval\n\u{0}\u{7}\n--state",
    ] {
        sleigh::fuzzing::check_cli_bytes(line.as_bytes());
    }
    let long = format!("eval\n{}\n--state\n1", "x".repeat(20_000));
    sleigh::fuzzing::check_cli_bytes(long.as_bytes());
}

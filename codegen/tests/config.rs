//! `Config`, the build-script entry point, as a build script uses it: on the shipped specs, in
//! temporary directories (removed at the end of each test).
//!
//! The behaviour asked of it: files are written only when their content changes (so unchanged
//! specs trigger no recompilation), two specs with one model name are an error naming both
//! files, a missing `OUT_DIR` without an explicit output directory is an error and not a panic,
//! and the index refers to the files it wrote wherever they are. That the index compiles from a
//! directory other than `OUT_DIR` is shown by the root crate's tests/golden.rs, which compiles
//! the index of its golden directory; here its includes are resolved and parsed with `syn`.
//!
//! Two tests need an environment of their own (no `OUT_DIR`, or a stdout to read): they run
//! this test binary again as a child process, filtered to themselves.

use codegen::{Config, Error};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, SystemTime};

/// Set in the child process of a test that re-runs itself.
const CHILD: &str = "CODEGEN_CONFIG_TEST_CHILD";

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../models")
        .join(format!("{name}.toml"))
}

/// A fresh directory under the system's temporary directory, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(test: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("codegen-config-{}-{test}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }

    fn join(&self, relative: &str) -> PathBuf {
        self.0.join(relative)
    }

    /// A copy of a shipped spec at `relative`, with `edit` applied to its text.
    fn spec(&self, relative: &str, shipped_name: &str, edit: impl Fn(String) -> String) -> PathBuf {
        let path = self.join(relative);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, edit(std::fs::read_to_string(shipped(shipped_name)).unwrap())).unwrap();
        path
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn quiet() -> Config {
    let mut c = Config::new();
    c.emit_rerun_if_changed(false);
    c
}

fn modified(path: &Path) -> SystemTime {
    std::fs::metadata(path).unwrap().modified().unwrap()
}

/// Runs `test` of this binary in a child process with `env` set and `OUT_DIR` removed.
fn in_child(test: &str, env: &[(&str, &Path)]) -> std::process::Output {
    let mut cmd = Command::new(std::env::current_exe().unwrap());
    cmd.args([test, "--exact", "--nocapture", "--test-threads=1"])
        .env(CHILD, "1")
        .env_remove("OUT_DIR");
    for (k, v) in env {
        cmd.env(k, v);
    }
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "child {test} failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    // The filter must have matched: a misspelt name would run nothing and pass.
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("1 passed"),
        "child {test} did not run"
    );
    out
}

#[test]
fn default_is_new() {
    assert_eq!(format!("{:?}", Config::default()), format!("{:?}", Config::new()));
}

#[test]
fn a_custom_out_dir_gets_every_model_and_an_index_that_includes_them_from_there() {
    let dir = TempDir::new("custom");
    let out = dir.join("deeper/out");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    // Given out of order and one twice: the order of the outputs is that of the paths.
    let specs = [shipped("duffing"), shipped("chaplygin_sleigh"), shipped("duffing")];
    let written = quiet().out_dir(&out).display_root(&root).compile_specs(&specs).unwrap();
    let expected: Vec<PathBuf> = ["chaplygin_sleigh.rs", "duffing.rs", "models.rs"]
        .iter()
        .map(|f| out.join(f))
        .collect();
    assert_eq!(written, expected);
    let mut listed: Vec<_> = std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().path()).collect();
    listed.sort();
    assert_eq!(listed, expected, "the output directory holds exactly the written files");

    // Each model file is what `generate` gives, its header naming the spec from the root.
    for name in ["chaplygin_sleigh", "duffing"] {
        let spec = model_spec::Spec::from_path(&shipped(name)).unwrap();
        let code = std::fs::read_to_string(out.join(format!("{name}.rs"))).unwrap();
        assert_eq!(
            code,
            codegen::generate_named(&spec, &format!("models/{name}.toml")).unwrap()
        );
        assert!(code.contains(&format!("from `models/{name}.toml`")), "{name}: header");
    }

    // The index names no environment variable: every `include!` is a literal path relative to
    // the index, naming a file next to it that parses as Rust.
    let index = std::fs::read_to_string(out.join("models.rs")).unwrap();
    assert!(!index.contains("OUT_DIR") && !index.contains("env!"), "{index}");
    let file = syn::parse_file(&index).unwrap();
    let mut included = Vec::new();
    for item in &file.items {
        let syn::Item::Mod(m) = item else { continue };
        let (_, items) = m.content.as_ref().expect("an inline module");
        let [syn::Item::Macro(mac)] = items.as_slice() else {
            panic!("module {} is not one include!", m.ident)
        };
        assert!(mac.mac.path.is_ident("include"));
        let target: syn::LitStr = mac.mac.parse_body().unwrap();
        let target = Path::new(&target.value()).to_path_buf();
        assert!(target.is_relative(), "{}", target.display());
        syn::parse_file(&std::fs::read_to_string(out.join(&target)).unwrap()).unwrap();
        included.push(format!("{}:{}", m.ident, target.display()));
    }
    assert_eq!(included, ["chaplygin_sleigh:chaplygin_sleigh.rs", "duffing:duffing.rs"]);
    assert!(index.contains(r#"pub const NAMES: &[&str] = &["chaplygin_sleigh", "duffing"];"#));
}

#[test]
fn unchanged_files_are_not_rewritten_and_changed_ones_are() {
    let dir = TempDir::new("unchanged");
    let out = dir.join("out");
    let duffing = dir.spec("specs/duffing.toml", "duffing", |s| s);
    let sleigh = dir.spec("specs/chaplygin_sleigh.toml", "chaplygin_sleigh", |s| s);
    let specs = [duffing.clone(), sleigh];
    let written = quiet().out_dir(&out).compile_specs(&specs).unwrap();
    // Back-date every output, so that a rewrite shows whatever the file system's time
    // resolution.
    let old = SystemTime::UNIX_EPOCH + Duration::from_secs(1_000_000_000);
    for f in &written {
        std::fs::File::options()
            .write(true)
            .open(f)
            .unwrap()
            .set_modified(old)
            .unwrap();
    }
    assert_eq!(quiet().out_dir(&out).compile_specs(&specs).unwrap(), written);
    for f in &written {
        assert_eq!(modified(f), old, "{} was rewritten with the same content", f.display());
    }

    // A changed default rewrites that model alone; the index (same names) stays.
    let before = std::fs::read_to_string(out.join("duffing.rs")).unwrap();
    let text = std::fs::read_to_string(&duffing).unwrap();
    let edited = text.replace(
        "value = 0.1, doc = \"viscous damping\"",
        "value = 0.25, doc = \"viscous damping\"",
    );
    assert_ne!(edited, text, "the edit must apply to the shipped duffing.toml");
    std::fs::write(&duffing, edited).unwrap();
    quiet().out_dir(&out).compile_specs(&specs).unwrap();
    let after = std::fs::read_to_string(out.join("duffing.rs")).unwrap();
    assert_ne!(after, before);
    assert!(after.contains("c: 0.25f64"), "the new default is in the generated code");
    assert_ne!(modified(&out.join("duffing.rs")), old);
    assert_eq!(modified(&out.join("chaplygin_sleigh.rs")), old);
    assert_eq!(modified(&out.join("models.rs")), old);
}

#[test]
fn two_specs_of_one_model_name_are_an_error_naming_both_files_and_nothing_is_written() {
    let dir = TempDir::new("duplicate");
    let first = dir.spec("a/duffing.toml", "duffing", |s| s);
    let second = dir.spec("b/oscillator.toml", "duffing", |s| s);
    let out = dir.join("out");
    let err = quiet().out_dir(&out).compile_specs(&[&second, &first]).unwrap_err();
    let Error::DuplicateModel {
        name,
        first: f,
        second: s,
    } = &err
    else {
        panic!("expected a duplicate model, got {err}")
    };
    assert_eq!((name.as_str(), f, s), ("duffing", &first, &second));
    let message = err.to_string();
    for path in [&first, &second] {
        assert!(message.contains(&path.display().to_string()), "{message}");
    }
    assert!(message.contains("[model] name"), "says what to change: {message}");
    assert!(!out.exists(), "nothing is written when a spec is refused");
}

#[test]
fn a_model_named_like_the_index_is_refused() {
    let dir = TempDir::new("reserved");
    let spec = dir.spec("models.toml", "duffing", |s| {
        s.replace("name = \"duffing\"", "name = \"models\"")
    });
    let err = quiet().out_dir(dir.join("out")).compile_specs(&[&spec]).unwrap_err();
    assert!(
        matches!(&err, Error::ReservedName { name, .. } if name == "models"),
        "{err}"
    );
    assert!(err.to_string().contains(&spec.display().to_string()), "{err}");
}

#[test]
fn a_bad_spec_is_a_located_diagnostic_and_a_missing_one_names_its_path() {
    let dir = TempDir::new("bad");
    let bad = dir.spec("specs/bad.toml", "duffing", |s| {
        s.replace("[coordinates]", "[coordinates]\nx = 3")
    });
    let err = quiet()
        .out_dir(dir.join("out"))
        .display_root(&dir.0)
        .compile_specs(&[&bad])
        .unwrap_err();
    assert!(matches!(err, Error::Generate { .. }), "{err:?}");
    // Shown relative to the display root, with a line and column.
    assert!(err.to_string().starts_with("specs/bad.toml:"), "{err}");

    let missing = dir.join("specs/missing.toml");
    let err = quiet().out_dir(dir.join("out")).compile_specs(&[&missing]).unwrap_err();
    assert!(matches!(err, Error::Io { .. }), "{err:?}");
    assert!(err.to_string().starts_with(&missing.display().to_string()), "{err}");
    assert!(std::error::Error::source(&err).is_some());
}

#[test]
fn without_out_dir_and_without_an_explicit_one_it_is_a_clear_error() {
    if std::env::var_os(CHILD).is_none() {
        in_child("without_out_dir_and_without_an_explicit_one_it_is_a_clear_error", &[]);
        return;
    }
    assert!(std::env::var_os("OUT_DIR").is_none());
    let err = quiet().compile_specs(&[shipped("duffing")]).unwrap_err();
    assert!(matches!(err, Error::NoOutputDirectory), "{err:?}");
    let message = err.to_string();
    assert!(
        message.contains("OUT_DIR") && message.contains("Config::out_dir"),
        "{message}"
    );
}

#[test]
fn rerun_if_changed_is_printed_for_every_spec_unless_turned_off() {
    if std::env::var_os(CHILD).is_none() {
        let dir = TempDir::new("rerun");
        let out = in_child(
            "rerun_if_changed_is_printed_for_every_spec_unless_turned_off",
            &[("CODEGEN_CONFIG_TEST_OUT", &dir.0)],
        );
        let stdout = String::from_utf8_lossy(&out.stdout);
        // The first line follows libtest's `test NAME ... ` on the same line.
        let lines: Vec<&str> = stdout
            .lines()
            .filter_map(|l| l.find("cargo:").map(|at| &l[at..]))
            .collect();
        let expected: Vec<String> = ["chaplygin_sleigh", "duffing"]
            .iter()
            .map(|n| format!("cargo:rerun-if-changed={}", shipped(n).display()))
            .collect();
        // Once from Config::new() (on by default), not at all from the run with it off.
        assert_eq!(lines, expected);
        return;
    }
    let out = PathBuf::from(std::env::var_os("CODEGEN_CONFIG_TEST_OUT").unwrap());
    let specs = [shipped("duffing"), shipped("chaplygin_sleigh")];
    Config::new().out_dir(&out).compile_specs(&specs).unwrap();
    quiet().out_dir(&out).compile_specs(&specs).unwrap();
}

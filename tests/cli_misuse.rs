//! The command line misused, every way a user can: wrong state lengths, unknown models and
//! parameters, values that are not numbers or not finite, empty and inverted ranges, missing
//! files, a directory or an empty or unreadable file where a spec belongs. Each must end with
//! exit code 2, exactly one line on stderr naming what is wrong, nothing on stdout, and no panic
//! (the contract of shared/design/cli.md).

use std::path::{Path, PathBuf};
use std::process::Command;

struct Outcome {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn sleigh(args: &[String]) -> Outcome {
    let out = Command::new(env!("CARGO_BIN_EXE_sleigh"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("run sleigh");
    Outcome {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// What is wrong with the outcome of a misuse, if anything.
fn violation(o: &Outcome, names: &str) -> Option<String> {
    let lines: Vec<&str> = o.stderr.lines().collect();
    if o.stderr.contains("panicked") || o.stderr.contains("RUST_BACKTRACE") {
        Some(format!("panicked: {:?}", o.stderr))
    } else if o.code != Some(2) {
        Some(format!("exit code {:?}, not 2 (stderr {:?})", o.code, o.stderr))
    } else if !o.stdout.is_empty() {
        Some(format!("printed on stdout: {:?}", o.stdout))
    } else if lines.len() != 1 {
        Some(format!("{} lines on stderr, not 1: {:?}", lines.len(), o.stderr))
    } else if !lines[0].contains(names) {
        Some(format!("the error does not name `{names}`: {:?}", lines[0]))
    } else {
        None
    }
}

/// Files the cases point at: an empty spec, one that cannot be read as text (no permissions
/// for a normal user; not UTF-8 either, so that it fails the same way when run as root), a
/// directory, and a path that does not exist.
struct Files {
    empty: String,
    unreadable: String,
    dir: String,
    missing: String,
}

fn files() -> Files {
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("cli_misuse_{}", std::process::id()));
    std::fs::create_dir_all(root.join("a_directory.toml")).unwrap();
    let empty = root.join("empty.toml");
    std::fs::write(&empty, "").unwrap();
    let unreadable = root.join("unreadable.toml");
    std::fs::write(&unreadable, b"\xff\xfe[model]\nname = \"x\"\n").unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&unreadable, std::fs::Permissions::from_mode(0o000)).unwrap();
    }
    let s = |p: &Path| p.to_str().unwrap().to_string();
    Files {
        empty: s(&empty),
        unreadable: s(&unreadable),
        dir: s(&root.join("a_directory.toml")),
        missing: s(&root.join("no_such_spec.toml")),
    }
}

/// Splits a command line on spaces; `''` stands for an empty argument.
fn split(line: &str) -> Vec<String> {
    line.split(' ')
        .map(|w| if w == "''" { String::new() } else { w.to_string() })
        .collect()
}

/// (arguments, a word the one-line error must contain).
#[rustfmt::skip]
const CASES: &[(&str, &str)] = &[
    // Wrong state length.
    ("eval two_link_sleigh --state 1,2 --json", "--state"),
    ("eval two_link_sleigh --state '' --json", "--state"),
    ("simulate duffing --state 1 --t-end 1 --json", "--state"),
    ("simulate duffing --state 1,2 --t-end 1 --group 1 --json", "--group"),
    ("continue-equilibria two_link_sleigh --energy 1 --param eps --range 0.1:0.2 --start 1,2 --json", "--start"),
    // Unknown model.
    ("eval no_such_model --state 1,2 --json", "no_such_model"),
    ("simulate no_such_model --state 1,2 --t-end 1 --json", "no_such_model"),
    ("equilibria no_such_model --energy 1 --json", "no_such_model"),
    ("continue-equilibria no_such_model --energy 1 --param eps --range 0:1 --json", "no_such_model"),
    // Unknown parameter, malformed --set.
    ("eval duffing --state 1,2 --set zz=1 --json", "zz"),
    ("eval duffing --state 1,2 --set beta --json", "beta"),
    ("simulate duffing --state 1,2 --t-end 1 --set zz=1 --json", "zz"),
    ("equilibria two_link_sleigh --energy 1 --set zz=1 --json", "zz"),
    ("continue-equilibria two_link_sleigh --energy 1 --param eps --range 0:1 --set zz=1 --json", "zz"),
    ("continue-equilibria two_link_sleigh --energy 1 --param zz --range 0:1 --json", "zz"),
    // Values that are not numbers, or not finite.
    ("eval duffing --state a,2 --json", "--state"),
    ("eval duffing --state nan,2 --json", "--state"),
    ("eval duffing --state 1,inf --json", "--state"),
    ("eval duffing --state 1,2 --set beta=abc --json", "beta"),
    ("eval duffing --state 1,2 --set beta=NaN --json", "beta"),
    ("eval duffing --state 1,2 --t abc --json", "--t"),
    ("eval duffing --state 1,2 --t nan --json", "--t"),
    ("simulate duffing --state 1,nan --t-end 1 --json", "--state"),
    ("simulate duffing --state 1,2 --t-end abc --json", "--t-end"),
    ("simulate duffing --state 1,2 --t-end nan --json", "--t-end"),
    ("simulate duffing --state 1,2 --t-end -1 --json", "--t-end"),
    ("simulate duffing --state 1,2 --t-end 1 --rtol nan --json", "--rtol"),
    ("simulate duffing --state 1,2 --t-end 1 --rtol -1 --json", "--rtol"),
    ("equilibria two_link_sleigh --energy abc --json", "--energy"),
    ("equilibria two_link_sleigh --energy nan --json", "--energy"),
    ("continue-equilibria two_link_sleigh --energy nan --param eps --range 0:1 --json", "--energy"),
    ("new chain --links abc", "--links"),
    ("new chain --links 0", "--links"),
    ("new chain --links -1", "--links"),
    ("reproduce --threads abc", "--threads"),
    // Empty, inverted and non-numeric ranges.
    ("equilibria two_link_sleigh --energy 1 --shape-box 1:1 --json", "--shape-box"),
    ("equilibria two_link_sleigh --energy 1 --shape-box 2:1 --json", "--shape-box"),
    ("equilibria two_link_sleigh --energy 1 --shape-box a:b --json", "--shape-box"),
    ("equilibria two_link_sleigh --energy 1 --shape-box 1 --json", "--shape-box"),
    ("continue-equilibria two_link_sleigh --energy 1 --param eps --range 1:1 --json", "--range"),
    ("continue-equilibria two_link_sleigh --energy 1 --param eps --range 2:1 --json", "--range"),
    ("continue-equilibria two_link_sleigh --energy 1 --param eps --range a:b --json", "--range"),
    ("continue-equilibria two_link_sleigh --energy 1 --param eps --range nan:1 --json", "--range"),
    // Arguments missing altogether, unknown commands and flags.
    ("eval duffing --json", "--state"),
    ("merge", "FILES"),
    ("no-such-command", "no-such-command"),
    ("models --no-such-flag", "--no-such-flag"),
    // Files to write that cannot be written.
    ("codegen models/duffing.toml -o /nonexistent-dir/x.rs", "/nonexistent-dir/x.rs"),
    ("simulate duffing --state 1,2 --t-end 1 --csv /nonexistent-dir/x.csv --json", "/nonexistent-dir/x.csv"),
    ("new chain --links 2 --out /nonexistent-dir/x.toml", "/nonexistent-dir/x.toml"),
];

/// Where a spec (or a model given as a path) is taken: the command, then SPEC, then the rest.
#[rustfmt::skip]
const SPEC_COMMANDS: &[(&str, &str)] = &[
    ("check", ""),
    ("codegen", ""),
    ("eval", "--state 1,2 --json"),
    ("simulate", "--state 1,2 --t-end 1 --json"),
    ("equilibria", "--energy 1 --json"),
    ("continue-equilibria", "--energy 1 --param eps --range 0:1 --json"),
];

fn cases(f: &Files) -> Vec<(Vec<String>, String)> {
    let mut all: Vec<(Vec<String>, String)> = CASES
        .iter()
        .map(|(line, names)| (split(line), names.to_string()))
        .collect();
    for path in [&f.missing, &f.dir, &f.empty, &f.unreadable] {
        for (command, rest) in SPEC_COMMANDS {
            let mut args = vec![command.to_string(), path.clone()];
            if !rest.is_empty() {
                args.extend(split(rest));
            }
            all.push((args, path.clone()));
        }
        all.push((vec!["merge".to_string(), path.clone()], path.clone()));
    }
    // An existing file is kept without --force (a scratch file: never risk a real spec).
    let mut args = split("new chain --links 2 --out");
    args.push(f.empty.clone());
    all.push((args, f.empty.clone()));
    all
}

/// Misuses that do not meet the contract yet: clap's own errors, several lines with a usage
/// block. Each must still exit with code 2, print nothing on stdout and not panic; the test
/// fails when one of them meets the whole contract, so that this list stays true.
const PENDING: &[&str] = &[
    "eval duffing --state 1,2 --t abc --json",
    "simulate duffing --state 1,2 --t-end abc --json",
    "simulate duffing --state 1,2 --t-end 1 --rtol -1 --json",
    "equilibria two_link_sleigh --energy abc --json",
    "new chain --links abc",
    "new chain --links -1",
    "reproduce --threads abc",
    "eval duffing --json",
    "merge",
    "no-such-command",
    "models --no-such-flag",
];

#[test]
fn every_misuse_is_one_clear_line_and_exit_code_2() {
    let f = files();
    // Every command `sleigh --help` lists is covered here (or takes no input that can be wrong).
    let help = sleigh(&["--help".to_string()]).stdout;
    for command in [
        "models",
        "check",
        "codegen",
        "eval",
        "new",
        "simulate",
        "reproduce",
        "equilibria",
        "continue-equilibria",
        "merge",
    ] {
        assert!(help.contains(command), "`sleigh --help` no longer lists {command}");
    }
    let mut failures = Vec::new();
    let mut fixed = Vec::new();
    for (args, names) in cases(&f) {
        let outcome = sleigh(&args);
        let pending = PENDING.iter().any(|p| split(p) == args);
        let shown = format!("sleigh {}", args.join(" "));
        match (violation(&outcome, &names), pending) {
            (None, false) => {}
            (None, true) => fixed.push(shown),
            (Some(why), false) => failures.push(format!("{shown}: {why}")),
            (Some(why), true) => {
                // The weaker contract every misuse must meet already.
                let weak = outcome.code == Some(2) && outcome.stdout.is_empty() && !outcome.stderr.contains("panicked");
                if !weak {
                    failures.push(format!("{shown}: {why}"));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "misuses not reported as the contract says:\n{}",
        failures.join("\n")
    );
    assert!(
        fixed.is_empty(),
        "these misuses now meet the contract: remove them from PENDING:\n{}",
        fixed.join("\n")
    );
}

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
    // Specs too large for the symbolic engine (codegen/tests/bad), and a number too long to read.
    ("check codegen/tests/bad/power_of_sum.toml", "expression too large"),
    ("codegen codegen/tests/bad/nested_sin.toml", "expression too large"),
    ("check codegen/tests/bad/nested_sin_second_derivative.toml", "expression too large"),
    ("eval codegen/tests/bad/deep_definitions.toml --state 1,2 --json", "expression too large"),
    ("check model-spec/tests/bad/number_too_long.toml", "1601 digits"),
    // Files to write that cannot be written.
    ("codegen models/duffing.toml -o /nonexistent-dir/x.rs", "/nonexistent-dir/x.rs"),
    ("simulate duffing --state 1,2 --t-end 1 --csv /nonexistent-dir/x.csv --json", "/nonexistent-dir/x.csv"),
    ("new chain --links 2 --out /nonexistent-dir/x.toml", "/nonexistent-dir/x.toml"),
    // Periodic orbits and their continuation.
    ("orbit two_link_sleigh --guess 1,2 --json", "--guess"),
    ("orbit no_such_model --guess 0.5,0,0,0 --json", "no_such_model"),
    ("orbit two_link_sleigh --guess 0.5,0,0,0 --set zz=1 --json", "zz"),
    ("orbit two_link_sleigh --guess nan,0,0,0 --json", "--guess"),
    ("orbit two_link_sleigh --guess 0.5,0,0,0 --periods 0 --json", "--periods"),
    ("orbit two_link_sleigh --guess 0.5,0,0,0 --periods abc --json", "--periods"),
    ("orbit two_link_sleigh --guess 0.5,0,0,0 --forcing-param zz --json", "zz"),
    ("continue-orbit two_link_sleigh --guess 1,2 --param eps --range 0.1:0.2 --json", "--guess"),
    ("continue-orbit no_such_model --guess 0.5,0,0,0 --param eps --range 0.1:0.2 --json", "no_such_model"),
    ("continue-orbit two_link_sleigh --guess 0.5,0,0,0 --param zz --range 0.1:0.2 --json", "zz"),
    ("continue-orbit two_link_sleigh --guess 0.5,0,0,0 --param eps --range 1:1 --json", "--range"),
    ("continue-orbit two_link_sleigh --guess 0.5,0,0,0 --param eps --range 2:1 --json", "--range"),
    ("continue-orbit two_link_sleigh --guess 0.5,0,0,0 --param eps --range a:b --json", "--range"),
    ("continue-bifurcation two_link_sleigh --guess 1,2 --param eps --param2 c --type LP --range 0.1:0.2 --range2 0:1 --json", "--guess"),
    ("continue-bifurcation no_such_model --guess 0.5,0,0,0 --param eps --param2 c --type LP --range 0.1:0.2 --range2 0:1 --json", "no_such_model"),
    ("continue-bifurcation two_link_sleigh --guess 0.5,0,0,0 --param zz --param2 c --type LP --range 0.1:0.2 --range2 0:1 --json", "zz"),
    ("continue-bifurcation two_link_sleigh --guess 0.5,0,0,0 --param eps --param2 zz --type LP --range 0.1:0.2 --range2 0:1 --json", "zz"),
    ("continue-bifurcation two_link_sleigh --guess 0.5,0,0,0 --param eps --param2 eps --type LP --range 0.1:0.2 --range2 0:1 --json", "--param2"),
    ("continue-bifurcation two_link_sleigh --guess 0.5,0,0,0 --param eps --param2 c --type XX --range 0.1:0.2 --range2 0:1 --json", "--type"),
    ("continue-bifurcation two_link_sleigh --guess 0.5,0,0,0 --param eps --param2 c --type LP --range 1:1 --range2 0:1 --json", "--range"),
    ("continue-bifurcation two_link_sleigh --guess 0.5,0,0,0 --param eps --param2 c --type LP --range 0.1:0.2 --range2 2:1 --json", "--range2"),
    ("continue-bifurcation two_link_sleigh --guess 0.5,0,0,0 --param eps --param2 c --type LP --range 0.1:0.2 --range2 a:b --json", "--range2"),
    // Basins: grid axes STATE=LO:HI:N, shards.
    ("basin two_link_sleigh --base 1,2 --x u=0:1:3 --y delta=0:1:3 --json", "--base"),
    ("basin no_such_model --base 0.5,0,0,0 --x u=0:1:3 --y delta=0:1:3 --json", "no_such_model"),
    ("basin two_link_sleigh --base 0.5,0,0,0 --x u=0:1:3 --y delta=0:1:3 --set zz=1 --json", "zz"),
    ("basin two_link_sleigh --base nan,0,0,0 --x u=0:1:3 --y delta=0:1:3 --json", "--base"),
    ("basin two_link_sleigh --base 0.5,0,0,0 --x zz=0:1:3 --y delta=0:1:3 --json", "zz"),
    ("basin two_link_sleigh --base 0.5,0,0,0 --x u=1:1:3 --y delta=0:1:3 --json", "--x"),
    ("basin two_link_sleigh --base 0.5,0,0,0 --x u=2:1:3 --y delta=0:1:3 --json", "--x"),
    ("basin two_link_sleigh --base 0.5,0,0,0 --x u=a:b:3 --y delta=0:1:3 --json", "--x"),
    ("basin two_link_sleigh --base 0.5,0,0,0 --x u=0:1:0 --y delta=0:1:3 --json", "--x"),
    ("basin two_link_sleigh --base 0.5,0,0,0 --x u=0:1:3 --y delta=2:1:3 --json", "--y"),
    ("basin two_link_sleigh --base 0.5,0,0,0 --x u=0:1:3 --y delta=0:1:3 --observe zz --json", "zz"),
    ("basin two_link_sleigh --base 0.5,0,0,0 --x u=0:1:3 --y delta=0:1:3 --threshold nan --json", "--threshold"),
    ("basin two_link_sleigh --base 0.5,0,0,0 --x u=0:1:3 --y delta=0:1:3 --tasks 0 --json", "tasks"),
    ("basin two_link_sleigh --base 0.5,0,0,0 --x u=0:1:3 --y delta=0:1:3 --task-id 5 --tasks 2 --json", "5"),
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
    ("orbit", "--guess 1,0 --json"),
    ("continue-orbit", "--guess 1,0 --param eps --range 0:1 --json"),
    ("continue-bifurcation", "--guess 1,0 --param eps --param2 c --type LP --range 0:1 --range2 0:1 --json"),
    ("basin", "--base 1,0 --x v=0:1:3 --y x=0:1:3 --json"),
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

/// Misuses that do not meet the contract yet, each with what is wrong. They are only checked not
/// to panic; the test fails when one of them meets the whole contract, so that this list stays
/// true (remove the entry then).
#[rustfmt::skip]
const PENDING: &[(&str, &str)] = &[];

/// The commands `sleigh --help` lists (clap's own `help` aside).
fn listed_commands() -> Vec<String> {
    let help = sleigh(&["--help".to_string()]).stdout;
    help.lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .map(str::to_string)
        .collect()
}

#[test]
fn every_misuse_is_one_clear_line_and_exit_code_2() {
    let f = files();
    let commands = listed_commands();
    assert!(
        commands.len() >= 10,
        "cannot read the commands from `sleigh --help`: {commands:?}"
    );
    let cases: Vec<_> = cases(&f)
        .into_iter()
        // A case of a command this build does not have (yet) is skipped, an unknown command
        // on purpose aside.
        .filter(|(args, _)| commands.contains(&args[0]) || args[0] == "no-such-command")
        .collect();
    // Every command is misused at least once.
    for command in &commands {
        assert!(
            cases.iter().any(|(args, _)| &args[0] == command),
            "no misuse case for `sleigh {command}`"
        );
    }
    let mut failures = Vec::new();
    let mut fixed = Vec::new();
    for (args, names) in cases {
        let outcome = sleigh(&args);
        let pending = PENDING.iter().any(|(p, _)| split(p) == args);
        let shown = format!("sleigh {}", args.join(" "));
        match (violation(&outcome, &names), pending) {
            (None, false) => {}
            (None, true) => fixed.push(shown),
            (Some(why), false) => failures.push(format!("{shown}: {why}")),
            (Some(_), true) if outcome.stderr.contains("panicked") => failures.push(format!("{shown}: panicked")),
            (Some(_), true) => {}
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

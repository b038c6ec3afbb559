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
    root: String,
    /// A copy of models/duffing.toml, to be (not) overwritten.
    spec: String,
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
    let spec = root.join("spec.toml");
    std::fs::copy(Path::new(env!("CARGO_MANIFEST_DIR")).join("models/duffing.toml"), &spec).unwrap();
    // Names the generated code cannot use: a model called `model`, a parameter called `self`.
    let duffing = std::fs::read_to_string(&spec).unwrap();
    std::fs::write(
        root.join("model_named_model.toml"),
        duffing.replace("name = \"duffing\"", "name = \"model\""),
    )
    .unwrap();
    let self_param = duffing.replace("\nk     = ", "\nself  = ").replace("k*x^2", "self*x^2");
    std::fs::write(root.join("parameter_named_self.toml"), self_param).unwrap();
    let s = |p: &Path| p.to_str().unwrap().to_string();
    Files {
        root: s(&root),
        spec: s(&spec),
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
    ("eval two_link_sleigh --state 1,2,3,4 --group 1,2 --json", "--group"),
    // The friction check: a model without constraints, a load that is not positive.
    ("orbit duffing --guess 0.5,0 --friction 0.5 --normal-load 1 --json", "no constraints"),
    ("orbit two_link_sleigh --guess 15,0,0,0 --friction 0.5 --normal-load -1 --json", "--normal-load"),
    ("continue-equilibria two_link_sleigh --energy 1 --param eps --range 0.1:0.2 --start 1,2 --json", "--start"),
    ("equilibrium duffing --set A=0 --guess 1 --json", "--guess"),
    ("lyapunov duffing --state 1 --t-end 10 --json", "--state"),
    ("cycle duffing --set A=0 --guess 1 --json", "--guess"),
    ("cycle duffing --set A=0 --guess 0,0 --json", "is an equilibrium"),
    ("cycle duffing --guess 1,0 --json", "autonomous model"),
    ("continue-cycle duffing --set A=0 --guess 1,0 --param zz --range 0:1 --json", "zz"),
    ("continue-cycle duffing --set A=0 --from-hopf 1 --param c --range 0:1 --json", "--start"),
    ("continue-equilibrium-curve duffing --set A=0 --start 0,0 --param c --param2 c --type H --range -1:1 --range2 -1:1 --json", "--param2"),
    ("continue-equilibrium-curve duffing --set A=0 --start 0,0 --param c --param2 k --type XX --range -1:1 --range2 -1:2 --json", "--type"),
    ("continue-equilibrium-curve duffing --set A=0 --start 0,0 --param c --param2 k --type H --range 1:2 --range2 -1:2 --json", "--range"),
    ("lyapunov duffing --state 1,0 --t-end 10 --transient 10 --json", "later than the transient"),
    ("lyapunov duffing --state 1,0 --t-end 10 --interval 0 --json", "interval"),
    ("lyapunov no_such_model --state 1,0 --t-end 10 --json", "no_such_model"),
    ("lyapunov duffing --state 1,0 --t-end 10 --set zz=1 --json", "zz"),
    ("regime duffing --state 1,0 --x zz=0:1:3 --y A=0:1:3", "zz"),
    ("regime duffing --state 1,0 --x A=0:1:3 --y A=0:2:3", "same parameter"),
    ("regime duffing --state 1,0 --x A=0:1:3 --y c=0:1:3 --periods 4", "--periods"),
    ("regime duffing --state 1 --x A=0:1:3 --y c=0:1:3", "--state"),
    ("continue-equilibria duffing --set A=0 --start 1 --param k --range 0:2 --json", "--start"),
    // Equilibria of the full system: a time-dependent right-hand side, no --start, the
    // energy-level options without --energy, a range without the start value.
    ("equilibrium duffing --guess 0,0 --json", "forcing amplitude"),
    ("continue-equilibria duffing --start 0,0 --param k --range 0:2 --json", "forcing amplitude"),
    ("continue-equilibria duffing --set A=0 --param k --range 0:2 --json", "--start"),
    ("continue-equilibria duffing --set A=0 --start 0,0 --param k --range 0:2 --shape-box 0:1 --json", "--shape-box"),
    ("continue-equilibria duffing --set A=0 --start 0,0 --param k --range 2:3 --json", "--range"),
    ("continue-equilibria duffing --set A=0 --start 0,0 --param energy --range 0:2 --json", "energy"),
    // Unknown model.
    ("eval no_such_model --state 1,2 --json", "no_such_model"),
    ("simulate no_such_model --state 1,2 --t-end 1 --json", "no_such_model"),
    ("equilibria no_such_model --energy 1 --json", "no_such_model"),
    ("equilibrium no_such_model --guess 1,2 --json", "no_such_model"),
    ("continue-equilibria no_such_model --energy 1 --param eps --range 0:1 --json", "no_such_model"),
    // Unknown parameter, malformed --set.
    ("eval duffing --state 1,2 --set zz=1 --json", "zz"),
    ("eval duffing --state 1,2 --set beta --json", "beta"),
    ("simulate duffing --state 1,2 --t-end 1 --set zz=1 --json", "zz"),
    ("equilibria two_link_sleigh --energy 1 --set zz=1 --json", "zz"),
    ("continue-equilibria two_link_sleigh --energy 1 --param eps --range 0:1 --set zz=1 --json", "zz"),
    ("continue-equilibria two_link_sleigh --energy 1 --param zz --range 0:1 --json", "zz"),
    ("equilibrium duffing --guess 1,2 --set zz=1 --json", "zz"),
    ("continue-equilibria duffing --set A=0 --start 0,0 --param zz --range 0:1 --json", "zz"),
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
    ("new chain --links 65", "between 1 and 64 links"),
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
    // The symmetric subspace and the switch at a pitchfork need a half-period symmetry, a
    // symmetric start and orbits of one forcing period.
    ("continue-orbit duffing --guess 0.5,0 --param A --range 0:1 --symmetric --json", "--symmetric"),
    ("continue-orbit duffing --guess 0.5,0 --param A --range 0:1 --switch-at 1 --json", "--switch-at"),
    (
        "continue-orbit tests/specs/duffing_symmetric.toml --set Omega=1.25 --guess -0.73,2.12 --param Omega --range 1.2:1.3 --symmetric --json",
        "not symmetric",
    ),
    (
        "continue-orbit tests/specs/duffing_symmetric.toml --guess 0.56,2.17 --param Omega --range 0.5:1.5 --periods 2 --symmetric --json",
        "--periods",
    ),
    (
        "continue-orbit tests/specs/duffing_symmetric.toml --guess 0.56,2.17 --param Omega --range 0.5:1.5 --switch-at 1 --switch-offset 0 --json",
        "--switch-offset",
    ),
    ("continue-bifurcation two_link_sleigh --guess 1,2 --param eps --param2 c --type LP --range 0.1:0.2 --range2 0:1 --json", "--guess"),
    ("continue-bifurcation no_such_model --guess 0.5,0,0,0 --param eps --param2 c --type LP --range 0.1:0.2 --range2 0:1 --json", "no_such_model"),
    ("continue-bifurcation two_link_sleigh --guess 0.5,0,0,0 --param zz --param2 c --type LP --range 0.1:0.2 --range2 0:1 --json", "zz"),
    ("continue-bifurcation two_link_sleigh --guess 0.5,0,0,0 --param eps --param2 zz --type LP --range 0.1:0.2 --range2 0:1 --json", "zz"),
    ("continue-bifurcation two_link_sleigh --guess 0.5,0,0,0 --param eps --param2 eps --type LP --range 0.1:0.2 --range2 0:1 --json", "--param2"),
    ("continue-zero two_link_sleigh --guess 23,20,2.6,1.9 --param Omega --param2 A --zero top_speed=1 --range 20:22 --range2 0.5:1.5 --json", "top_speed"),
    ("continue-zero two_link_sleigh --guess 23,20,2.6,1.9 --param Omega --param2 A --zero mean_speed --range 20:22 --range2 0.5:1.5 --json", "--zero"),
    ("continue-orbit two_link_sleigh --guess 23,20,2.6,1.9 --param Omega --zero friction_utilisation=1 --range 20:22 --json", "--friction"),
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
    // Counts: zero where at least one is needed, negative numbers (clap would otherwise take
    // `-1` for a flag and hide the constraint), sizes that would not fit in memory.
    ("simulate duffing --state 1,2 --t-end 1 --csv /nonexistent-dir/x.csv --samples 0", "--samples"),
    ("simulate duffing --state 1,2 --t-end 1 --samples -1 --json", "at least 1"),
    ("simulate duffing --state 1,2 --t-end 1 --max-steps 0 --json", "--max-steps"),
    ("orbit two_link_sleigh --guess 0.5,0,0,0 --periods -1 --json", "at least 1"),
    ("continue-orbit two_link_sleigh --guess 0.5,0,0,0 --param eps --range 0:1 --periods -1 --json", "--periods"),
    ("basin two_link_sleigh --base 0.5,0,0,0 --x u=0:1:3 --y delta=0:1:3 --tasks -1 --json", "--tasks"),
    ("basin two_link_sleigh --base 0.5,0,0,0 --x u=0:1:3 --y delta=0:1:3 --threads -1 --json", "whole number"),
    ("basin two_link_sleigh --base 0.5,0,0,0 --x u=0:1:3 --y delta=0:1:3 --task-id -1 --json", "--task-id"),
    ("basin two_link_sleigh --base 0.5,0,0,0 --x u=0:1:3 --y delta=0:1:3 --periods -1 --json", "--periods"),
    ("basin two_link_sleigh --base 0.5,0,0,0 --x u=0:1:3 --y delta=0:1:3 --max-steps 0 --json", "--max-steps"),
    ("reproduce --threads -1", "--threads"),
    ("basin two_link_sleigh --base 0.5,0,0,0 --x w1=0:1:4294967296 --y delta=0:1:3 --json", "--x"),
    ("basin two_link_sleigh --base 0.5,0,0,0 --x w1=0:1:3 --y delta=0:1:18446744073709551615 --json", "--y"),
    // Values out of range: a time whose steps would drown in rounding, a grid whose width
    // overflows (its points would be NaN), a range that misses the parameter's value.
    ("simulate duffing --state 1,2 --t-end 1.7e308 --json", "--t-end"),
    ("basin two_link_sleigh --base 0.5,0,0,0 --x w1=-1e308:1e308:3 --y delta=0:1:3 --json", "--x"),
    ("continue-bifurcation duffing --guess 0.5,0 --param A --param2 c --type LP --range 0:1 --range2 5:6 --json", "--range2"),
    // --set with a parameter twice, or empty items.
    ("eval duffing --state 1,2 --set k=1,k=2 --json", "`k` is given twice"),
    ("eval duffing --state 1,2 --set ,, --json", "empty item"),
    ("simulate duffing --state 1,2 --t-end 1 --set k=1,,c=0 --json", "empty item"),
    // A forcing parameter that is not the forcing's frequency, or a model without forcing.
    ("orbit duffing --guess 0.5,0 --forcing-param k --json", "--forcing-param k"),
    ("orbit chaplygin_sleigh --guess 0.5,0 --forcing-param a --json", "no time-dependent forcing"),
    ("continue-orbit duffing --guess 0.5,0 --param A --range 0:1 --forcing-param k --json", "--forcing-param k"),
    ("basin chaplygin_sleigh --base 0.5,0 --x u=0:1:3 --y w=0:1:3 --forcing-param a", "no time-dependent forcing"),
    ("basin chaplygin_sleigh --base 0.5,0 --x u=0:1:3 --y w=0:1:3", "forcing"),
    // Something endless where a spec belongs.
    ("check /dev/zero", "larger than 16 MiB"),
    // A shape box too wide to seed.
    ("equilibria two_link_sleigh --energy 1 --shape-box -1e308:1e308 --json", "too wide to search"),
    ("eval /dev/zero --state 1,2 --json", "larger than 16 MiB"),
];

/// Where a spec (or a model given as a path) is taken: the command, then SPEC, then the rest.
#[rustfmt::skip]
const SPEC_COMMANDS: &[(&str, &str)] = &[
    ("check", ""),
    ("codegen", ""),
    ("eval", "--state 1,2 --json"),
    ("simulate", "--state 1,2 --t-end 1 --json"),
    ("equilibria", "--energy 1 --json"),
    ("equilibrium", "--guess 1,0 --json"),
    ("continue-equilibria", "--energy 1 --param eps --range 0:1 --json"),
    ("orbit", "--guess 1,0 --json"),
    ("continue-orbit", "--guess 1,0 --param eps --range 0:1 --json"),
    ("continue-bifurcation", "--guess 1,0 --param eps --param2 c --type LP --range 0:1 --range2 0:1 --json"),
    ("basin", "--base 1,0 --x v=0:1:3 --y x=0:1:3 --json"),
    ("lyapunov", "--state 1,0 --t-end 1 --json"),
    ("cycle", "--guess 1,0 --json"),
    ("continue-cycle", "--guess 1,0 --param c --range 0:1 --json"),
    ("continue-equilibrium-curve", "--start 1,0 --param c --param2 k --type LP --range 0:1 --range2 0:1 --json"),
    ("regime", "--state 1,0 --x A=0:1:3 --y c=0:1:3"),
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
    all.push((
        split(&format!("check {}/model_named_model.toml", f.root)),
        "model_named_model.toml:4:9: model name `model` cannot be used".into(),
    ));
    all.push((
        split(&format!("codegen {}/parameter_named_self.toml", f.root)),
        // Line 10 of models/duffing.toml: its parameter `k`.
        "parameter_named_self.toml:10:1: `self` cannot be a parameter name".into(),
    ));
    // A file where reproduce's output folder belongs.
    #[cfg(feature = "figures")]
    all.push((
        vec!["reproduce".into(), "--out".into(), f.empty.clone()],
        "--out".into(),
    ));
    // Without the figures, reproduce says which feature it needs.
    #[cfg(not(feature = "figures"))]
    all.push((split("reproduce --quiet"), "feature `figures`".into()));
    // An output that is one of the inputs, also through another spelling of its path.
    let spec = &f.spec;
    let dotted = format!(
        "{}/../{}/spec.toml",
        f.root,
        Path::new(&f.root).file_name().unwrap().to_str().unwrap()
    );
    for line in [
        format!("codegen {spec} -o {spec}"),
        format!("codegen {spec} -o {dotted}"),
        format!("simulate {spec} --state 1,2 --t-end 1 --csv {dotted}"),
        format!("basin {spec} --base 1,0 --x v=0:1:3 --y x=0:1:3 --observe v -o {spec}"),
        format!("merge {} {spec} -o {spec}", f.empty),
    ] {
        let option = if line.contains("--csv") { "--csv" } else { "-o" };
        all.push((split(&line), format!("{option} ")));
    }
    // Names echoed back are escaped and cut, never printed raw or whole.
    all.push((
        split(&format!("eval duffing --state 1,2 --set {}=1", "q".repeat(20_000))),
        "… (20002 characters)".into(),
    ));
    all.push((
        vec![
            "eval".into(),
            "duffing".into(),
            "--state".into(),
            "1,2".into(),
            "--set".into(),
            "k\u{1}z=1".into(),
        ],
        "k\\u{1}z".into(),
    ));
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
        let shown: String = format!("sleigh {}", args.join(" ")).chars().take(300).collect();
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

/// How stdout is connected in [`run_with_stdout`].
#[derive(Clone, Copy, Debug)]
enum Sink {
    /// A pipe whose reading end is closed before the program starts (`sleigh ... | head -0`).
    ClosedPipe,
    /// A device where every write fails with "no space left".
    #[cfg(target_os = "linux")]
    Full,
}

fn run_with_stdout(args: &[String], sink: Sink, dir: &Path) -> Outcome {
    let stdout = match sink {
        Sink::ClosedPipe => {
            let (reader, writer) = std::io::pipe().expect("pipe");
            drop(reader);
            std::process::Stdio::from(writer)
        }
        #[cfg(target_os = "linux")]
        Sink::Full => std::process::Stdio::from(std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap()),
    };
    let out = Command::new(env!("CARGO_BIN_EXE_sleigh"))
        .args(args)
        .current_dir(dir)
        .env_remove("RUST_BACKTRACE")
        .stdout(stdout)
        .output()
        .expect("run sleigh");
    Outcome {
        code: out.status.code(),
        stdout: String::new(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// The files in `dir`, hidden ones (temporary files) included.
fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Every command with stdout on a closed pipe ends quietly with exit code 0, as Unix tools do;
/// with stdout on a full device it ends with one line and exit code 2, or succeeds if it writes
/// its output to a file (which is then complete). Nothing panics, no temporary file is left.
#[test]
fn every_command_survives_a_closed_or_full_stdout() {
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("cli_sinks_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(&root).unwrap();
    let manifest = env!("CARGO_MANIFEST_DIR");
    let duffing = format!("{manifest}/models/duffing.toml");
    let basin = "basin duffing --base 0.5,0 --x v=0:1:2 --y x=0:1:2 --periods 2 --observe v";
    // Shards for merge, made once.
    for t in 0..2 {
        let o = sleigh(&split(&format!(
            "{basin} --tasks 2 --task-id {t} -o {}/shard{t}.csv",
            root.display()
        )));
        assert_eq!(o.code, Some(0), "{}", o.stderr);
    }
    // (command line, whether it writes to stdout, files it writes in its folder)
    #[rustfmt::skip]
    let cases: Vec<(String, bool, Vec<&str>)> = vec![
        ("--help".into(), true, vec![]),
        ("--version".into(), true, vec![]),
        ("basin --help".into(), true, vec![]),
        ("models".into(), true, vec![]),
        ("models --json".into(), true, vec![]),
        (format!("check {duffing}"), true, vec![]),
        (format!("codegen {duffing}"), true, vec![]),
        (format!("codegen {duffing} -o gen.rs"), false, vec!["gen.rs"]),
        ("eval duffing --state 1,2".into(), true, vec![]),
        ("eval duffing --state 1,2 --json".into(), true, vec![]),
        ("simulate duffing --state 1,2 --t-end 1".into(), true, vec![]),
        ("simulate duffing --state 1,2 --t-end 1 --json --csv run.csv".into(), true, vec!["run.csv"]),
        ("new chain --links 2".into(), true, vec![]),
        ("new chain --links 2 --out chain.toml".into(), false, vec!["chain.toml"]),
        ("equilibria two_link_sleigh --energy 1".into(), true, vec![]),
        ("equilibria two_link_sleigh --energy 1 --json".into(), true, vec![]),
        ("continue-equilibria two_link_sleigh --energy 1 --param eps --range 0.1:0.2 --json".into(), true, vec![]),
        ("equilibrium duffing --set A=0 --guess 0.1,0.1".into(), true, vec![]),
        ("equilibrium duffing --set A=0 --guess 0.1,0.1 --json".into(), true, vec![]),
        ("continue-equilibria duffing --set A=0,c=-0.2 --start 0,0 --param c --range=-0.5:0.5 --json".into(), true, vec![]),
        ("orbit duffing --guess 0.5,0".into(), true, vec![]),
        ("orbit duffing --guess 0.5,0 --json".into(), true, vec![]),
        ("continue-orbit duffing --guess 0.5,0 --param A --range 0.2:0.4".into(), true, vec![]),
        ("continue-orbit duffing --guess 0.5,0 --param A --range 0.2:0.4 --json".into(), true, vec![]),
        ("continue-bifurcation duffing --set c=0.02,A=0.05 --guess 0,-0.116 --param Omega --param2 c --type LP --range 0.9:1.3 --range2=-0.05:0.05 --json".into(), true, vec![]),
        (basin.into(), true, vec![]),
        (format!("{basin} -o basin.csv"), false, vec!["basin.csv"]),
        (format!("merge {0}/shard0.csv {0}/shard1.csv", root.display()), true, vec![]),
        (format!("merge {0}/shard0.csv {0}/shard1.csv -o merged.csv", root.display()), false, vec!["merged.csv"]),
    ];
    let mut sinks = vec![Sink::ClosedPipe];
    #[cfg(target_os = "linux")]
    sinks.push(Sink::Full);
    let mut failures = Vec::new();
    for (k, (line, to_stdout, files)) in cases.iter().enumerate() {
        for sink in &sinks {
            let dir = root.join(format!("case{k}_{sink:?}"));
            std::fs::create_dir_all(&dir).unwrap();
            let o = run_with_stdout(&split(line), *sink, &dir);
            let shown = format!("sleigh {line} > {sink:?}");
            let lines: Vec<&str> = o.stderr.lines().collect();
            let full = !matches!(sink, Sink::ClosedPipe);
            if o.stderr.contains("panicked") || o.stderr.contains("RUST_BACKTRACE") {
                failures.push(format!("{shown}: panicked: {}", o.stderr));
            } else if full && *to_stdout {
                if o.code != Some(2) || lines.len() != 1 || !lines[0].contains("No space left") {
                    failures.push(format!("{shown}: exit {:?}, stderr {:?}", o.code, o.stderr));
                }
            } else if o.code != Some(0) {
                failures.push(format!("{shown}: exit {:?}, stderr {:?}", o.code, o.stderr));
            }
            // The files are all there when the command succeeded, and nothing else ever is:
            // no temporary file. (A file written before stdout failed is complete.)
            let found = listing(&dir);
            let missing = o.code == Some(0) && found.len() != files.len();
            if missing || found.iter().any(|f| !files.contains(&f.as_str())) {
                failures.push(format!("{shown}: the folder holds {found:?}, expected {files:?}"));
            }
            for f in &found {
                let text = std::fs::read_to_string(dir.join(f)).unwrap_or_default();
                if !text.ends_with('\n') {
                    failures.push(format!("{shown}: {f} is incomplete"));
                }
            }
        }
    }
    // reproduce writes only files (and takes seconds): once, with stdout on the full device.
    #[cfg(all(target_os = "linux", feature = "figures"))]
    {
        let dir = root.join("reproduce");
        std::fs::create_dir_all(&dir).unwrap();
        let o = run_with_stdout(&split("reproduce --quiet --threads 2 --out out"), Sink::Full, &dir);
        let out = dir.join("out");
        let mut hidden = Vec::new();
        for sub in ["", "data", "figures"] {
            hidden.extend(listing(&out.join(sub)).into_iter().filter(|f| f.starts_with('.')));
        }
        if o.code != Some(0) || !o.stderr.is_empty() || !out.join("report.md").is_file() || !hidden.is_empty() {
            failures.push(format!(
                "reproduce > Full: exit {:?}, stderr {:?}, temporary files {hidden:?}",
                o.code, o.stderr
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    std::fs::remove_dir_all(&root).ok();
}

/// A run that fails half-way leaves no output file, complete-looking or not, and no temporary
/// file; the file it would replace is kept as it was.
#[test]
fn a_failed_run_leaves_no_partial_output_file() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("cli_partial_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("run.csv");
    let args = |path: &Path| {
        split(&format!(
            "simulate duffing --state 1,2 --t-end 1000 --max-steps 200 --samples 100000 --csv {}",
            path.display()
        ))
    };
    let o = sleigh(&args(&csv));
    assert_eq!(o.code, Some(1), "{}", o.stderr);
    assert!(o.stderr.contains("max_steps"), "{}", o.stderr);
    assert_eq!(listing(&dir), Vec::<String>::new());
    std::fs::write(&csv, "an earlier run\n").unwrap();
    let o = sleigh(&args(&csv));
    assert_eq!(o.code, Some(1), "{}", o.stderr);
    assert_eq!(listing(&dir), vec!["run.csv".to_string()]);
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), "an earlier run\n");
    // A device is written in place (never renamed over), and its failure is one line.
    #[cfg(target_os = "linux")]
    for line in [
        "simulate duffing --state 1,2 --t-end 1 --csv /dev/full --json",
        "codegen models/duffing.toml -o /dev/full",
        "basin duffing --base 0.5,0 --x v=0:1:2 --y x=0:1:2 --periods 2 --observe v -o /dev/full",
    ] {
        let o = sleigh(&split(line));
        assert_eq!(o.code, Some(2), "{line}: {}", o.stderr);
        assert_eq!(o.stderr.lines().count(), 1, "{line}: {}", o.stderr);
        assert!(o.stderr.contains("/dev/full: No space left"), "{line}: {}", o.stderr);
        assert!(o.stdout.is_empty(), "{line}: {}", o.stdout);
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `--samples` is streamed: a million rows are written without a million-entry list first (the
/// list of times alone was 8 bytes a row, the text 100), and the rows are all there.
#[test]
fn many_samples_are_streamed_to_the_file() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("cli_stream_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("run.csv");
    let o = sleigh(&split(&format!(
        "simulate duffing --state 1,2 --t-end 10 --samples 1000000 --csv {}",
        csv.display()
    )));
    assert_eq!(o.code, Some(0), "{}", o.stderr);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 1_000_002);
    assert!(
        text.lines().last().unwrap().starts_with("1e1,"),
        "{:?}",
        text.lines().last()
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Numerical failures: exit code 1, one line saying why.
#[test]
fn a_meaningless_answer_is_a_numerical_failure() {
    for (line, names) in [
        (
            "orbit duffing --guess 0.5,0 --set Omega=1e12 --json",
            "too short for the integrator",
        ),
        (
            "orbit duffing --guess 0.5,0 --set Omega=1e300 --json",
            "too short for the integrator",
        ),
        (
            "continue-orbit duffing --guess 0.5,0 --set Omega=1e12 --param A --range 0:1 --json",
            "too short",
        ),
        // N = diag(m, m r^2) of polar coordinates is singular at r = 0: no NaN printed as null.
        (
            "eval library/polar_particle.toml --state 0.1,1,0 --json",
            "rhs[v] is NaN at t = 0, v = 0.1, w = 1, r = 0",
        ),
    ] {
        let o = sleigh(&split(line));
        assert_eq!(o.code, Some(1), "{line}: {}", o.stderr);
        assert!(o.stdout.is_empty(), "{line}: {}", o.stdout);
        assert_eq!(o.stderr.lines().count(), 1, "{line}: {}", o.stderr);
        assert!(o.stderr.contains(names), "{line}: {}", o.stderr);
    }
    // The same orbit at an ordinary frequency is found, and the chart away from r = 0 is fine.
    let o = sleigh(&split("orbit duffing --guess 0.5,0 --set Omega=1.2 --json"));
    assert_eq!(o.code, Some(0), "{}", o.stderr);
    let o = sleigh(&split("eval library/polar_particle.toml --state 0.1,1,0.5 --json"));
    assert_eq!(o.code, Some(0), "{}", o.stderr);
}

/// Basin cells that fail say why, in their row and on stderr, and the limit is an option.
#[test]
fn failed_basin_cells_say_why() {
    let line = "basin duffing --base 0.5,0 --x v=0:1:2 --y x=0:1:2 --periods 30 --observe v --max-steps 50";
    let o = sleigh(&split(line));
    assert_eq!(o.code, Some(0), "{}", o.stderr);
    let rows: Vec<&str> = o.stdout.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(rows[0], "index,v,x,mean_v,gait,failure", "{}", o.stdout);
    assert_eq!(rows.len(), 5);
    for row in &rows[1..] {
        assert!(row.ends_with(",NaN,failed,step_limit"), "{row}");
    }
    let lines: Vec<&str> = o.stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{}", o.stderr);
    assert!(
        lines[0].contains("4 of the task's cells failed: 4 hit the step limit")
            && lines[0].contains("--max-steps (now 50)"),
        "{}",
        lines[0]
    );
    // With room for the steps, the same cells are classified.
    let o = sleigh(&split(&line.replace("--max-steps 50", "--max-steps 100000")));
    assert_eq!(o.code, Some(0), "{}", o.stderr);
    assert!(o.stderr.is_empty(), "{}", o.stderr);
    assert!(!o.stdout.contains("failed"), "{}", o.stdout);
}

/// The peak resident memory of a command, in bytes, sampled from /proc while it runs (the peak,
/// VmHWM, only grows, so the last sample is the closest to the true peak).
#[cfg(target_os = "linux")]
fn peak_memory(args: &[String]) -> (Outcome, u64) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_sleigh"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run sleigh");
    let status_file = format!("/proc/{}/status", child.id());
    let mut peak = 0u64;
    let status = loop {
        if let Ok(text) = std::fs::read_to_string(&status_file) {
            let kb = text
                .lines()
                .find_map(|l| l.strip_prefix("VmHWM:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok());
            if let Some(kb) = kb {
                peak = peak.max(kb * 1024);
            }
        }
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        std::thread::sleep(std::time::Duration::from_millis(2));
    };
    let mut stderr = String::new();
    std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut stderr).unwrap();
    (
        Outcome {
            code: status.code(),
            stdout: String::new(),
            stderr,
        },
        peak,
    )
}

/// One task of a sharded sweep of 9 million points holds its share, not the grid: its peak
/// memory is the same for a share of 9 points as for one of 900, and far below the ~400 MB the
/// whole grid took when it was materialised.
#[cfg(target_os = "linux")]
#[test]
fn a_sharded_task_uses_memory_for_its_share_only() {
    let run = |tasks: usize| {
        let line = format!(
            "basin duffing --base 0.5,0 --observe v --x v=0:1:3000 --y x=0:1:3000 --periods 1 --tasks {tasks} --task-id 7"
        );
        let (o, peak) = peak_memory(&split(&line));
        assert_eq!(o.code, Some(0), "{line}: {}", o.stderr);
        peak
    };
    let (small, large) = (run(1_000_000), run(10_000));
    const MB: u64 = 1 << 20;
    assert!(small > 0 && large > 0, "no memory samples");
    assert!(
        small < 64 * MB && large < 64 * MB,
        "peaks {} and {} MB",
        small / MB,
        large / MB
    );
    assert!(
        small.abs_diff(large) < 16 * MB,
        "peaks {} and {} MB",
        small / MB,
        large / MB
    );
}

fn equilibria_json(line: &str) -> (serde_json::Value, String) {
    let o = sleigh(&split(line));
    assert_eq!(o.code, Some(0), "{line}: {}", o.stderr);
    (serde_json::from_str(&o.stdout).expect("JSON"), o.stderr)
}

fn states(v: &serde_json::Value) -> Vec<Vec<f64>> {
    let list = v["equilibria"].as_array().unwrap();
    list.iter()
        .map(|e| serde_json::from_value(e["state"].clone()).unwrap())
        .collect()
}

/// A shape box that contains the default one finds every equilibrium the default finds (it
/// found 2 of 10 when its 13 seeds per shape variable were spread over the wider box).
#[test]
fn a_wider_shape_box_finds_what_the_default_box_finds() {
    let (narrow, _) = equilibria_json("equilibria two_link_sleigh --energy 100 --json");
    let (wide, _) = equilibria_json("equilibria two_link_sleigh --energy 100 --shape-box -30:30 --json");
    let (narrow, wide) = (states(&narrow), states(&wide));
    assert_eq!(narrow.len(), 10, "{narrow:?}");
    for x in &narrow {
        let found = wide
            .iter()
            .any(|y| x.iter().zip(y).all(|(a, b)| (a - b).abs() <= 1e-6 * (1.0 + a.abs())));
        assert!(found, "{x:?} is found in the default box, not in -30:30 ({wide:?})");
    }
}

/// No equilibrium is an answer, but not a silent one: stderr says what the search did.
#[test]
fn an_empty_equilibria_answer_says_why() {
    for (line, why) in [
        (
            // The exact energy gradient finds the straight motions up to about E = 1e20 (at
            // rounding-level residuals relative to |xi|^2); at 1e30 Newton cannot converge.
            "equilibria two_link_sleigh --energy 1e30 --json",
            "converged from none of the",
        ),
        (
            "equilibria two_link_sleigh --energy -100 --json",
            "no start lies on the level",
        ),
    ] {
        let (v, stderr) = equilibria_json(line);
        assert!(states(&v).is_empty(), "{line}: {v}");
        assert_eq!(stderr.lines().count(), 1, "{line}: {stderr}");
        assert!(
            stderr.starts_with("warning: no equilibria") && stderr.contains(why),
            "{line}: {stderr}"
        );
    }
}

/// An equilibrium whose eigenvalues lie on the imaginary axis within the tolerance is stated as
/// neutral, not only as "stable": false; every class agrees with the eigenvalues listed.
#[test]
fn neutral_equilibria_are_stated() {
    let (v, _) = equilibria_json("equilibria two_link_sleigh --energy 1e10 --json");
    let mut classes = Vec::new();
    for e in v["equilibria"].as_array().unwrap() {
        let ev: Vec<(f64, f64)> = e["eigenvalues"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
            .collect();
        let scale = ev.iter().map(|(r, i)| r.hypot(*i)).fold(1.0, f64::max);
        let tol = 1e-8 * scale;
        let expected = if ev.iter().all(|(r, _)| *r < -tol) {
            "stable"
        } else if ev.iter().any(|(r, _)| *r > tol) {
            "unstable"
        } else {
            "neutral"
        };
        assert_eq!(e["stability"], expected, "{e}");
        assert_eq!(e["stable"], expected == "stable", "{e}");
        classes.push(expected);
    }
    assert!(classes.contains(&"neutral"), "{classes:?}");
}

/// Any name `check` accepts generates code; the names it refuses are exactly those Rust cannot
/// use. Keywords and other awkward names are mixed into random identifiers.
mod generated_names {
    use proptest::prelude::*;

    const AWKWARD: &[&str] = &[
        "self",
        "Self",
        "crate",
        "super",
        "_",
        "type",
        "fn",
        "match",
        "async",
        "dyn",
        "gen",
        "try",
        "union",
        "raw",
        "Model",
        "Parts",
        "ModelInfo",
        "ForceParts",
        "Default",
        "f64",
        "p",
        "x",
        "t_",
        "NAMES",
        "DIM",
        "assemble",
    ];
    const UNUSABLE: &[&str] = &["self", "Self", "crate", "super", "_"];

    fn name() -> impl Strategy<Value = String> {
        prop_oneof![
            proptest::sample::select(AWKWARD).prop_map(str::to_string),
            "[a-zA-Z_][a-zA-Z0-9_]{0,6}",
        ]
        // Functions, time, and the names the test spec defines itself (its coordinate, velocity
        // and the coordinate's rate): a parameter with one of those names is a spec error of its
        // own ("defined twice"), not the naming question asked here.
        .prop_filter("not a function, not time, not a name of the spec", |n| {
            ![
                "sin", "cos", "tan", "exp", "ln", "sqrt", "abs", "pi", "t", "q", "v", "q_dot",
            ]
            .contains(&n.as_str())
        })
    }

    fn model_name() -> impl Strategy<Value = String> {
        prop_oneof![
            proptest::sample::select(
                &[
                    "model",
                    "model_info",
                    "parts",
                    "force_parts",
                    "default",
                    "self",
                    "vec",
                    "option",
                    "r#"
                ][..]
            )
            .prop_map(str::to_string),
            "[a-z][a-z0-9]{0,4}(_[a-z0-9]{1,4}){0,2}",
        ]
    }

    /// A one-coordinate spec whose model and only parameter carry the given names.
    fn spec_source(model: &str, param: &str) -> String {
        format!(
            "[model]\nname = \"{model}\"\n[parameters]\n{param} = 2\n[coordinates]\nnames = [\"q\"]\n\
             [energy]\nkinetic = \"q_dot^2/2\"\npotential = \"{param}*q^2/2\"\n\
             [reduction]\nvelocities = [\"v\"]\nkinematics = {{ q_dot = \"v\" }}\nshape = {{ q = \"q\" }}\nstate = [\"v\", \"q\"]\n"
        )
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        #[test]
        fn accepted_names_generate_and_refused_ones_are_unusable(param in name(), model in model_name()) {
            let source = spec_source(&model, &param);
            match model_spec::Spec::parse("m.toml", &source) {
                Ok(spec) => {
                    prop_assert!(!UNUSABLE.contains(&param.as_str()), "`{}` was accepted", param);
                    if let Err(e) = codegen::generate(&spec) {
                        prop_assert!(false, "model `{}`, parameter `{}`: {}", model, param, e);
                    }
                }
                Err(e) => {
                    let refused_param = UNUSABLE.contains(&param.as_str()) && e.message.contains(&format!("`{param}`"));
                    let reserved = ["model", "model_info", "parts", "force_parts", "default", "self", "r#"];
                    let refused_model = e.message.contains("model name") && reserved.contains(&model.as_str());
                    prop_assert!(refused_param || refused_model, "model `{}`, parameter `{}`: {}", model, param, e);
                }
            }
        }
    }

    /// rustc on generated code, the crate `sleigh_generated` built from its source into `dir`
    /// (it has no dependencies) and linked in, type-checked only (`--emit=metadata`): the
    /// question is whether the code compiles, not what it computes.
    fn rustc(dir: &std::path::Path, args: &[&std::ffi::OsStr]) -> std::process::Output {
        let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
        std::process::Command::new(rustc)
            .args(["--edition", "2024", "--out-dir"])
            .arg(dir)
            .args(args)
            .output()
            .expect("run rustc")
    }

    /// The names `check` accepts, drawn at random with the awkward ones mixed in as above, give
    /// generated code that rustc compiles: all drawn models in one crate, one module each (as the
    /// generated index places them), so one rustc run checks them all; on a failure each model is
    /// compiled alone to name the one that breaks.
    #[test]
    fn generated_code_of_random_accepted_names_compiles() {
        use proptest::strategy::ValueTree;
        use proptest::test_runner::TestRunner;

        let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("generated_names_{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let runtime = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("sleigh-generated/src/lib.rs");
        let built = rustc(
            &dir,
            &[
                "--crate-type".as_ref(),
                "rlib".as_ref(),
                "--crate-name".as_ref(),
                "sleigh_generated".as_ref(),
                runtime.as_os_str(),
            ],
        );
        assert!(
            built.status.success(),
            "sleigh_generated: {}",
            String::from_utf8_lossy(&built.stderr)
        );
        let extern_arg = format!("sleigh_generated={}", dir.join("libsleigh_generated.rlib").display());

        let mut runner = TestRunner::default();
        let strategy = (model_name(), name());
        let mut cases = Vec::new();
        while cases.len() < 40 {
            let (model, param) = strategy.new_tree(&mut runner).unwrap().current();
            if let Ok(spec) = model_spec::Spec::parse("m.toml", &spec_source(&model, &param)) {
                let code =
                    codegen::generate(&spec).unwrap_or_else(|e| panic!("model `{model}`, parameter `{param}`: {e}"));
                let file = format!("case_{}.rs", cases.len());
                std::fs::write(dir.join(&file), code).unwrap();
                cases.push((model, param, file));
            }
        }
        let compile = |lib: &str| {
            let path = dir.join("cases.rs");
            std::fs::write(&path, lib).unwrap();
            rustc(
                &dir,
                &[
                    "--crate-type".as_ref(),
                    "lib".as_ref(),
                    "--emit=metadata".as_ref(),
                    "--cap-lints".as_ref(),
                    "allow".as_ref(),
                    "--extern".as_ref(),
                    extern_arg.as_ref(),
                    path.as_os_str(),
                ],
            )
        };
        let module = |k: usize, file: &str| format!("pub mod case_{k} {{ include!(\"{file}\"); }}\n");
        let all: String = cases
            .iter()
            .enumerate()
            .map(|(k, (_, _, file))| module(k, file))
            .collect();
        if compile(&all).status.success() {
            let _ = std::fs::remove_dir_all(&dir);
            return;
        }
        for (k, (model, param, file)) in cases.iter().enumerate() {
            let alone = compile(&module(k, file));
            assert!(
                alone.status.success(),
                "model `{model}`, parameter `{param}`: the generated code does not compile:\n{}",
                String::from_utf8_lossy(&alone.stderr)
            );
        }
        panic!("the generated models compile one by one but not side by side in one crate");
    }
}

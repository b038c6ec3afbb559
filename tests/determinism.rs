//! Run to run, the command line prints the same bytes: no hash-map order, thread scheduling or
//! time stamp may reach stdout. And a compiled model and its spec read at run time print the
//! same JSON (the interpreter performs the compiled code's floating-point operations in order).

use std::path::Path;
use std::process::Command;

fn sleigh(args: &[&str]) -> Vec<u8> {
    let out = Command::new(env!("CARGO_BIN_EXE_sleigh"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run sleigh");
    assert!(
        out.status.success(),
        "sleigh {} failed ({}): {}",
        args.join(" "),
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!out.stdout.is_empty(), "sleigh {} printed nothing", args.join(" "));
    out.stdout
}

/// The first line where two outputs differ, for a readable failure.
fn first_difference(a: &[u8], b: &[u8]) -> String {
    let (a, b) = (String::from_utf8_lossy(a), String::from_utf8_lossy(b));
    for (i, (x, y)) in a.lines().zip(b.lines()).enumerate() {
        if x != y {
            return format!("line {}: `{x}` vs `{y}`", i + 1);
        }
    }
    format!("lengths {} vs {}", a.len(), b.len())
}

fn twice_identical(args: &[&str]) {
    let first = sleigh(args);
    let second = sleigh(args);
    assert!(
        first == second,
        "sleigh {} is not byte-identical run to run: {}",
        args.join(" "),
        first_difference(&first, &second)
    );
}

#[test]
fn eval_is_deterministic() {
    twice_identical(&["eval", "two_link_sleigh", "--state", "0.5,-0.2,0.3,0.4", "--json"]);
}

#[test]
fn equilibria_are_deterministic() {
    twice_identical(&["equilibria", "two_link_sleigh", "--energy", "300", "--json"]);
}

#[test]
fn simulate_is_deterministic() {
    twice_identical(&["simulate", "duffing", "--state", "0,1", "--t-end", "20", "--json"]);
}

#[test]
fn codegen_is_deterministic() {
    twice_identical(&["codegen", "models/two_link_sleigh.toml"]);
}

/// Neither output names where the model came from, so the whole JSON must match byte for byte.
#[test]
fn compiled_and_spec_path_print_the_same_json() {
    assert!(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("models/two_link_sleigh.toml")
            .is_file()
    );
    let state = "0.5,-0.2,0.3,0.4";
    let compiled = sleigh(&["eval", "two_link_sleigh", "--state", state, "--t", "0.3", "--json"]);
    let path = sleigh(&[
        "eval",
        "models/two_link_sleigh.toml",
        "--state",
        state,
        "--t",
        "0.3",
        "--json",
    ]);
    assert!(
        compiled == path,
        "eval: compiled and interpreted JSON differ: {}",
        first_difference(&compiled, &path)
    );
    let compiled = sleigh(&["simulate", "duffing", "--state", "0,1", "--t-end", "20", "--json"]);
    let path = sleigh(&[
        "simulate",
        "models/duffing.toml",
        "--state",
        "0,1",
        "--t-end",
        "20",
        "--json",
    ]);
    assert!(
        compiled == path,
        "simulate: compiled and interpreted JSON differ: {}",
        first_difference(&compiled, &path)
    );
}

/// The same bytes with one thread and with two: the second thread traces the other direction,
/// locates half of the special points and summarizes half of the points, each a function of
/// its own start, so nothing may depend on which thread computed it.
fn identical_on_one_and_two_threads(args: &[&str]) -> Vec<u8> {
    let with = |threads: &str| sleigh(&[args, &["--threads", threads]].concat());
    let (one, two) = (with("1"), with("2"));
    assert!(
        one == two,
        "sleigh {} differs on 1 and 2 threads: {}",
        args.join(" "),
        first_difference(&one, &two)
    );
    one
}

#[test]
fn orbit_continuations_are_the_same_on_one_and_two_threads() {
    let guess = "23.0852,20.3774,2.6547,1.8896";
    let branch = identical_on_one_and_two_threads(&[
        "continue-orbit",
        "two_link_sleigh",
        "--guess",
        guess,
        "--param",
        "Omega",
        "--range",
        "17:27",
        "--json",
    ]);
    // Both directions and located points are in it: the folds on either side of the start.
    let text = String::from_utf8_lossy(&branch);
    assert!(text.matches("\"LP\"").count() >= 2, "{text}");
    let curve = identical_on_one_and_two_threads(&[
        "continue-bifurcation",
        "two_link_sleigh",
        "--guess",
        guess,
        "--param",
        "Omega",
        "--range",
        "17:27",
        "--param2",
        "A",
        "--range2",
        "0.5:1.5",
        "--type",
        "LP",
        "--json",
    ]);
    let text = String::from_utf8_lossy(&curve);
    assert!(text.matches("\"EP\"").count() == 2, "both ends of the curve: {text}");
}

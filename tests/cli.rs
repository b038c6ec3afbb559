//! The command line as a user meets it: the JSON contract of shared/design/cli.md, compiled
//! names and spec paths giving the same numbers, and clear one-line errors with exit code 2.

mod common;

use common::sleigh;
use serde_json::Value;

fn json(args: &[&str]) -> Value {
    let (code, stdout, stderr) = sleigh(args);
    assert_eq!(code, 0, "{args:?} failed: {stderr}");
    serde_json::from_str(&stdout).unwrap_or_else(|e| panic!("{args:?}: stdout is not one JSON object ({e}): {stdout}"))
}

#[test]
fn models_lists_every_compiled_model() {
    let v = json(&["models", "--json"]);
    let names: Vec<&str> = v["models"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    for n in [
        "two_link_sleigh",
        "two_link_sleigh_study",
        "chaplygin_sleigh",
        "duffing",
    ] {
        assert!(names.contains(&n), "{n} missing from {names:?}");
    }
    let two = v["models"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == "two_link_sleigh")
        .unwrap();
    assert_eq!(two["state"], serde_json::json!(["u", "w1", "w2", "delta"]));
    assert_eq!(two["parameters"]["eps"], 0.15);
}

#[test]
fn eval_gives_the_same_numbers_compiled_and_interpreted() {
    let args = [
        "--state",
        "0.5,-0.2,0.3,0.4",
        "--t",
        "0.7",
        "--set",
        "A=1.2,eps=0.2",
        "--json",
    ];
    let a = json(&[&["eval", "two_link_sleigh"], &args[..]].concat());
    let b = json(&[&["eval", "models/two_link_sleigh.toml"], &args[..]].concat());
    for key in ["N", "g", "f", "rhs", "jacobian", "energy", "power"] {
        let (x, y) = (a[key].to_string(), b[key].to_string());
        let xs: Vec<f64> = x
            .split(|c: char| "[],".contains(c))
            .filter(|s| !s.is_empty())
            .map(|s| s.parse().unwrap())
            .collect();
        let ys: Vec<f64> = y
            .split(|c: char| "[],".contains(c))
            .filter(|s| !s.is_empty())
            .map(|s| s.parse().unwrap())
            .collect();
        assert_eq!(xs.len(), ys.len(), "{key}");
        for (p, q) in xs.iter().zip(&ys) {
            assert!(
                (p - q).abs() <= 1e-10 * p.abs().max(q.abs()).max(1e-300),
                "{key}: {p} vs {q}"
            );
        }
    }
    assert_eq!(a["params"]["A"], 1.2);
    assert_eq!(a["state_names"], serde_json::json!(["u", "w1", "w2", "delta"]));
    assert_eq!(a["N"].as_array().unwrap().len(), 4);
}

#[test]
fn check_reports_the_symmetry_verdict() {
    let (code, out, err) = sleigh(&["check", "models/two_link_sleigh_study.toml"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("x1, y1, theta1 drop out"), "{out}");
    assert!(out.contains("reduced state:   u, w1, w2, delta"), "{out}");
}

/// A kinetic energy that is negative (a negative mass at the defaults) is a valid spec, but
/// `check` says so on stderr; a positive one gets no word.
#[test]
fn check_warns_of_a_kinetic_energy_that_is_not_positive() {
    let dir =
        std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("negative_mass_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let spec = |m: &str| {
        format!(
            "[model]\nname = \"point\"\n[parameters]\nm = {m}\n[coordinates]\nnames = [\"x\", \"y\"]\n\
             [energy]\nkinetic = \"m*x_dot^2/2 + y_dot^2/2\"\n[reduction]\nvelocities = [\"vx\", \"vy\"]\n\
             kinematics = {{ x_dot = \"vx\", y_dot = \"vy\" }}\ngroup = [\"x\", \"y\"]\nstate = [\"vx\", \"vy\"]\n"
        )
    };
    for (m, warned) in [("-1.0", true), ("1.0", false)] {
        let path = dir.join(format!("point_{m}.toml"));
        std::fs::write(&path, spec(m)).unwrap();
        let (code, out, err) = sleigh(&["check", path.to_str().unwrap()]);
        assert_eq!(code, 0, "m = {m}: {err}");
        assert!(out.contains("is valid"), "m = {m}: {out}");
        if warned {
            assert_eq!(err.lines().count(), 1, "{err}");
            assert!(
                err.contains("warning: the kinetic energy is not positive definite"),
                "{err}"
            );
            assert!(err.contains("pivot -1.0000e0"), "{err}");
        } else {
            assert!(err.is_empty(), "m = {m}: {err}");
        }
    }
}

/// The kinetic energy of the study's printed mass matrix, whose N22 lacks the `gamma r^2` that
/// N23 and N33 carry (here: the tail's inertia lowered by `gamma r^2`, which changes N22 alone),
/// is positive only for the joint angle near a right angle: `check` names a shape where it is
/// not, although most of the shapes it samples are regular.
#[test]
fn check_warns_of_a_kinetic_energy_that_is_indefinite_at_some_shapes() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("printed_n22_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let study = std::fs::read_to_string("models/two_link_sleigh_study.toml").unwrap();
    let correct = "I1 = \"gamma*m1*(16*eps^2 + r^2)\"";
    assert!(
        study.contains(correct),
        "the study spec no longer defines I1 as {correct}"
    );
    let printed = study.replace(correct, "I1 = \"gamma*m1*(16*eps^2 + r^2) - gamma*r^2\"");
    let path = dir.join("printed.toml");
    std::fs::write(&path, printed).unwrap();
    let (code, out, err) = sleigh(&["check", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("is valid"), "{out}");
    assert!(
        err.contains("warning: the kinetic energy is not positive definite"),
        "{err}"
    );
    // The witness: a joint angle where the printed N is indefinite (|delta| below about 0.93 or
    // above about 2.2 rad, mod 2 pi, at the defaults).
    let delta: f64 = err
        .split("delta = ")
        .nth(1)
        .and_then(|s| s.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-')).next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no witness shape in {err:?}"));
    let folded = delta.rem_euclid(std::f64::consts::TAU);
    let folded = folded.min(std::f64::consts::TAU - folded);
    assert!(
        !(0.94..=2.2).contains(&folded),
        "delta = {delta} is where the printed N is positive definite"
    );
    // The consistent model gets no word.
    let (code, _, err) = sleigh(&["check", "models/two_link_sleigh_study.toml"]);
    assert_eq!(code, 0);
    assert!(err.is_empty(), "{err}");
}

#[test]
fn codegen_is_byte_identical_run_to_run() {
    let (c1, a, _) = sleigh(&["codegen", "models/two_link_sleigh.toml"]);
    let (c2, b, _) = sleigh(&["codegen", "models/two_link_sleigh.toml"]);
    assert_eq!((c1, c2), (0, 0));
    assert_eq!(a, b);
    assert!(a.starts_with("// @generated"));
}

#[test]
fn bad_input_gets_one_clear_line_and_exit_code_2() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["eval", "no_such_model", "--state", "1"],
            "unknown model `no_such_model`",
        ),
        (&["eval", "two_link_sleigh", "--state", "1,2,3"], "3 values given"),
        (&["eval", "two_link_sleigh", "--state", "1,2,x,4"], "is not a number"),
        (
            &["eval", "two_link_sleigh", "--state", "1,2,NaN,4"],
            "not a finite number",
        ),
        (
            &["eval", "two_link_sleigh", "--state", "1,2,3,4", "--set", "zeta=1"],
            "unknown parameter `zeta`",
        ),
        (
            &["eval", "two_link_sleigh", "--state", "1,2,3,4", "--set", "eps"],
            "not of the form name=value",
        ),
        (&["check", "no/such/file.toml"], "no/such/file.toml"),
        (&["codegen", "codegen/tests/bad/singular_n.toml"], "singular"),
    ];
    for (args, message) in cases {
        let (code, stdout, stderr) = sleigh(args);
        assert_eq!(code, 2, "{args:?}: exit code {code}, stderr: {stderr}");
        assert!(stderr.contains(message), "{args:?}: expected `{message}` in: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?} panicked: {stderr}");
        assert_eq!(
            stderr.trim().lines().count(),
            1,
            "{args:?}: one line expected: {stderr}"
        );
        assert!(stdout.is_empty(), "{args:?}: nothing on stdout expected");
    }
}

#[test]
fn a_conservative_simulation_keeps_its_energy() {
    let v = json(&[
        "simulate",
        "two_link_sleigh",
        "--state",
        "3,0.5,0.3,0.2",
        "--t-end",
        "1000",
        "--conservative",
        "--rtol",
        "1e-12",
        "--atol",
        "1e-12",
        "--json",
    ]);
    let drift = v["energy_drift"].as_f64().unwrap();
    assert!(drift < 1e-10, "relative energy drift {drift:e} over t = 1000");
    assert_eq!(v["t_end"], 1000.0);
    assert_eq!(v["path_end"].as_array().unwrap().len(), 2);
    // The same run from the spec file.
    let w = json(&[
        "simulate",
        "models/two_link_sleigh.toml",
        "--state",
        "3,0.5,0.3,0.2",
        "--t-end",
        "1000",
        "--conservative",
        "--rtol",
        "1e-12",
        "--atol",
        "1e-12",
        "--json",
    ]);
    assert_eq!(v["state_end"], w["state_end"], "compiled and interpreted runs differ");
}

#[test]
fn simulate_writes_a_csv_with_one_row_per_sample() {
    let dir = std::env::temp_dir().join(format!("sleigh-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("run.csv");
    let (code, _, err) = sleigh(&[
        "simulate",
        "duffing",
        "--state",
        "0,1",
        "--t-end",
        "10",
        "--samples",
        "50",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "t,v,x,energy");
    assert_eq!(lines.len(), 52);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn equilibria_json_and_the_same_numbers_from_the_spec_file() {
    let a = json(&["equilibria", "two_link_sleigh", "--energy", "300", "--json"]);
    let b = json(&["equilibria", "models/two_link_sleigh.toml", "--energy", "300", "--json"]);
    let (ea, eb) = (a["equilibria"].as_array().unwrap(), b["equilibria"].as_array().unwrap());
    assert_eq!(ea.len(), 10);
    assert_eq!(ea.len(), eb.len());
    for (x, y) in ea.iter().zip(eb) {
        for (p, q) in x["state"]
            .as_array()
            .unwrap()
            .iter()
            .zip(y["state"].as_array().unwrap())
        {
            let (p, q) = (p.as_f64().unwrap(), q.as_f64().unwrap());
            assert!((p - q).abs() <= 1e-10 * (1.0 + p.abs()), "{p} vs {q}");
        }
        assert_eq!(x["stable"], y["stable"]);
        assert_eq!(x["eigenvalues"].as_array().unwrap().len(), 3);
        assert!(x["residual"].as_f64().unwrap() < 1e-10);
    }
    // A level below every equilibrium has none, and says so rather than failing.
    let none = json(&["equilibria", "two_link_sleigh", "--energy", "-1", "--json"]);
    assert_eq!(none["equilibria"].as_array().unwrap().len(), 0);
}

#[test]
fn continue_equilibria_reports_the_folds() {
    let v = json(&[
        "continue-equilibria",
        "two_link_sleigh",
        "--energy",
        "300",
        "--param",
        "eps",
        "--range",
        "0.01:0.28",
        "--json",
    ]);
    let folds: Vec<f64> = v["branches"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|b| b["special_points"].as_array().unwrap().iter())
        .filter(|s| s["type"] == "LP")
        .map(|s| s["param"].as_f64().unwrap())
        .collect();
    assert_eq!(
        folds.len(),
        4,
        "the four buckled families fold (two pairs of mirror images)"
    );
    for f in &folds {
        assert!((f - folds[0]).abs() < 1e-10, "mirror-image folds agree: {folds:?}");
    }
    let (code, _, err) = sleigh(&[
        "continue-equilibria",
        "two_link_sleigh",
        "--energy",
        "300",
        "--param",
        "eps",
        "--range",
        "0.2:0.28",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("does not contain the starting value"), "{err}");
    let (code, _, err) = sleigh(&[
        "continue-equilibria",
        "two_link_sleigh",
        "--energy",
        "300",
        "--param",
        "eps",
        "--range",
        "0.3:0.1",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("empty or inverted"), "{err}");
}

/// A basin of 20 cells that reaches both gaits in well under a second.
const SMALL_BASIN: [&str; 10] = [
    "basin",
    "two_link_sleigh",
    "--base",
    "20,0,0,0",
    "--x",
    "w1=-25:25:5",
    "--y",
    "delta=-2:2:4",
    "--periods",
    "40",
];

/// Progress is drawn only on a terminal: with stderr piped (as here) a basin prints nothing on
/// stderr, with or without `--quiet`, and `--quiet` changes nothing on stdout.
#[test]
fn a_piped_basin_prints_no_progress_and_quiet_changes_nothing_else() {
    let args = SMALL_BASIN;
    let (code, plain, err) = sleigh(&args);
    assert_eq!((code, err.as_str()), (0, ""), "a piped run prints nothing on stderr");
    assert!(
        plain.starts_with("# sleigh sweep shard v1\n") && !plain.contains('\r'),
        "{plain}"
    );
    for quiet in ["--quiet", "-q"] {
        let (code, out, err) = sleigh(&[&args[..], &[quiet]].concat());
        assert_eq!((code, err.as_str()), (0, ""), "{quiet}");
        assert_eq!(out, plain, "{quiet} changes the output");
    }
}

/// The continuations draw progress only on a terminal: piped, their stderr stays empty, and
/// `--quiet` changes nothing on stdout.
#[test]
fn piped_continuations_print_no_progress() {
    let orbit = [
        "continue-orbit",
        "duffing",
        "--set",
        "c=0,A=0.05",
        "--guess",
        "0,-0.116",
        "--param",
        "Omega",
        "--range",
        "1.05:1.3",
        "--json",
    ];
    let equilibria = [
        "continue-equilibria",
        "duffing",
        "--set",
        "A=0",
        "--start",
        "0,0",
        "--param",
        "k",
        "--range",
        "0.5:1.5",
    ];
    let curve = [
        "continue-bifurcation",
        "duffing",
        "--guess",
        "0.5297,0.9027",
        "--param",
        "Omega",
        "--param2",
        "A",
        "--type",
        "LP",
        "--range",
        "1:2",
        "--range2",
        "0.25:0.35",
    ];
    for args in [&orbit[..], &equilibria[..], &curve[..]] {
        let (code, plain, err) = sleigh(args);
        assert_eq!(
            (code, err.as_str()),
            (0, ""),
            "{args:?}: a piped run prints nothing on stderr"
        );
        assert!(!plain.contains('\r'), "{plain}");
        let (code, quiet, err) = sleigh(&[args, &["--quiet"]].concat());
        assert_eq!((code, err.as_str()), (0, ""), "{args:?} --quiet");
        assert_eq!(quiet, plain, "{args:?}: --quiet changes the output");
    }
}

#[test]
fn a_sharded_basin_sweep_merges_to_the_unsharded_one_byte_for_byte() {
    let dir = std::env::temp_dir().join(format!("sleigh-basin-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let args = SMALL_BASIN;
    let whole = dir.join("whole.csv");
    let (code, _, err) = sleigh(&[&args[..], &["-o", whole.to_str().unwrap()]].concat());
    assert_eq!(code, 0, "{err}");
    let mut shards = Vec::new();
    for task in 0..3 {
        let path = dir.join(format!("shard{task}.csv"));
        let (t, n) = (task.to_string(), "3".to_string());
        let extra = [
            "--task-id",
            t.as_str(),
            "--tasks",
            n.as_str(),
            "--threads",
            "1",
            "-o",
            path.to_str().unwrap(),
        ];
        let (code, _, err) = sleigh(&[&args[..], &extra[..]].concat());
        assert_eq!(code, 0, "{err}");
        shards.push(path.to_str().unwrap().to_string());
    }
    shards.reverse(); // merge does not depend on the order the files are given in
    let merged = dir.join("merged.csv");
    let mut merge_args = vec!["merge"];
    merge_args.extend(shards.iter().map(String::as_str));
    merge_args.extend(["-o", merged.to_str().unwrap()]);
    let (code, _, err) = sleigh(&merge_args);
    assert_eq!(code, 0, "{err}");
    let (a, b) = (std::fs::read(&whole).unwrap(), std::fs::read(&merged).unwrap());
    assert!(a == b, "merged shards differ from the unsharded sweep");
    let text = String::from_utf8(a).unwrap();
    assert!(
        text.contains("turning") && text.contains("straight"),
        "both gaits appear in the grid"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn continue_bifurcation_follows_a_neimark_sacker_curve() {
    // The forced Duffing oscillator with damping c: the product of the two multipliers is
    // exp(-c T), so its complex pair is on the unit circle exactly at c = 0, for every Omega:
    // the NS curve in (c, Omega) is the line c = 0, up to where the pair meets at +1 (R1).
    let v = json(&[
        "continue-bifurcation",
        "duffing",
        "--set",
        "c=0.02,A=0.05",
        "--guess",
        "0,0",
        "--param",
        "c",
        "--param2",
        "Omega",
        "--type",
        "NS",
        "--range=-0.05:0.05",
        "--range2",
        "1.1:1.3",
        "--json",
    ]);
    assert_eq!(v["type"], "NS");
    let curve = v["curve"].as_array().unwrap();
    assert!(curve.len() > 3, "{v}");
    for p in curve {
        assert!(p["param"].as_f64().unwrap().abs() < 1e-9, "{p}");
        let kappa = p["cos_theta"].as_f64().unwrap();
        let upper: Vec<(f64, f64)> = p["multipliers"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| (m[0].as_f64().unwrap(), m[1].as_f64().unwrap()))
            .filter(|m| m.1 > 0.0)
            .collect();
        assert_eq!(upper.len(), 1, "{p}");
        let r = upper[0].0.hypot(upper[0].1);
        assert!((r - 1.0).abs() < 1e-8 && (upper[0].0 / r - kappa).abs() < 1e-8, "{p}");
    }
    let specials = v["special_points"].as_array().unwrap();
    let omegas = |kind: &str| -> Vec<f64> {
        specials
            .iter()
            .filter(|s| s["type"] == kind)
            .map(|s| s["param2"].as_f64().unwrap())
            .collect()
    };
    assert!(omegas("EP").contains(&1.3), "{specials:?}");
    // Below Omega = 1.2 the pair reaches +1 before the range ends: R1, where the curve stops.
    // At c = 0 the map preserves area, and a double multiplier +1 is a fold of its orbits in
    // Omega: the LP of `continue-orbit` at c = 0 is the same point. So is the R1 on the fold
    // curve in (Omega, c) through the fold of the damped orbits (c = 0.02), found there by the
    // sign change of w^T v.
    let r1 = omegas("R1");
    assert_eq!(r1.len(), 1, "{specials:?}");
    // Beyond R1 there is no complex pair, hence no Lyapunov coefficient to change sign.
    assert!(omegas("CH").is_empty(), "{specials:?}");
    let branch = json(&[
        "continue-orbit",
        "duffing",
        "--set",
        "c=0,A=0.05",
        "--guess",
        "0,-0.116",
        "--param",
        "Omega",
        "--range",
        "1.05:1.3",
        "--json",
    ]);
    let lp: Vec<f64> = branch["special_points"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["type"] == "LP")
        .map(|s| s["param"].as_f64().unwrap())
        .collect();
    assert_eq!(lp.len(), 1, "{branch}");
    assert!(
        (r1[0] - lp[0]).abs() < 1e-9,
        "R1 at {} against the LP at c = 0, {}",
        r1[0],
        lp[0]
    );
    let fold_curve = json(&[
        "continue-bifurcation",
        "duffing",
        "--set",
        "c=0.02,A=0.05",
        "--guess",
        "0,-0.116",
        "--param",
        "Omega",
        "--param2",
        "c",
        "--type",
        "LP",
        "--range",
        "0.9:1.3",
        "--range2=-0.05:0.05",
        "--json",
    ]);
    let r1_on_fold: Vec<(f64, f64)> = fold_curve["special_points"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["type"] == "R1")
        .map(|s| (s["param"].as_f64().unwrap(), s["param2"].as_f64().unwrap()))
        .collect();
    assert_eq!(r1_on_fold.len(), 1, "{fold_curve}");
    let (omega, c) = r1_on_fold[0];
    assert!(
        c.abs() < 1e-9 && (omega - lp[0]).abs() < 1e-9,
        "R1 on the fold curve at ({omega}, {c})"
    );
}

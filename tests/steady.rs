//! `sleigh equilibrium` and `sleigh continue-equilibria` without `--energy` against oracles:
//! van der Pol's oscillator written as a mechanical spec (negative Rayleigh damping), whose
//! Hopf point and first Lyapunov coefficient are known in closed form, in its supercritical and
//! a subcritical variant; the unforced Duffing oscillator of models/ (its equilibria and their
//! eigenvalues); and the refusals with their exit codes: a time-dependent right-hand side (2),
//! an unknown parameter (2), a guess from which Newton cannot converge (1).

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_sleigh");

/// `x'' = 1 + x^2`: no equilibrium at all.
const NO_REST: &str = r#"
[model]
name = "no_rest"
description = "a particle pushed by 1 + x^2"

[parameters]
m = { value = 1.0, doc = "mass" }

[coordinates]
names = ["x"]

[energy]
kinetic = "m*x_dot^2/2"
potential = "-(x + x^3/3)"

[reduction]
velocities = ["v"]
kinematics = { x_dot = "v" }
group = []
shape = { x = "x" }
state = ["v", "x"]
"#;

fn spec(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sleigh-steady-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

fn sleigh(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(BIN)
        .args(args)
        .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")))
        .output()
        .expect("run sleigh");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(args: &[&str]) -> Value {
    let (code, out, err) = sleigh(args);
    assert_eq!(code, 0, "sleigh {}: {err}", args.join(" "));
    serde_json::from_str(&out).unwrap()
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// The H points of the van der Pol spec with `s`, continued in mu over [-1, 1].
fn van_der_pol_hopf(s: &str) -> Vec<Value> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/specs/van_der_pol_scaled.toml");
    let set = format!("s={s}");
    let v = json(&[
        "continue-equilibria",
        path.to_str().unwrap(),
        "--set",
        &set,
        "--start",
        "0.01,-0.02",
        "--param",
        "mu",
        "--range=-1:1",
        "--json",
    ]);
    let branch = &v["branches"][0];
    let points = branch["points"].as_array().unwrap();
    for p in points {
        let mu = num(&p["param"]);
        let kind = p["stability"].as_str().unwrap();
        if mu < -1e-6 {
            assert_eq!(kind, "stable focus", "mu = {mu}");
        } else if mu > 1e-6 {
            assert_eq!(kind, "unstable focus", "mu = {mu}");
        }
        // The eigenvalues mu/2 +- i sqrt(1 - mu^2/4).
        let ev = &p["eigenvalues"][0];
        assert!((num(&ev[0]) - mu / 2.0).abs() < 1e-12 && (num(&ev[1]) - (1.0 - mu * mu / 4.0).sqrt()).abs() < 1e-12);
    }
    let specials = branch["special_points"].as_array().unwrap();
    specials.iter().filter(|s| s["type"] == "H").cloned().collect()
}

#[test]
fn van_der_pol_hopf_point_is_supercritical_with_l1_minus_a_quarter() {
    let h = van_der_pol_hopf("-1");
    assert_eq!(h.len(), 1, "{h:?}");
    assert!(num(&h[0]["param"]).abs() < 1e-10, "{}", h[0]);
    assert!((num(&h[0]["frequency"]) - 1.0).abs() < 1e-10);
    // f = s x^2 v in v' with omega = 1 and |q| = 1: l1 = s / 4 (steady::lyapunov; the
    // Guckenheimer-Holmes coefficient is f_vxx / 16 = s / 8 in their normalization, half ours).
    assert!(
        (num(&h[0]["first_lyapunov_coefficient"]) + 0.25).abs() < 1e-8,
        "{}",
        h[0]
    );
    assert_eq!(h[0]["criticality"], "supercritical");
}

#[test]
fn the_subcritical_variant_has_l1_plus_a_quarter() {
    let h = van_der_pol_hopf("1");
    assert_eq!(h.len(), 1, "{h:?}");
    assert!(num(&h[0]["param"]).abs() < 1e-10);
    assert!(
        (num(&h[0]["first_lyapunov_coefficient"]) - 0.25).abs() < 1e-8,
        "{}",
        h[0]
    );
    assert_eq!(h[0]["criticality"], "subcritical");
}

#[test]
fn unforced_duffing_equilibria_from_models() {
    // x'' + c x' + k x + beta x^3 = 0, state (v, x). With k = -1, beta = 1: x = +-1 with
    // lambda^2 + c lambda + 2 = 0, and x = 0 a saddle (lambda^2 + c lambda - 1 = 0).
    let c: f64 = 0.1;
    let v = json(&[
        "equilibrium",
        "duffing",
        "--set",
        "A=0,k=-1",
        "--guess",
        "0.1,-0.8",
        "--json",
    ]);
    let state: Vec<f64> = v["state"].as_array().unwrap().iter().map(num).collect();
    assert!(state[0].abs() < 1e-12 && (state[1] + 1.0).abs() < 1e-12, "{state:?}");
    let ev = &v["eigenvalues"];
    assert!((num(&ev[0][0]) + c / 2.0).abs() < 1e-12);
    assert!((num(&ev[0][1]) - (2.0 - c * c / 4.0).sqrt()).abs() < 1e-12);
    assert_eq!(v["stability"], "stable focus");
    assert_eq!(v["stable"], true);
    assert_eq!(
        (v["half_planes"]["left"].as_u64(), v["half_planes"]["right"].as_u64()),
        (Some(2), Some(0))
    );
    let v = json(&[
        "equilibrium",
        "duffing",
        "--set",
        "A=0,k=-1",
        "--guess",
        "0.2,0.1",
        "--json",
    ]);
    assert_eq!(v["stability"], "saddle");
    let root = (-c + (c * c + 4.0).sqrt()) / 2.0;
    assert!((num(&v["eigenvalues"][0][0]) - root).abs() < 1e-12);
    assert_eq!(
        (v["half_planes"]["left"].as_u64(), v["half_planes"]["right"].as_u64()),
        (Some(1), Some(1))
    );
}

#[test]
fn refusals_and_their_exit_codes() {
    // Duffing's default forcing A cos(Omega t) is on: no equilibria as it stands.
    let (code, _, err) = sleigh(&["equilibrium", "duffing", "--guess", "0,0"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("depends on time") && err.contains("forcing amplitude to zero"),
        "{err}"
    );
    let (code, _, err) = sleigh(&[
        "continue-equilibria",
        "duffing",
        "--set",
        "A=0",
        "--start",
        "0,0",
        "--param",
        "stiffness",
        "--range",
        "0:2",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("`stiffness` is not a parameter of `duffing`"), "{err}");
    let path = spec("no_rest", NO_REST);
    let (code, _, err) = sleigh(&["equilibrium", path.to_str().unwrap(), "--guess", "0,0.5"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("Newton from the guess failed"), "{err}");
    // Without --energy the general form needs a start.
    let (code, _, err) = sleigh(&["continue-equilibria", "duffing", "--param", "k", "--range", "0:2"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--start"), "{err}");
}

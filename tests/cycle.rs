//! `sleigh cycle` and `sleigh continue-cycle` against van der Pol's oscillator written as a
//! mechanical spec (a negative Rayleigh function): its limit cycle's period at `mu = 1`,
//! `T = 6.663286859323130189...` (the value quoted in issue 14; checked here to 30 digits by
//! a Taylor-series shooting in mpmath, see BENCHMARKS.md), the same cycle in reverse time (`mu = -1`: unstable) by single
//! and multiple shooting; the branch switched onto at the Hopf point of the scaled oscillator
//! `x'' - (mu + s x^2) x' + x = 0` (`x = sqrt(|mu|) y` turns it into van der Pol's with
//! parameter `|mu|`, forward in time for `s = -1`, backward for `s = +1`), which reaches the
//! same period at `|mu| = 1`; and the refusals with their exit codes.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_sleigh");

/// The period of van der Pol's limit cycle at mu = 1.
const VDP_PERIOD: f64 = 6.663_286_859_323_13;

/// The spec at `tests/specs/NAME.toml`.
fn spec(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/specs")
        .join(format!("{name}.toml"))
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

/// The non-trivial multiplier of a planar cycle (the one that is not `trivial_multiplier`),
/// checking the trivial one is 1.
fn nontrivial(v: &Value) -> f64 {
    let m = v["multipliers"].as_array().unwrap();
    assert_eq!(m.len(), 2);
    let k = v["trivial_multiplier"].as_u64().unwrap() as usize;
    assert!((num(&m[k][0]) - 1.0).abs() < 1e-8 && num(&m[k][1]) == 0.0, "{v}");
    assert!(num(&v["trivial_defect"]) < 1e-8, "{v}");
    num(&m[1 - k][0])
}

#[test]
fn van_der_pol_period_against_the_literature_in_both_time_directions() {
    let path = spec("van_der_pol");
    let p = path.to_str().unwrap();
    // From a state off the cycle, without a period: the first return gives the guess.
    let forward = json(&["cycle", p, "--guess", "0,1.5", "--json"]);
    assert!(
        (num(&forward["period"]) - VDP_PERIOD).abs() < 1e-9,
        "{}",
        forward["period"]
    );
    assert_eq!(forward["stable"], true);
    let mu_forward = nontrivial(&forward);
    assert!(mu_forward > 0.0 && mu_forward < 1.0, "{mu_forward}");
    assert!(num(&forward["liouville_defect"]) < 1e-9);
    // Reverse time is mu = -1: the same orbit, unstable, with the inverse multiplier; single and
    // multiple shooting agree.
    let single = json(&[
        "cycle", p, "--set", "mu=-1", "--guess", "0,2", "--period", "6.5", "--json",
    ]);
    let multiple = json(&[
        "cycle",
        p,
        "--set",
        "mu=-1",
        "--guess",
        "0,2",
        "--period",
        "6.5",
        "--segments",
        "4",
        "--json",
    ]);
    for v in [&single, &multiple] {
        assert!((num(&v["period"]) - VDP_PERIOD).abs() < 1e-9, "{}", v["period"]);
        assert_eq!(v["stable"], false);
        let m = nontrivial(v);
        assert!((m * mu_forward - 1.0).abs() < 1e-8, "{m} {mu_forward}");
    }
    assert_eq!(multiple["segments"], 4);
    for i in 0..2 {
        assert!((num(&single["state0"][i]) - num(&multiple["state0"][i])).abs() < 1e-9);
    }
}

/// `continue-cycle --from-hopf 1` on the scaled oscillator with `s`, over mu in `range`.
fn from_hopf(s: &str, range: &str) -> Value {
    let path = spec("van_der_pol_scaled");
    let set = format!("s={s}");
    json(&[
        "continue-cycle",
        path.to_str().unwrap(),
        "--set",
        &set,
        "--from-hopf",
        "1",
        "--start",
        "0.01,-0.02",
        "--param",
        "mu",
        &format!("--range={range}"),
        "--json",
    ])
}

#[test]
fn hopf_switch_of_the_scaled_oscillator_reaches_van_der_pol_at_mu_one() {
    for (s, range, side) in [("-1", "-0.5:1", 1.0), ("1", "-1:0.5", -1.0)] {
        let v = from_hopf(s, range);
        let h = &v["hopf"];
        assert!(
            num(&h["param"]).abs() < 1e-10 && (num(&h["frequency"]) - 1.0).abs() < 1e-10,
            "{h}"
        );
        // l1 = s/4 in the normalization |q| = 1 (see tests/steady.rs); the first cycle on the
        // side where mu l1 < 0, with the period 2 pi of the linearization to O(mu^2).
        let l1 = num(&h["first_lyapunov_coefficient"]);
        assert!((l1 - s.parse::<f64>().unwrap() / 4.0).abs() < 1e-6, "{h}");
        let start = num(&h["start_param"]);
        assert_eq!(start.signum(), side, "s = {s}: {h}");
        assert!((num(&h["predicted_period"]) - 2.0 * std::f64::consts::PI).abs() < 1e-10);
        let t0 = num(&v["start"]["period"]);
        assert!(
            (t0 - 2.0 * std::f64::consts::PI * (1.0 + start * start / 16.0)).abs() < 1e-6,
            "{t0}"
        );
        let branch = &v["branch"];
        let points = branch["points"].as_array().unwrap();
        for p in points {
            assert_eq!(p["stable"], side > 0.0, "{p}");
            assert_eq!(num(&p["param"]).signum(), side, "{p}");
        }
        // The end at |mu| = 1 is van der Pol's cycle at mu = 1 (forward or reverse time).
        let end = branch["special_points"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["type"] == "EP" && (num(&e["param"]) - side).abs() < 1e-12)
            .unwrap_or_else(|| panic!("no end at mu = {side}: {}", branch["special_points"]));
        assert!((num(&end["period"]) - VDP_PERIOD).abs() < 1e-8, "{end}");
    }
}

#[test]
fn refusals_and_their_exit_codes() {
    let path = spec("van_der_pol");
    let p = path.to_str().unwrap();
    // The equilibrium as guess: bad input.
    let (code, _, err) = sleigh(&["cycle", p, "--guess", "0,0"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("equilibrium"), "{err}");
    // van der Pol's own Hopf point is degenerate (l1 = 0: at mu = 0 it is a centre).
    let (code, _, err) = sleigh(&[
        "continue-cycle",
        p,
        "--set",
        "mu=-0.5",
        "--from-hopf",
        "1",
        "--start",
        "0,0",
        "--param",
        "mu",
        "--range=-1:1",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("degenerate"), "{err}");
    // No cycle near the guess (a stable focus, no cycle at all): numerical failure.
    let scaled = spec("van_der_pol_scaled");
    let (code, _, err) = sleigh(&["cycle", scaled.to_str().unwrap(), "--guess", "0,1", "--period", "6"]);
    assert_eq!(code, 1, "{err}");
    // A guess far out, on van der Pol's fast, stiff transient: the search for the first return
    // runs out of steps, which is said as what it means for the guess (not as integrator settings
    // the command line does not have).
    let (code, _, err) = sleigh(&["cycle", p, "--guess", "100,100"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("first return") && err.contains("far from any cycle") && err.contains("--period"),
        "{err}"
    );
    assert!(!err.contains("max_steps"), "{err}");
    // Neither or both starts; a second H point that is not there.
    let (code, _, err) = sleigh(&["continue-cycle", p, "--param", "mu", "--range=0:2"]);
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = sleigh(&[
        "continue-cycle",
        scaled.to_str().unwrap(),
        "--from-hopf",
        "2",
        "--start",
        "0,0",
        "--param",
        "mu",
        "--range=-1:1",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("1 H point"), "{err}");
}

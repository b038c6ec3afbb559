//! `sleigh lyapunov` end to end: on a stable forced orbit against `sleigh orbit`'s Floquet
//! multipliers (another method on the same model), on Ueda's chaotic attractor of the Duffing
//! oscillator (a positive exponent, the sum fixed by the damping), and its exit codes.

use serde_json::Value;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_sleigh");

fn sleigh(args: &[&str]) -> (i32, Value, String) {
    let out = Command::new(BIN).args(args).output().expect("run sleigh");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let json = serde_json::from_str(&stdout).unwrap_or(Value::Null);
    (
        out.status.code().unwrap_or(-1),
        json,
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap_or(f64::NAN))
        .collect()
}

#[test]
fn stable_orbit_exponents_are_the_log_multipliers_of_sleigh_orbit() {
    let set = "Omega=1.75,A=0.3";
    let (code, orbit, err) = sleigh(&["orbit", "duffing", "--set", set, "--guess", "0,2.2", "--json"]);
    assert_eq!(code, 0, "{err}");
    let period = orbit["period"].as_f64().unwrap_or(f64::NAN);
    let state0: Vec<String> = numbers(&orbit["state0"]).iter().map(|v| v.to_string()).collect();
    let mut expected: Vec<f64> = orbit["multipliers"]
        .as_array()
        .map(|m| {
            m.iter()
                .map(|z| numbers(z)[0].hypot(numbers(z)[1]).ln() / period)
                .collect()
        })
        .unwrap_or_default();
    expected.sort_by(|a, b| b.total_cmp(a));
    let t_end = (300.0 * period).to_string();
    let tau = period.to_string();
    let (code, s, err) = sleigh(&[
        "lyapunov",
        "duffing",
        "--set",
        set,
        "--state",
        &state0.join(","),
        "--t-end",
        &t_end,
        "--interval",
        &tau,
        "--running",
        "7",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let exponents = numbers(&s["exponents"]);
    // O(1/t) convergence on a periodic orbit (the bounded factor of the tangent flow).
    for (l, e) in exponents.iter().zip(&expected) {
        assert!(
            (l - e).abs() < 3.0 / (300.0 * period),
            "{exponents:?} against {expected:?}"
        );
    }
    assert!(s["zero_exponent"].is_null(), "forced: no zero exponent");
    let running = s["running"].as_array().map(Vec::len).unwrap_or(0);
    assert_eq!(running, 7);
    assert_eq!(s["running"][6]["t"].as_f64(), s["t_end"].as_f64());
}

#[test]
fn ueda_attractor_is_chaotic_and_its_sum_is_minus_the_damping() {
    // x'' + 0.05 x' + x^3 = 7.5 cos t (Ueda's strange attractor): one positive exponent
    // (about 0.1 in the literature; 0.103 over 3000 time units here), and tr J = -c
    // everywhere.
    let (code, s, err) = sleigh(&[
        "lyapunov",
        "duffing",
        "--set",
        "k=0,c=0.05,A=7.5,Omega=1",
        "--state",
        "0,0",
        "--transient",
        "100",
        "--t-end",
        "1100",
        "--interval",
        "6.283185307179586",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let exponents = numbers(&s["exponents"]);
    assert!(exponents[0] > 0.07 && exponents[0] < 0.14, "{exponents:?}");
    let sum = s["sum"].as_f64().unwrap_or(f64::NAN);
    assert!((sum + 0.05).abs() < 1e-8, "{sum}");
    assert!((s["mean_trace"].as_f64().unwrap_or(f64::NAN) + 0.05).abs() < 1e-12);
}

#[test]
fn blow_up_is_a_numerical_failure_with_the_partial_spectrum() {
    // x'' = -x + x^3 from x = 2 escapes to infinity within a time unit.
    let (code, _, err) = sleigh(&[
        "lyapunov",
        "duffing",
        "--set",
        "beta=-1",
        "--state",
        "0,2",
        "--t-end",
        "10",
        "--interval",
        "0.1",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("the estimate up to t ="), "{err}");
}

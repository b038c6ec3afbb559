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

/// `sleigh regime` on Duffing's oscillator: the regimes against the spectra of single runs and
/// the periods against the orbit the cells settle on, and the shards merging into the whole.
#[test]
fn regime_map_classifies_and_merges_like_a_basin() {
    let dir = std::env::temp_dir().join(format!("sleigh-regime-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    let args = |extra: &[&str]| -> Vec<String> {
        let mut a: Vec<String> = "regime duffing --set k=0,Omega=1 --state 0,0 --x A=0.5:7.5:2 --y c=0.05:0.25:2 --transient 60 --periods 120"
            .split(' ')
            .map(String::from)
            .collect();
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    let run = |a: Vec<String>| {
        let out = Command::new(BIN).args(&a).output().expect("run sleigh");
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let whole = run(args(&[]));
    let mut shards = Vec::new();
    for i in 0..2 {
        let path = dir.join(format!("s{i}.csv"));
        let p = path.to_string_lossy().into_owned();
        run(args(&["--task-id", &i.to_string(), "--tasks", "2", "-o", &p]));
        shards.push(p);
    }
    let mut merge = vec!["merge".to_string()];
    merge.extend(shards);
    assert_eq!(run(merge), whole);
    let rows: Vec<Vec<&str>> = whole
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let regime = |a: &str, c: &str| {
        rows.iter()
            .find(|r| r[1] == a && r[2] == c)
            .map(|r| {
                (
                    r[3].parse::<f64>().unwrap_or(f64::NAN),
                    r[4].to_string(),
                    r[5].to_string(),
                )
            })
            .unwrap_or_else(|| panic!("no cell A={a} c={c} in {whole}"))
    };
    // Small forcing: the period-1 response, contracting at -c/2 (a complex pair of multipliers).
    let (largest, period, word) = regime("0.5", "0.25");
    assert_eq!((period.as_str(), word.as_str()), ("1", "periodic"));
    assert!((largest + 0.125).abs() < 0.01, "{largest}");
    // Ueda's attractor: chaotic, as `sleigh lyapunov` finds it.
    let (largest, period, word) = regime("7.5", "0.05");
    assert_eq!((period.as_str(), word.as_str()), ("", "chaotic"), "{whole}");
    assert!(largest > 0.05, "{largest}");
    let _ = std::fs::remove_dir_all(&dir);
}

//! Cycles on an energy level (`sleigh cycle --energy`, `continue-cycle --energy`) against
//! closed forms: the pendulum `theta'' = -w0^2 sin(theta)` (`tests/specs/pendulum.toml`), whose
//! orbit on the level `E = -w0^2 cos(theta_max)` has the period `4 K(k) / w0`,
//! `k = sin(theta_max / 2)`, with the complete elliptic integral `K(k) = pi / (2 AGM(1, k'))`;
//! the same families continued in the energy and in `w0`; the pendulum with an uncoupled
//! oscillator of frequency `w2` (`tests/specs/pendulum_oscillator.toml`), whose cycles with the
//! oscillator at rest have the restricted multipliers `exp(+-i w2 T)`; and the refusals with
//! their exit codes.

use serde_json::Value;
use sleigh::source;
use sleigh_analysis::cycle::level::{continue_level_cycle, find_level_cycle};
use sleigh_analysis::cycle::{CycleContinuationOptions, CycleOptions};
use sleigh_analysis::equilibria::FamilyParameter;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_sleigh");

fn spec(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/specs")
        .join(format!("{name}.toml"))
}

fn load(name: &str) -> Box<dyn sleigh::Model> {
    source::load(spec(name).to_str().unwrap()).unwrap().model
}

/// `K(k)` by the arithmetic-geometric mean of `1` and `sqrt(1 - k^2)` (quadratic convergence:
/// 30 steps reach rounding for every `k < 1 - 1e-300`; a stopping test on `a - b` could cycle
/// between the last two roundings).
fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0f64, (1.0 - k * k).sqrt());
    for _ in 0..30 {
        (a, b) = ((a + b) / 2.0, (a * b).sqrt());
    }
    PI / (2.0 * a)
}

/// The pendulum's period on the level `energy` (a libration: `-w0^2 < energy < w0^2`).
fn pendulum_period(w0: f64, energy: f64) -> f64 {
    let k = ((1.0 + energy / (w0 * w0)) / 2.0).sqrt();
    4.0 * elliptic_k(k) / w0
}

#[test]
fn the_pendulum_period_on_a_level_is_the_elliptic_integral() {
    let mut model = load("pendulum");
    let w0 = 1.3;
    model.set_params(&[w0]);
    for theta_max in [0.3, 1.5, 2.5, 3.0] {
        let energy = -w0 * w0 * f64::cos(theta_max);
        // Off the orbit and off the level: Newton corrects both.
        let guess = [0.2, 0.95 * theta_max];
        let exact = pendulum_period(w0, energy);
        let c = find_level_cycle(&mut *model, energy, &guess, Some(0.9 * exact), &CycleOptions::default()).unwrap();
        assert!(c.newton_iterations >= 2, "{c:?}");
        assert!(
            (c.period - exact).abs() < 1e-9,
            "theta_max {theta_max}: {} vs {exact}",
            c.period
        );
        assert!((model.energy(&c.state0) - energy).abs() < 1e-11, "{c:?}");
        assert!(
            c.sigma.abs() < 1e-11,
            "the unfolding parameter vanishes on a cycle: {c:?}"
        );
        // One degree of freedom: the level is the orbit, no restricted multiplier is left.
        let f = &c.floquet;
        assert!(f.nontrivial().is_empty() && f.restricted.floquet.multipliers.len() == 1);
        assert!(f.restricted.trivial_defect < 1e-8 && f.level_defect < 1e-8, "{f:?}");
    }
}

#[test]
fn the_restricted_multipliers_of_an_uncoupled_oscillator_are_its_rotation() {
    let mut model = load("pendulum_oscillator");
    let (w0, w2) = (1.0, 1.7);
    model.set_params(&[w0, w2]);
    let theta_max = 2.0;
    let energy = -f64::cos(theta_max);
    let c = find_level_cycle(
        &mut *model,
        energy,
        &[0.1, 0.0, 1.9, 0.0],
        None,
        &CycleOptions::default(),
    )
    .unwrap();
    let t = pendulum_period(w0, energy);
    assert!((c.period - t).abs() < 1e-9, "{} vs {t}", c.period);
    let f = &c.floquet;
    assert!(f.restricted.trivial_defect < 1e-8 && f.level_defect < 1e-8, "{f:?}");
    let mut pair = f.nontrivial();
    pair.sort_by(|a, b| b.im.total_cmp(&a.im));
    let (re, im) = ((w2 * t).cos(), (w2 * t).sin().abs());
    assert!(
        (pair[0].re - re).abs() < 1e-8 && (pair[0].im - im).abs() < 1e-8 && (pair[1].im + im).abs() < 1e-8,
        "{pair:?} vs exp(+-i {})",
        w2 * t
    );
    assert_eq!(f.stability.label(), "neutral");
}

#[test]
fn pendulum_families_in_the_energy_and_in_w0_follow_the_closed_form() {
    let mut model = load("pendulum");
    model.set_params(&[1.0]);
    let options = CycleOptions::default();
    let start = find_level_cycle(&mut *model, -0.5, &[0.0, 1.0], None, &options).unwrap();
    let mut copts = CycleContinuationOptions::default().with_range(-0.9, 0.5);
    copts.continuation.max_step = 0.2;
    let branch = continue_level_cycle(&mut *model, &start, FamilyParameter::Energy, &copts).unwrap();
    assert!(branch.points.len() > 5, "{}", branch.points.len());
    let reached = branch.points.iter().map(|p| p.energy);
    assert!(reached.clone().fold(f64::INFINITY, f64::min) < -0.85 && reached.fold(-1.0, f64::max) > 0.45);
    for p in &branch.points {
        assert!((p.period - pendulum_period(1.0, p.energy)).abs() < 1e-8, "{p:?}");
        assert!(p.sigma.abs() < 1e-10, "{p:?}");
    }
    // In w0 at fixed E = -0.5: k^2 = (1 - 0.5 / w0^2) / 2.
    let mut copts = CycleContinuationOptions::default().with_range(0.8, 1.5);
    copts.continuation.max_step = 0.2;
    let branch = continue_level_cycle(&mut *model, &start, FamilyParameter::Model(0), &copts).unwrap();
    assert!(branch.points.len() > 5, "{}", branch.points.len());
    for p in &branch.points {
        assert!((p.period - pendulum_period(p.param, -0.5)).abs() < 1e-8, "{p:?}");
    }
    assert_eq!(model.params(), &[1.0], "the parameters are restored");
}

fn sleigh(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(BIN).args(args).output().expect("run sleigh");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn cycle_and_continue_cycle_on_a_level_from_the_command_line() {
    let pendulum = spec("pendulum");
    let p = pendulum.to_str().unwrap();
    let (code, out, err) = sleigh(&["cycle", p, "--energy", "0", "--guess", "0,1.5", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let period = v["period"].as_f64().unwrap();
    assert!((period - pendulum_period(1.0, 0.0)).abs() < 1e-9, "{v}");
    assert_eq!(v["multipliers"].as_array().unwrap().len(), 1);
    let (code, out, err) = sleigh(&[
        "continue-cycle",
        p,
        "--energy",
        "0",
        "--param",
        "energy",
        "--range",
        "-0.5:0.5",
        "--guess",
        "0,1.5",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    for q in v["branch"]["points"].as_array().unwrap() {
        let (e, t) = (q["energy"].as_f64().unwrap(), q["period"].as_f64().unwrap());
        assert!((t - pendulum_period(1.0, e)).abs() < 1e-8, "{q}");
    }
}

#[test]
fn misuse_of_level_cycles_is_refused_with_what_to_change() {
    let pendulum = spec("pendulum");
    let p = pendulum.to_str().unwrap();
    // Below the potential's minimum -w0^2: no motion has that energy.
    let (code, _, err) = sleigh(&["cycle", p, "--energy", "-2", "--guess", "0,0.5"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("below the potential energy") && err.contains("raise --energy"),
        "{err}"
    );
    // The equilibrium at the bottom is no point of a cycle.
    let (code, _, err) = sleigh(&["cycle", p, "--energy", "-1", "--guess", "0,0"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("is an equilibrium"), "{err}");
    // A rotation (theta grows without bound) never returns: far from any cycle.
    let (code, _, err) = sleigh(&["cycle", p, "--energy", "0.5", "--guess", "3,0"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("the first return to the section"), "{err}");
    let (code, _, err) = sleigh(&["cycle", p, "--energy", "nan", "--guess", "0,1"]);
    assert_eq!(code, 2, "{err}");
    // A forced, damped model has no conserved energy in its full form: its conservative part is
    // used, and a level cycle of the sleigh needs no --set c=0,A=0.
    let (code, _, err) = sleigh(&[
        "continue-cycle",
        p,
        "--energy",
        "0",
        "--param",
        "energy",
        "--range",
        "-0.5:0.5",
        "--from-hopf",
        "1",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--start"), "{err}");
}

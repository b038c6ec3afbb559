//! Declared symmetries in the analysis: the symmetric forced Duffing oscillator
//! (tests/specs/duffing_symmetric.toml) and its symmetry-breaking pitchfork.

use sleigh::Model;
use sleigh_analysis::periodic::{self, OrbitOptions};
use std::path::Path;

fn duffing() -> codegen::Interpreted {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/specs/duffing_symmetric.toml");
    let spec = model_spec::Spec::from_path(&path).unwrap();
    codegen::interpret(&spec).unwrap()
}

const OMEGA: usize = 3;

/// `max_i |a_i - b_i|`.
fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m: f64, (p, q)| m.max((p - q).abs()))
}

/// The fold test of the period map on the unrestricted problem (no symmetry used): the orbit
/// by full-period shooting at `omega`, then the bordered test `g` of `Phi - I` with fixed
/// borders, which changes sign where a multiplier passes through +1.
fn full_period_test(m: &mut codegen::Interpreted, omega: f64, guess: &[f64], borders: &periodic::Borders) -> f64 {
    m.set_param(OMEGA, omega);
    let orbit = periodic::find_orbit(&*m, guess, &OrbitOptions::default()).unwrap();
    let mut g = orbit.monodromy.clone();
    g[0] -= 1.0;
    g[3] -= 1.0;
    periodic::bordered_test(&g, 2, borders).unwrap().g
}

/// The root near `centre` of the full-period fold test, from its quintic interpolant on six
/// nodes `centre + k h` (k = +-1, +-2, +-3). At the pitchfork itself `P - I` is singular and
/// full-period shooting only converges linearly to the noise floor of the integration, so the
/// test is evaluated where shooting is well conditioned and interpolated (error about
/// `h^6 g^(6) / 6!`, far below `1e-10` for `h = 1e-3`).
fn full_period_root(m: &mut codegen::Interpreted, centre: f64, guess: &[f64], borders: &periodic::Borders) -> f64 {
    let h = 1e-3;
    let nodes: Vec<f64> = [-3.0, -2.0, -1.0, 1.0, 2.0, 3.0]
        .iter()
        .map(|k| centre + k * h)
        .collect();
    let values: Vec<f64> = nodes.iter().map(|&p| full_period_test(m, p, guess, borders)).collect();
    let interpolant = |p: f64| -> f64 {
        (0..6)
            .map(|i| {
                let basis: f64 = (0..6)
                    .filter(|&j| j != i)
                    .map(|j| (p - nodes[j]) / (nodes[i] - nodes[j]))
                    .product();
                values[i] * basis
            })
            .sum()
    };
    let (mut lo, mut hi) = (nodes[2], nodes[3]);
    assert!(
        interpolant(lo) * interpolant(hi) < 0.0,
        "the fold test of P changes sign across the pitchfork"
    );
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if interpolant(lo) * interpolant(mid) <= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The Duffing oscillator at c = 0.2, b = 1, F = 5: along its symmetric orbits a real
/// eigenvalue of DG (G the half-period map composed with x -> -x) passes through -1 between
/// Omega = 1.30 and 1.25, where the orbits lose their symmetry.
#[test]
fn the_symmetry_breaking_pitchfork_of_the_duffing_oscillator_is_located_and_switched() {
    let mut m = duffing();
    let options = OrbitOptions::default();
    m.set_param(OMEGA, 1.25);
    let start = periodic::find_orbit(&m, &[0.5, 2.15], &options).unwrap();
    assert!(periodic::is_symmetric(&m, &start.state0, &options).unwrap() == Some(true));
    let mut y0 = start.state0.clone();
    y0.push(1.25);
    let bp = periodic::locate_symmetry_breaking(&mut m, OMEGA, &y0, &options, 0.5).unwrap();
    assert!(bp.param > 1.25 && bp.param < 1.3, "{bp:?}");
    // At the located point: a symmetric orbit whose DG has the eigenvalue -1 along an
    // antisymmetric direction, i.e. a multiplier +1 of the period map.
    m.set_param(OMEGA, bp.param);
    assert!(periodic::is_symmetric(&m, &bp.state, &options).unwrap() == Some(true));
    let ev = periodic::half_map_eigenvalues(&m, &bp.state, &options).unwrap();
    let nearest = ev
        .iter()
        .map(|m| (m.re + 1.0).hypot(m.im))
        .fold(f64::INFINITY, f64::min);
    assert!(nearest < 1e-9, "{ev:?}");

    // The independent oracle: the root of the full period map's bordered fold test, on orbits
    // found by full-period shooting.
    m.set_param(OMEGA, 1.25);
    let phi = periodic::find_orbit(&m, &start.state0, &options).unwrap().monodromy;
    let borders = periodic::initial_borders(&phi, 2, periodic::ExtendedKind::LP).unwrap();
    let root = full_period_root(&mut m, bp.param, &bp.state, &borders);
    assert!(
        (root - bp.param).abs() < 1e-10,
        "G's flip at {} and P's fold test at {root}",
        bp.param
    );

    // The asymmetric pair: one orbit reached along the antisymmetric direction, the other its
    // image under G; the second is also what shooting finds from the opposite side.
    let pair = periodic::switch_at_symmetry_breaking(&mut m, OMEGA, &bp, 0.05, &options).unwrap();
    m.set_param(OMEGA, pair.param);
    let (first, second) = (&pair.first.state0, &pair.second.state0);
    assert!(distance(first, second) > 1e-2);
    assert_eq!(periodic::is_symmetric(&m, first, &options).unwrap(), Some(false));
    assert_eq!(periodic::is_symmetric(&m, second, &options).unwrap(), Some(false));
    let mut strobe = periodic::Stroboscopic::new(&m, &options).unwrap();
    let image = |x: &[f64], strobe: &mut periodic::Stroboscopic| periodic::half_map(strobe, &m, x, None).unwrap().image;
    assert!(distance(&image(first, &mut strobe), second) < 1e-9);
    assert!(distance(&image(second, &mut strobe), first) < 1e-9);
    let opposite: Vec<f64> = bp.state.iter().zip(&bp.direction).map(|(x, v)| x - 0.05 * v).collect();
    let other = periodic::find_orbit(&m, &opposite, &options).unwrap();
    assert!(distance(&other.state0, second) < 1e-9, "{:?} {second:?}", other.state0);
    // The pitchfork is supercritical here: the pair is stable where the symmetric orbit is not.
    assert!(pair.first.stable() && pair.second.stable());
    assert!((pair.first.floquet.multipliers[0].re - pair.second.floquet.multipliers[0].re).abs() < 1e-8);
}

/// `sleigh orbit --json` on the spec: `(symmetric, state0)`.
fn orbit_json(omega: &str, guess: &str) -> (serde_json::Value, Vec<f64>) {
    let spec = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/specs/duffing_symmetric.toml");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_sleigh"))
        .args([
            "orbit",
            spec.to_str().unwrap(),
            "--set",
            &format!("Omega={omega}"),
            "--guess",
            guess,
            "--json",
        ])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let state: Vec<f64> = v["state0"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    (v["symmetric"].clone(), state)
}

#[test]
fn orbit_json_tells_symmetric_orbits_from_asymmetric_ones() {
    // Above the pitchfork (Omega = 1.2581...) the orbit is symmetric; below it shooting from
    // near the symmetric orbit lands on one of the asymmetric pair.
    let (symmetric, _) = orbit_json("1.3", "0.56,2.17");
    assert_eq!(symmetric, serde_json::json!(true));
    let (symmetric, state) = orbit_json("1.25812", "0.4822,2.1574");
    assert_eq!(symmetric, serde_json::json!(false), "{state:?}");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_sleigh"))
        .args(["orbit", "duffing", "--set", "Omega=0.5", "--guess", "0,0", "--json"])
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["symmetric"].is_null(), "a model without a declared symmetry");
}

/// The symmetric family of the Duffing oscillator over [1.2, 1.35] in Omega from its stable
/// symmetric orbit at 1.3 (unrestricted, or on the symmetric subspace).
fn symmetric_branch(m: &mut codegen::Interpreted, subspace: bool) -> periodic::OrbitBranch {
    m.set_param(OMEGA, 1.3);
    let options = periodic::OrbitContinuationOptions::default()
        .with_range(1.2, 1.35)
        .on_symmetric_subspace(subspace);
    periodic::continue_orbit(m, &[0.56, 2.17], "Omega", &options).unwrap()
}

/// The one symmetry-breaking BP of `branch`, located.
fn the_pitchfork(branch: &periodic::OrbitBranch) -> &periodic::OrbitSpecialPoint {
    let found: Vec<_> = branch
        .special(periodic::OrbitSpecialKind::BP)
        .filter(|s| s.symmetry_breaking)
        .collect();
    assert_eq!(found.len(), 1, "{:?}", branch.special_points);
    assert!(found[0].located, "{:?}", found[0]);
    found[0]
}

#[test]
fn continue_orbit_detects_the_pitchfork_by_its_own_test_and_locates_it() {
    let mut m = duffing();
    let branch = symmetric_branch(&mut m, false);
    // Every orbit of the branch is symmetric (it passes the pitchfork on its family), and the
    // branch point of P's fold test in the pitchfork's step is not reported a second time.
    assert!(branch.points.iter().all(|p| p.symmetric == Some(true)));
    assert!(branch.left_symmetric_family.is_empty());
    assert_eq!(branch.special(periodic::OrbitSpecialKind::BP).count(), 1);
    let bp = the_pitchfork(&branch);
    // P has the multiplier +1 there.
    assert!(
        (bp.multipliers[0].re - 1.0).abs() < 1e-9 && bp.multipliers[0].im == 0.0,
        "{bp:?}"
    );

    // The independent oracle: the root of the full period map's bordered fold test, on
    // orbits found by full-period shooting (no symmetry used).
    let options = OrbitOptions::default();
    m.set_param(OMEGA, 1.25);
    let phi = periodic::find_orbit(&m, &bp.state0, &options).unwrap().monodromy;
    let borders = periodic::initial_borders(&phi, 2, periodic::ExtendedKind::LP).unwrap();
    let root = full_period_root(&mut m, bp.param, &bp.state0, &borders);
    assert!(
        (root - bp.param).abs() < 1e-10,
        "the branch's pitchfork at {} and P's fold test at {root}",
        bp.param
    );
}

#[test]
fn the_symmetric_subspace_branch_is_the_unrestricted_one() {
    let mut m = duffing();
    let full = symmetric_branch(&mut m, false);
    let half = symmetric_branch(&mut m, true);
    assert!(half.symmetric_subspace && half.points.iter().all(|p| p.symmetric == Some(true)));
    // The pitchfork is the flip of G on the subspace: the same point as on P's branch.
    let (a, b) = (the_pitchfork(&full), the_pitchfork(&half));
    assert!((a.param - b.param).abs() < 1e-10, "{} {}", a.param, b.param);
    assert!(distance(&a.state0, &b.state0) < 1e-9);
    // Every point of the restricted branch is a fixed point of P with P's multipliers (the
    // squares of DG's eigenvalues): full-period shooting from it at its parameter, at the
    // tolerances of the branch points, stays there.
    let tol = periodic::OrbitContinuationOptions::default().point_tolerances();
    let options = OrbitOptions::default().with_tol(tol.rtol, tol.atol);
    for p in &half.points {
        m.set_param(OMEGA, p.param);
        let orbit = periodic::find_orbit(&m, &p.state0, &options).unwrap();
        assert!(
            distance(&orbit.state0, &p.state0) < 1e-9,
            "{} {:?} {:?}",
            p.param,
            orbit.state0,
            p.state0
        );
        for (mu, nu) in orbit.floquet.multipliers.iter().zip(&p.multipliers) {
            assert!((mu - nu).norm() < 1e-9, "{} {mu} {nu}", p.param);
        }
    }
    // Both branches trace the same family: each restricted point is within the unrestricted
    // branch's parameter interval.
    let (lo, hi) = full
        .points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
            (l.min(p.param), h.max(p.param))
        });
    assert!(half.points.iter().all(|p| p.param >= lo && p.param <= hi));
}

/// `sleigh continue-orbit` on the symmetric Duffing spec with `extra` arguments: the JSON.
fn continue_json(extra: &[&str]) -> serde_json::Value {
    let spec = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/specs/duffing_symmetric.toml");
    let mut args = vec![
        "continue-orbit",
        spec.to_str().unwrap(),
        "--set",
        "Omega=1.3",
        "--guess",
        "0.56,2.17",
        "--param",
        "Omega",
        "--range",
        "1.2:1.35",
        "--json",
        "-q",
    ];
    args.extend_from_slice(extra);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_sleigh"))
        .args(&args)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

#[test]
fn switch_at_continues_the_asymmetric_branch_and_reports_its_partner() {
    let v = continue_json(&["--switch-at", "1"]);
    let points = v["points"].as_array().unwrap();
    assert!(points.len() > 3 && points.iter().all(|p| p["symmetric"] == serde_json::json!(false)));
    let s = &v["switch"];
    let (first, partner) = (numbers(&s["state0"]), numbers(&s["partner"]["state0"]));
    let omega = s["param"].as_f64().unwrap();
    // The partner is G of the orbit and the orbit G of the partner: the pair maps onto itself.
    let mut m = duffing();
    m.set_param(OMEGA, omega);
    let options = OrbitOptions::default();
    let mut strobe = periodic::Stroboscopic::new(&m, &options).unwrap();
    let mut image = |x: &[f64]| periodic::half_map(&mut strobe, &m, x, None).unwrap().image;
    assert!(distance(&first, &partner) > 1e-2);
    assert!(distance(&image(&first), &partner) < 1e-9);
    assert!(distance(&image(&partner), &first) < 1e-9);
    // The asymmetric branch runs into the pitchfork it was born at (from one orbit of the pair
    // to the other): located there from that side, at the same parameter.
    let from = s["from"]["param"].as_f64().unwrap();
    let seen: Vec<f64> = v["special_points"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["symmetry_breaking"] == serde_json::json!(true))
        .map(|p| p["param"].as_f64().unwrap())
        .collect();
    assert_eq!(seen.len(), 1, "{seen:?}");
    assert!((seen[0] - from).abs() < 1e-10, "{} {from}", seen[0]);
}

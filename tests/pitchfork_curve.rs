//! Pitchfork curves in two parameters: the symmetry-breaking pitchfork of the symmetric forced
//! Duffing oscillator (tests/specs/duffing_symmetric.toml) followed in (Omega, F) as a flip
//! curve of the half-period map, and each of its points checked by locating the pitchfork
//! anew at its F.

use sleigh::Model;
use sleigh_analysis::periodic::{
    self, CurveKind, CurveOptions, CurveStart, OrbitContinuationOptions, OrbitOptions, continue_bifurcation,
};
use std::path::Path;

fn duffing() -> codegen::Interpreted {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/specs/duffing_symmetric.toml");
    let spec = model_spec::Spec::from_path(&path).unwrap();
    codegen::interpret(&spec).unwrap()
}

const F: usize = 2;
const OMEGA: usize = 3;

#[test]
fn the_pitchfork_curve_of_the_duffing_oscillator_is_made_of_located_pitchforks() {
    let mut m = duffing();
    let options = OrbitOptions::default();
    m.set_param(OMEGA, 1.3);
    let start = periodic::find_orbit(&m, &[0.56, 2.17], &options).unwrap();
    let branch_options = OrbitContinuationOptions::default().with_range(1.2, 1.3);
    let branch = periodic::continue_orbit_from(&mut m, &start.state0, "Omega", &branch_options).unwrap();
    let found = periodic::pitchforks_on_branch(&mut m, &branch, &options).unwrap();
    assert_eq!(found.len(), 1, "{found:?}");
    let bp = &found[0];
    // tests/symmetry.rs checks this pitchfork against the period map's own fold test.
    assert!(bp.param > 1.25 && bp.param < 1.26, "{bp:?}");

    let mut curve_options = CurveOptions::default()
        .with_orbit(options.clone())
        .with_ranges((0.5, 3.0), (4.0, 6.0));
    curve_options.continuation.max_points = 12;
    let curve = continue_bifurcation(&mut m, &CurveStart::pitchfork("Omega", bp), "F", &curve_options).unwrap();
    assert_eq!(curve.kind, CurveKind::BP);
    assert!(curve.points.len() >= 10, "{}", curve.points.len());
    let (f_lo, f_hi) = curve
        .points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.param2), b.max(p.param2))
        });
    assert!(f_hi - f_lo > 0.2, "the curve moves in F: [{f_lo}, {f_hi}]");
    for p in &curve.points {
        // Re-located at its own F from a point moved off the curve in Omega, the pitchfork of
        // the symmetric family must come back to the curve's Omega and state.
        m.set_param(F, p.param2);
        let mut y0 = p.state0.clone();
        y0.push(p.param + 1e-3);
        let again = periodic::locate_symmetry_breaking(&mut m, OMEGA, &y0, &options, 0.5).unwrap();
        assert!(
            (again.param - p.param).abs() < 1e-9,
            "F = {}: the curve has Omega = {}, the pitchfork is at {}",
            p.param2,
            p.param,
            again.param
        );
        m.set_param(OMEGA, p.param);
        assert_eq!(periodic::is_symmetric(&m, &p.state0, &options).unwrap(), Some(true));
        // DP = DG^2: the eigenvalue -1 of DG is a Floquet multiplier +1 of the orbit.
        let nearest = p
            .multipliers
            .iter()
            .map(|mu| (mu.re - 1.0).hypot(mu.im))
            .fold(f64::INFINITY, f64::min);
        assert!(nearest < 1e-8, "{:?}", p.multipliers);
    }
    // The curve goes through the start.
    assert!(
        curve
            .points
            .iter()
            .any(|p| (p.param - bp.param).abs() < 1e-12 && (p.param2 - 5.0).abs() < 1e-12)
    );
}

/// `continue-bifurcation --type BP` starts at the pitchfork the library locates on the branch
/// and reports a BP curve; a model without a half-period symmetry is refused with exit code 2.
#[test]
fn continue_bifurcation_follows_the_pitchfork_from_the_command_line() {
    let spec = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/specs/duffing_symmetric.toml");
    let run = |model: &str| {
        std::process::Command::new(env!("CARGO_BIN_EXE_sleigh"))
            .args([
                "continue-bifurcation",
                model,
                "--guess",
                "0.56,2.17",
                "--set",
                "Omega=1.3",
                "--param",
                "Omega",
                "--param2",
                "F",
                "--type",
                "BP",
                "--range",
                "1.2:1.3",
                "--range2",
                "4.5:5.5",
                "--max-points",
                "4",
                "--json",
                "--quiet",
            ])
            .output()
            .unwrap()
    };
    let out = run(spec.to_str().unwrap());
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["type"], "BP");
    let mut m = duffing();
    m.set_param(OMEGA, 1.25);
    let options = OrbitOptions::default();
    let start = periodic::find_orbit(&m, &[0.5, 2.15], &options).unwrap();
    let mut y0 = start.state0.clone();
    y0.push(1.25);
    let bp = periodic::locate_symmetry_breaking(&mut m, OMEGA, &y0, &options, 0.5).unwrap();
    let at = v["start"]["param"].as_f64().unwrap();
    assert!(
        (at - bp.param).abs() < 1e-9,
        "the command starts at {at}, the pitchfork is at {}",
        bp.param
    );
    assert!(v["curve"].as_array().unwrap().len() >= 5);

    let out = run("duffing");
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stderr).contains("declares no symmetry"));
}

//! `sleigh reproduce` end to end, and its data files checked against the analysis commands'
//! JSON for the same points: the report's figures are drawn from the same numbers a user gets
//! from `sleigh equilibria`.

mod common;

use common::sleigh;
use serde_json::Value;
use std::path::Path;

fn rows(path: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn the_reproduction_writes_its_report_and_its_data_agree_with_the_commands() {
    let dir = std::env::temp_dir().join(format!("sleigh-reproduce-{}", std::process::id()));
    let (code, _, err) = sleigh(&["reproduce", "--out", dir.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 0, "{err}");
    let report = std::fs::read_to_string(dir.join("report.md")).unwrap();
    for section in [
        "straight equilibria",
        "buckled equilibria",
        "Omega branch",
        "fold and flip curves",
        "basins",
        "printed formulas",
    ] {
        assert!(report.contains(section), "report lacks `{section}`");
    }
    // Every figure the report embeds exists, as PNG and SVG.
    for line in report.lines().filter(|l| l.starts_with("![")) {
        let stem = line
            .split("](figures/")
            .nth(1)
            .and_then(|s| s.strip_suffix(".png)"))
            .unwrap();
        for ext in ["png", "svg"] {
            let f = dir.join("figures").join(format!("{stem}.{ext}"));
            assert!(
                std::fs::metadata(&f).map(|m| m.len() > 1000).unwrap_or(false),
                "{} missing or empty",
                f.display()
            );
        }
    }

    let v: Value =
        serde_json::from_str(&sleigh(&["equilibria", "two_link_sleigh", "--energy", "300", "--json"]).1).unwrap();
    let eqs = v["equilibria"].as_array().unwrap();
    let state = |e: &Value| -> Vec<f64> {
        e["state"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };

    // Straight motions at E = 300: the forward one's restricted eigenvalues.
    let straight = rows(&dir.join("data/straight_equilibria.csv"));
    let row = straight.iter().find(|r| r[0] == 300.0).unwrap();
    let forward = eqs.iter().find(|e| state(e)[0] > 0.0 && state(e)[1] == 0.0).unwrap();
    assert!(close(row[1], state(forward)[0]));
    let ev: Vec<f64> = forward["eigenvalues"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|c| [c[0].as_f64().unwrap(), c[1].as_f64().unwrap()])
        .collect();
    for (a, b) in row[2..8].iter().zip(&ev) {
        assert!(close(*a, *b), "straight eigenvalue {a} vs {b}");
    }

    // The buckled family at E = 300 starts (eps = 0.15) at the stable buckled equilibrium turning left.
    let buckled = rows(&dir.join("data/buckled_families.csv"));
    let start = buckled.iter().find(|r| r[0] == 300.0 && r[1] == 0.15).unwrap();
    let stable = eqs
        .iter()
        .find(|e| e["stable"] == true && state(e)[1] > 1.0 && state(e)[3] > 0.0)
        .unwrap();
    for (a, b) in start[2..6].iter().zip(state(stable)) {
        assert!(close(*a, b), "buckled state {a} vs {b}");
    }

    // The Omega branch of the turning gait is the branch `continue-orbit` computes from the
    // same start orbit: the same points, states and multipliers.
    let branch = rows(&dir.join("data/buckled_omega_branch.csv"));
    let start = branch.iter().find(|r| r[0] == 21.0).unwrap();
    let guess: Vec<String> = start[3..7].iter().map(|x| format!("{x:?}")).collect();
    let guess = format!("--guess={}", guess.join(","));
    let args = [
        "continue-orbit",
        "two_link_sleigh",
        &guess,
        "--param",
        "Omega",
        "--range",
        "17:27",
        "--json",
    ];
    let (code, out, err) = sleigh(&args);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), branch.len());
    // The JSON says how accurately its points and its special points were integrated.
    let tol = &v["integration_tolerances"];
    let rtol = |which: &str| tol[which]["rtol"].as_f64().unwrap();
    assert!(
        rtol("points") >= rtol("special_points") && rtol("special_points") > 0.0,
        "{tol}"
    );
    for (p, row) in points.iter().zip(&branch) {
        assert!(close(p["param"].as_f64().unwrap(), row[0]));
        assert_eq!(p["stable"].as_bool().unwrap(), row[1] == 1.0);
        let numbers = p["state0"]
            .as_array()
            .unwrap()
            .iter()
            .chain(
                p["multipliers"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .flat_map(|c| c.as_array().unwrap()),
            )
            .map(|x| x.as_f64().unwrap());
        for (a, b) in numbers.zip(&row[3..]) {
            assert!(close(a, *b), "branch point at Omega = {}: {a} vs {b}", row[0]);
        }
    }

    // The torus curves of the period-2 gait: each passes through its NS point at A = 1, where
    // the critical pair is on the unit circle (|cos theta| < 1), and spans the A range.
    let ns = rows(&dir.join("data/ns_curves.csv"));
    let curves: Vec<f64> = ns.iter().map(|r| r[0]).fold(Vec::new(), |mut v, c| {
        if !v.contains(&c) {
            v.push(c);
        }
        v
    });
    assert_eq!(curves.len(), 2, "two NS points on the period-2 branch");
    for c in curves {
        let pts: Vec<&Vec<f64>> = ns.iter().filter(|r| r[0] == c).collect();
        assert!(pts.iter().any(|r| r[2] == 1.0), "curve {c} starts at A = 1");
        assert!(
            pts.iter().any(|r| r[2] == 0.5) && pts.iter().any(|r| r[2] == 1.5),
            "curve {c} spans A"
        );
        assert!(
            pts.iter().all(|r| r[3].abs() < 1.0),
            "curve {c}: a pair on the unit circle"
        );
    }

    // Omega stepped in time: turning at Omega = 21 before, straight after the passage at the
    // lower Omega and for good once Omega is back at 21.
    let steps = rows(&dir.join("data/omega_steps.csv"));
    assert!(steps.first().unwrap()[2] > 1.0, "starts turning");
    assert!(steps.iter().any(|r| r[0] < 18.0), "Omega is lowered below the fold");
    let back: Vec<&Vec<f64>> = steps.iter().rev().take_while(|r| r[0] == 21.0).collect();
    assert!(
        back.len() > 100 && back.iter().all(|r| r[2].abs() < 1.0),
        "straight after the switch"
    );
    std::fs::remove_dir_all(&dir).ok();
}

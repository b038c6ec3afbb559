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
    std::fs::remove_dir_all(&dir).ok();
}

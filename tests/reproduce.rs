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

/// A JSON array of numbers.
fn numbers(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// `--guess=x1,x2,...` from a JSON state, in shortest round-trip form.
fn guess_option(v: &Value) -> String {
    let x: Vec<String> = numbers(v).iter().map(|x| format!("{x:?}")).collect();
    format!("--guess={}", x.join(","))
}

fn state(e: &Value) -> Vec<f64> {
    numbers(&e["state"])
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
        "cycles on the level born at the H points",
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

    // A cycle on the level of the family born at the H point: `sleigh cycle --energy` from its
    // state and period returns it (the same cycle, the same period), with sigma = 0.
    let cycles = rows(&dir.join("data/level_cycles_eps.csv"));
    let c = &cycles[cycles.len() / 3];
    let (code, out, err) = sleigh(&[
        "cycle",
        "two_link_sleigh",
        "--energy",
        &c[1].to_string(),
        "--set",
        &format!("eps={:?}", c[0]),
        &format!("--guess={:?},{:?},{:?},{:?}", c[5], c[6], c[7], c[8]),
        "--period",
        &format!("{:?}", c[2]),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let cycle: Value = serde_json::from_str(&out).unwrap();
    assert!(
        (cycle["period"].as_f64().unwrap() - c[2]).abs() < 1e-9,
        "{cycle} vs {c:?}"
    );
    assert!(cycle["sigma"].as_f64().unwrap().abs() < 1e-10, "{cycle}");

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

    // Every figure of the study the report describes has its counterpart, named in a caption.
    let described: Vec<&str> = report
        .lines()
        .filter(|l| l.starts_with("| Fig. ") && !l.contains("the sources do not say"))
        .map(|l| l.split('|').nth(1).unwrap().trim())
        .collect();
    assert!(described.len() >= 4, "{described:?}");
    for fig in described {
        let name = format!("{fig} of the study");
        assert!(
            report.lines().any(|l| l.starts_with("![") && l.contains(&name)),
            "no counterpart of {fig}"
        );
    }
    // Every figure is either the counterpart of one of the study's or marked as going beyond it.
    for line in report.lines().filter(|l| l.starts_with("![")) {
        assert!(
            line.contains(" of the study") || line.starts_with("![Beyond the study: "),
            "a figure neither of the study nor marked as beyond it: {line}"
        );
    }
    study_table_agrees_with_the_commands(&dir, &report, eqs, &v);
    printed_n22_agrees_with_eval(&dir, &report);
    gait_map_curves_are_located_bifurcations(&dir, &report);
    std::fs::remove_dir_all(&dir).ok();
}

/// The boundaries of the gait map are bifurcations of their kind: the middle point of every
/// fold, flip and pitchfork curve in data/gait_map_curves.csv, moved off the curve in A and
/// re-located at its own Omega (a fold or flip of the period map; a pitchfork on the flip
/// system of the half map G), comes back to the curve's A; and the report says where the
/// straight gait's pitchfork is.
fn gait_map_curves_are_located_bifurcations(dir: &Path, report: &str) {
    use sleigh::Model;
    use sleigh::models::two_link_sleigh::TwoLinkSleigh;
    use sleigh_analysis::periodic::{self, ExtendedKind, OrbitOptions, OrbitProblem};
    const A: usize = 5;
    const OMEGA: usize = 6;
    assert!(
        report.contains("a pitchfork of the straight gait"),
        "the gait map finds the straight gait's pitchfork"
    );
    let rows = rows(&dir.join("data/gait_map_curves.csv"));
    let options = OrbitOptions::default();
    let mut checked = [0; 4];
    let ids: std::collections::BTreeSet<u64> = rows.iter().map(|r| r[0] as u64).collect();
    for id in ids {
        let curve: Vec<&Vec<f64>> = rows.iter().filter(|r| r[0] as u64 == id).collect();
        let r = curve[curve.len() / 2];
        let kind = r[1] as usize;
        let mut m = TwoLinkSleigh::default();
        m.set_param(OMEGA, r[2]);
        let mut y0 = r[4..8].to_vec();
        y0.push(r[3] + 1e-4);
        let a = match kind {
            0 | 1 => {
                m.set_param(A, y0[4]);
                let extended = if kind == 0 { ExtendedKind::LP } else { ExtendedKind::PD };
                let mut problem = OrbitProblem::new(&mut m, A, &options).unwrap();
                periodic::refine_special(&mut problem, &y0, extended, 0.5).unwrap().y[4]
            }
            3 => {
                let bp = periodic::locate_symmetry_breaking(&mut m, A, &y0, &options, 0.5).unwrap();
                m.set_param(A, bp.param);
                assert_eq!(periodic::is_symmetric(&m, &bp.state, &options).unwrap(), Some(true));
                bp.param
            }
            _ => continue,
        };
        assert!(
            (a - r[3]).abs() < 1e-8,
            "curve {id} (kind {kind}) at Omega = {}: A = {} on the curve, {a} re-located",
            r[2],
            r[3]
        );
        checked[kind] += 1;
    }
    assert!(
        checked[0] >= 1 && checked[3] >= 1,
        "fold and pitchfork curves checked: {checked:?}"
    );
}

/// `det` of the leading 3 x 3 block (the velocities) of a JSON matrix.
fn velocity_det(n: &Value) -> f64 {
    let a: Vec<Vec<f64>> = n.as_array().unwrap().iter().take(3).map(numbers).collect();
    a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
        + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
}

/// The section on the printed N22: the shapes where the report says its kinetic energy changes
/// sign are zeros of det N_vv as `sleigh eval` computes it for the printed spec (written here
/// from the shipped study spec on its own), and the determinant at delta = 0 is the one reported.
fn printed_n22_agrees_with_eval(dir: &Path, report: &str) {
    let study = std::fs::read_to_string("models/two_link_sleigh_study.toml").unwrap();
    let printed = study.replace(
        "I1 = \"gamma*m1*(16*eps^2 + r^2)\"",
        "I1 = \"gamma*m1*(16*eps^2 + r^2) - gamma*r^2\"",
    );
    assert_ne!(printed, study);
    let path = dir.join("printed_n22.toml");
    std::fs::write(&path, printed).unwrap();
    let det_at = |delta: f64| {
        let state = format!("--state=0,0,0,{delta:?}");
        let (code, out, err) = sleigh(&["eval", path.to_str().unwrap(), &state, "--json"]);
        assert_eq!(code, 0, "{err}");
        velocity_det(&serde_json::from_str::<Value>(&out).unwrap()["N"])
    };
    let section = report
        .split("the study's printed N22, run\n")
        .nth(1)
        .expect("no section on the printed N22");
    let number_after = |key: &str| -> Vec<f64> {
        section
            .split(key)
            .skip(1)
            .map(|s| {
                s.split(|c: char| !(c.is_ascii_digit() || ".-e".contains(c)))
                    .next()
                    .unwrap()
                    .parse()
                    .unwrap()
            })
            .collect()
    };
    let at_zero = number_after("det N_vv is ")[0];
    assert!(
        (det_at(0.0) - at_zero).abs() <= 1e-4 * at_zero.abs(),
        "{} vs {at_zero}",
        det_at(0.0)
    );
    assert!(at_zero < 0.0);
    let vanishes = section.split("it vanishes at δ = ").nth(1).unwrap();
    let roots: Vec<f64> = vanishes
        .split(" (mod")
        .next()
        .unwrap()
        .split(" and ")
        .map(|r| r.parse().unwrap())
        .collect();
    assert_eq!(roots.len(), 2, "{vanishes}");
    let scale = det_at(std::f64::consts::FRAC_PI_2);
    for r in roots {
        // Printed to 6 decimals: the determinant changes sign within 1e-6 of it.
        let (below, above) = (det_at(r - 1e-6), det_at(r + 1e-6));
        assert!(
            below * above < 0.0,
            "det N_vv does not change sign at delta = {r}: {below:e}, {above:e}"
        );
        assert!(det_at(r).abs() < 1e-4 * scale, "det N_vv({r}) = {:e}", det_at(r));
    }
}

/// Decimals of a printed number.
fn decimals(printed: &str) -> usize {
    printed.split_once('.').map_or(0, |(_, f)| f.len())
}

/// The table "the study and this reproduction" (data/study_comparison.json, the rows of the
/// report): its numbers are those the commands print for the same computations, and each
/// verdict says "agrees" exactly when ours rounds to the printed value.
fn study_table_agrees_with_the_commands(dir: &Path, report: &str, equilibria: &[Value], omega_branch: &Value) {
    let table: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("data/study_comparison.json")).unwrap()).unwrap();
    let entries = table.as_array().unwrap();
    let find = |part: &str| -> Vec<&Value> {
        entries
            .iter()
            .filter(|r| r["quantity"].as_str().unwrap().contains(part))
            .collect()
    };
    for r in entries {
        let (printed, verdict) = (r["printed"].as_str().unwrap(), r["verdict"].as_str().unwrap());
        assert!(report.contains(verdict), "the report shows the verdict {verdict}");
        let rounds = |x: f64| format!("{x:.*}", decimals(printed)) == printed;
        let agrees = match &r["ours"] {
            Value::Number(x) => rounds(x.as_f64().unwrap()),
            Value::Array(ends) => ends.iter().all(|x| rounds(x.as_f64().unwrap())),
            _ => false,
        };
        assert_eq!(verdict == "agrees to the printed digits", agrees, "{r}");
        if let Value::Object(claim) = &r["ours"] {
            assert_eq!(verdict == "holds", claim["holds"] == true, "{r}");
        }
    }
    let number = |r: &Value| r["ours"].as_f64().unwrap();

    // Im mu_1 at E = 300: the stable buckled equilibrium of `sleigh equilibria`.
    let buckled = equilibria
        .iter()
        .find(|e| e["stable"] == true && state(e)[1] > 1.0 && state(e)[3] > 0.0)
        .unwrap();
    let im = buckled["eigenvalues"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c[1].as_f64().unwrap().abs())
        .fold(0.0, f64::max);
    assert!(close(number(find("Im μ1")[0]), im));

    // The folds eps_l(E): `sleigh continue-equilibria` in eps from the same stable buckled
    // equilibrium of each level.
    let folds = find("fold ε_l(E)");
    assert_eq!(folds.len(), 4);
    for (row, energy) in folds.iter().zip(["100", "200", "300", "400"]) {
        let (_, out, _) = sleigh(&["equilibria", "two_link_sleigh", "--energy", energy, "--json"]);
        let v: Value = serde_json::from_str(&out).unwrap();
        let start = v["equilibria"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["stable"] == true && state(e)[1] > 1.0 && state(e)[3] > 0.0)
            .map(state)
            .unwrap();
        let start: Vec<String> = start.iter().map(|x| format!("{x:?}")).collect();
        let start = format!("--start={}", start.join(","));
        let args = [
            "continue-equilibria",
            "two_link_sleigh",
            "--energy",
            energy,
            "--param",
            "eps",
            "--range",
            "0.005:0.28",
            &start,
            "--json",
        ];
        let (code, out, err) = sleigh(&args);
        assert_eq!(code, 0, "{err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        let lp = v["branches"][0]["special_points"]
            .as_array()
            .unwrap()
            .iter()
            .find(|s| s["type"] == "LP")
            .unwrap();
        assert!(
            close(number(row), lp["param"].as_f64().unwrap()),
            "eps_l at E = {energy}"
        );
    }

    // The stability window: recomputed from the JSON branch of `continue-orbit`: the stretch of
    // stable points through Omega = 21, each end bounded by the special point nearest (in the
    // state) to the step from its last stable point to the first unstable one.
    let points = omega_branch["points"].as_array().unwrap();
    let special = omega_branch["special_points"].as_array().unwrap();
    let start = points
        .iter()
        .position(|p| p["param"].as_f64().unwrap() == 21.0)
        .unwrap();
    let stable = |i: usize| points[i]["stable"] == true;
    let (mut lo, mut hi) = (start, start);
    while lo > 0 && stable(lo - 1) {
        lo -= 1;
    }
    while hi + 1 < points.len() && stable(hi + 1) {
        hi += 1;
    }
    let between = |i: usize, j: usize| -> f64 {
        let (a, b) = (numbers(&points[i]["state0"]), numbers(&points[j]["state0"]));
        let distance = |s: &Value| -> f64 {
            let x = numbers(&s["state0"]);
            (0..x.len()).map(|k| (x[k] - a[k]).abs() + (x[k] - b[k]).abs()).sum()
        };
        let s = special
            .iter()
            .filter(|s| s["type"] != "EP")
            .min_by(|x, y| distance(x).total_cmp(&distance(y)))
            .unwrap();
        s["param"].as_f64().unwrap()
    };
    let window = [between(lo, lo - 1), between(hi, hi + 1)];
    let (lower, upper) = (
        find("lower end of the stability window"),
        find("upper end of the stability window"),
    );
    assert!(close(number(lower[0]), window[0].min(window[1])));
    assert!(close(number(upper[0]), window[0].max(window[1])));

    // The end of the buckled family in A: the fold `continue-orbit --param A` finds from the
    // same orbit, and the energy of the A = 1.4 cycle as `sleigh orbit` prints it.
    let guess = guess_option(&points[start]["state0"]);
    let (code, out, err) = sleigh(&[
        "continue-orbit",
        "two_link_sleigh",
        &guess,
        "--param",
        "A",
        "--range",
        "0.5:1.5",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let fold = v["special_points"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["type"] == "LP")
        .unwrap();
    let ours = rows(&dir.join("data/buckled_a_special_points.csv"));
    let end = ours.iter().find(|r| r[2] == 1.0).unwrap();
    assert!(close(end[0], fold["param"].as_f64().unwrap()));
    assert!(report.contains(&format!("ends at a fold in A at A = {:.6}", end[0])));
    let near = v["points"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|p| p["stable"] == true)
        .min_by(|a, b| {
            (a["param"].as_f64().unwrap() - 1.4)
                .abs()
                .total_cmp(&(b["param"].as_f64().unwrap() - 1.4).abs())
        })
        .unwrap();
    let guess = guess_option(&near["state0"]);
    let (code, out, err) = sleigh(&["orbit", "two_link_sleigh", &guess, "--set", "A=1.4", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let energy = find("A = 1.4")[0]["ours"].as_array().unwrap();
    for (a, b) in energy.iter().zip(v["energy_range"].as_array().unwrap()) {
        assert!(
            (a.as_f64().unwrap() - b.as_f64().unwrap()).abs() < 1e-9 * 317.0,
            "energy at A = 1.4: {a} vs {b}"
        );
    }

    // The Fig. 8 run: the claim's verdict is what its data show at the end.
    let run = rows(&dir.join("data/fig8_run.csv"));
    let fell = run.iter().rev().take(20).all(|r| r[2].abs() < 1.0);
    assert_eq!(find("Fig. 8")[0]["ours"]["holds"] == true, fell);
}

//! The constraint forces (issue 15) by a check that needs no reference: along a trajectory of a
//! planar model, the external forces in the plane (the knife edge's constraint force in world
//! coordinates and the dissipative force of the spec's Rayleigh function) equal the total mass
//! times the acceleration of the centre of mass, computed by finite differences of the
//! reconstructed path. The multipliers against the unreduced Lagrange-d'Alembert equations are
//! in tests/library.rs (with every other quantity of each model), compiled against interpreted
//! in tests/compiled_vs_interpreted.rs; the orbit's maximum and slip phases against a dense
//! simulation here.

mod common;

use common::sleigh;
use serde_json::Value;
use sleigh::models::chaplygin_sleigh::ChaplyginSleigh;
use sleigh::models::two_link_sleigh::TwoLinkSleigh;
use sleigh_analysis::integrate::{Integrator, Options};
use sleigh_analysis::reconstruct::Reconstructed;
use sleigh_generated::Model;

/// The sixth-order central difference of the second derivative, from the 7 values around it.
fn second_derivative(f: &[f64; 7], h: f64) -> f64 {
    let w = [2.0, -27.0, 270.0, -490.0, 270.0, -27.0, 2.0];
    w.iter().zip(f).map(|(w, f)| w * f).sum::<f64>() / (180.0 * h * h)
}

/// Samples `(t, [xi, group])` of the reconstructed trajectory from `start`, `intervals` steps of
/// `h`.
fn path<M: Model>(model: M, start: &[f64], h: f64, intervals: usize) -> (Reconstructed<M>, Vec<(f64, Vec<f64>)>) {
    let system = Reconstructed::new(model);
    let mut integ = Integrator::for_model(&system);
    let mut samples = Vec::new();
    integ
        .sample_evenly(
            &system,
            0.0,
            start,
            h * intervals as f64,
            intervals,
            &Options::with_tol(1e-13, 1e-14),
            |t, x| {
                samples.push((t, x.to_vec()));
                true
            },
        )
        .unwrap_or_else(|e| panic!("{e}"));
    (system, samples)
}

/// `max |m a_com - F|` over the interior samples, relative to `max |F|`: `com` the centre of
/// mass at a sample, `force` the external force there (from the model's constraint forces).
fn newton_defect(
    samples: &[(f64, Vec<f64>)],
    h: f64,
    mass: f64,
    com: impl Fn(&[f64]) -> [f64; 2],
    force: impl Fn(f64, &[f64]) -> [f64; 2],
) -> f64 {
    let centres: Vec<[f64; 2]> = samples.iter().map(|(_, x)| com(x)).collect();
    let (mut worst, mut scale) = (0.0f64, 0.0f64);
    for k in 3..samples.len() - 3 {
        let (t, x) = &samples[k];
        let f = force(*t, x);
        for (axis, fa) in f.iter().enumerate() {
            let window: [f64; 7] = std::array::from_fn(|j| centres[k + j - 3][axis]);
            worst = worst.max((mass * second_derivative(&window, h) - fa).abs());
            scale = scale.max(fa.abs());
        }
    }
    assert!(scale > 0.1, "the forces are too small to test anything ({scale:e})");
    worst / scale
}

/// The error budget of the difference: the integration tolerance 1e-13 over `h^2` times the
/// weights of the stencil (about 6) is 3e-8 at `h = 5e-3`, and the truncation
/// `h^6 |x^(8)| / 560` about 1e-8 for the sleigh's motion at the forcing frequency 21; a
/// wrong force (a sign, a missing term, a lost factor) is of the size of the force itself.
const NEWTON_TOL: f64 = 1e-7;
const H: f64 = 5e-3;

#[test]
fn the_two_link_sleighs_centre_of_mass_accelerates_with_the_external_forces() {
    let mut model = TwoLinkSleigh::default();
    let index = |name: &str| model.info().parameter_index(name).unwrap();
    let (eps_i, c_i) = (index("eps"), index("c"));
    // Enough damping that its force is a visible part of the balance.
    model.set_param(c_i, 0.05);
    let p = model.params().to_vec();
    let (eps, c) = (p[eps_i], p[c_i]);
    let (m1, m2) = (eps, 1.0 - eps);
    // State [u, w1, w2, delta, x, y, theta]; (x, y) the knife edge.
    let (system, samples) = path(model, &[3.0, 0.5, 0.3, 0.2, 0.0, 0.0, 0.0], H, 400);
    let com = |x: &[f64]| {
        let (th, d) = (x[6], x[3]);
        let tail = [x[4] + eps * th.cos(), x[5] + eps * th.sin()];
        let head = [
            x[4] + 2.0 * eps * th.cos() + m2 * (th + d).cos(),
            x[5] + 2.0 * eps * th.sin() + m2 * (th + d).sin(),
        ];
        [m1 * tail[0] + m2 * head[0], m1 * tail[1] + m2 * head[1]]
    };
    // W^T lambda on (x, y) is lambda (-sin, cos); the Rayleigh function's u^2 term pulls back
    // along the heading; the joint torque and the other damping terms are internal or torques.
    let force = |t: f64, x: &[f64]| {
        let mut lambda = [0.0];
        system.inner.constraint_forces(t, &x[..4], &x[4..], &mut lambda);
        let (s, co) = x[6].sin_cos();
        [-lambda[0] * s - c * x[0] * co, lambda[0] * co - c * x[0] * s]
    };
    let defect = newton_defect(&samples, H, m1 + m2, com, force);
    println!("two-link sleigh: m a_com - F relative {defect:e}");
    assert!(defect < NEWTON_TOL, "{defect:e}");
}

#[test]
fn the_chaplygin_sleighs_centre_of_mass_accelerates_with_the_external_forces() {
    let mut model = ChaplyginSleigh::default();
    let index = |name: &str| model.info().parameter_index(name).unwrap();
    let (m_i, a_i, c_i) = (index("m"), index("a"), index("c"));
    model.set_param(c_i, 0.2);
    let p = model.params().to_vec();
    let (mass, a, c) = (p[m_i], p[a_i], p[c_i]);
    // State [u, w, x, y, theta].
    let (system, samples) = path(model, &[1.0, 2.0, 0.0, 0.0, 0.3], H, 400);
    let com = |x: &[f64]| [x[2] + a * x[4].cos(), x[3] + a * x[4].sin()];
    let force = |t: f64, x: &[f64]| {
        let mut lambda = [0.0];
        system.inner.constraint_forces(t, &x[..2], &x[2..], &mut lambda);
        let (s, co) = x[4].sin_cos();
        [-lambda[0] * s - c * x[0] * co, lambda[0] * co - c * x[0] * s]
    };
    let defect = newton_defect(&samples, H, mass, com, force);
    println!("Chaplygin sleigh: m a_com - F relative {defect:e}");
    assert!(defect < NEWTON_TOL, "{defect:e}");
}

/// The rows of a CSV file written by `sleigh simulate --csv`, with its header.
fn csv(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// `orbit`'s largest constraint force and slip phases (from 256 samples, refined) against the
/// multiplier column of `simulate --csv` over the same period at 20000 samples.
#[test]
fn the_orbits_largest_constraint_force_and_slip_phases_match_a_dense_simulation() {
    let (mu, load) = (0.5, 4.0);
    let (code, out, err) = sleigh(&[
        "orbit",
        "two_link_sleigh",
        "--guess",
        "15.15,0.133,-0.34,-0.022",
        "--friction",
        &mu.to_string(),
        "--normal-load",
        &load.to_string(),
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let state0: Vec<String> = v["state0"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| format!("{:e}", x.as_f64().unwrap()))
        .collect();
    let period = v["period"].as_f64().unwrap();
    let peak = &v["observables"]["constraint_force_max"]["knife_edge"];
    let (max_abs, phase) = (peak["max_abs"].as_f64().unwrap(), peak["phase"].as_f64().unwrap());
    let dir = std::env::temp_dir().join(format!("sleigh-lambda-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("period.csv");
    let samples = 20000;
    let (code, _, err) = sleigh(&[
        "simulate",
        "two_link_sleigh",
        "--state",
        &state0.join(","),
        "--t-end",
        &format!("{period:e}"),
        "--samples",
        &samples.to_string(),
        "--rtol",
        "1e-13",
        "--atol",
        "1e-14",
        "--csv",
        path.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (header, rows) = csv(&path);
    let col = header.iter().position(|h| h == "lambda_knife_edge").unwrap();
    let lambda: Vec<f64> = rows.iter().map(|r| r[col].abs()).collect();
    let (k, dense_max) = lambda
        .iter()
        .enumerate()
        .fold((0, 0.0), |(k, m), (i, &l)| if l > m { (i, l) } else { (k, m) });
    let dense_phase = k as f64 / samples as f64;
    println!("max |lambda| {max_abs} at phase {phase}; dense {dense_max} at {dense_phase}");
    // The refined peak's error is fourth order in the spacing of the 256 samples, the dense
    // maximum's second order in its spacing 5e-5: they agree to about 1e-8 here.
    assert!(
        (max_abs - dense_max).abs() <= 1e-7 * dense_max,
        "{max_abs} vs {dense_max}"
    );
    assert!((phase - dense_phase).abs() <= 1e-4, "{phase} vs {dense_phase}");

    // The crossings of mu N by the dense column, as phases in [0, 1) and the orbit's intervals
    // (whose ends may pass 1) folded into [0, 1).
    let limit = mu * load;
    let mut dense: Vec<f64> = (0..samples)
        .filter(|&i| (lambda[i] > limit) != (lambda[i + 1] > limit))
        .map(|i| (i as f64 + (limit - lambda[i]) / (lambda[i + 1] - lambda[i])) / samples as f64)
        .collect();
    dense.sort_by(f64::total_cmp);
    let friction = &v["friction"];
    assert_eq!(friction["limit"].as_f64().unwrap(), limit);
    assert_eq!(friction["slips"], Value::Bool(!dense.is_empty()));
    let mut ends: Vec<f64> = friction["slip_phases"]["knife_edge"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|p| {
            p.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap().rem_euclid(1.0))
        })
        .collect();
    ends.sort_by(f64::total_cmp);
    println!("slip phase ends {ends:?}, dense crossings {dense:?}");
    assert!(
        !dense.is_empty(),
        "the limit must be crossed for this test to test anything"
    );
    assert_eq!(ends.len(), dense.len());
    // Linear interpolation between 256 samples: an error of h^2 |lambda''| / (8 |lambda'|),
    // below 1e-4 of the period here.
    for (a, b) in ends.iter().zip(&dense) {
        assert!((a - b).abs() <= 2e-4, "{ends:?} vs {dense:?}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

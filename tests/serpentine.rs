//! The serpentine study (`sleigh reproduce --target serpentine`, src/reproduce/serpentine.rs)
//! on the 4-link chain driven by a travelling wave: properties of its gait that hold whatever
//! the numbers are, and the study's numbers against a direct `sleigh orbit` run.
#![cfg(feature = "figures")]

use serde_json::Value;
use sleigh::reproduce::serpentine::{gait, gait_by_amplitude, lag_for, wave_chain};
use sleigh_analysis::integrate::{Integrator, Options};
use sleigh_analysis::linalg::c64;
use sleigh_generated::Model;
use std::f64::consts::PI;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_sleigh");

/// A value printed as `sleigh --json` prints it, and read back.
macro_rules! printed {
    ($x:expr) => {
        serde_json::from_str::<Value>(&serde_json::to_string(&$x).unwrap()).unwrap()
    };
}
const LINKS: usize = 4;

/// The 4-link gait at the study's lag (0.5).
fn four_link_gait() -> (Box<dyn Model>, sleigh::reproduce::serpentine::Gait) {
    let mut m = wave_chain(LINKS).unwrap();
    let g = gait(&mut *m, LINKS, lag_for(LINKS)).unwrap();
    (m, g)
}

/// The mirror image of the plane, y -> -y, reduced: headings, spins and joint angles change
/// sign, the forward speed does not. The wave A sin(Omega t - j lag) changes sign after half a
/// period, so the mirror image of a gait shifted by T/2 is again a gait; a gait that is its
/// own image, `x(t + T/2) = R x(t)`, drives straight on average.
#[test]
fn the_gait_is_its_own_mirror_image_half_a_period_later() {
    let (m, g) = four_link_gait();
    let x0 = &g.orbit.state0;
    let half = g.orbit.period / 2.0;
    let mut integrator = Integrator::for_model(&*m);
    let flow = integrator
        .flow(&*m, 0.0, x0, half, &Options::with_tol(1e-12, 1e-12))
        .unwrap();
    let names = &m.info().state_names;
    let scale = x0.iter().fold(1.0_f64, |a, v| a.max(v.abs()));
    for (i, name) in names.iter().enumerate() {
        let image = if name == "u" { x0[i] } else { -x0[i] };
        assert!(
            (flow.x[i] - image).abs() < 1e-8 * scale,
            "{name}: x(T/2) = {}, R x(0) = {image}",
            flow.x[i]
        );
    }
    // The symmetric gait has no mean turning.
    let turning = g.report.turning_rate.unwrap();
    assert!(turning.abs() < 1e-9, "turning rate {turning}");
    assert!(
        (2.0 * PI / 21.0 - g.orbit.period).abs() < 1e-15,
        "period {}",
        g.orbit.period
    );
}

/// Liouville: the product of the multipliers (the eigenvalues of the monodromy) is
/// `exp(int_0^T tr J dt)`, with the trace integral here by the trapezoidal rule on samples of
/// the orbit (spectrally accurate for a periodic integrand), independent of the variational
/// equations the monodromy comes from.
#[test]
fn the_product_of_the_multipliers_is_the_exponential_of_the_trace_integral() {
    let (m, g) = four_link_gait();
    let n = m.dim();
    let samples = 256;
    let dt = g.orbit.period / samples as f64;
    let mut integrator = Integrator::for_model(&*m);
    let options = Options::with_tol(1e-12, 1e-12);
    let (mut x, mut rhs, mut jac) = (g.orbit.state0.clone(), vec![0.0; n], vec![0.0; n * n]);
    let mut integral = 0.0;
    for k in 0..samples {
        let t = k as f64 * dt;
        m.rhs_and_jacobian(t, &x, &mut rhs, &mut jac);
        integral += (0..n).map(|i| jac[i * n + i]).sum::<f64>() * dt;
        x = integrator.flow(&*m, t, &x, t + dt, &options).unwrap().x;
    }
    let product = g
        .report
        .multipliers
        .iter()
        .fold(c64::new(1.0, 0.0), |p, z| p * c64::new(z[0], z[1]));
    let liouville = integral.exp();
    assert!(product.im.abs() < 1e-12 * liouville, "product {product:?}");
    assert!(
        (product.re / liouville - 1.0).abs() < 1e-7,
        "product of the multipliers {} against exp(int tr J) = {liouville}",
        product.re
    );
    assert!(g.report.liouville_defect < 1e-9, "{}", g.report.liouville_defect);
}

/// The study's gait is what `sleigh new chain --links 4 --wave` and `sleigh orbit` give, bit
/// for bit: the same spec, the same defaults.
#[test]
fn the_study_gait_equals_a_direct_orbit_run() {
    let (_, g) = four_link_gait();
    let dir = std::env::temp_dir().join(format!("sleigh-serpentine-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let spec = dir.join("w4.toml");
    let spec = spec.to_str().unwrap();
    let made = Command::new(BIN)
        .args(["new", "chain", "--links", "4", "--wave", "--out", spec])
        .output()
        .unwrap();
    assert!(made.status.success(), "{}", String::from_utf8_lossy(&made.stderr));
    let rest = vec!["0"; g.orbit.state0.len()].join(",");
    let lag = format!("lag={:?}", g.lag);
    let out = Command::new(BIN)
        .args(["orbit", spec, "--guess", &rest, "--set", &lag, "--json"])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    // serde_json's parser may round a printed number to a neighbouring float: ours go through
    // the same printing and parsing, so equal values mean equal printed digits.
    assert_eq!(v["state0"], printed!(g.orbit.state0));
    assert_eq!(v["multipliers"], printed!(g.report.multipliers));
    assert_eq!(v["observables"]["forward_speed"], printed!(g.speed()));
    assert_eq!(v["liouville_defect"], printed!(g.report.liouville_defect));
    std::fs::remove_dir_all(&dir).ok();
}

/// The two ways the study reaches a gait, single shooting from rest and continuation in the
/// amplitude from nearly rest, meet at the same orbit where both work (4 links).
#[test]
fn the_gait_by_amplitude_continuation_is_the_gait_from_rest() {
    let (_, from_rest) = four_link_gait();
    let mut m = wave_chain(LINKS).unwrap();
    let by_amplitude = gait_by_amplitude(&mut *m, LINKS, lag_for(LINKS)).unwrap();
    let (a, b) = (&from_rest.orbit.state0, &by_amplitude.orbit.state0);
    let scale = 1.0 + a.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
    let gap = a.iter().zip(b).fold(0.0, |m: f64, (x, y)| m.max((x - y).abs()));
    assert!(
        gap <= 1e-9 * scale,
        "the two gaits differ by {gap:e}: {a:?} against {b:?}"
    );
    assert_eq!(m.params()[m.info().parameter_index("A").unwrap()], 1.0, "A is restored");
}

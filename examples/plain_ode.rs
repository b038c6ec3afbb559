//! A textbook ODE written as a Rust closure and analysed without a spec: the forced, damped
//! Duffing oscillator `x'' + c x' + k x + beta x^3 = A cos(Omega t)` through the public adapter
//! `sleigh::analysis::ode::Ode`. Its periodic orbit at `Omega = 1.2` with its Floquet
//! multipliers (whose product is `exp(-c T)` exactly: the trace of the Jacobian is `-c`), and
//! its continuation in `Omega` over [0.5, 2.5], with the two folds LP of the hardening
//! resonance curve. Each is checked against the same oscillator compiled from
//! models/duffing.toml (state `(v, x)` there, `(x, v)` here).
//!
//! Run with `cargo run --release --example plain_ode`.

use sleigh::analysis::ode::Ode;
use sleigh::analysis::periodic::{
    OrbitContinuationOptions, OrbitOptions, OrbitSpecialKind, continue_orbit, find_orbit,
};
use sleigh::models::duffing::Duffing;

fn main() {
    // `Display`, not the `Debug` a `main` returning `Result` would print.
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let parameters = [("c", 0.1), ("k", 1.0), ("beta", 1.0), ("A", 0.3), ("Omega", 1.2)];
    // x' = f(t, x; p) and, optionally, df/dx; df/dp is left to central differences.
    let mut model = Ode::new("duffing", &["x", "v"], &parameters, |t, x, p, out| {
        let [c, k, beta, a, omega] = [p[0], p[1], p[2], p[3], p[4]];
        out[0] = x[1];
        out[1] = -c * x[1] - k * x[0] - beta * x[0].powi(3) + a * (omega * t).cos();
    })?
    .with_jacobian(|_t, x, p, out| {
        out.copy_from_slice(&[0.0, 1.0, -p[1] - 3.0 * p[2] * x[0] * x[0], -p[0]]);
    })
    .with_energy(|x, p| 0.5 * x[1] * x[1] + 0.5 * p[1] * x[0] * x[0] + 0.25 * p[2] * x[0].powi(4))
    .with_forcing_frequency("Omega")?;

    let orbit = find_orbit(&model, &[0.5, 0.0], &OrbitOptions::default())?;
    let period = 2.0 * std::f64::consts::PI / 1.2;
    let product = orbit
        .floquet
        .multipliers
        .iter()
        .product::<sleigh::analysis::linalg::c64>();
    println!(
        "orbit at Omega = 1.2: x(0) = {:.10}, v(0) = {:.10}, |multipliers| {:?}",
        orbit.state0[0],
        orbit.state0[1],
        orbit.floquet.moduli()
    );
    println!(
        "  product of the multipliers {:.12} (exp(-c T) = {:.12})",
        product.re,
        (-0.1 * period).exp()
    );
    // Liouville: det Phi = exp(int tr J) = exp(-c T), to the integration tolerance.
    assert!((product.re - (-0.1 * period).exp()).abs() < 1e-9 && product.im.abs() < 1e-12);

    let compiled = Duffing::default();
    let reference = find_orbit(&compiled, &[orbit.state0[1], orbit.state0[0]], &OrbitOptions::default())?;
    println!(
        "  the compiled model: x(0) = {:.10}, v(0) = {:.10}",
        reference.state0[1], reference.state0[0]
    );
    assert!(
        (reference.state0[1] - orbit.state0[0]).abs() < 1e-9 && (reference.state0[0] - orbit.state0[1]).abs() < 1e-9
    );

    let options = OrbitContinuationOptions::default().with_range(0.5, 2.5);
    let branch = continue_orbit(&mut model, &orbit.state0, "Omega", &options)?;
    let mut compiled = Duffing::default();
    let start = [orbit.state0[1], orbit.state0[0]];
    let reference = continue_orbit(&mut compiled, &start, "Omega", &options)?;
    println!(
        "{} points on the branch; special points (the compiled model's in brackets):",
        branch.points.len()
    );
    let folds: Vec<f64> = reference.special(OrbitSpecialKind::LP).map(|s| s.param).collect();
    // The resonance curve of the hardening oscillator folds twice over [0.5, 2.5].
    assert_eq!(branch.special(OrbitSpecialKind::LP).count(), 2);
    assert_eq!(folds.len(), 2);
    for s in &branch.special_points {
        let nearest = folds
            .iter()
            .min_by(|a, b| (*a - s.param).abs().total_cmp(&(*b - s.param).abs()));
        let compared = match (s.kind, nearest) {
            (OrbitSpecialKind::LP, Some(f)) => {
                // Located on each branch by its own Newton: the same fold to that tolerance.
                assert!((f - s.param).abs() < 1e-7, "LP at {} here, {f} compiled", s.param);
                format!(" [{f:.10}]")
            }
            _ => String::new(),
        };
        println!(
            "  {:<2} at Omega = {:.10}{compared} ({})",
            s.kind.label(),
            s.param,
            if s.stable { "stable" } else { "unstable" }
        );
    }
    Ok(())
}

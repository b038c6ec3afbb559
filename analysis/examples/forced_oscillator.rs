//! The forced, damped linear oscillator `x'' + c x' + k x = A cos(Omega t)` as a plain ODE
//! (`sleigh_analysis::ode::Ode`), checked against its closed forms: the periodic orbit
//! `x = a cos(Omega t) + b sin(Omega t)` with `a = A (k - Omega^2)/D`, `b = A c Omega/D`,
//! `D = (k - Omega^2)^2 + (c Omega)^2`; the Floquet multipliers `exp(lambda T)` of
//! `lambda = -c/2 +- i sqrt(k - c^2/4)`; without forcing (`A = 0`) the equilibrium `0`, whose
//! eigenvalues are those `lambda`.
//!
//! Run with `cargo run --release -p sleigh-analysis --example forced_oscillator`.

use sleigh_analysis::ode::Ode;
use sleigh_analysis::periodic::{OrbitOptions, find_orbit};
use sleigh_analysis::steady::{SteadyOptions, find_equilibrium};
use sleigh_generated::Model;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (c, k, amp, w) = (0.3, 1.0, 0.7, 1.3);
    let parameters = [("c", c), ("k", k), ("A", amp), ("Omega", w)];
    // Only the right-hand side: the Jacobians are central differences.
    let mut model = Ode::new("oscillator", &["x", "v"], &parameters, |t, x, p, out| {
        out[0] = x[1];
        out[1] = -p[0] * x[1] - p[1] * x[0] + p[2] * (p[3] * t).cos();
    })?
    .with_forcing_frequency("Omega")?;

    let orbit = find_orbit(&model, &[0.0, 0.0], &OrbitOptions::default())?;
    let d = (k - w * w).powi(2) + (c * w).powi(2);
    let exact = [amp * (k - w * w) / d, amp * c * w * w / d];
    println!("orbit at t = 0: {:?}, closed form {exact:?}", orbit.state0);
    assert!((orbit.state0[0] - exact[0]).abs() < 1e-10 && (orbit.state0[1] - exact[1]).abs() < 1e-10);
    let period = 2.0 * std::f64::consts::PI / w;
    for m in orbit.floquet.moduli() {
        println!("|mu| = {m:.12}, exp(-c T / 2) = {:.12}", (-c * period / 2.0).exp());
        assert!((m - (-c * period / 2.0).exp()).abs() < 1e-9);
    }

    model.set_param(2, 0.0);
    let rest = find_equilibrium(&model, &[0.2, -0.1], &SteadyOptions::default())?;
    let omega = (k - c * c / 4.0).sqrt();
    println!(
        "equilibrium {:?}, eigenvalues {:?}",
        rest.state, rest.spectrum.eigenvalues
    );
    assert!(rest.state.iter().all(|x| x.abs() < 1e-12));
    for l in &rest.spectrum.eigenvalues {
        assert!((l.re + c / 2.0).abs() < 1e-8 && (l.im.abs() - omega).abs() < 1e-8);
    }
    Ok(())
}

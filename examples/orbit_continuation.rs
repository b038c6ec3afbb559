//! A compiled model: the turning gait of the two-link sleigh, found by shooting and continued in
//! the forcing frequency Omega over [17, 27], with its special points (folds LP, flips PD,
//! Neimark-Sacker points NS, ends EP). The command line's equivalent is
//! `sleigh continue-orbit two_link_sleigh --guess 23.085,20.377,2.655,1.890 --param Omega --range 17:27`.
//!
//! Run with `cargo run --release --example orbit_continuation`.

use sleigh::Model;
use sleigh::analysis::periodic::{OrbitContinuationOptions, OrbitOptions, continue_orbit, find_orbit};
use sleigh::models::two_link_sleigh::TwoLinkSleigh;

fn main() {
    // `Display`, not the `Debug` a `main` returning `Result` would print: the errors of the
    // library are sentences (a spec error with its file, line and column).
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    // The generated type, with the parameter defaults of models/two_link_sleigh.toml
    // (A = 1, Omega = 21, ...).
    let mut model = TwoLinkSleigh::default();
    println!("{}: state {}", model.info().name, model.info().state_names.join(", "));

    // The turning gait at Omega = 21: a fixed point of the stroboscopic map over one forcing
    // period, by Newton shooting from a rough guess of its state at t = 0.
    let guess = [23.085, 20.377, 2.655, 1.890];
    let orbit = find_orbit(&model, &guess, &OrbitOptions::default())?;
    let moduli: Vec<String> = orbit
        .floquet
        .multipliers
        .iter()
        .map(|m| format!("{:.6}", m.norm()))
        .collect();
    println!(
        "orbit at Omega = 21: period {:.6}, {} after {} Newton iterations, |multipliers| {}",
        orbit.period,
        if orbit.floquet.stable { "stable" } else { "unstable" },
        orbit.newton_iterations,
        moduli.join(", ")
    );

    // Pseudo-arclength continuation in Omega, both ways from the start, until the range ends.
    let options = OrbitContinuationOptions::default().with_range(17.0, 27.0);
    let branch = continue_orbit(&mut model, &orbit.state0, "Omega", &options)?;
    println!("{} points on the branch; special points:", branch.points.len());
    for s in &branch.special_points {
        println!(
            "  {:<2} at Omega = {:.10} ({}){}",
            s.kind.label(),
            s.param,
            if s.stable { "stable" } else { "unstable" },
            s.note.as_deref().map(|n| format!(": {n}")).unwrap_or_default()
        );
    }
    Ok(())
}

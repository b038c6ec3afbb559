//! A spec read at run time: `models/two_link_sleigh.toml` parsed and interpreted (no code
//! generation, no rebuild; the numbers are those of the compiled model), then every equilibrium
//! of its conservative part on the energy level E = 300, with its stability on the level. The
//! command line's equivalent is `sleigh equilibria models/two_link_sleigh.toml --energy 300`.
//!
//! Run with `cargo run --release --example equilibria_from_spec [SPEC [E]]`.

use sleigh::Model;
use sleigh::analysis::equilibria::{SearchOptions, find_equilibria};

fn main() {
    // `Display`, not the `Debug` a `main` returning `Result` would print: the errors of the
    // library are sentences (a spec error with its file, line and column).
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args.next().unwrap_or_else(|| "models/two_link_sleigh.toml".to_string());
    let energy: f64 = match args.next() {
        Some(text) => text.parse()?,
        None => 300.0,
    };

    // Parse and check the spec (errors carry file, line and column), then derive and lower its
    // equations into an interpreter that implements the same `Model` trait as compiled models.
    let spec = sleigh::spec::Spec::from_path(std::path::Path::new(&path))?;
    let mut model = sleigh::codegen::interpret(&spec)?;
    let info = model.info().clone();
    println!("{} ({}), state {}", info.name, path, info.state_names.join(", "));

    // The search drops the Rayleigh function and the forces itself: equilibria of the
    // conservative part, isolated on the level E.
    let report = find_equilibria(&mut model, energy, &SearchOptions::default())?;
    println!(
        "{} equilibria on E = {energy} ({} starts, {} converged):",
        report.equilibria.len(),
        report.starts,
        report.converged
    );
    for e in &report.equilibria {
        let state: Vec<String> = e.state.iter().map(|v| format!("{v:.6}")).collect();
        let eigenvalues: Vec<String> = e
            .eigenvalues
            .iter()
            .map(|c| format!("{:.4}{:+.4}i", c.re, c.im))
            .collect();
        println!(
            "  ({}) {:<8} restricted eigenvalues {}",
            state.join(", "),
            e.stability.label(),
            eigenvalues.join(", ")
        );
    }
    Ok(())
}

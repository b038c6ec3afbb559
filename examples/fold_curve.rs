//! A bifurcation curve started from a located special point: the turning gait of the two-link
//! sleigh is continued in Omega (at A = 1), its lower fold LP is taken as located there, and the
//! fold is followed as a curve in (Omega, A): where the turning gait exists. The codimension-two
//! points met on the way are printed with the ends (EP); this curve has only its ends, the one
//! through the upper folds (near Omega = 24.6) has a cusp CP. The command line's equivalent
//! is `sleigh continue-bifurcation two_link_sleigh --guess 23.085,20.377,2.655,1.890 --param Omega
//! --param2 A --type LP --range 17:27 --range2 0.5:1.5`.
//!
//! Run with `cargo run --release --example fold_curve`.

use sleigh::analysis::periodic::{
    CurveOptions, OrbitContinuationOptions, OrbitSpecialKind, continue_bifurcation_from, continue_orbit,
};
use sleigh::models::two_link_sleigh::TwoLinkSleigh;

fn main() {
    // `Display`, not the `Debug` a `main` returning `Result` would print.
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn std::error::Error>> {
    let mut model = TwoLinkSleigh::default();
    let guess = [23.085, 20.377, 2.655, 1.890];

    // The branch in Omega over [17, 27]; continue_orbit converges the guess first.
    let options = OrbitContinuationOptions::default().with_range(17.0, 27.0);
    let branch = continue_orbit(&mut model, &guess, "Omega", &options)?;
    let fold = branch
        .special(OrbitSpecialKind::LP)
        .next()
        .ok_or("no fold on the branch over [17, 27]")?;
    println!("LP of the branch at Omega = {:.10}, A = 1", fold.param);

    // The curve through it in (Omega, A), both ways, until it leaves [17, 27] x [0.5, 1.5].
    let curve_options = CurveOptions::default().with_ranges((17.0, 27.0), (0.5, 1.5));
    let curve = continue_bifurcation_from(&mut model, &branch, fold, "A", &curve_options)?;
    println!("fold curve: {} points", curve.points.len());
    for p in curve.points.iter().step_by(5) {
        println!("  Omega = {:.6}, A = {:.6}", p.param, p.param2);
    }
    for s in &curve.special_points {
        println!(
            "  {:<2} at Omega = {:.9}, A = {:.9}{}",
            s.kind.label(),
            s.param,
            s.param2,
            s.note.as_deref().map(|n| format!(": {n}")).unwrap_or_default()
        );
    }
    Ok(())
}

//! `sleigh reproduce`: the study of the two-link sleigh (docs/model.md) end to end, and
//! further; `sleigh reproduce --target serpentine`: the serpentine gaits of many-link chains
//! ([`serpentine`], docs/serpentine.md). Every number in a report is computed in the run that
//! writes it.
//!
//! Each step is one file: it computes, writes its data (CSV/JSON under `data/`) and figures
//! (PNG and SVG under `figures/`), and returns a section of `report.md`.

mod coexistence;
mod context;
mod equilibria;
mod gait_map;
mod level_cycles;
pub mod orbits;
mod printed;
mod report;
pub mod serpentine;
mod study;
mod switching;
mod torus;

pub use context::{Context, ReproduceError};

use std::path::PathBuf;

#[derive(Clone, Debug)]
/// The settings of `sleigh reproduce`.
pub struct Options {
    /// The output folder: `report.md`, `data/` and `figures/` are written under it.
    pub out: PathBuf,
    /// Progress lines on stderr.
    pub progress: bool,
    /// Threads for the embarrassingly parallel sweeps.
    pub threads: usize,
}

/// Runs every step and writes `report.md`; returns the report's path.
pub fn run(options: &Options) -> Result<PathBuf, ReproduceError> {
    let mut cx = Context::create(options)?;
    let mut sections = Vec::new();
    sections.push(cx.step("straight equilibria over the energy", equilibria::straight)?);
    sections.push(cx.step("buckled equilibria against eps", equilibria::buckled)?);
    sections.push(cx.step("cycles on the level born at the H points", level_cycles::hopf_families)?);
    let mut gaits = None;
    sections.push(cx.step("the two gaits and the Omega branch of the turning gait", |cx| {
        let (body, g) = orbits::gaits(cx)?;
        gaits = Some(g);
        Ok(body)
    })?);
    if let Some(g) = &gaits {
        sections.push(cx.step("the gait families against the amplitude", |cx| orbits::amplitude(cx, g))?);
        sections.push(cx.step("fold and flip curves in (Omega, A)", |cx| orbits::fold_curve(cx, g))?);
        sections.push(cx.step("the period-2 gait and its torus curves", |cx| {
            torus::torus_curves(cx, g)
        })?);
        sections.push(cx.step("stepping the forcing frequency over time", |cx| {
            switching::in_time(cx, g)
        })?);
        sections.push(
            cx.step("the gaits above the window: Fig. 8 of the study at Omega = 25", |cx| {
                coexistence::above_window(cx, g)
            })?,
        );
        sections.push(cx.step("the study's printed N22, run", |cx| printed::printed_n22(cx, g))?);
        sections.push(cx.step(
            "where the turning gaits come from: the map of the gaits in (Omega, A)",
            |cx| gait_map::gait_map(cx, g),
        )?);
    }
    sections.push(cx.step("basins of the gaits", switching::basin)?);
    // First in the report: what a reader holding the study looks for.
    sections.insert(0, cx.step("the study and this reproduction", study::table)?);
    report::write(&cx, &sections)
}

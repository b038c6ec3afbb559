//! `sleigh reproduce`: the study of the two-link sleigh (shared/design/model.md) end to end, and
//! further. Every number in the report is computed in the run that writes it.
//!
//! Each step is one file: it computes, writes its data (CSV/JSON under `data/`) and figures
//! (PNG and SVG under `figures/`), and returns a section of `report.md`.

mod context;
mod equilibria;
mod report;

pub use context::{Context, ReproduceError};

use std::path::PathBuf;

#[derive(Clone, Debug)]
pub struct Options {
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
    report::write(&cx, &sections)
}

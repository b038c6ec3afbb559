//! `sleigh reproduce [--target T] [--out DIR]`: the whole study on the shipped two-link sleigh,
//! or the serpentine gaits of many-link chains (`--target serpentine`). It draws
//! figures, so it needs the feature `figures` (on by default); a build without it keeps the
//! command, which then says how to get it.

use super::args::ReproduceArgs;
use super::{Failure, Outcome};

#[cfg(feature = "figures")]
pub fn run(a: ReproduceArgs) -> Outcome {
    use super::args::ReproduceTarget;
    use super::out::note;
    use sleigh::reproduce::{self, Options, ReproduceError};
    use std::io::IsTerminal;

    let threads = a
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    let out = a.out.clone().unwrap_or_else(|| {
        match a.target {
            ReproduceTarget::Sleigh => "reproduction",
            ReproduceTarget::Serpentine => "reproduction-serpentine",
        }
        .into()
    });
    let options = Options {
        out,
        progress: !a.quiet && (a.progress || std::io::stderr().is_terminal()),
        threads,
    };
    let written = match a.target {
        ReproduceTarget::Sleigh => reproduce::run(&options),
        ReproduceTarget::Serpentine => reproduce::serpentine::run(&options),
    };
    match written {
        Ok(report) => {
            if !a.quiet {
                note!("report written to {}", report.display());
            }
            Ok(())
        }
        Err(e @ ReproduceError::Numerical { .. }) => Err(Failure::Numerical(e.to_string())),
        Err(e) => Err(Failure::Input(e.to_string())),
    }
}

#[cfg(not(feature = "figures"))]
pub fn run(_: ReproduceArgs) -> Outcome {
    Err(Failure::Input(
        "reproduce: this sleigh was built without the feature `figures`, which draws the study's figures; \
         rebuild with it (it is a default feature: `cargo build --release`, or `--features figures` next to \
         --no-default-features)"
            .into(),
    ))
}

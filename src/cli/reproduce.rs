//! `sleigh reproduce [--out DIR]`: the whole study on the shipped two-link sleigh.

use super::args::ReproduceArgs;
use super::out::note;
use super::{Failure, Outcome};
use sleigh::reproduce::{self, Options, ReproduceError};
use std::io::IsTerminal;

pub fn run(a: ReproduceArgs) -> Outcome {
    let threads = a
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    let options = Options {
        out: a.out.clone(),
        progress: !a.quiet && (a.progress || std::io::stderr().is_terminal()),
        threads,
    };
    match reproduce::run(&options) {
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

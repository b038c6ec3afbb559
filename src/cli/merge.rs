//! `sleigh merge FILES... [-o OUT]`: the shards of a sweep (one file per task of a job array)
//! into the whole sweep, checked to be all the tasks of one sweep, each once
//! (sleigh::sweep::merge). Without `-o` the merged CSV goes to stdout.

use super::args::MergeArgs;
use super::{Failure, Outcome};
use sleigh::sweep;
use std::io::Write;

pub fn run(a: MergeArgs) -> Outcome {
    // Every merge failure is about the files given (missing, foreign, truncated): bad input.
    let fail = |e: sweep::SweepError| Failure::Input(e.to_string());
    match a.output {
        Some(out) => {
            sweep::merge_to_file(&a.files, &out).map_err(fail)?;
            eprintln!("merged {} shard file(s) into {}", a.files.len(), out.display());
        }
        None => {
            let text = sweep::merge(&a.files).map_err(fail)?;
            let mut stdout = std::io::stdout().lock();
            stdout
                .write_all(text.as_bytes())
                .and_then(|()| stdout.flush())
                .map_err(|e| Failure::Input(format!("cannot write the merged sweep to stdout: {e}")))?;
        }
    }
    Ok(())
}

//! `sleigh merge FILES... [-o OUT]`: the shards of a sweep (one file per task of a job array)
//! into the whole sweep, checked to be all the tasks of one sweep, each once
//! (sleigh::sweep::merge). Without `-o` the merged CSV goes to stdout.

use super::args::MergeArgs;
use super::out::{self, note, out};
use super::{Failure, Outcome};
use sleigh::sweep;
use std::path::Path;

pub fn run(a: MergeArgs) -> Outcome {
    if let Some(path) = &a.output {
        let inputs: Vec<&Path> = a.files.iter().map(|f| f.as_path()).collect();
        out::refuse_overwrite(path, "-o", &inputs)?;
    }
    // Every merge failure is about the files given (missing, foreign, truncated): bad input.
    let text = sweep::merge(&a.files).map_err(|e| Failure::Input(e.to_string()))?;
    match a.output {
        Some(path) => {
            out::write_file(&path, text.as_bytes())?;
            note!("merged {} shard file(s) into {}", a.files.len(), path.display());
            Ok(())
        }
        None => out!("{text}"),
    }
}

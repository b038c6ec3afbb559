//! `sleigh new chain --links N [--wave] [--out FILE] [--force]`: a spec from a template, to edit and run.
//!
//! The template is [`sleigh::chain::chain_spec`]: an N-link sleigh chain whose state is
//! `(u, w1, ..., wN, delta1, ..., delta(N-1))`. Without `--out` the spec goes to stdout, so that
//! `sleigh new chain --links 3 > chain.toml` works as well; with `--out` an existing file is kept
//! unless `--force` is given, because a user's edited spec is worth more than a regenerated one.

use super::args::{NewArgs, NewTemplate};
use super::out::{self, note, out};
use super::{Failure, Outcome};
use sleigh::chain::Drive;
use sleigh::output_file::OutputFile;
use std::io::Write;

pub fn run(a: NewArgs) -> Outcome {
    match a.template {
        NewTemplate::Chain(c) => {
            let drive = if c.wave { Drive::Wave } else { Drive::Joints };
            let text = sleigh::chain::chain_spec_driven(c.links, drive).map_err(Failure::Input)?;
            match c.out {
                None => out!("{text}"),
                Some(path) => {
                    write_spec(&path, &text, c.force)?;
                    note!(
                        "wrote {}: a {}-link sleigh chain; try `sleigh check {}`",
                        path.display(),
                        c.links,
                        path.display()
                    );
                    Ok(())
                }
            }
        }
    }
}

/// Writes `text` to `path` all or nothing; without `force` the file must not exist yet, and
/// the test and the creation are one step, so a file appearing in between is not clobbered.
fn write_spec(path: &std::path::Path, text: &str, force: bool) -> Outcome {
    let written = OutputFile::create(path).and_then(|mut file| {
        file.write_all(text.as_bytes())?;
        if force { file.commit() } else { file.commit_new() }
    });
    written.map_err(|e| {
        if e.kind() == std::io::ErrorKind::AlreadyExists {
            Failure::Input(format!(
                "{} already exists; pass --force to overwrite it, or choose another --out",
                path.display()
            ))
        } else {
            out::file_failure(path, e)
        }
    })
}

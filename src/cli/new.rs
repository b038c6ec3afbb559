//! `sleigh new chain --links N [--out FILE] [--force]`: a spec from a template, to edit and run.
//!
//! The template is [`sleigh::chain::chain_spec`]: an N-link sleigh chain whose state is
//! `(u, w1, ..., wN, delta1, ..., delta(N-1))`. Without `--out` the spec goes to stdout, so that
//! `sleigh new chain --links 3 > chain.toml` works as well; with `--out` an existing file is kept
//! unless `--force` is given, because a user's edited spec is worth more than a regenerated one.

use super::args::{NewArgs, NewTemplate};
use super::{Failure, Outcome};
use std::io::Write;

pub fn run(a: NewArgs) -> Outcome {
    match a.template {
        NewTemplate::Chain(c) => {
            let text = sleigh::chain::chain_spec(c.links).map_err(Failure::Input)?;
            match c.out {
                None => {
                    print!("{text}");
                    Ok(())
                }
                Some(path) => {
                    write_spec(&path, &text, c.force)?;
                    eprintln!(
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

/// Writes `text` to `path`; without `force` the file must not exist yet. `create_new` makes the
/// existence test and the creation one step, so a file appearing in between is not clobbered.
fn write_spec(path: &std::path::Path, text: &str, force: bool) -> Outcome {
    let mut options = std::fs::OpenOptions::new();
    options.write(true);
    if force {
        options.create(true).truncate(true);
    } else {
        options.create_new(true);
    }
    let mut file = options.open(path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::AlreadyExists {
            Failure::Input(format!(
                "{} already exists; pass --force to overwrite it, or choose another --out",
                path.display()
            ))
        } else {
            Failure::Input(format!("cannot write {}: {e}", path.display()))
        }
    })?;
    file.write_all(text.as_bytes())
        .map_err(|e| Failure::Input(format!("cannot write {}: {e}", path.display())))
}

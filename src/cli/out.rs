//! Where the commands write: every line of stdout goes through [`stdout`] (the `out!` and
//! `outln!` macros), every message to stderr through [`stderr`] (`note!`), and every output
//! file through [`sleigh::output_file`]. A failed write thus ends any command the same way: a
//! closed pipe (`sleigh check s.toml | head -3`) quietly, as Unix tools do, a full disk with one
//! line and exit code 2, and never with a panic (`println!` panics on a failed write).

use super::Failure;
use std::fmt;
use std::io::{self, Write};
use std::path::Path;

/// `print!` that returns the write error as a [`Failure`] instead of panicking.
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::cli::out::stdout(format_args!($($arg)*))
    };
}

/// `println!` that returns the write error as a [`Failure`] instead of panicking.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::cli::out::stdout(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// `eprintln!` that never panics: if stderr itself cannot be written there is nobody left to
/// tell, so the message is dropped.
macro_rules! note {
    ($($arg:tt)*) => {
        $crate::cli::out::stderr(format_args!("{}\n", format_args!($($arg)*)))
    };
}

pub(crate) use {note, out, outln};

pub fn stdout(args: fmt::Arguments<'_>) -> Result<(), Failure> {
    io::stdout().lock().write_fmt(args).map_err(|error| Failure::Output {
        target: "stdout".into(),
        error,
    })
}

/// Writes what stdout still buffers; called once a command has succeeded, so that a write
/// failure of the last line is not lost.
pub fn flush_stdout() -> Result<(), Failure> {
    io::stdout().lock().flush().map_err(|error| Failure::Output {
        target: "stdout".into(),
        error,
    })
}

pub fn stderr(args: fmt::Arguments<'_>) {
    let _ = io::stderr().lock().write_fmt(args);
}

/// The failure of writing the file `path`.
pub fn file_failure(path: &Path, error: io::Error) -> Failure {
    Failure::Output {
        target: path.display().to_string(),
        error,
    }
}

/// Writes `bytes` to the file `path` all or nothing ([`sleigh::output_file`]).
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), Failure> {
    sleigh::output_file::write(path, bytes).map_err(|e| file_failure(path, e))
}

/// Refuses to write `output` (given with `option`) when it is one of `inputs`: the command
/// would destroy what it reads. Paths are compared canonicalized (symbolic links and `..`
/// resolved) and, on Unix, also by device and inode (hard links).
pub fn refuse_overwrite(output: &Path, option: &str, inputs: &[&Path]) -> Result<(), Failure> {
    // A missing output cannot be an input, which all exist.
    let Ok(out) = output.canonicalize() else {
        return Ok(());
    };
    for input in inputs {
        let Ok(inp) = input.canonicalize() else { continue };
        if inp == out || same_inode(&inp, &out) {
            return Err(Failure::Input(format!(
                "{option} {}: that is the input {}, which would be overwritten; write the output to another file",
                output.display(),
                input.display()
            )));
        }
    }
    Ok(())
}

#[cfg(unix)]
fn same_inode(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(a), Ok(b)) => a.is_file() && a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_inode(_: &Path, _: &Path) -> bool {
    false
}

/// A message made safe to print on one line: control characters (a NUL, a line break from a
/// user's argument) escaped, and any word longer than [`LONG_WORD`] characters (a 20,000-character
/// name) cut to its start and an ellipsis.
pub fn printable(message: &str) -> String {
    let escaped: String = message
        .chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect();
    let mut out = String::with_capacity(escaped.len().min(4 * LONG_WORD));
    let mut rest = escaped.as_str();
    while !rest.is_empty() {
        let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
        let (word, tail) = rest.split_at(end);
        let chars = word.chars().count();
        if chars > LONG_WORD {
            out.extend(word.chars().take(KEPT));
            out.push_str(&format!("… ({chars} characters)"));
        } else {
            out.push_str(word);
        }
        let space = tail.find(|c: char| !c.is_whitespace()).unwrap_or(tail.len());
        out.push_str(&tail[..space]);
        rest = &tail[space..];
    }
    out
}

/// Longer words are cut: no name or path a user means to read back is that long.
const LONG_WORD: usize = 200;
const KEPT: usize = 60;

#[cfg(test)]
mod tests {
    use super::printable;

    #[test]
    fn control_characters_are_escaped_and_long_words_cut() {
        assert_eq!(printable("unknown `a\0b` here\n"), "unknown `a\\u{0}b` here\\n");
        let long = format!("name `{}` is unknown", "x".repeat(20_000));
        let shown = printable(&long);
        assert!(shown.len() < 200, "{shown}");
        assert!(shown.starts_with("name `xxx"), "{shown}");
        assert!(
            shown.contains("… (20002 characters)") && shown.ends_with(" is unknown"),
            "{shown}"
        );
        assert_eq!(printable("a  b\tc"), "a  b\\tc");
    }
}

//! Output files written all or nothing: the text goes to a hidden temporary file in the same
//! folder, which is renamed over the target only once everything is written and flushed. A full
//! disk, a killed process or a failed computation half-way thus never leaves a truncated file
//! that looks complete; the temporary file is removed when the writer is dropped uncommitted.
//!
//! A target that exists and is not a regular file (`/dev/stdout`, `/dev/full`, a FIFO) is
//! written in place: renaming over it would replace the device node instead of writing to it.

use std::fs::{File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A file being written; [`OutputFile::commit`] makes it appear at its path.
pub struct OutputFile {
    path: PathBuf,
    /// The temporary file while uncommitted; `None` when writing in place.
    tmp: Option<PathBuf>,
    file: BufWriter<File>,
}

impl OutputFile {
    /// Starts writing `path`.
    pub fn create(path: &Path) -> io::Result<Self> {
        let special = std::fs::metadata(path).is_ok_and(|m| !m.is_file());
        if special {
            let file = OpenOptions::new().write(true).open(path)?;
            return Ok(OutputFile {
                path: path.to_path_buf(),
                tmp: None,
                file: BufWriter::new(file),
            });
        }
        let tmp = temporary_name(path)?;
        let file = OpenOptions::new().write(true).create_new(true).open(&tmp)?;
        Ok(OutputFile {
            path: path.to_path_buf(),
            tmp: Some(tmp),
            file: BufWriter::new(file),
        })
    }

    /// Writes everything out and moves the file to its path, replacing what was there.
    pub fn commit(self) -> io::Result<()> {
        self.finish(true)
    }

    /// [`OutputFile::commit`], but fails with [`io::ErrorKind::AlreadyExists`] if the path
    /// exists: the test and the creation are one step (a hard link), so a file that appears
    /// in between is not clobbered either.
    pub fn commit_new(self) -> io::Result<()> {
        self.finish(false)
    }

    fn finish(mut self, replace: bool) -> io::Result<()> {
        self.file.flush()?;
        let Some(tmp) = self.tmp.take() else {
            return Ok(());
        };
        let result = self.file.get_ref().sync_all().and_then(|()| {
            if replace {
                std::fs::rename(&tmp, &self.path)
            } else {
                std::fs::hard_link(&tmp, &self.path)
            }
        });
        // After a rename the name is gone already; after a link (or a failure) it must go.
        let _ = std::fs::remove_file(&tmp);
        result
    }
}

impl Write for OutputFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.file.write(buf)
    }

    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.file.write_all(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.file.flush()
    }
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        if let Some(tmp) = &self.tmp {
            let _ = std::fs::remove_file(tmp);
        }
    }
}

/// `.NAME.PID.K.tmp` next to `path`: hidden, so that a glob such as `shard-*.csv` never picks
/// it up, and unique within and across processes.
fn temporary_name(path: &Path) -> io::Result<PathBuf> {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let Some(name) = path.file_name() else {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "the path names a folder, not a file",
        ));
    };
    let mut tmp = std::ffi::OsString::from(".");
    tmp.push(name);
    tmp.push(format!(
        ".{}.{}.tmp",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    Ok(path.with_file_name(tmp))
}

/// Writes `bytes` to `path` all or nothing.
pub fn write(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut file = OutputFile::create(path)?;
    file.write_all(bytes)?;
    file.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("sleigh_output_file_{}_{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// Whether `name` is the only entry of `dir` (no temporary file beside it).
    fn alone(dir: &Path, name: &str) -> bool {
        dir.join(name).is_file() && std::fs::read_dir(dir).unwrap().count() == 1
    }

    #[test]
    fn nothing_appears_before_commit_and_nothing_stays_after_a_drop() {
        let dir = scratch("drop");
        let path = dir.join("out.csv");
        std::fs::write(&path, "old\n").unwrap();
        let mut f = OutputFile::create(&path).unwrap();
        f.write_all(b"new, half-written").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old\n");
        drop(f);
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old\n");
        assert!(alone(&dir, "out.csv"));
        write(&path, b"new\n").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new\n");
        assert!(alone(&dir, "out.csv"));
    }

    #[test]
    fn commit_new_keeps_an_existing_file() {
        let dir = scratch("new");
        let path = dir.join("spec.toml");
        let mut f = OutputFile::create(&path).unwrap();
        f.write_all(b"first").unwrap();
        f.commit_new().unwrap();
        let mut g = OutputFile::create(&path).unwrap();
        g.write_all(b"second").unwrap();
        assert_eq!(g.commit_new().unwrap_err().kind(), io::ErrorKind::AlreadyExists);
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "first");
        assert!(alone(&dir, "spec.toml"));
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn a_device_is_written_in_place() {
        use std::os::unix::fs::FileTypeExt;
        let e = write(Path::new("/dev/full"), b"x\n").unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::StorageFull);
        write(Path::new("/dev/null"), b"x\n").unwrap();
        assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device());
    }
}

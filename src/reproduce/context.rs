//! The output directory, progress reporting and error type shared by the steps.

use super::Options;
use super::study::Printed;
use crate::figures::{Figure, FigureError, Panels, Saved};
use std::fmt;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug)]
/// Why `sleigh reproduce` stopped: a file, a figure or a computation of one step.
pub enum ReproduceError {
    /// A data file, the report or a folder could not be written.
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The system's error.
        error: std::io::Error,
    },
    /// A figure could not be drawn or saved.
    Figure {
        /// The figure's file stem under `figures/`.
        name: String,
        /// Why drawing or saving it failed.
        error: FigureError,
    },
    /// A computation failed: which step, and why.
    Numerical {
        /// The title of the step.
        step: String,
        /// The failure, as the analysis reported it.
        message: String,
    },
}

impl fmt::Display for ReproduceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReproduceError::Io { path, error } => write!(f, "cannot write {}: {error}", path.display()),
            ReproduceError::Figure { name, error } => write!(f, "figure {name}: {error}"),
            ReproduceError::Numerical { step, message } => write!(f, "reproduce, {step}: {message}"),
        }
    }
}

impl std::error::Error for ReproduceError {}

/// A section of the report: markdown, with the figures it embeds already written.
pub struct Section {
    pub title: String,
    pub body: String,
    pub seconds: f64,
}

/// What the caption of a counterpart of one of the study's figures says ("Fig. 7(a) of the
/// study").
pub const STUDY_FIGURE: &str = " of the study";
/// How the caption of every other figure begins.
pub const BEYOND_THE_STUDY: &str = "Beyond the study: ";

/// The state shared by the steps: the output folder, the options, the study's numbers met so
/// far, the clock of the run.
pub struct Context {
    /// The output folder (`--out`), with `data/` and `figures/` inside.
    pub out: PathBuf,
    /// The options of the run.
    pub options: Options,
    /// The study's printed numbers met so far, with ours beside them (see study.rs).
    pub study: Vec<Printed>,
    started: Instant,
    step_name: String,
}

impl Context {
    /// Creates the output folder with its `data/` and `figures/` (a file in the way is an error).
    pub fn create(options: &Options) -> Result<Self, ReproduceError> {
        // create_dir_all on a file says only "File exists".
        if options.out.exists() && !options.out.is_dir() {
            return Err(ReproduceError::Io {
                path: options.out.clone(),
                error: std::io::Error::new(
                    std::io::ErrorKind::AlreadyExists,
                    "--out must name a folder (created if missing), and this is a file; choose another --out",
                ),
            });
        }
        for sub in ["", "data", "figures"] {
            let dir = options.out.join(sub);
            std::fs::create_dir_all(&dir).map_err(|error| ReproduceError::Io {
                path: dir.clone(),
                error,
            })?;
        }
        Ok(Context {
            out: options.out.clone(),
            options: options.clone(),
            study: Vec::new(),
            started: Instant::now(),
            step_name: String::new(),
        })
    }

    /// Runs one step, timing it and reporting progress.
    pub fn step(
        &mut self,
        title: &str,
        f: impl FnOnce(&mut Context) -> Result<String, ReproduceError>,
    ) -> Result<Section, ReproduceError> {
        self.step_name = title.to_string();
        let t0 = Instant::now();
        if self.options.progress {
            progress(format_args!(
                "[{:6.1} s] {title} ...",
                self.started.elapsed().as_secs_f64()
            ));
        }
        let body = f(self)?;
        let seconds = t0.elapsed().as_secs_f64();
        if self.options.progress {
            progress(format_args!(
                "[{:6.1} s] {title}: done in {seconds:.2} s",
                self.started.elapsed().as_secs_f64()
            ));
        }
        Ok(Section {
            title: title.to_string(),
            body,
            seconds,
        })
    }

    /// Seconds since the run started.
    pub fn elapsed(&self) -> f64 {
        self.started.elapsed().as_secs_f64()
    }

    /// A numerical failure in the current step.
    pub fn fail(&self, message: impl fmt::Display) -> ReproduceError {
        ReproduceError::Numerical {
            step: self.step_name.clone(),
            message: message.to_string(),
        }
    }

    /// Writes `content` to the file `relative` under the output folder.
    pub fn write(&self, relative: &str, content: &str) -> Result<(), ReproduceError> {
        let path = self.out.join(relative);
        crate::output_file::write(&path, content.as_bytes()).map_err(|error| ReproduceError::Io { path, error })
    }

    /// Writes `figures/stem.{png,svg}` and returns the markdown that embeds it; a caption that
    /// does not name a figure of the study is marked as going beyond it.
    pub fn figure(&self, stem: &str, figure: &Figure, caption: &str) -> Result<String, ReproduceError> {
        self.embed(stem, caption, |dir| figure.save(dir, stem))
    }

    /// [`Context::figure`] for a grid of panels.
    pub fn panels(&self, stem: &str, panels: &Panels, caption: &str) -> Result<String, ReproduceError> {
        self.embed(stem, caption, |dir| panels.save(dir, stem))
    }

    fn embed(
        &self,
        stem: &str,
        caption: &str,
        save: impl FnOnce(&Path) -> Result<Saved, FigureError>,
    ) -> Result<String, ReproduceError> {
        save(&self.out.join("figures")).map_err(|error| ReproduceError::Figure {
            name: stem.to_string(),
            error,
        })?;
        // A referee looks for the study's figures: every other one says, in its caption, that
        // it is ours alone.
        let caption = if caption.contains(STUDY_FIGURE) {
            caption.to_string()
        } else {
            format!("{BEYOND_THE_STUDY}{caption}")
        };
        Ok(format!(
            "![{caption}](figures/{stem}.png)\n\n*{caption}* ([SVG](figures/{stem}.svg))\n\n"
        ))
    }

    /// The path of `relative` under the output folder.
    pub fn path(&self, relative: &str) -> PathBuf {
        Path::new(&self.out).join(relative)
    }
}

/// CSV text from a header and rows; numbers in shortest round-trip form.
pub fn csv(header: &[&str], rows: &[Vec<f64>]) -> String {
    let mut s = header.join(",");
    s.push('\n');
    for row in rows {
        let cells: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// A progress line on stderr. Unlike `eprintln!` it does not panic when stderr is closed: the
/// study goes on, only its progress is lost.
fn progress(line: fmt::Arguments<'_>) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "{line}");
}

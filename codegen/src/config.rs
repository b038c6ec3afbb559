//! The build-script entry point, in the manner of prost-build: a [`Config`] builder whose
//! setters return `&mut Self`, over the pure [`generate`](crate::generate) function.
//!
//! [`Config::compile_specs`] writes one `<model>.rs` per spec and an index `models.rs` that
//! includes them all and can construct any of them by name. The index includes its neighbours
//! by relative path (`include!` resolves relative to the file it appears in, also inside an
//! included file), so it is valid in whatever directory it was written to.

use crate::{GenerateError, Strategy, generate_with};
use model_spec::Spec;
use std::fmt;
use std::path::{Path, PathBuf};

/// The file name of the index module, next to the models it includes.
const INDEX: &str = "models.rs";

/// Why [`Config::compile_specs`] failed.
#[derive(Debug)]
pub enum Error {
    /// A spec failed to parse, derive or emit. A parse or derivation diagnostic names its file
    /// and line itself; `spec` is the path as given, for an emitter failure.
    Generate {
        /// The spec's path, as given to [`Config::compile_specs`].
        spec: PathBuf,
        /// What went wrong.
        error: GenerateError,
    },
    /// A spec could not be read, or a generated file not written.
    Io {
        /// The file read or written.
        path: PathBuf,
        /// The operating system's error.
        error: std::io::Error,
    },
    /// `OUT_DIR` unset and no output directory configured.
    NoOutputDirectory,
    /// Two specs declare the same `[model] name`, which names the generated file and module.
    DuplicateModel {
        /// The model name both declare.
        name: String,
        /// The spec that declared it first.
        first: PathBuf,
        /// The spec that declared it again.
        second: PathBuf,
    },
    /// A model name that would overwrite the index module.
    ReservedName {
        /// The reserved name (`models`).
        name: String,
        /// The spec that declares it.
        spec: PathBuf,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Generate {
                error: GenerateError::Spec(d),
                ..
            } => write!(f, "{d}"),
            Error::Generate { spec, error } => write!(f, "{}: {error}", spec.display()),
            Error::Io { path, error } => write!(f, "{}: {error}", path.display()),
            Error::NoOutputDirectory => write!(
                f,
                "no output directory: OUT_DIR is not set (cargo sets it for build scripts); \
                 call Config::out_dir outside a build script"
            ),
            Error::DuplicateModel { name, first, second } => write!(
                f,
                "{}: model name `{name}` is already used by {}; give each spec its own [model] name",
                second.display(),
                first.display()
            ),
            Error::ReservedName { name, spec } => write!(
                f,
                "{}: model name `{name}` would overwrite the index {INDEX} written next to the models; \
                 choose another [model] name",
                spec.display()
            ),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Generate { error, .. } => Some(error),
            Error::Io { error, .. } => Some(error),
            _ => None,
        }
    }
}

/// Generation of compiled models from spec files, for a build script.
///
/// Every file is written only when its content changes, so that rerunning the build script on
/// unchanged specs leaves their modification times alone and triggers no recompilation.
///
/// ```no_run
/// // build.rs of a crate with its specs in models/ (OUT_DIR is set by cargo):
/// let root = std::path::PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap());
/// codegen::Config::new()
///     .display_root(&root)
///     .compile_specs(&[root.join("models/rotor_sleigh.toml")])
///     .unwrap_or_else(|e| panic!("{e}"));
/// ```
///
/// In the crate, `pub mod models { include!(concat!(env!("OUT_DIR"), "/models.rs")); }` then
/// gives `models::rotor_sleigh::RotorSleigh` and `models::by_name("rotor_sleigh")`.
#[derive(Clone, Debug)]
pub struct Config {
    out_dir: Option<PathBuf>,
    rerun_if_changed: bool,
    display_root: Option<PathBuf>,
    strategy: Strategy,
}

impl Default for Config {
    fn default() -> Self {
        Config::new()
    }
}

impl Config {
    /// Output to `$OUT_DIR`, `cargo:rerun-if-changed` printed for every spec, paths shown as
    /// given, the automatic strategy.
    pub fn new() -> Self {
        Config {
            out_dir: None,
            rerun_if_changed: true,
            display_root: None,
            strategy: Strategy::Automatic,
        }
    }

    /// Where generated files go (default: `$OUT_DIR`); created if missing.
    pub fn out_dir(&mut self, dir: impl Into<PathBuf>) -> &mut Self {
        self.out_dir = Some(dir.into());
        self
    }

    /// Print `cargo:rerun-if-changed` on stdout for every spec (default: on). Turn it off
    /// outside a build script, where stdout is not read by cargo.
    pub fn emit_rerun_if_changed(&mut self, on: bool) -> &mut Self {
        self.rerun_if_changed = on;
        self
    }

    /// Spec paths in headers and diagnostics are shown relative to this directory, which keeps
    /// the generated bytes independent of where the checkout lives.
    pub fn display_root(&mut self, dir: impl Into<PathBuf>) -> &mut Self {
        self.display_root = Some(dir.into());
        self
    }

    /// The form every spec is generated in (default: [`Strategy::Automatic`], the expanded
    /// form for small models).
    pub fn strategy(&mut self, strategy: Strategy) -> &mut Self {
        self.strategy = strategy;
        self
    }

    fn display(&self, path: &Path) -> String {
        let shown = match &self.display_root {
            Some(root) => path.strip_prefix(root).unwrap_or(path),
            None => path,
        };
        shown.to_string_lossy().replace('\\', "/")
    }

    /// Generates every spec into the output directory, with the index `models.rs`, and returns
    /// the paths of the generated files (the models in the order of their spec paths, then the
    /// index), whether rewritten or found unchanged. A spec given twice is compiled once.
    pub fn compile_specs<P: AsRef<Path>>(&self, specs: &[P]) -> Result<Vec<PathBuf>, Error> {
        let out = match &self.out_dir {
            Some(d) => d.clone(),
            None => std::env::var_os("OUT_DIR")
                .map(PathBuf::from)
                .ok_or(Error::NoOutputDirectory)?,
        };
        // Sorted, so that the index (and the order of the names) does not depend on the order
        // the caller found the files in.
        let mut paths: Vec<PathBuf> = specs.iter().map(|p| p.as_ref().to_path_buf()).collect();
        paths.sort();
        paths.dedup();
        // Everything is generated before anything is written, so a bad spec leaves the output
        // directory as it was.
        let mut models: Vec<(String, PathBuf)> = Vec::new();
        let mut files: Vec<(PathBuf, String)> = Vec::new();
        for path in &paths {
            if self.rerun_if_changed {
                println!("cargo:rerun-if-changed={}", path.display());
            }
            let source = std::fs::read_to_string(path).map_err(|error| Error::Io {
                path: path.clone(),
                error,
            })?;
            let generate_error = |error| Error::Generate {
                spec: path.clone(),
                error,
            };
            let shown = self.display(path);
            let spec = Spec::parse(&shown, &source).map_err(|d| generate_error(GenerateError::Spec(d)))?;
            if let Some((_, first)) = models.iter().find(|(n, _)| *n == spec.name) {
                return Err(Error::DuplicateModel {
                    name: spec.name.clone(),
                    first: first.clone(),
                    second: path.clone(),
                });
            }
            let file = format!("{}.rs", spec.name);
            if file == INDEX {
                return Err(Error::ReservedName {
                    name: spec.name.clone(),
                    spec: path.clone(),
                });
            }
            let code = generate_with(&spec, &shown, self.strategy).map_err(generate_error)?;
            files.push((out.join(file), code));
            models.push((spec.name.clone(), path.clone()));
        }
        let shown: Vec<(String, String)> = models.iter().map(|(n, p)| (n.clone(), self.display(p))).collect();
        files.push((out.join(INDEX), index_module(&shown)));
        std::fs::create_dir_all(&out).map_err(|error| Error::Io {
            path: out.clone(),
            error,
        })?;
        let mut written = Vec::new();
        for (file, code) in files {
            write_if_changed(&file, &code)?;
            written.push(file);
        }
        Ok(written)
    }
}

fn write_if_changed(path: &Path, content: &str) -> Result<(), Error> {
    if std::fs::read(path).is_ok_and(|old| old == content.as_bytes()) {
        return Ok(());
    }
    std::fs::write(path, content).map_err(|error| Error::Io {
        path: path.to_path_buf(),
        error,
    })
}

/// The index module of `(name, shown spec path)`: one submodule per model, including its file
/// from the index's own directory, the list of names, and construction by name.
fn index_module(models: &[(String, String)]) -> String {
    let mut s = String::from("// @generated by sleigh codegen: the index of compiled models. Do not edit.\n\n");
    for (n, spec) in models {
        s += &format!("/// The model generated from `{spec}`.\npub mod {n} {{\n    include!(\"{n}.rs\");\n}}\n\n");
    }
    s += &format!(
        "/// Names of the compiled models.\npub const NAMES: &[&str] = &[{}];\n\n",
        models
            .iter()
            .map(|(n, _)| format!("\"{n}\""))
            .collect::<Vec<_>>()
            .join(", ")
    );
    s += "/// A compiled model with its default parameters, by spec name.\n";
    s += "pub fn by_name(name: &str) -> Option<Box<dyn sleigh_generated::Model>> {\n    match name {\n";
    for (n, _) in models {
        let ty = crate::emit_type_name(n);
        s += &format!("        \"{n}\" => Some(Box::new({n}::{ty}::default())),\n");
    }
    s += "        _ => None,\n    }\n}\n";
    s
}

//! Where a model comes from: a compiled model named in `models/`, or a spec file read and
//! interpreted at run time. Both are a `Box<dyn Model>` afterwards and give the same numbers.

use crate::models;
use sleigh_generated::Model;
use std::fmt;
use std::path::{Path, PathBuf};

#[derive(Clone, Debug, PartialEq)]
/// Which of the two ways a model was obtained.
pub enum Origin {
    /// Generated from a spec of `models/` at build time and compiled in.
    Compiled,
    /// Read from the spec file at this path and evaluated by the interpreter of `codegen`.
    Interpreted(PathBuf),
}

/// A model ready for the analysis, with where it came from.
pub struct LoadedModel {
    /// The model, compiled or interpreted behind the same trait.
    pub model: Box<dyn Model>,
    /// Whether it is compiled or interpreted (and from which file).
    pub origin: Origin,
}

/// Why a model could not be loaded: always bad input (exit code 2).
#[derive(Debug)]
pub struct LoadError(pub String);

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for LoadError {}

/// A compiled model by name, else a spec file by path.
pub fn load(name_or_path: &str) -> Result<LoadedModel, LoadError> {
    if let Some(model) = models::by_name(name_or_path) {
        return Ok(LoadedModel {
            model,
            origin: Origin::Compiled,
        });
    }
    let path = Path::new(name_or_path);
    if !path.exists() {
        return Err(LoadError(format!(
            "unknown model `{name_or_path}`: it is neither a compiled model ({}) nor an existing spec file; \
             run `sleigh models` for the list, or give the path of a .toml spec",
            models::NAMES.join(", ")
        )));
    }
    let spec = model_spec::Spec::from_path(path).map_err(|d| LoadError(d.to_string()))?;
    let model = codegen::interpret(&spec).map_err(|d| LoadError(d.to_string()))?;
    Ok(LoadedModel {
        model: Box::new(model),
        origin: Origin::Interpreted(path.to_path_buf()),
    })
}

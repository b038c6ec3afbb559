//! Model parameters addressed by name: the one lookup of the crate, and its error (which
//! lists the names the model has).

use sleigh_generated::Model;
use std::fmt;

/// A name that is none of the model's parameters.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownParameter {
    /// The name asked for.
    pub name: String,
    /// The model's parameter names.
    pub available: Vec<String>,
}

impl fmt::Display for UnknownParameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "the model has no parameter named `{}` (it has: {})",
            self.name,
            self.available.join(", ")
        )
    }
}

impl std::error::Error for UnknownParameter {}

/// The index of the parameter `name` of `model`.
pub fn parameter_index<M: Model + ?Sized>(model: &M, name: &str) -> Result<usize, UnknownParameter> {
    model.info().parameter_index(name).ok_or_else(|| UnknownParameter {
        name: name.into(),
        available: model.info().parameter_names.clone(),
    })
}

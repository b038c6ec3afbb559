//! Rust failures as Python exceptions, with the Rust message unchanged. The exception classes
//! are defined in Python (`sleigh/_errors.py`, so that they are documented and typed there):
//! `SpecError` (a `ValueError` with `file`, `line`, `column`) for a bad spec, `ValueError` for
//! any other bad input, `NumericalError` (a `RuntimeError` with `partial`) when the numbers fail.

use crate::core::Failure;
use model_spec::Diagnostic;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

fn class<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("sleigh._errors")?.getattr(name)
}

pub fn spec_error(py: Python<'_>, d: &Diagnostic) -> PyErr {
    match class(py, "SpecError").and_then(|c| c.call1((d.to_string(), d.file.clone(), d.line, d.column))) {
        Ok(e) => PyErr::from_value(e),
        Err(e) => e,
    }
}

/// A numerical failure carrying `partial` (the result up to the failure, or `None`).
pub fn numerical_error(py: Python<'_>, message: &str, partial: Option<Bound<'_, PyAny>>) -> PyErr {
    match class(py, "NumericalError").and_then(|c| c.call1((message, partial))) {
        Ok(e) => PyErr::from_value(e),
        Err(e) => e,
    }
}

pub fn to_py(py: Python<'_>, f: Failure) -> PyErr {
    match f {
        Failure::Input(m) => PyValueError::new_err(m),
        Failure::Spec(d) => spec_error(py, &d),
        Failure::Numerical(m) => numerical_error(py, &m, None),
    }
}

//! numpy arrays in and out. An input is a float64 array or anything `numpy.asarray` makes one
//! of without loss (lists, integer arrays); any other dtype (complex, bool, strings, objects)
//! and any wrong shape is a `ValueError` that names the argument, the expected shape and the
//! state names. Outputs are fresh float64 (or complex128) arrays owned by Python.

use numpy::{Complex64, PyArray1, PyArray2, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use sleigh_generated::ModelInfo;

/// An input array: its shape and its values in row-major order.
pub struct Input {
    pub shape: Vec<usize>,
    pub values: Vec<f64>,
}

/// `obj` as float64 values, refusing dtypes that do not convert exactly to float.
pub fn input(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Input> {
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        return Ok(read(a));
    }
    let np = obj.py().import("numpy")?;
    let array = np.call_method1("asarray", (obj,)).map_err(|e| {
        PyValueError::new_err(format!(
            "{what}: cannot be read as an array of numbers ({e}); give a float array or a list of floats"
        ))
    })?;
    let kind: String = array.getattr("dtype")?.getattr("kind")?.extract()?;
    // Integers and narrower floats convert exactly; bool, complex, strings and objects do not
    // mean a state.
    if !matches!(kind.as_str(), "f" | "i" | "u") {
        let dtype = array.getattr("dtype")?.str()?.to_string();
        return Err(PyValueError::new_err(format!(
            "{what}: an array of dtype {dtype} is not a state; give real numbers (float64)"
        )));
    }
    let array = array.call_method1("astype", ("float64",))?;
    Ok(read(array.cast::<PyArrayDyn<f64>>()?))
}

fn read(a: &Bound<'_, PyArrayDyn<f64>>) -> Input {
    let view = a.readonly();
    // A contiguous array is one copy; a strided view is read element by element.
    let values = match view.as_slice() {
        Ok(s) => s.to_vec(),
        Err(_) => view.as_array().iter().copied().collect(),
    };
    Input {
        shape: a.shape().to_vec(),
        values,
    }
}

fn check_finite(values: &[f64], what: &str, info: &ModelInfo) -> PyResult<()> {
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        let dim = info.dim().max(1);
        return Err(PyValueError::new_err(format!(
            "{what}: component `{}` of state {} is {}; give finite numbers",
            info.state_names.get(i % dim).map_or("?", String::as_str),
            i / dim,
            values[i]
        )));
    }
    Ok(())
}

/// One state (shape `(dim,)`) of the model.
pub fn state(obj: &Bound<'_, PyAny>, what: &str, info: &ModelInfo) -> PyResult<Vec<f64>> {
    let a = input(obj, what)?;
    if a.shape != [info.dim()] {
        return Err(PyValueError::new_err(format!(
            "{what}: shape {:?}, but model `{}` has states of shape ({},): {}",
            a.shape,
            info.name,
            info.dim(),
            info.state_names.join(", ")
        )));
    }
    check_finite(&a.values, what, info)?;
    Ok(a.values)
}

/// One state (`(dim,)`) or a batch of them (`(n, dim)`): the values and the batch size
/// (`None` for one state).
pub fn states(obj: &Bound<'_, PyAny>, what: &str, info: &ModelInfo) -> PyResult<(Vec<f64>, Option<usize>)> {
    let a = input(obj, what)?;
    let n = info.dim();
    let batch = match a.shape.as_slice() {
        [d] if *d == n => None,
        [rows, d] if *d == n => Some(*rows),
        _ => {
            return Err(PyValueError::new_err(format!(
                "{what}: shape {:?}, but model `{}` takes a state of shape ({n},) or a batch of shape (n, {n}); its states are {}",
                a.shape,
                info.name,
                info.state_names.join(", ")
            )));
        }
    };
    check_finite(&a.values, what, info)?;
    Ok((a.values, batch))
}

pub fn vector<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, v)
}

/// A row-major matrix with `cols` columns.
pub fn matrix<'py>(py: Python<'py>, v: Vec<f64>, cols: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows = v.len().checked_div(cols).unwrap_or(0);
    PyArray1::from_vec(py, v).reshape([rows, cols])
}

/// `[re, im]` pairs as a complex vector.
pub fn complex<'py>(py: Python<'py>, pairs: &[[f64; 2]]) -> Bound<'py, PyArray1<Complex64>> {
    let v: Vec<Complex64> = pairs.iter().map(|c| Complex64::new(c[0], c[1])).collect();
    PyArray1::from_vec(py, v)
}

/// Rows of `[re, im]` pairs, all of the same length, as a complex matrix.
pub fn complex_rows<'py>(
    py: Python<'py>,
    rows: &[&[[f64; 2]]],
    cols: usize,
) -> PyResult<Bound<'py, PyArray2<Complex64>>> {
    let v: Vec<Complex64> = rows
        .iter()
        .flat_map(|r| r.iter().map(|c| Complex64::new(c[0], c[1])))
        .collect();
    PyArray1::from_vec(py, v).reshape([rows.len(), cols])
}

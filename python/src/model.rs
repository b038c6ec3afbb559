//! `sleigh.Model`: a reduced model `N(xi) xi' = g(xi) + f(t, xi)`, compiled or interpreted,
//! at fixed parameter values. Immutable (`with_params` makes a new one), so any number of
//! Python threads may call into the same model at once; a batch `rhs(X)` of shape `(n, dim)`
//! runs without the GIL.

use crate::arrays;
use crate::core::{self, Source};
use crate::errors;
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use sleigh_generated::Model as _;

/// A model of sleigh: a compiled model or an interpreted spec, at fixed parameter values.
///
/// Made by `sleigh.load(name_or_path)` or `sleigh.loads(spec_text)`. States are float64
/// arrays of shape `(dim,)` in the order of `state_names`.
#[pyclass(frozen, module = "sleigh")]
pub struct Model {
    source: Source,
    pub(crate) model: Box<dyn sleigh_generated::Model>,
}

impl Model {
    pub fn new(source: Source) -> Self {
        let model = source.instance();
        Model { source, model }
    }

    /// A fresh copy with the same parameters, for a computation that changes them as it goes.
    pub fn instance(&self) -> Box<dyn sleigh_generated::Model> {
        let mut m = self.source.instance();
        m.set_params(self.model.params());
        m
    }

    /// How to make fresh copies with the same parameters from any thread, without the model
    /// (a computation that needs one model per worker thread).
    pub fn recipe(&self) -> (Source, Vec<f64>) {
        (self.source.clone(), self.model.params().to_vec())
    }

    fn info(&self) -> &sleigh_generated::ModelInfo {
        self.model.info()
    }
}

#[pymethods]
impl Model {
    /// The model's name (the spec's `name`).
    #[getter]
    fn name(&self) -> &str {
        &self.info().name
    }

    /// The reduced state's components, in state order.
    #[getter]
    fn state_names(&self) -> Vec<String> {
        self.info().state_names.clone()
    }

    /// The parameters' names, in the spec's order.
    #[getter]
    fn param_names(&self) -> Vec<String> {
        self.info().parameter_names.clone()
    }

    /// The group coordinates of the reconstruction (the path in the plane).
    #[getter]
    fn group_names(&self) -> Vec<String> {
        self.info().group_names.clone()
    }

    /// The current parameter values: a new dict, name -> value.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (n, v) in self.info().parameter_names.iter().zip(self.model.params()) {
            d.set_item(n, *v)?;
        }
        Ok(d)
    }

    /// The dimension of the reduced state.
    #[getter]
    fn dim(&self) -> usize {
        self.info().dim()
    }

    /// A new model with some parameters changed by name; this one is unchanged.
    ///
    /// Unknown names and non-finite values raise `ValueError`.
    #[pyo3(signature = (**values))]
    fn with_params(&self, values: Option<&Bound<'_, PyDict>>) -> PyResult<Model> {
        let info = self.info();
        let mut params = self.model.params().to_vec();
        for (k, v) in values.into_iter().flat_map(|d| d.iter()) {
            let name: String = k.extract()?;
            let Some(i) = info.parameter_index(&name) else {
                return Err(PyValueError::new_err(format!(
                    "unknown parameter `{name}` of model `{}`; its parameters are {}",
                    info.name,
                    info.parameter_names.join(", ")
                )));
            };
            let value: f64 = v
                .extract()
                .map_err(|_| PyValueError::new_err(format!("parameter `{name}`: {} is not a number", v)))?;
            if !value.is_finite() {
                return Err(PyValueError::new_err(format!(
                    "parameter `{name}`: {value} is not a finite number"
                )));
            }
            params[i] = value;
        }
        let mut model = self.source.instance();
        model.set_params(&params);
        Ok(Model {
            source: self.source.clone(),
            model,
        })
    }

    /// The right-hand side `xi' = N(xi)^-1 (g(xi) + f(t, xi))` at one state `(dim,)`, or at
    /// each row of a batch `(n, dim)` (then without the GIL). NaN where `N` is singular.
    #[pyo3(signature = (x, t = 0.0))]
    fn rhs<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>, t: f64) -> PyResult<Bound<'py, PyAny>> {
        let info = self.info();
        let (values, batch) = arrays::states(x, "x", info)?;
        let n = info.dim();
        let mut out = vec![0.0; values.len()];
        match batch {
            None => {
                self.model.rhs(t, &values, &mut out);
                Ok(arrays::vector(py, out).into_any())
            }
            Some(_) => {
                py.detach(|| {
                    for (x, o) in values.chunks_exact(n).zip(out.chunks_exact_mut(n)) {
                        self.model.rhs(t, x, o);
                    }
                });
                Ok(arrays::matrix(py, out, n)?.into_any())
            }
        }
    }

    /// The Jacobian `d rhs / d xi` at one state, shape `(dim, dim)`.
    #[pyo3(signature = (x, t = 0.0))]
    fn jacobian<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>, t: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let x = arrays::state(x, "x", self.info())?;
        let n = x.len();
        let (mut rhs, mut jac) = (vec![0.0; n], vec![0.0; n * n]);
        // The pair shares the factorization of N, as `sleigh eval` computes it.
        self.model.rhs_and_jacobian(t, &x, &mut rhs, &mut jac);
        arrays::matrix(py, jac, n)
    }

    /// The total mechanical energy (kinetic + potential) at a state (at time `t` for
    /// constraints that move with time).
    #[pyo3(signature = (x, t = 0.0))]
    fn energy(&self, x: &Bound<'_, PyAny>, t: f64) -> PyResult<f64> {
        let x = arrays::state(x, "x", self.info())?;
        Ok(self.model.energy_at(t, &x))
    }

    /// `dE/dt` along the flow: the power of the dissipative and applied forces.
    #[pyo3(signature = (x, t = 0.0))]
    fn power(&self, x: &Bound<'_, PyAny>, t: f64) -> PyResult<f64> {
        let x = arrays::state(x, "x", self.info())?;
        Ok(self.model.power(t, &x))
    }

    /// The reduced mass matrix `N(xi)`, shape `(dim, dim)`.
    fn mass_matrix<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let x = arrays::state(x, "x", self.info())?;
        let n = x.len();
        let mut out = vec![0.0; n * n];
        self.model.mass_matrix(&x, &mut out);
        arrays::matrix(py, out, n)
    }

    /// The autonomous force `g(xi)` and the forcing `f(t, xi)`, each of shape `(dim,)`.
    #[pyo3(signature = (x, t = 0.0))]
    fn forces<'py>(&self, py: Python<'py>, x: &Bound<'py, PyAny>, t: f64) -> PyResult<Bound<'py, PyTuple>> {
        let x = arrays::state(x, "x", self.info())?;
        let n = x.len();
        let (mut g, mut f) = (vec![0.0; n], vec![0.0; n]);
        self.model.autonomous_force(&x, &mut g);
        self.model.forcing(t, &x, &mut f);
        let (g, f): (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) =
            (arrays::vector(py, g), arrays::vector(py, f));
        PyTuple::new(py, [g.into_any(), f.into_any()])
    }

    fn __repr__(&self) -> String {
        format!(
            "sleigh.Model({:?}, states={:?}, params={{{}}})",
            self.info().name,
            self.info().state_names,
            self.info()
                .parameter_names
                .iter()
                .zip(self.model.params())
                .map(|(n, v)| format!("{n:?}: {v:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    }
}

/// `sleigh.load`: a compiled model by name, or a spec file by path (interpreted).
#[pyfunction]
pub fn load(py: Python<'_>, name_or_path: &str) -> PyResult<Model> {
    let source = py
        .detach(|| core::load(name_or_path))
        .map_err(|f| errors::to_py(py, f))?;
    Ok(Model::new(source))
}

/// `sleigh.loads`: a spec given as TOML text (interpreted); `file` names it in messages.
#[pyfunction]
#[pyo3(signature = (text, file = "<string>"))]
pub fn loads(py: Python<'_>, text: &str, file: &str) -> PyResult<Model> {
    let source = py
        .detach(|| core::loads(text, file))
        .map_err(|f| errors::to_py(py, f))?;
    Ok(Model::new(source))
}

/// The names of the compiled models.
#[pyfunction]
pub fn models() -> Vec<String> {
    sleigh::models::NAMES.iter().map(|s| s.to_string()).collect()
}

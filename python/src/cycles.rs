//! Limit cycles of autonomous models as Python functions: `cycle` and `continue_cycle`, the
//! commands `sleigh cycle` and `sleigh continue-cycle` (the same library calls through `core`),
//! their results as dicts of numpy arrays with the field names of the commands' JSON.

use crate::arrays;
use crate::core;
use crate::errors;
use crate::functions::{range, steady_special_dict};
use crate::interrupt::{self, Interruptible};
use crate::model::Model;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sleigh::cycle_start::CycleFrom;
use sleigh_analysis::cycle::{Cycle, CyclePoint};
use sleigh_analysis::linalg::pairs;
use sleigh_generated::ModelInfo;

fn params_dict<'py>(py: Python<'py>, info: &ModelInfo, values: &[f64]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (n, v) in info.parameter_names.iter().zip(values) {
        d.set_item(n, *v)?;
    }
    Ok(d)
}

fn cycle_dict<'py>(py: Python<'py>, info: &ModelInfo, c: &Cycle) -> PyResult<Bound<'py, PyDict>> {
    let f = &c.floquet;
    let d = PyDict::new(py);
    d.set_item("state0", arrays::vector(py, c.state0.clone()))?;
    d.set_item("period", c.period)?;
    d.set_item("params", params_dict(py, info, &c.params)?)?;
    d.set_item("multipliers", arrays::complex(py, &f.floquet.pairs()))?;
    d.set_item("trivial_multiplier", f.trivial)?;
    d.set_item("trivial_defect", f.trivial_defect)?;
    d.set_item("eigenvector_defect", f.eigenvector_defect)?;
    d.set_item("stable", c.stable())?;
    d.set_item("liouville_defect", f.floquet.liouville_defect)?;
    d.set_item("liouville_defect_absolute", f.floquet.liouville_defect_absolute)?;
    d.set_item("segments", c.segments)?;
    d.set_item("newton_iterations", c.newton_iterations)?;
    d.set_item("residual", c.residual)?;
    d.set_item("residual_history", arrays::vector(py, c.residual_history.clone()))?;
    d.set_item("warnings", f.floquet.warnings.clone())?;
    Ok(d)
}

/// `sleigh cycle`: the limit cycle of the autonomous model near `guess`, by shooting with the
/// period free (near `period`, default the first return to the section through `guess`) over
/// `segments` segments, and its Floquet multipliers with the trivial one identified.
#[pyfunction]
#[pyo3(signature = (model, guess, period = None, segments = 1))]
pub fn cycle<'py>(
    py: Python<'py>,
    model: &Model,
    guess: &Bound<'py, PyAny>,
    period: Option<f64>,
    segments: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let inner = model.instance();
    let info = inner.info().clone();
    let guess = arrays::state(guess, "guess", &info)?;
    let c = interrupt::run(py, |stop| {
        core::cycle(&Interruptible { inner, stop }, &guess, period, segments)
    })?
    .map_err(|f| errors::to_py(py, f))?;
    cycle_dict(py, &info, &c)
}

fn point_items(d: &Bound<'_, PyDict>, p: &CyclePoint) -> PyResult<()> {
    let py = d.py();
    d.set_item("param", p.param)?;
    d.set_item("period", p.period)?;
    d.set_item("state0", arrays::vector(py, p.state0.clone()))?;
    d.set_item("multipliers", arrays::complex(py, &pairs(&p.multipliers)))?;
    d.set_item("trivial_multiplier", p.trivial)?;
    d.set_item("trivial_defect", p.trivial_defect)?;
    d.set_item("stable", p.stable)
}

/// `sleigh continue-cycle`: the branch of limit cycles in `param` over `range` from the cycle
/// near `guess` (with `period`), or, with `from_hopf = K`, from the cycle of amplitude
/// `amplitude` born at the K-th H point of the equilibrium branch through `start`; its LP, BP,
/// PD and NS points located.
#[pyfunction]
#[pyo3(signature = (model, param, range, guess = None, period = None, from_hopf = None, start = None, amplitude = None, segments = 1))]
#[allow(clippy::too_many_arguments)]
pub fn continue_cycle<'py>(
    py: Python<'py>,
    model: &Model,
    param: &str,
    range: (f64, f64),
    guess: Option<&Bound<'py, PyAny>>,
    period: Option<f64>,
    from_hopf: Option<usize>,
    start: Option<&Bound<'py, PyAny>>,
    amplitude: Option<f64>,
    segments: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let inner = model.instance();
    let info = inner.info().clone();
    let range = self::range(range, "range")?;
    let (guess, start) = match (from_hopf, guess, start) {
        (None, Some(g), None) => (arrays::state(g, "guess", &info)?, None),
        (Some(0), _, _) => {
            return Err(PyValueError::new_err(
                "continue_cycle: from_hopf=0; the H points are counted from 1 along the branch",
            ));
        }
        (Some(_), None, Some(s)) => (Vec::new(), Some(arrays::state(s, "start", &info)?)),
        (Some(_), None, None) => {
            return Err(PyValueError::new_err(
                "continue_cycle(from_hopf=...): give start=, the equilibrium whose branch in param has the H point",
            ));
        }
        _ => {
            return Err(PyValueError::new_err(
                "continue_cycle: give either guess= (with period=) for a cycle, or from_hopf=K with start= for the \
                 cycles born at the K-th H point of an equilibrium branch",
            ));
        }
    };
    let from = match (&start, from_hopf) {
        (Some(start), Some(k)) => CycleFrom::Hopf { k, start, amplitude },
        _ => CycleFrom::Guess { guess: &guess, period },
    };
    let (first, branch) = interrupt::run(py, |stop| {
        let mut m = Interruptible { inner, stop };
        core::continue_cycle(&mut m, from, param, range, segments)
    })?
    .map_err(|f| errors::to_py(py, f))?;
    let d = PyDict::new(py);
    d.set_item("param", param)?;
    d.set_item("start", cycle_dict(py, &info, &first.cycle)?)?;
    let hopf = match &first.hopf {
        None => None,
        Some((h, hc)) => {
            let v = steady_special_dict(py, h)?;
            v.set_item("start_param", hc.param_value)?;
            v.set_item("amplitude", hc.amplitude)?;
            v.set_item("transversality", hc.transversality)?;
            v.set_item("predicted_period", hc.predicted_period)?;
            Some(v)
        }
    };
    d.set_item("hopf", hopf)?;
    let p = &branch.points;
    let dim = info.dim();
    d.set_item("params", arrays::vector(py, p.iter().map(|p| p.param).collect()))?;
    d.set_item("periods", arrays::vector(py, p.iter().map(|p| p.period).collect()))?;
    d.set_item(
        "states",
        arrays::matrix(py, p.iter().flat_map(|p| p.state0.iter().copied()).collect(), dim)?,
    )?;
    let rows: Vec<Vec<[f64; 2]>> = p.iter().map(|p| pairs(&p.multipliers)).collect();
    let rows: Vec<&[[f64; 2]]> = rows.iter().map(Vec::as_slice).collect();
    d.set_item("multipliers", arrays::complex_rows(py, &rows, dim)?)?;
    d.set_item("trivial_multiplier", p.iter().map(|p| p.trivial).collect::<Vec<_>>())?;
    d.set_item(
        "trivial_defect",
        arrays::vector(py, p.iter().map(|p| p.trivial_defect).collect()),
    )?;
    d.set_item("stable", p.iter().map(|p| p.stable).collect::<Vec<_>>())?;
    let special = PyList::empty(py);
    for s in &branch.special_points {
        let v = PyDict::new(py);
        v.set_item("kind", s.kind.label())?;
        point_items(&v, &s.point)?;
        v.set_item("located", s.located)?;
        v.set_item("note", &s.note)?;
        special.append(v)?;
    }
    d.set_item("special_points", special)?;
    d.set_item("evaluations", branch.evaluations)?;
    Ok(d)
}

//! Lyapunov exponents as Python functions: `lyapunov` (`sleigh lyapunov`, with the whole
//! running estimate as numpy arrays) and `regime_shard` (`sleigh regime --task-id I --tasks N`,
//! one shard of a regime map in two parameters), through the same library calls as the commands.

use crate::arrays;
use crate::core::{self, Source};
use crate::errors;
use crate::functions::axis;
use crate::interrupt::{self, Interruptible};
use crate::model::Model;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sleigh::regime::RegimeSettings;
use sleigh_analysis::integrate::Options;
use sleigh_analysis::lyapunov::LyapunovOptions;
use sleigh_generated::Model as _;

/// `sleigh lyapunov`: the Lyapunov spectrum along the trajectory from `state` at t = 0,
/// averaged over `[transient, t_end]` with re-orthonormalisation every `interval`; the running
/// estimate at the end of every interval (`running_t` (n,), `running_exponents` (n, dim)) and
/// the accuracy warning (or `None`).
#[pyfunction]
#[pyo3(signature = (model, state, t_end, transient = 0.0, interval = 1.0, rtol = 1e-10, atol = 1e-12, max_steps = 1_000_000))]
#[allow(clippy::too_many_arguments)]
pub fn lyapunov<'py>(
    py: Python<'py>,
    model: &Model,
    state: &Bound<'py, PyAny>,
    t_end: f64,
    transient: f64,
    interval: f64,
    rtol: f64,
    atol: f64,
    max_steps: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let inner = model.instance();
    let dim = inner.dim();
    let state = arrays::state(state, "state", inner.info())?;
    let options = LyapunovOptions {
        transient,
        interval,
        t_end,
        integration: Options {
            max_steps,
            ..Options::with_tol(rtol, atol)
        },
    };
    let (s, warning) = interrupt::run(py, |stop| {
        core::lyapunov(&Interruptible { inner, stop }, &state, &options)
    })?
    .map_err(|f| errors::to_py(py, f))?;
    let d = PyDict::new(py);
    d.set_item("exponents", arrays::vector(py, s.exponents))?;
    d.set_item("sum", s.sum)?;
    d.set_item("mean_trace", s.mean_trace)?;
    d.set_item("liouville_difference", s.liouville_difference)?;
    let zero = match s.flow {
        Some(f) => {
            let z = PyDict::new(py);
            z.set_item("index", f.index)?;
            z.set_item("flow_exponent", f.exponent)?;
            Some(z)
        }
        None => None,
    };
    d.set_item("zero_exponent", zero)?;
    d.set_item("final_state", arrays::vector(py, s.state))?;
    d.set_item("steps", s.steps)?;
    d.set_item("running_t", arrays::vector(py, s.running.iter().map(|e| e.t).collect()))?;
    d.set_item(
        "running_exponents",
        arrays::matrix(
            py,
            s.running.iter().flat_map(|e| e.exponents.iter().copied()).collect(),
            dim,
        )?,
    )?;
    d.set_item("warning", warning)?;
    Ok(d)
}

/// `sleigh regime --task-id I --tasks N`: one shard of the regime map of the parameters
/// `x = (name, lo, hi, n)` and `y`, as the text of its shard file, and the warning about failed
/// cells (or `None`).
#[pyfunction]
#[pyo3(signature = (model, state, x, y, task_id = 0, tasks = 1, threads = 1, transient = 200, periods = 200, max_period = 8, subdivisions = 1, threshold = 1e-3, forcing_param = None, max_steps = 100_000))]
#[allow(clippy::too_many_arguments)]
pub fn regime_shard<'py>(
    py: Python<'py>,
    model: &Model,
    state: &Bound<'py, PyAny>,
    x: (String, f64, f64, usize),
    y: (String, f64, f64, usize),
    task_id: usize,
    tasks: usize,
    threads: usize,
    transient: usize,
    periods: usize,
    max_period: usize,
    subdivisions: usize,
    threshold: f64,
    forcing_param: Option<String>,
    max_steps: usize,
) -> PyResult<(String, Option<String>)> {
    let inner = model.instance();
    let base = arrays::state(state, "state", inner.info())?;
    let settings = RegimeSettings {
        base,
        x: axis(x),
        y: axis(y),
        transient,
        periods,
        max_period,
        subdivisions,
        threshold,
        forcing_param,
        max_steps,
    };
    let (source, params): (Source, Vec<f64>) = model.recipe();
    interrupt::run(py, |stop| {
        // One model per worker thread, each stopped by Ctrl-C like the others.
        let make = || {
            let mut m = source.instance();
            m.set_params(&params);
            Box::new(Interruptible { inner: m, stop }) as Box<dyn sleigh_generated::Model + '_>
        };
        core::regime_shard(&*inner, &make, settings, (task_id, tasks), threads)
    })?
    .map_err(|f| errors::to_py(py, f))
}

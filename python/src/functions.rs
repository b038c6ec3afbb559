//! The analysis as Python functions of `sleigh._sleigh`: arguments checked and converted, the
//! computation run without the GIL (`interrupt::run`, Ctrl-C honoured) through `core`, the
//! result returned as a dict of numpy arrays and plain values that `python/sleigh/` turns into
//! its result classes. The field names are those of the command line's JSON (docs/cli.md).

use crate::arrays;
use crate::core::{self, CurveStart, Simulation};
use crate::errors;
use crate::interrupt::{self, Interruptible};
use crate::model::Model;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sleigh::basin::BasinAxis;
use sleigh::continued::{self, Front};
use sleigh::equilibrium_curve::CurveSettings;
use sleigh::report::PointReport;
use sleigh_analysis::equilibria::EquilibriumBranch;
use sleigh_analysis::linalg::{c64, pairs};
use sleigh_analysis::steady::{Spectrum, SteadyBranch, SteadySpecialPoint, SteadyState};

pub(crate) fn range(r: (f64, f64), what: &str) -> PyResult<(f64, f64)> {
    continued::interval(r, Front::Python, what).map_err(PyValueError::new_err)
}

/// `sleigh simulate`: the trajectory from `x0` (and the group coordinates `group0`) sampled at
/// `samples + 1` evenly spaced times from 0 to `t_end`.
#[pyfunction]
#[pyo3(signature = (model, x0, t_end, samples = 1000, group0 = None, conservative = false, rtol = 1e-10, atol = 1e-12, max_steps = 10_000_000))]
#[allow(clippy::too_many_arguments)]
pub fn simulate<'py>(
    py: Python<'py>,
    model: &Model,
    x0: &Bound<'py, PyAny>,
    t_end: f64,
    samples: usize,
    group0: Option<&Bound<'py, PyAny>>,
    conservative: bool,
    rtol: f64,
    atol: f64,
    max_steps: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let inner = model.instance();
    let info = inner.info().clone();
    let x0 = arrays::state(x0, "x0", &info)?;
    let group0 = match group0 {
        Some(g) => arrays::input(g, "group0")?.values,
        None => vec![0.0; info.group_names.len()],
    };
    let s = Simulation {
        x0,
        group0,
        t_end,
        samples,
        rtol,
        atol,
        max_steps,
        conservative,
    };
    let (trajectory, failure) = interrupt::run(py, |stop| core::simulate(Interruptible { inner, stop }, &s))?;
    let dict = |tr: core::Trajectory| -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("t", arrays::vector(py, tr.t))?;
        d.set_item("states", arrays::matrix(py, tr.states, info.dim())?)?;
        d.set_item("group", arrays::matrix(py, tr.group, info.group_names.len())?)?;
        d.set_item("energy", arrays::vector(py, tr.energy))?;
        d.set_item("steps", tr.steps)?;
        d.set_item("state_names", info.state_names.clone())?;
        d.set_item("group_names", info.group_names.clone())?;
        Ok(d)
    };
    match failure {
        None => dict(trajectory),
        Some(core::Failure::Numerical(m)) => Err(errors::numerical_error(py, &m, Some(dict(trajectory)?.into_any()))),
        Some(f) => Err(errors::to_py(py, f)),
    }
}

/// `sleigh orbit`: the `periods`-periodic orbit near `guess` by Newton shooting, and its gait
/// observables (the cost of transport divided by `weight`: a number, or a parameter's name).
#[pyfunction]
#[pyo3(signature = (model, guess, periods = 1, forcing_param = None, weight = "1"))]
pub fn find_orbit<'py>(
    py: Python<'py>,
    model: &Model,
    guess: &Bound<'py, PyAny>,
    periods: usize,
    forcing_param: Option<&str>,
    weight: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let inner = model.instance();
    let guess = arrays::state(guess, "guess", inner.info())?;
    let (r, observables) = interrupt::run(py, |stop| {
        core::find_orbit(&Interruptible { inner, stop }, &guess, periods, forcing_param, weight)
    })?
    .map_err(|f| errors::to_py(py, f))?;
    let o = PyDict::new(py);
    for (name, v) in &observables.values {
        o.set_item(*name, *v)?;
    }
    o.set_item("weight", observables.weight)?;
    let outputs = PyDict::new(py);
    for (name, v) in &observables.output_means {
        outputs.set_item(name, *v)?;
    }
    o.set_item("output_means", outputs)?;
    let forces = PyDict::new(py);
    for (name, max_abs, phase) in &observables.constraint_force_max {
        let p = PyDict::new(py);
        p.set_item("max_abs", *max_abs)?;
        p.set_item("phase", *phase)?;
        forces.set_item(name, p)?;
    }
    o.set_item("constraint_force_max", forces)?;
    let d = PyDict::new(py);
    d.set_item("state0", arrays::vector(py, r.state0))?;
    d.set_item("period", r.period)?;
    d.set_item("multipliers", arrays::complex(py, &r.multipliers))?;
    d.set_item("stable", r.stable)?;
    d.set_item("energy_range", (r.energy_range[0], r.energy_range[1]))?;
    d.set_item("mean", arrays::vector(py, r.mean))?;
    d.set_item("liouville_defect", r.liouville_defect)?;
    d.set_item("liouville_defect_absolute", r.liouville_defect_absolute)?;
    d.set_item("newton_iterations", r.newton_iterations)?;
    d.set_item("residual", r.residual)?;
    d.set_item("residual_history", arrays::vector(py, r.residual_history))?;
    d.set_item("turning_rate", r.turning_rate)?;
    d.set_item("observables", o)?;
    d.set_item("warnings", r.warnings)?;
    Ok(d)
}

fn points_dict<'py>(py: Python<'py>, points: &[PointReport], dim: usize) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let m = points.first().map_or(0, |p| p.multipliers.len());
    d.set_item("params", arrays::vector(py, points.iter().map(|p| p.param).collect()))?;
    d.set_item(
        "states",
        arrays::matrix(py, points.iter().flat_map(|p| p.state0.iter().copied()).collect(), dim)?,
    )?;
    let rows: Vec<&[[f64; 2]]> = points.iter().map(|p| p.multipliers.as_slice()).collect();
    d.set_item("multipliers", arrays::complex_rows(py, &rows, m)?)?;
    d.set_item("stable", points.iter().map(|p| p.stable).collect::<Vec<_>>())?;
    Ok(d)
}

/// `sleigh continue-orbit`: the branch through the orbit near `guess`, continued in `param`
/// over `range`, with its special points.
#[pyfunction]
#[pyo3(signature = (model, guess, param, range, periods = 1, forcing_param = None))]
pub fn continue_orbit<'py>(
    py: Python<'py>,
    model: &Model,
    guess: &Bound<'py, PyAny>,
    param: &str,
    range: (f64, f64),
    periods: usize,
    forcing_param: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let inner = model.instance();
    let dim = inner.dim();
    let guess = arrays::state(guess, "guess", inner.info())?;
    let range = self::range(range, "range")?;
    let r = interrupt::run(py, |stop| {
        let mut m = Interruptible { inner, stop };
        core::continue_orbit(&mut m, &guess, param, range, periods, forcing_param)
    })?
    .map_err(|f| errors::to_py(py, f))?;
    let d = points_dict(py, &r.report.points, dim)?;
    let special = PyList::empty(py);
    for s in &r.report.special_points {
        let p = PyDict::new(py);
        p.set_item("kind", &s.kind)?;
        p.set_item("param", s.param)?;
        p.set_item("state0", arrays::vector(py, s.state0.clone()))?;
        p.set_item("multipliers", arrays::complex(py, &s.multipliers))?;
        p.set_item("note", &s.note)?;
        special.append(p)?;
    }
    d.set_item("special_points", special)?;
    d.set_item("param", param)?;
    d.set_item("max_liouville_defect", r.max_liouville_defect)?;
    d.set_item("max_liouville_defect_absolute", r.max_liouville_defect_absolute)?;
    Ok(d)
}

/// `sleigh continue-bifurcation` from the special point (`kind` LP, PD or NS at
/// `param = value`, orbit `state0`) of a branch: its curve in `(param, param2)`.
#[pyfunction]
#[pyo3(signature = (model, kind, param, value, state0, param2, range, range2, periods = 1, forcing_param = None))]
#[allow(clippy::too_many_arguments)]
pub fn continue_bifurcation<'py>(
    py: Python<'py>,
    model: &Model,
    kind: &str,
    param: &str,
    value: f64,
    state0: &Bound<'py, PyAny>,
    param2: &str,
    range: (f64, f64),
    range2: (f64, f64),
    periods: usize,
    forcing_param: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let inner = model.instance();
    let dim = inner.dim();
    let state0 = arrays::state(state0, "state0", inner.info())?;
    let (range, range2) = (self::range(range, "range")?, self::range(range2, "range2")?);
    let start = CurveStart {
        kind,
        param,
        value,
        state0: &state0,
    };
    let (label, r) = interrupt::run(py, |stop| {
        let mut m = Interruptible { inner, stop };
        core::continue_bifurcation(&mut m, &start, param2, range, range2, periods, forcing_param)
    })?
    .map_err(|f| errors::to_py(py, f))?;
    let d = PyDict::new(py);
    let c = &r.curve;
    let m = c.first().map_or(0, |p| p.multipliers.len());
    d.set_item("kind", label)?;
    d.set_item("param", param)?;
    d.set_item("param2", param2)?;
    d.set_item("params", arrays::vector(py, c.iter().map(|p| p.param).collect()))?;
    d.set_item("params2", arrays::vector(py, c.iter().map(|p| p.param2).collect()))?;
    d.set_item(
        "states",
        arrays::matrix(py, c.iter().flat_map(|p| p.state0.iter().copied()).collect(), dim)?,
    )?;
    let rows: Vec<&[[f64; 2]]> = c.iter().map(|p| p.multipliers.as_slice()).collect();
    d.set_item("multipliers", arrays::complex_rows(py, &rows, m)?)?;
    let optional = |f: fn(&sleigh::report::CurvePointReport) -> Option<f64>| {
        c.iter()
            .all(|p| f(p).is_some())
            .then(|| c.iter().map(|p| f(p).unwrap_or(f64::NAN)).collect::<Vec<_>>())
    };
    d.set_item("cos_theta", optional(|p| p.cos_theta).map(|v| arrays::vector(py, v)))?;
    d.set_item(
        "first_lyapunov_coefficient",
        optional(|p| p.first_lyapunov).map(|v| arrays::vector(py, v)),
    )?;
    let special = PyList::empty(py);
    for s in &r.special_points {
        let p = PyDict::new(py);
        p.set_item("kind", &s.kind)?;
        p.set_item("param", s.param)?;
        p.set_item("param2", s.param2)?;
        p.set_item("note", &s.note)?;
        special.append(p)?;
    }
    d.set_item("special_points", special)?;
    Ok(d)
}

fn shape_box(b: Option<(f64, f64)>) -> PyResult<Option<(f64, f64)>> {
    b.map(|b| range(b, "shape_box")).transpose()
}

/// `sleigh equilibria`: every equilibrium of the conservative part on the level `E = energy`.
#[pyfunction]
#[pyo3(signature = (model, energy, shape_box = None))]
pub fn equilibria<'py>(
    py: Python<'py>,
    model: &Model,
    energy: f64,
    shape_box: Option<(f64, f64)>,
) -> PyResult<Bound<'py, PyList>> {
    let inner = model.instance();
    let shape_box = self::shape_box(shape_box)?;
    let report = interrupt::run(py, |stop| {
        let mut m = Interruptible { inner, stop };
        core::equilibria(&mut m, energy, shape_box)
    })?
    .map_err(|f| errors::to_py(py, f))?;
    let list = PyList::empty(py);
    for e in report.equilibria {
        let d = PyDict::new(py);
        d.set_item("state", arrays::vector(py, e.state))?;
        d.set_item("energy", e.energy)?;
        d.set_item("eigenvalues", arrays::complex(py, &pairs(&e.eigenvalues)))?;
        d.set_item("stable", e.stable)?;
        d.set_item("stability", e.stability.label())?;
        d.set_item("residual", e.residual)?;
        d.set_item("energy_residual", e.energy_residual)?;
        list.append(d)?;
    }
    Ok(list)
}

/// One point of a branch of equilibria: the parameter, the state, stable or not, the eigenvalues.
type PointRow<'a> = (f64, &'a [f64], bool, &'a [c64]);

/// A branch of equilibria as columns, one row per point: `params` (n,), `states` (n, dim),
/// `stable` (n,) and `eigenvalues` (n, `eigenvalues` per point).
fn branch_columns<'py, P>(
    py: Python<'py>,
    points: &[P],
    dim: usize,
    eigenvalues: usize,
    row: fn(&P) -> PointRow<'_>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let rows: Vec<PointRow<'_>> = points.iter().map(row).collect();
    d.set_item("params", arrays::vector(py, rows.iter().map(|r| r.0).collect()))?;
    d.set_item(
        "states",
        arrays::matrix(py, rows.iter().flat_map(|r| r.1.iter().copied()).collect(), dim)?,
    )?;
    d.set_item("stable", rows.iter().map(|r| r.2).collect::<Vec<_>>())?;
    let eig: Vec<Vec<[f64; 2]>> = rows.iter().map(|r| pairs(r.3)).collect();
    let eig: Vec<&[[f64; 2]]> = eig.iter().map(Vec::as_slice).collect();
    d.set_item("eigenvalues", arrays::complex_rows(py, &eig, eigenvalues)?)?;
    Ok(d)
}

fn branch_dict<'py>(py: Python<'py>, b: &EquilibriumBranch, dim: usize) -> PyResult<Bound<'py, PyDict>> {
    let d = branch_columns(py, &b.points, dim, dim.saturating_sub(1), |p| {
        (p.param, &p.state, p.stable, &p.eigenvalues)
    })?;
    let special = PyList::empty(py);
    for s in &b.special_points {
        let e = PyDict::new(py);
        e.set_item("kind", s.kind.label())?;
        e.set_item("param", s.param)?;
        e.set_item("state", arrays::vector(py, s.state.clone()))?;
        e.set_item("eigenvalues", arrays::complex(py, &pairs(&s.eigenvalues)))?;
        e.set_item("converged", s.converged)?;
        e.set_item("note", &s.note)?;
        special.append(e)?;
    }
    d.set_item("special_points", special)?;
    d.set_item("ends", b.ends.iter().map(|e| e.reason.to_string()).collect::<Vec<_>>())?;
    d.set_item("energy", b.energy)?;
    Ok(d)
}

/// The eigenvalues of a spectrum, its verdict and its count per half plane.
fn spectrum_items(d: &Bound<'_, PyDict>, s: &Spectrum) -> PyResult<()> {
    let py = d.py();
    d.set_item("eigenvalues", arrays::complex(py, &pairs(&s.eigenvalues)))?;
    d.set_item("stable", s.kind.is_stable())?;
    d.set_item("stability", s.kind.label())?;
    let half = PyDict::new(py);
    half.set_item("left", s.left)?;
    half.set_item("axis", s.axis)?;
    half.set_item("right", s.right)?;
    d.set_item("half_planes", half)
}

fn steady_dict<'py>(py: Python<'py>, eq: SteadyState) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("state", arrays::vector(py, eq.state))?;
    d.set_item("residual", eq.residual)?;
    d.set_item("newton_iterations", eq.newton_iterations)?;
    spectrum_items(&d, &eq.spectrum)?;
    Ok(d)
}

/// `sleigh equilibrium`: the equilibrium of the full system (every part of the model on) near
/// `guess`, by damped Newton on `rhs(x) = 0`, and the spectrum of its Jacobian.
#[pyfunction]
pub fn equilibrium<'py>(py: Python<'py>, model: &Model, guess: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
    let inner = model.instance();
    let guess = arrays::state(guess, "guess", inner.info())?;
    let eq = interrupt::run(py, |stop| core::equilibrium(&Interruptible { inner, stop }, &guess))?
        .map_err(|f| errors::to_py(py, f))?;
    steady_dict(py, eq)
}

pub(crate) fn steady_special_dict<'py>(py: Python<'py>, s: &SteadySpecialPoint) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("kind", s.kind.label())?;
    d.set_item("param", s.param)?;
    d.set_item("state", arrays::vector(py, s.state.clone()))?;
    d.set_item("eigenvalues", arrays::complex(py, &pairs(&s.spectrum.eigenvalues)))?;
    d.set_item("stability", s.spectrum.kind.label())?;
    d.set_item("residual", s.residual)?;
    d.set_item("test_value", s.test_value)?;
    d.set_item("converged", s.converged)?;
    d.set_item("note", &s.note)?;
    let hopf = s.hopf.as_ref();
    d.set_item("frequency", hopf.map(|h| h.frequency))?;
    d.set_item("first_lyapunov_coefficient", hopf.and_then(|h| h.lyapunov.clone().ok()))?;
    d.set_item("criticality", hopf.map(|h| h.criticality()))?;
    Ok(d)
}

fn steady_branch_dict<'py>(py: Python<'py>, b: &SteadyBranch, dim: usize) -> PyResult<Bound<'py, PyDict>> {
    let d = branch_columns(py, &b.points, dim, dim, |p| {
        (p.param, &p.state, p.spectrum.kind.is_stable(), &p.spectrum.eigenvalues)
    })?;
    let stability: Vec<&str> = b.points.iter().map(|p| p.spectrum.kind.label()).collect();
    d.set_item("stability", stability)?;
    let special = PyList::empty(py);
    for s in &b.special_points {
        special.append(steady_special_dict(py, s)?)?;
    }
    d.set_item("special_points", special)?;
    Ok(d)
}

/// `sleigh continue-equilibria`. With `energy`: the families of equilibria of the conservative
/// part on the level `E = energy` (or the one through `start`), continued in `param` (a model
/// parameter, or `energy`) over `range`. Without: the branch of equilibria of the full system
/// through the one near `start`, continued in the model parameter `param`, with its LP, BP, H
/// and NSA points and the first Lyapunov coefficient at each H; a failed continuation raises
/// `NumericalError` with the equilibrium it started from as `partial`.
#[pyfunction]
#[pyo3(signature = (model, energy, param, range, start = None, shape_box = None))]
#[allow(clippy::too_many_arguments)]
pub fn continue_equilibria<'py>(
    py: Python<'py>,
    model: &Model,
    energy: Option<f64>,
    param: &str,
    range: (f64, f64),
    start: Option<&Bound<'py, PyAny>>,
    shape_box: Option<(f64, f64)>,
) -> PyResult<Bound<'py, PyList>> {
    let inner = model.instance();
    let dim = inner.dim();
    let start = start.map(|s| arrays::state(s, "start", inner.info())).transpose()?;
    let (range, shape_box) = (self::range(range, "range")?, self::shape_box(shape_box)?);
    let list = PyList::empty(py);
    let Some(energy) = energy else {
        let Some(start) = start else {
            return Err(PyValueError::new_err(
                "continue_equilibria: give start= to continue the equilibria of the full system through it, \
                 or energy= for the families of the conservative part on an energy level",
            ));
        };
        if shape_box.is_some() {
            return Err(PyValueError::new_err(
                "continue_equilibria: shape_box= bounds the search on an energy level and needs energy=",
            ));
        }
        let result = interrupt::run(py, |stop| {
            let mut m = Interruptible { inner, stop };
            core::continue_steady(&mut m, &start, param, range)
        })?;
        return match result {
            Ok((_, branch)) => {
                list.append(steady_branch_dict(py, &branch, dim)?)?;
                Ok(list)
            }
            Err((core::Failure::Numerical(m), Some(eq))) => {
                Err(errors::numerical_error(py, &m, Some(steady_dict(py, *eq)?.into_any())))
            }
            Err((f, _)) => Err(errors::to_py(py, f)),
        };
    };
    let branches = interrupt::run(py, |stop| {
        let mut m = Interruptible { inner, stop };
        core::continue_equilibria(&mut m, energy, param, range, start.as_deref(), shape_box)
    })?
    .map_err(|f| errors::to_py(py, f))?;
    for b in &branches {
        list.append(branch_dict(py, b, dim)?)?;
    }
    Ok(list)
}

/// `sleigh continue-equilibrium-curve`: the branch of equilibria through the one near `start`
/// in `param` over `range`, its first point of `kind` (LP or H), and the curve of such points in
/// `(param, param2)` over `range` x `range2` with its codimension-two points.
#[pyfunction]
#[pyo3(signature = (model, start, param, param2, kind, range, range2))]
#[allow(clippy::too_many_arguments)]
pub fn continue_equilibrium_curve<'py>(
    py: Python<'py>,
    model: &Model,
    start: &Bound<'py, PyAny>,
    param: &str,
    param2: &str,
    kind: &str,
    range: (f64, f64),
    range2: (f64, f64),
) -> PyResult<Bound<'py, PyDict>> {
    let inner = model.instance();
    let dim = inner.dim();
    let start = arrays::state(start, "start", inner.info())?;
    let (range, range2) = (self::range(range, "range")?, self::range(range2, "range2")?);
    let settings = CurveSettings {
        start: &start,
        param,
        param2,
        kind,
        range,
        range2,
    };
    let (from, curve) = interrupt::run(py, |stop| {
        let mut m = Interruptible { inner, stop };
        core::continue_equilibrium_curve(&mut m, &settings)
    })?
    .map_err(|f| errors::to_py(py, f))?;
    let d = PyDict::new(py);
    let p = &curve.points;
    d.set_item("kind", curve.kind.label())?;
    d.set_item("param", param)?;
    d.set_item("param2", param2)?;
    d.set_item("start", steady_special_dict(py, &from)?)?;
    d.set_item("params", arrays::vector(py, p.iter().map(|p| p.param).collect()))?;
    d.set_item("params2", arrays::vector(py, p.iter().map(|p| p.param2).collect()))?;
    d.set_item(
        "states",
        arrays::matrix(py, p.iter().flat_map(|p| p.state.iter().copied()).collect(), dim)?,
    )?;
    let eig: Vec<Vec<[f64; 2]>> = p.iter().map(|p| pairs(&p.eigenvalues)).collect();
    let eig: Vec<&[[f64; 2]]> = eig.iter().map(Vec::as_slice).collect();
    d.set_item("eigenvalues", arrays::complex_rows(py, &eig, dim)?)?;
    let tests = PyDict::new(py);
    for (i, t) in curve.tests.iter().enumerate() {
        tests.set_item(
            t.label(),
            arrays::vector(
                py,
                p.iter().map(|p| p.tests.get(i).copied().unwrap_or(f64::NAN)).collect(),
            ),
        )?;
    }
    d.set_item("tests", tests)?;
    let special = PyList::empty(py);
    for s in &curve.special_points {
        let e = PyDict::new(py);
        e.set_item("kind", s.kind.label())?;
        e.set_item("param", s.param)?;
        e.set_item("param2", s.param2)?;
        e.set_item("state", arrays::vector(py, s.state.clone()))?;
        e.set_item("eigenvalues", arrays::complex(py, &pairs(&s.eigenvalues)))?;
        e.set_item("test_value", s.test_value)?;
        e.set_item("located", s.located)?;
        e.set_item("note", &s.note)?;
        special.append(e)?;
    }
    d.set_item("special_points", special)?;
    Ok(d)
}

/// A grid axis `(name, lo, hi, n)` as the sweeps take it.
pub(crate) fn axis((state, lo, hi, n): (String, f64, f64, usize)) -> BasinAxis {
    BasinAxis { state, lo, hi, n }
}

/// `sleigh basin --task-id I --tasks N`: one shard of a basin map, as the text of its shard
/// file, and the warning about failed cells (or `None`).
#[pyfunction]
#[pyo3(signature = (model, base, x, y, task_id = 0, tasks = 1, threads = 1, periods = 200, observe = None, threshold = 1.0, forcing_param = None, max_steps = 100_000))]
#[allow(clippy::too_many_arguments)]
pub fn basin_shard<'py>(
    py: Python<'py>,
    model: &Model,
    base: &Bound<'py, PyAny>,
    x: (String, f64, f64, usize),
    y: (String, f64, f64, usize),
    task_id: usize,
    tasks: usize,
    threads: usize,
    periods: usize,
    observe: Option<&str>,
    threshold: f64,
    forcing_param: Option<&str>,
    max_steps: usize,
) -> PyResult<(String, Option<String>)> {
    let inner = model.instance();
    let base = arrays::state(base, "base", inner.info())?;
    let (x, y) = (axis(x), axis(y));
    interrupt::run(py, |stop| {
        let m = Interruptible { inner, stop };
        core::basin_shard(
            &m,
            base,
            x,
            y,
            periods,
            observe,
            threshold,
            forcing_param,
            max_steps,
            (task_id, tasks),
            threads,
        )
    })?
    .map_err(|f| errors::to_py(py, f))
}

/// `sleigh merge`: the shards' texts (in any order) joined into the whole sweep, checked to be
/// every task of one sweep once.
#[pyfunction]
pub fn merge_shards(py: Python<'_>, shards: Vec<String>) -> PyResult<String> {
    let named: Vec<(String, String)> = shards
        .into_iter()
        .enumerate()
        .map(|(i, text)| (format!("shard {i}"), text))
        .collect();
    core::merge(&named).map_err(|f| errors::to_py(py, f))
}

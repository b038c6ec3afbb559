//! `sleigh._sleigh`: the extension module of the Python package `sleigh` (python/sleigh/),
//! built by maturin from the repository's pyproject.toml.
//!
//! - `model`: `sleigh.Model` (states, parameters, rhs, Jacobian, energy, mass matrix; batched
//!   rhs) and `load` / `loads`;
//! - `functions`: the analysis (`simulate`, `find_orbit`, `continue_orbit`,
//!   `continue_bifurcation`, `equilibria`, `equilibrium`, `continue_equilibria`,
//!   `continue_equilibrium_curve`, `basin_shard`, `merge_shards`), each the command of the same
//!   name;
//! - `cycles`: limit cycles of autonomous models (`cycle`, `continue_cycle`);
//! - `lyapunov`: Lyapunov exponents (`lyapunov`) and regime maps (`regime_shard`);
//! - `core`: the one place that calls into `sleigh-analysis`, in plain Rust;
//! - `interrupt`: computations without the GIL, stopped by Ctrl-C;
//! - `arrays`, `errors`: numpy arrays and Python exceptions.

mod arrays;
mod core;
mod cycles;
mod errors;
mod functions;
mod interrupt;
mod lyapunov;
mod model;

use pyo3::prelude::*;

#[pymodule]
fn _sleigh(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<model::Model>()?;
    m.add_function(wrap_pyfunction!(model::load, m)?)?;
    m.add_function(wrap_pyfunction!(model::loads, m)?)?;
    m.add_function(wrap_pyfunction!(model::models, m)?)?;
    m.add_function(wrap_pyfunction!(functions::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(functions::find_orbit, m)?)?;
    m.add_function(wrap_pyfunction!(functions::continue_orbit, m)?)?;
    m.add_function(wrap_pyfunction!(functions::continue_bifurcation, m)?)?;
    m.add_function(wrap_pyfunction!(functions::equilibria, m)?)?;
    m.add_function(wrap_pyfunction!(functions::equilibrium, m)?)?;
    m.add_function(wrap_pyfunction!(functions::continue_equilibria, m)?)?;
    m.add_function(wrap_pyfunction!(functions::basin_shard, m)?)?;
    m.add_function(wrap_pyfunction!(functions::merge_shards, m)?)?;
    m.add_function(wrap_pyfunction!(functions::continue_equilibrium_curve, m)?)?;
    m.add_function(wrap_pyfunction!(cycles::cycle, m)?)?;
    m.add_function(wrap_pyfunction!(cycles::continue_cycle, m)?)?;
    m.add_function(wrap_pyfunction!(lyapunov::lyapunov, m)?)?;
    m.add_function(wrap_pyfunction!(lyapunov::regime_shard, m)?)?;
    Ok(())
}

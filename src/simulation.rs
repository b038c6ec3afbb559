//! The settings of one simulation, checked once for the command line (`sleigh simulate`) and the
//! Python front (`sleigh.simulate`): a positive end time small enough for an f64 clock, at
//! least one sampling interval, tolerances `0 < rtol < 1` and `atol > 0`, and one starting value
//! per group coordinate. A message names the setting as the front spells it (`--t-end`,
//! `t_end`).

use crate::continued::Front;
use sleigh_generated::ModelInfo;

/// Beyond 1e15 (about 2^50) an f64 time keeps fewer than four bits below 0.1.
pub const MAX_T_END: f64 = 1e15;

/// What a simulation is asked for.
#[derive(Clone, Copy, Debug)]
pub struct Settings<'a> {
    /// The end time (the run starts at t = 0), at most [`MAX_T_END`].
    pub t_end: f64,
    /// The number of sampling intervals from 0 to `t_end`.
    pub samples: usize,
    /// The integrator's relative tolerance.
    pub rtol: f64,
    /// The integrator's absolute tolerance.
    pub atol: f64,
    /// The starting group coordinates.
    pub group0: &'a [f64],
}

/// Checks `s` for a simulation of the model `info`.
pub fn check(info: &ModelInfo, s: &Settings<'_>, front: Front) -> Result<(), String> {
    let (t_end, samples, group, tolerances, rows) = match front {
        Front::Cli => (
            "--t-end",
            "--samples",
            "--group",
            "--rtol must lie in (0, 1) and --atol be positive",
            "CSV rows",
        ),
        Front::Python => (
            "t_end",
            "samples",
            "group0",
            "rtol must lie in (0, 1) and atol be positive",
            "samples",
        ),
    };
    if s.group0.len() != info.group_names.len() {
        return Err(format!(
            "{group}: {} values given, but the model has {} group coordinates ({})",
            s.group0.len(),
            info.group_names.len(),
            info.group_names.join(", ")
        ));
    }
    if !(s.t_end.is_finite() && s.t_end > 0.0) {
        return Err(format!("{t_end}: {} must be a positive number", s.t_end));
    }
    if s.t_end > MAX_T_END {
        return Err(format!(
            "{t_end}: {:e} is too large: time is an f64, and beyond {MAX_T_END:e} steps shorter than 0.1 \
             are lost to rounding; give at most {MAX_T_END:e} (or rescale time)",
            s.t_end
        ));
    }
    if !(s.rtol > 0.0 && s.rtol < 1.0 && s.atol > 0.0) {
        return Err(tolerances.to_string());
    }
    if s.samples == 0 {
        return Err(format!(
            "{samples}: must be at least 1 (the number of intervals between {rows})"
        ));
    }
    Ok(())
}

//! Basins of gaits: which gait each initial condition of a grid reaches. Each start is the base
//! state with two components replaced by the coordinates of a grid point; it is integrated for
//! `K` forcing periods, then the time average of one state component over one more period
//! ([`settled_mean`]) classifies it: `|mean| > threshold` is "turning", else "straight". A start
//! whose integration fails is "failed", with the reason ([`FAILURES`]).
//!
//! The grid is a [`Sweep`] (the product of two linspaced axes), so a basin computed in shards
//! (`sleigh basin --task-id I --tasks N`, or `sleigh.basin_shard` from Python on any Dask
//! deployment) merges byte for byte into the unsharded one. The checks of the settings are made
//! here, once for every front; a message names a setting as the front spells it (the `naming`
//! function: `--threshold` on the command line, `threshold=` in Python).

use crate::forcing::{self, ForcingError};
use crate::progress::Progress;
use crate::sweep::{Axis, Cell, Grid, Sweep, SweepError, Task};
use sleigh_analysis::integrate::{IntegrationError, Options};
use sleigh_analysis::periodic::settled_mean;
use sleigh_generated::Model;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Points along one axis at most: the axis values are kept in memory (8 bytes each), and a
/// million by a million cells is already beyond any cluster's time.
pub const MAX_AXIS_POINTS: usize = 1_000_000;

/// The failure column's words, and what they mean. The step limit comes first (see the hint
/// of [`BasinShard::warning`]).
pub const FAILURES: [(&str, &str); 4] = [
    ("step_limit", "hit the step limit"),
    ("step_underflow", "needed steps below the time resolution"),
    ("blow_up", "blew up (non-finite state)"),
    ("invalid", "could not be integrated"),
];

/// Trapezoids of the period average.
const MEAN_SAMPLES: usize = 64;

/// One axis of a grid from `lo` to `hi` in `n` points: a state component of a basin map, a
/// parameter of a regime map ([`crate::regime`]).
#[derive(Clone, Debug, PartialEq)]
pub struct BasinAxis {
    /// The name of the state component the axis replaces.
    pub state: String,
    /// The first value of the axis.
    pub lo: f64,
    /// The last value of the axis.
    pub hi: f64,
    /// The number of points, ends included (at least 2).
    pub n: usize,
}

/// What a basin map computes, as given by a user (checked by [`Basin::new`]).
#[derive(Clone, Debug, PartialEq)]
pub struct BasinSettings {
    /// The state every start is made from.
    pub base: Vec<f64>,
    /// The first axis of the grid (the columns of a map).
    pub x: BasinAxis,
    /// The second axis of the grid.
    pub y: BasinAxis,
    /// Forcing periods integrated before the average.
    pub periods: usize,
    /// The state component averaged; `None`: the model's declared heading rate
    /// (`[locomotion] heading_rate`).
    pub observe: Option<String>,
    /// A mean of magnitude above this is a turning gait, else a straight one.
    pub threshold: f64,
    /// The forcing-frequency parameter; `None`: the model's declared one
    /// (`[model] forcing_frequency`).
    pub forcing_param: Option<String>,
    /// Integration steps per cell at most.
    pub max_steps: usize,
}

/// A checked basin map of one model.
#[derive(Clone, Debug)]
pub struct Basin {
    settings: BasinSettings,
    sweep: Sweep,
    axes: [usize; 2],
    observe: usize,
    period: f64,
}

/// One cell: the period mean of the observed component and the gait, or why it failed.
#[derive(Clone, Debug, PartialEq)]
pub enum BasinCell {
    /// The integration ran all its periods: the gait from the mean.
    Settled {
        /// The time average of the observed component over the last period.
        mean: f64,
        /// `|mean| > threshold`: a turning gait, else a straight one.
        turning: bool,
    },
    /// An index into [`FAILURES`].
    Failed(usize),
}

/// A task's share of the map: the shard file's text and the count of failed cells by reason.
#[derive(Clone, Debug, PartialEq)]
pub struct BasinShard {
    /// The shard file: `#` lines identifying the sweep, the grid and the task, then a CSV row per
    /// cell of the task (see `sleigh basin` in docs/cli.md).
    pub text: String,
    /// The number of failed cells of each reason, in the order of [`FAILURES`].
    pub failures: [usize; FAILURES.len()],
}

/// Why a basin map cannot be computed.
#[derive(Clone, Debug, PartialEq)]
pub enum BasinError {
    /// A setting is wrong.
    Input(String),
    /// The sweep itself failed (a worker panicked).
    Numerical(String),
}

impl std::fmt::Display for BasinError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            BasinError::Input(m) | BasinError::Numerical(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for BasinError {}

impl From<ForcingError> for BasinError {
    fn from(e: ForcingError) -> Self {
        match e {
            ForcingError::Input(m) => BasinError::Input(m),
            ForcingError::Numerical(m) => BasinError::Numerical(m),
        }
    }
}

/// The axis makes a grid: `LO < HI` (neither NaN), at least 2 points, a finite width `HI - LO`
/// (else the grid values are NaN) and at most [`MAX_AXIS_POINTS`] points; `flag` names it in
/// the error.
pub fn check_axis(a: &BasinAxis, flag: &str) -> Result<(), BasinError> {
    // NaN bounds fail too.
    if a.lo.is_nan() || a.hi.is_nan() || a.lo >= a.hi || a.n < 2 {
        return Err(BasinError::Input(format!(
            "{flag}: need LO < HI and at least 2 points, got {}={}:{}:{}",
            a.state, a.lo, a.hi, a.n
        )));
    }
    if !(a.hi - a.lo).is_finite() {
        return Err(BasinError::Input(format!(
            "{flag}: the width HI - LO of {}:{} overflows a float, so the grid points would be NaN; give a narrower range",
            a.lo, a.hi
        )));
    }
    if a.n > MAX_AXIS_POINTS {
        return Err(BasinError::Input(format!(
            "{flag}: {} points along one axis is more than the {MAX_AXIS_POINTS} allowed; use fewer points",
            a.n
        )));
    }
    Ok(())
}

impl Basin {
    /// Checks `settings` against `model` (at its current parameters): state names, the forcing
    /// (a periodically forced model, `forcing_param` its frequency), the threshold, the axes.
    pub fn new(model: &dyn Model, settings: BasinSettings, naming: fn(&str) -> String) -> Result<Self, BasinError> {
        let info = model.info();
        if settings.base.len() != info.dim() || settings.base.iter().any(|v| !v.is_finite()) {
            return Err(BasinError::Input(format!(
                "{}: give {} finite values ({}), got {:?}",
                naming("base"),
                info.dim(),
                info.state_names.join(", "),
                settings.base
            )));
        }
        let index = |name: &str, flag: &str| {
            info.state_index(name).ok_or_else(|| {
                BasinError::Input(format!(
                    "{}: `{name}` is not a state of `{}` ({})",
                    naming(flag),
                    info.name,
                    info.state_names.join(", ")
                ))
            })
        };
        check_axis(&settings.x, &naming("x"))?;
        check_axis(&settings.y, &naming("y"))?;
        let axes = [index(&settings.x.state, "x")?, index(&settings.y.state, "y")?];
        // The forcing first: without one, no other setting of a basin means anything.
        let forcing = forcing::forcing_param(model, settings.forcing_param.as_deref(), &naming("forcing_param"))?;
        let Some(omega) = info.parameter_index(&forcing).map(|k| model.params()[k]) else {
            return Err(BasinError::Input(format!(
                "model `{}` has no forcing-frequency parameter `{forcing}`; a basin of gaits needs a periodically forced model (name its frequency with {})",
                info.name,
                naming("forcing_param")
            )));
        };
        if omega.is_nan() || omega <= 0.0 || settings.periods == 0 {
            return Err(BasinError::Input(format!(
                "the forcing frequency must be positive and {} at least 1",
                naming("periods")
            )));
        }
        forcing::check_forcing(model, &forcing, &settings.base, &naming("forcing_param"))?;
        let Some(observed) = settings.observe.clone().or(info.locomotion.heading_rate.clone()) else {
            return Err(BasinError::Input(format!(
                "{}: model `{}` declares no heading rate ([locomotion] heading_rate in its spec); name the \
                 state component whose mean classifies the gait ({})",
                naming("observe"),
                info.name,
                info.state_names.join(", ")
            )));
        };
        let observe = index(&observed, "observe")?;
        if !(settings.threshold.is_finite() && settings.threshold >= 0.0) {
            return Err(BasinError::Input(format!(
                "{}: {} must be a finite non-negative number",
                naming("threshold"),
                settings.threshold
            )));
        }
        if settings.max_steps == 0 {
            return Err(BasinError::Input(format!(
                "{}: must be at least 1",
                naming("max_steps")
            )));
        }
        let invalid = |e: SweepError| BasinError::Input(e.to_string());
        let grid = Grid::product(vec![
            Axis::linspace(&settings.x.state, settings.x.lo, settings.x.hi, settings.x.n),
            Axis::linspace(&settings.y.state, settings.y.lo, settings.y.hi, settings.y.n),
        ])
        .map_err(invalid)?;
        let identity = format!(
            "basin {} params={:?} base={:?} periods={} observe={} threshold={:?} max_steps={}",
            info.name,
            model.params(),
            settings.base,
            settings.periods,
            observed,
            settings.threshold,
            settings.max_steps
        );
        let columns = vec![format!("mean_{observed}"), "gait".to_string(), "failure".to_string()];
        let sweep = Sweep::new(identity, grid, columns).map_err(invalid)?;
        Ok(Basin {
            settings,
            sweep,
            axes,
            observe,
            period: std::f64::consts::TAU / omega,
        })
    }

    /// The start of the grid point `p` (its two coordinates).
    pub fn start(&self, p: &[f64]) -> Vec<f64> {
        let mut x0 = self.settings.base.clone();
        x0[self.axes[0]] = p[0];
        x0[self.axes[1]] = p[1];
        x0
    }

    /// The cell of the start `x0` (the model must be the one the basin was checked with).
    pub fn cell(&self, model: &dyn Model, x0: &[f64]) -> BasinCell {
        let options = Options {
            max_steps: self.settings.max_steps,
            ..Options::with_tol(1e-9, 1e-11)
        };
        let s = &self.settings;
        match settled_mean(model, x0, self.period, s.periods, self.observe, MEAN_SAMPLES, &options) {
            Ok(mean) => BasinCell::Settled {
                mean,
                turning: mean.abs() > s.threshold,
            },
            Err(e) => BasinCell::Failed(failure_kind(&e)),
        }
    }

    /// Task `task`'s share of the map on `threads` threads (0: all cores), with its progress on
    /// stderr when that is a terminal and not `quiet` (see [`crate::progress`]).
    pub fn shard(&self, model: &dyn Model, task: Task, threads: usize, quiet: bool) -> Result<BasinShard, BasinError> {
        let failures: [AtomicUsize; FAILURES.len()] = Default::default();
        let share = crate::sweep::shard(self.sweep.grid.len(), task.id, task.count)
            .map_err(|e| BasinError::Input(e.to_string()))?;
        let progress = Progress::stderr("basin", Some(share.len()), quiet);
        let classify = |p: &[f64]| -> Vec<Cell> {
            match self.cell(model, &self.start(p)) {
                BasinCell::Settled { mean, turning } => {
                    progress.tick();
                    let gait = if turning { "turning" } else { "straight" };
                    vec![Cell::Float(mean), Cell::Text(gait.into()), Cell::Text(String::new())]
                }
                BasinCell::Failed(k) => {
                    progress.tick_failed();
                    failures[k].fetch_add(1, Ordering::Relaxed);
                    vec![
                        Cell::Float(f64::NAN),
                        Cell::Text("failed".into()),
                        Cell::Text(FAILURES[k].0.into()),
                    ]
                }
            }
        };
        let text = self
            .sweep
            .run(task, threads, classify)
            .map_err(|e| BasinError::Numerical(e.to_string()))?;
        Ok(BasinShard {
            text,
            failures: failures.map(|c| c.load(Ordering::Relaxed)),
        })
    }
}

impl BasinShard {
    /// A warning counting the failed cells by reason, if any failed.
    pub fn warning(&self, naming: fn(&str) -> String, max_steps: usize) -> Option<String> {
        let failed: usize = self.failures.iter().sum();
        if failed == 0 {
            return None;
        }
        let reasons: Vec<String> = self
            .failures
            .iter()
            .zip(FAILURES)
            .filter(|(c, _)| **c > 0)
            .map(|(c, (word, why))| format!("{c} {why} ({word})"))
            .collect();
        let hint = if self.failures[0] > 0 {
            format!(
                "; raise {} (now {max_steps}) or lower {}",
                naming("max_steps"),
                naming("periods")
            )
        } else {
            String::new()
        };
        Some(format!(
            "warning: {failed} of the task's cells failed: {}{hint}; their gait is `failed` and the failure column says why",
            reasons.join(", ")
        ))
    }
}

/// The index into [`FAILURES`] of an integration failure.
pub(crate) fn failure_kind(e: &IntegrationError) -> usize {
    match e {
        IntegrationError::MaxStepsExceeded { .. } => 0,
        IntegrationError::StepSizeUnderflow { .. } => 1,
        IntegrationError::NonFinite { .. } => 2,
        IntegrationError::InvalidInput { .. } => 3,
    }
}

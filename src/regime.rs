//! Regime maps: on a grid of two parameters, what the forced model settles to from one state,
//! by the largest Lyapunov exponent ([`sleigh_analysis::lyapunov`]) and the period of the
//! stroboscopic map.
//!
//! Every cell integrates `transient` forcing periods `T = 2 pi / Omega` from the base state at
//! the cell's parameters and then `periods` more with the variational equations,
//! re-orthonormalised `subdivisions` times per period. The states at the ends of the periods
//! are the stroboscopic samples `x_j`; the attractor has period `k` (the smallest `k <=
//! max_period`) when `max_j |x_{j+k} - x_j| <= 1e-6 (1 + max_j |x_j|)` over the last half of the
//! samples. Otherwise the largest exponent `lambda` decides: "chaotic" when `lambda >
//! threshold`, "quasi_periodic" when `|lambda| <= threshold` (a torus has a zero largest
//! exponent; the finite-time estimate of a zero exponent is `O(1 / (periods T))`, which
//! `threshold` has to exceed), and "unresolved" when `lambda < -threshold`: a contracting
//! attractor whose period was not seen (not reached within the transient, or longer than
//! `max_period`).
//! Periods are detected in the raw state: a model whose angle drifts by whole turns (a joint
//! that spins) never repeats and is classified by its exponent alone.
//!
//! The grid is a [`Sweep`] of the two parameter axes (parsed by
//! [`crate::overrides::parse_axis`], checked by [`crate::basin::check_axis`]), so a map computed
//! in shards merges with `sleigh merge` byte for byte into the unsharded one, like a basin map.
//! A model is not `Clone`, and each cell needs its own parameter values: the workers take
//! models from a pool filled by a factory (one model per thread, made once).

use crate::basin::{BasinAxis, FAILURES, check_axis, failure_kind};
use crate::forcing;
use crate::progress::Progress;
use crate::sweep::{Axis, Cell, Grid, Sweep, Task};
use sleigh_analysis::integrate::Options;
use sleigh_analysis::lyapunov::{LyapunovError, LyapunovOptions, lyapunov_spectrum};
use sleigh_generated::Model;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Relative distance of stroboscopic samples `k` periods apart below which the attractor is
/// periodic with period `k`.
const PERIOD_TOLERANCE: f64 = 1e-6;

/// The failure words of a regime cell: the integration failures of a basin, then the
/// re-orthonormalisation (tangent vectors beyond floating point within one interval).
pub const TANGENT_FAILURE: (&str, &str) = ("tangent_range", "lost its tangent vectors (use more --subdivisions)");

/// What a regime map computes, as given by a user (checked by [`Regime::new`]).
#[derive(Clone, Debug, PartialEq)]
pub struct RegimeSettings {
    /// The state every cell starts from at `t = 0`.
    pub base: Vec<f64>,
    /// The parameter along the columns of the map.
    pub x: BasinAxis,
    /// The parameter along the rows.
    pub y: BasinAxis,
    /// Forcing periods integrated and discarded.
    pub transient: usize,
    /// Forcing periods averaged over (and sampled).
    pub periods: usize,
    /// The longest period of the stroboscopic map looked for.
    pub max_period: usize,
    /// Re-orthonormalisations per forcing period.
    pub subdivisions: usize,
    /// A largest exponent above this, with no period found, is chaos.
    pub threshold: f64,
    /// The forcing-frequency parameter; `None`: the model's declared one.
    pub forcing_param: Option<String>,
    /// Integration steps per interval at most.
    pub max_steps: usize,
}

/// A checked regime map of one model.
#[derive(Clone, Debug)]
pub struct Regime {
    settings: RegimeSettings,
    sweep: Sweep,
    /// Parameter indices of the two axes and of the forcing frequency.
    axes: [usize; 2],
    omega: usize,
}

/// What one cell settled to.
#[derive(Clone, Debug, PartialEq)]
pub enum RegimeCell {
    /// The cell's attractor, classified (see the module doc).
    Settled {
        /// The largest Lyapunov exponent.
        largest: f64,
        /// The period `k` of the stroboscopic map (in forcing periods), if one was found.
        period: Option<usize>,
        /// The regime's word: `periodic`, `chaotic`, `quasi_periodic` or `unresolved`.
        regime: &'static str,
    },
    /// An index into [`FAILURES`], or `FAILURES.len()` for [`TANGENT_FAILURE`].
    Failed(usize),
}

/// A task's share of the map: the shard file's text and the failed cells by reason.
#[derive(Clone, Debug, PartialEq)]
pub struct RegimeShard {
    /// The shard file's contents (header and one row per cell of the task).
    pub text: String,
    /// The number of failed cells, per reason (indexed like [`RegimeCell::Failed`]).
    pub failures: Vec<usize>,
}

fn failure_word(k: usize) -> (&'static str, &'static str) {
    FAILURES.get(k).copied().unwrap_or(TANGENT_FAILURE)
}

impl Regime {
    /// Checks `settings` against `model` at its current parameters: the axes name parameters,
    /// the forcing frequency is one of neither axis, the counts are positive.
    pub fn new(model: &dyn Model, settings: RegimeSettings, naming: fn(&str) -> String) -> Result<Self, String> {
        let info = model.info();
        if settings.base.len() != info.dim() || settings.base.iter().any(|v| !v.is_finite()) {
            return Err(format!(
                "{}: give {} finite values ({}), got {:?}",
                naming("state"),
                info.dim(),
                info.state_names.join(", "),
                settings.base
            ));
        }
        check_axis(&settings.x, &naming("x")).map_err(|e| e.to_string())?;
        check_axis(&settings.y, &naming("y")).map_err(|e| e.to_string())?;
        let index = |a: &BasinAxis, flag: &str| {
            info.parameter_index(&a.state).ok_or_else(|| {
                format!(
                    "{}: `{}` is not a parameter of `{}` ({})",
                    naming(flag),
                    a.state,
                    info.name,
                    info.parameter_names.join(", ")
                )
            })
        };
        let axes = [index(&settings.x, "x")?, index(&settings.y, "y")?];
        if axes[0] == axes[1] {
            return Err(format!("{} and {} name the same parameter", naming("x"), naming("y")));
        }
        let forcing = forcing::forcing_param(model, settings.forcing_param.as_deref(), &naming("forcing_param"))
            .map_err(|e| e.to_string())?;
        let omega = info.parameter_index(&forcing).ok_or_else(|| {
            format!(
                "model `{}` has no forcing-frequency parameter `{forcing}`; a regime map samples the stroboscopic map of a periodically forced model (name its frequency with {})",
                info.name,
                naming("forcing_param")
            )
        })?;
        for (count, name) in [
            (settings.periods, "periods"),
            (settings.max_period, "max_period"),
            (settings.subdivisions, "subdivisions"),
            (settings.max_steps, "max_steps"),
        ] {
            if count == 0 {
                return Err(format!("{}: must be at least 1", naming(name)));
            }
        }
        if settings.max_period * 2 > settings.periods {
            return Err(format!(
                "{}: {} periods cannot show a period of {} twice over their last half; average over at least {} periods",
                naming("periods"),
                settings.periods,
                settings.max_period,
                4 * settings.max_period
            ));
        }
        if !(settings.threshold.is_finite() && settings.threshold >= 0.0) {
            return Err(format!(
                "{}: {} must be a finite non-negative number",
                naming("threshold"),
                settings.threshold
            ));
        }
        let grid = Grid::product(vec![
            Axis::linspace(&settings.x.state, settings.x.lo, settings.x.hi, settings.x.n),
            Axis::linspace(&settings.y.state, settings.y.lo, settings.y.hi, settings.y.n),
        ])
        .map_err(|e| e.to_string())?;
        let identity = format!(
            "regime {} params={:?} base={:?} transient={} periods={} max_period={} subdivisions={} threshold={:?} forcing={forcing} max_steps={}",
            info.name,
            model.params(),
            settings.base,
            settings.transient,
            settings.periods,
            settings.max_period,
            settings.subdivisions,
            settings.threshold,
            settings.max_steps
        );
        let columns = ["largest_exponent", "period", "regime", "failure"]
            .map(String::from)
            .to_vec();
        let sweep = Sweep::new(identity, grid, columns).map_err(|e| e.to_string())?;
        Ok(Regime {
            settings,
            sweep,
            axes,
            omega,
        })
    }

    /// The cell of the grid point `p` for `model`, whose parameters it sets.
    pub fn cell(&self, model: &mut dyn Model, p: &[f64]) -> RegimeCell {
        let s = &self.settings;
        let mut params = model.params().to_vec();
        params[self.axes[0]] = p[0];
        params[self.axes[1]] = p[1];
        model.set_params(&params);
        let omega = params[self.omega];
        if !(omega.is_finite() && omega > 0.0) {
            return RegimeCell::Failed(FAILURES.len() - 1);
        }
        let period = std::f64::consts::TAU / omega;
        let options = LyapunovOptions {
            transient: s.transient as f64 * period,
            interval: period / s.subdivisions as f64,
            t_end: (s.transient + s.periods) as f64 * period,
            integration: Options {
                max_steps: s.max_steps,
                ..Options::with_tol(1e-9, 1e-11)
            },
        };
        match lyapunov_spectrum(&*model, &s.base, &options) {
            Ok(spectrum) => {
                let samples: Vec<&[f64]> = spectrum
                    .running
                    .iter()
                    .skip(s.subdivisions - 1)
                    .step_by(s.subdivisions)
                    .map(|e| &e.state[..])
                    .collect();
                let largest = spectrum.exponents[0];
                let period = stroboscopic_period(&samples, s.max_period);
                let regime = match period {
                    Some(_) => "periodic",
                    None if largest > s.threshold => "chaotic",
                    None if largest >= -s.threshold => "quasi_periodic",
                    None => "unresolved",
                };
                RegimeCell::Settled {
                    largest,
                    period,
                    regime,
                }
            }
            Err(LyapunovError::Integration { error, .. }) => RegimeCell::Failed(failure_kind(&error)),
            Err(LyapunovError::Orthonormalisation { .. }) => RegimeCell::Failed(FAILURES.len()),
            Err(LyapunovError::InvalidInput { .. }) => RegimeCell::Failed(FAILURES.len() - 1),
        }
    }

    /// Task `task`'s share of the map on `threads` threads (0: all cores), each with a model
    /// from `make` (called once per thread that needs one).
    pub fn shard<'m>(
        &self,
        make: &(dyn Fn() -> Box<dyn Model + 'm> + Sync),
        task: Task,
        threads: usize,
        quiet: bool,
    ) -> Result<RegimeShard, String> {
        let failures: Vec<AtomicUsize> = (0..=FAILURES.len()).map(|_| AtomicUsize::new(0)).collect();
        let share = crate::sweep::shard(self.sweep.grid.len(), task.id, task.count).map_err(|e| e.to_string())?;
        let progress = Progress::stderr("regime", Some(share.len()), quiet);
        let pool: Mutex<Vec<Box<dyn Model + 'm>>> = Mutex::new(Vec::new());
        let classify = |p: &[f64]| -> Vec<Cell> {
            let taken = pool.lock().ok().and_then(|mut free| free.pop());
            let mut model = taken.unwrap_or_else(make);
            let cell = self.cell(&mut *model, p);
            if let Ok(mut free) = pool.lock() {
                free.push(model);
            }
            match cell {
                RegimeCell::Settled {
                    largest,
                    period,
                    regime,
                } => {
                    progress.tick();
                    vec![
                        Cell::Float(largest),
                        period.map_or(Cell::Text(String::new()), |k| Cell::Int(k as i64)),
                        Cell::Text(regime.into()),
                        Cell::Text(String::new()),
                    ]
                }
                RegimeCell::Failed(k) => {
                    progress.tick_failed();
                    failures[k].fetch_add(1, Ordering::Relaxed);
                    vec![
                        Cell::Float(f64::NAN),
                        Cell::Text(String::new()),
                        Cell::Text("failed".into()),
                        Cell::Text(failure_word(k).0.into()),
                    ]
                }
            }
        };
        let text = self.sweep.run(task, threads, classify).map_err(|e| e.to_string())?;
        Ok(RegimeShard {
            text,
            failures: failures.iter().map(|c| c.load(Ordering::Relaxed)).collect(),
        })
    }
}

impl RegimeShard {
    /// A warning counting the failed cells by reason, if any failed.
    pub fn warning(&self) -> Option<String> {
        let failed: usize = self.failures.iter().sum();
        let reasons: Vec<String> = (0..self.failures.len())
            .filter(|&k| self.failures[k] > 0)
            .map(|k| format!("{} {} ({})", self.failures[k], failure_word(k).1, failure_word(k).0))
            .collect();
        (failed > 0).then(|| {
            format!(
                "warning: {failed} of the task's cells failed: {}; their regime is `failed` and the failure column says why",
                reasons.join(", ")
            )
        })
    }
}

/// The smallest `k <= max_period` with `x_{j+k} = x_j` (to a relative `1e-6`) over the last
/// half of the samples.
pub fn stroboscopic_period(samples: &[&[f64]], max_period: usize) -> Option<usize> {
    let tail = &samples[samples.len() / 2..];
    let scale = 1.0 + tail.iter().flat_map(|x| x.iter()).fold(0.0, |m: f64, v| m.max(v.abs()));
    (1..=max_period).find(|&k| {
        tail.len() > k
            && tail.windows(k + 1).all(|w| {
                let d = w[0].iter().zip(w[k]).fold(0.0, |m: f64, (a, b)| m.max((a - b).abs()));
                d <= PERIOD_TOLERANCE * scale
            })
    })
}

#[cfg(test)]
mod tests {
    use super::stroboscopic_period;

    #[test]
    fn period_of_samples() {
        let cycle = |k: usize, n: usize| -> Vec<Vec<f64>> { (0..n).map(|j| vec![(j % k) as f64, 1.0]).collect() };
        for k in 1..=4 {
            let s = cycle(k, 40);
            let refs: Vec<&[f64]> = s.iter().map(|v| &v[..]).collect();
            assert_eq!(stroboscopic_period(&refs, 8), Some(k));
            // A period longer than the ones looked for is none of them.
            assert_eq!(stroboscopic_period(&refs, k - 1), None);
        }
        let drifting: Vec<Vec<f64>> = (0..40).map(|j| vec![j as f64 * 1e-3]).collect();
        let refs: Vec<&[f64]> = drifting.iter().map(|v| &v[..]).collect();
        assert_eq!(stroboscopic_period(&refs, 8), None);
    }
}

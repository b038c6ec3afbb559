//! What an orbit looks like: energy range, time averages, turning rate, gait class, and the
//! path of the contact point.
//!
//! The orbit is sampled at `N` equally spaced times over its return time `K T` (dense output of
//! one integration of the state with its group coordinates, [`super::path`]):
//!
//! - time averages: `(1/N) sum_k xi(t_k)`, the trapezoidal rule of a periodic function, which
//!   converges faster than any power of `1/N` (spectrally) for a smooth orbit;
//! - energy range: the extreme samples of `E(xi(t_k))`, each refined by the vertex of the
//!   parabola through it and its two neighbours (error `O(h^3)` instead of `O(h^2)`);
//! - turning rate: the time average of the state component named `w1` when the model has one
//!   (the sleigh's heading rate), otherwise of the rate of the group coordinate named `theta`,
//!   otherwise of the first group coordinate's rate (its change over the period over the
//!   period);
//! - heading change per return time `dtheta = turning rate x K T`, and the gait class: straight
//!   on average when `|dtheta| <= straight_tol` (default `1e-6` rad: the heading returns to itself
//!   after every period, so the averaged path is a straight line), turning otherwise; a turning
//!   gait's mean radius is `mean speed / |turning rate|`, with the mean speed of the contact
//!   point `(px, py)` (path length over the period, from the samples);
//! - the path of the contact point over any number of periods ([`orbit_path`]).

use super::error::OrbitError;
use super::path::{Path, reconstruct_path};
use super::shooting::Orbit;
use crate::integrate::Options;
use sleigh_generated::Model;

/// Settings of [`summarize`].
#[derive(Clone, Debug, PartialEq)]
pub struct SummaryOptions {
    /// Samples per return time.
    pub samples: usize,
    /// Heading change per return time below which the gait is straight (rad).
    pub straight_tol: f64,
    pub integration: Options,
}

impl Default for SummaryOptions {
    fn default() -> Self {
        SummaryOptions {
            samples: 256,
            straight_tol: 1e-6,
            integration: Options::with_tol(1e-12, 1e-12),
        }
    }
}

/// Straight on average, or turning.
#[derive(Clone, Debug, PartialEq)]
pub enum Gait {
    Straight,
    Turning {
        /// `mean speed / |turning rate|`, when the model has outputs `px`, `py`.
        radius: Option<f64>,
    },
}

/// The summary of an orbit.
#[derive(Clone, Debug, PartialEq)]
pub struct OrbitSummary {
    /// `[min, max]` of the energy over the orbit.
    pub energy_range: [f64; 2],
    /// Time average of each state component.
    pub mean: Vec<f64>,
    /// Mean turning rate (see the module doc for its source).
    pub turning_rate: f64,
    /// What the turning rate is the mean of: `"w1"`, or a group coordinate's name, or empty
    /// when the model has neither.
    pub turning_source: String,
    /// Heading change per return time.
    pub heading_change: f64,
    /// Mean speed of the contact point `(px, py)`, if the model has these outputs.
    pub mean_speed: Option<f64>,
    pub gait: Gait,
    pub samples: usize,
}

/// Samples over one return time (`samples + 1` points, both ends).
fn sample_orbit<M: Model + ?Sized>(model: &M, orbit: &Orbit, options: &SummaryOptions) -> Result<Path, OrbitError> {
    orbit_path(model, orbit, 1, options.samples, &options.integration)
}

/// The extreme of `values` (periodic samples) refined by a parabola through its neighbours.
fn refined_extreme(values: &[f64], max: bool) -> f64 {
    let n = values.len();
    let pick = |a: f64, b: f64| if max { a > b } else { a < b };
    let mut k = 0;
    for (i, &v) in values.iter().enumerate() {
        if pick(v, values[k]) {
            k = i;
        }
    }
    let v0 = values[k];
    if n < 3 {
        return v0;
    }
    let (vm, vp) = (values[(k + n - 1) % n], values[(k + 1) % n]);
    let curvature = vm - 2.0 * v0 + vp;
    if curvature == 0.0 || !curvature.is_finite() {
        return v0;
    }
    // Vertex of the parabola through (-1, vm), (0, v0), (1, vp).
    let s = 0.5 * (vm - vp) / curvature;
    if s.abs() > 1.0 {
        return v0;
    }
    let vertex = v0 - 0.25 * (vm - vp) * s;
    if pick(vertex, v0) { vertex } else { v0 }
}

/// Summarize a converged orbit of `model` (with the parameters it was computed at).
pub fn summarize<M: Model + ?Sized>(
    model: &M,
    orbit: &Orbit,
    options: &SummaryOptions,
) -> Result<OrbitSummary, OrbitError> {
    if options.samples < 3 {
        return Err(OrbitError::invalid("an orbit summary needs at least 3 samples"));
    }
    let path = sample_orbit(model, orbit, options)?;
    let n = model.dim();
    let count = options.samples;
    if path.state.len() != count + 1 {
        return Err(OrbitError::invalid(
            "internal: the orbit sampling returned too few points",
        ));
    }
    // The last sample repeats the first (periodic): drop it.
    let states = &path.state[..count];
    let mut mean = vec![0.0; n];
    for s in states {
        for (m, v) in mean.iter_mut().zip(s) {
            *m += v;
        }
    }
    for m in &mut mean {
        *m /= count as f64;
    }
    let energy: Vec<f64> = states.iter().map(|s| model.energy(s)).collect();
    let energy_range = [refined_extreme(&energy, false), refined_extreme(&energy, true)];

    let info = model.info();
    let (turning_rate, turning_source) = if let Some(i) = info.state_index("w1") {
        (mean[i], "w1".to_string())
    } else {
        let g = info
            .group_names
            .iter()
            .position(|s| s == "theta")
            .or(if info.group_names.is_empty() { None } else { Some(0) });
        match g {
            Some(g) => {
                let first = path.group.first().map_or(0.0, |v| v[g]);
                let last = path.group.last().map_or(0.0, |v| v[g]);
                ((last - first) / orbit.period, info.group_names[g].clone())
            }
            None => (0.0, String::new()),
        }
    };
    let heading_change = turning_rate * orbit.period;
    let mean_speed = path.contact_point().map(|p| {
        let length: f64 = p.windows(2).map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1])).sum();
        length / orbit.period
    });
    let gait = if heading_change.abs() <= options.straight_tol {
        Gait::Straight
    } else {
        Gait::Turning {
            radius: mean_speed.map(|v| v / turning_rate.abs()),
        }
    };
    Ok(OrbitSummary {
        energy_range,
        mean,
        turning_rate,
        turning_source,
        heading_change,
        mean_speed,
        gait,
        samples: count,
    })
}

/// The path (state, group coordinates, outputs) along `orbit` over `periods` return times from
/// the group origin, with `samples_per_period` samples per return time.
pub fn orbit_path<M: Model + ?Sized>(
    model: &M,
    orbit: &Orbit,
    periods: usize,
    samples_per_period: usize,
    integration: &Options,
) -> Result<Path, OrbitError> {
    if periods == 0 || samples_per_period == 0 {
        return Err(OrbitError::invalid("a path needs at least one period and one sample"));
    }
    let ng = model.info().group_names.len();
    reconstruct_path(
        model,
        &orbit.state0,
        &vec![0.0; ng],
        orbit.t0,
        orbit.period * periods as f64,
        periods.saturating_mul(samples_per_period),
        integration,
    )
}

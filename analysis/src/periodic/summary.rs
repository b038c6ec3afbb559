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
//! - turning rate, from the model's locomotion roles ([`Locomotion`], the spec's
//!   `[locomotion]`): the time average of the heading-rate state component when there is one,
//!   otherwise the change of the heading (a group coordinate) over the return time, per return
//!   time; none for a model with neither role (an oscillator does not turn);
//! - heading change per return time `dtheta = turning rate x K T`, and the gait class: straight
//!   on average when `|dtheta| <= straight_tol` (default `1e-6` rad: the heading returns to itself
//!   after every period, so the averaged path is a straight line), turning otherwise; a turning
//!   gait's mean radius is `mean speed / |turning rate|`, with the mean speed of the point whose
//!   position in the plane the roles name (path length over the period, from the samples);
//! - the gait observables per return time: displacement, turning radius, forward speed, input
//!   power, output averages ([`super::observables`]);
//! - the path of that point over any number of periods ([`orbit_path`]).
//!
//! No name means anything by itself: a state called `w1` is the heading rate only if the roles
//! say so (in a three-link sleigh `w1` is a joint rate).

use super::branch::{OrbitBranch, OrbitBranchPoint};
use super::error::OrbitError;
use super::observables::{GaitObservables, gait_observables};
use super::options::OrbitOptions;
use super::path::{Path, reconstruct_path};
use super::shooting::Orbit;
use super::stroboscopic::Stroboscopic;
use crate::integrate::Options;
use sleigh_generated::{Locomotion, Model, ModelInfo};

/// Settings of [`summarize`].
#[derive(Clone, Debug, PartialEq)]
pub struct SummaryOptions {
    /// Samples per return time.
    pub samples: usize,
    /// Heading change per return time below which the gait is straight (rad).
    pub straight_tol: f64,
    /// Integration settings of the sampled run over the return time.
    pub integration: Options,
    /// The roles to read the heading and the position from; `None` (the default) takes the
    /// model's ([`ModelInfo::locomotion`]).
    pub locomotion: Option<Locomotion>,
}

impl Default for SummaryOptions {
    fn default() -> Self {
        SummaryOptions {
            samples: 256,
            straight_tol: 1e-6,
            integration: Options::with_tol(1e-12, 1e-12),
            locomotion: None,
        }
    }
}

/// Straight on average, or turning.
#[derive(Clone, Debug, PartialEq)]
pub enum Gait {
    /// `|heading change| <= straight_tol` per return time: no net turning.
    Straight,
    /// `|heading change| > straight_tol` per return time.
    Turning {
        /// `mean speed / |turning rate|`, when the roles name a position.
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
    /// Mean turning rate (see the module doc for its source), when the roles name a heading
    /// rate or a heading.
    pub turning_rate: Option<f64>,
    /// What the turning rate is the mean of: the heading-rate state component, or the heading.
    pub turning_source: Option<String>,
    /// Heading change per return time.
    pub heading_change: Option<f64>,
    /// Mean speed of the point the roles name as the position, if they name one.
    pub mean_speed: Option<f64>,
    /// The gait class, when there is a turning rate.
    pub gait: Option<Gait>,
    /// Displacement, turning radius, input power and output averages per return time.
    pub observables: GaitObservables,
    /// Samples per return time used.
    pub samples: usize,
}

/// The roles as indices: the heading-rate state component, the heading group coordinate.
struct Roles {
    heading_rate: Option<usize>,
    heading: Option<usize>,
}

/// Looks up every role of `roles` in `info`; a name the model does not have is an error, not
/// a missing number.
fn resolve_roles(info: &ModelInfo, roles: &Locomotion) -> Result<Roles, OrbitError> {
    let find = |name: Option<&str>, index: fn(&ModelInfo, &str) -> Option<usize>, role: &str, what: &str| {
        name.map(|n| {
            index(info, n).ok_or_else(|| {
                OrbitError::invalid(format!(
                    "the locomotion role {role} `{n}` is not {what} of model `{}`",
                    info.name
                ))
            })
        })
        .transpose()
    };
    let heading_rate = find(
        roles.heading_rate.as_deref(),
        ModelInfo::state_index,
        "heading_rate",
        "a state component",
    )?;
    let heading = find(
        roles.heading.as_deref(),
        ModelInfo::group_index,
        "heading",
        "a group coordinate",
    )?;
    for name in roles.position.iter().flatten() {
        find(Some(name), ModelInfo::output_index, "position", "an output")?;
    }
    Ok(Roles { heading_rate, heading })
}

/// The extreme of `values` (periodic samples) refined by a parabola through its neighbours.
fn refined_extreme(values: &[f64], max: bool) -> f64 {
    refined_peak(values, max).1
}

/// The extreme of `values` (periodic samples) refined by the vertex of the parabola through
/// the extreme sample and its neighbours: `(where, value)`, `where` in samples (fractional,
/// in `[0, n)`).
pub(super) fn refined_peak(values: &[f64], max: bool) -> (f64, f64) {
    let n = values.len();
    let pick = |a: f64, b: f64| if max { a > b } else { a < b };
    let mut k = 0;
    for (i, &v) in values.iter().enumerate() {
        if pick(v, values[k]) {
            k = i;
        }
    }
    let v0 = values[k];
    let at_sample = (k as f64, v0);
    if n < 3 {
        return at_sample;
    }
    let (vm, vp) = (values[(k + n - 1) % n], values[(k + 1) % n]);
    let curvature = vm - 2.0 * v0 + vp;
    if curvature == 0.0 || !curvature.is_finite() {
        return at_sample;
    }
    // Vertex of the parabola through (-1, vm), (0, v0), (1, vp).
    let s = 0.5 * (vm - vp) / curvature;
    if s.abs() > 1.0 {
        return at_sample;
    }
    let vertex = v0 - 0.25 * (vm - vp) * s;
    if pick(vertex, v0) {
        ((k as f64 + s).rem_euclid(n as f64), vertex)
    } else {
        at_sample
    }
}

/// Summarize a converged orbit of `model` (with the parameters it was computed at).
pub fn summarize<M: Model + ?Sized>(
    model: &M,
    orbit: &Orbit,
    options: &SummaryOptions,
) -> Result<OrbitSummary, OrbitError> {
    summarize_state(model, &orbit.state0, orbit.t0, orbit.period, options)
}

/// Summarize every point of `branch` (computed with `orbit`'s settings), each at its own
/// parameter value; `model` is left with its parameters as they were on entry.
pub fn summarize_branch<M: Model + ?Sized>(
    model: &mut M,
    branch: &OrbitBranch,
    orbit: &OrbitOptions,
    options: &SummaryOptions,
) -> Result<Vec<OrbitSummary>, OrbitError> {
    summarize_branch_with_spare(model, None, branch, orbit, options)
}

/// [`summarize_branch`], on two threads when `spare` (a copy of `model` with the same
/// parameters) is given: every other point is summarized on it. Every summary is a
/// function of its point alone, so the result does not depend on the split; `spare` too is
/// left with its parameters as they were on entry.
pub fn summarize_branch_with_spare<M: Model + ?Sized>(
    model: &mut M,
    spare: Option<&mut M>,
    branch: &OrbitBranch,
    orbit: &OrbitOptions,
    options: &SummaryOptions,
) -> Result<Vec<OrbitSummary>, OrbitError> {
    let map = Stroboscopic::new(&*model, &orbit.clone().with_periods(branch.periods))?;
    // The summaries of `points` in order, up to the first failure.
    let summarize_points = |model: &mut M, points: &[&OrbitBranchPoint]| {
        let saved = model.params().to_vec();
        let mut out = Vec::with_capacity(points.len());
        for p in points {
            model.set_param(branch.param_index, p.param);
            let summary = map
                .return_time(&*model)
                .and_then(|period| summarize_state(&*model, &p.state0, map.t0(), period, options));
            let failed = summary.is_err();
            out.push(summary);
            if failed {
                break;
            }
        }
        model.set_params(&saved);
        out
    };
    let Some(spare) = spare else {
        return summarize_points(model, &branch.points.iter().collect::<Vec<_>>())
            .into_iter()
            .collect();
    };
    // Every other point on each thread: neighbours cost about the same, halves of a branch
    // need not.
    let every_other = |first: usize| branch.points.iter().skip(first).step_by(2).collect::<Vec<_>>();
    let (even, odd) = (every_other(0), every_other(1));
    let (even, odd) = std::thread::scope(|scope| {
        let other = scope.spawn(|| summarize_points(spare, &odd));
        let mine = summarize_points(model, &even);
        (mine, other.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
    });
    // Merged in the order of the points, the first failure is the one a single thread meets:
    // each thread has every summary before its own first failure.
    let (mut even, mut odd) = (even.into_iter(), odd.into_iter());
    (0..branch.points.len())
        .map(|i| {
            if i % 2 == 0 { even.next() } else { odd.next() }
                .unwrap_or_else(|| Err(OrbitError::invalid("internal: a summary is missing")))
        })
        .collect()
}

/// The summary of the orbit through `state0` at the section time `t0` with return time
/// `period`.
pub fn summarize_state<M: Model + ?Sized>(
    model: &M,
    state0: &[f64],
    t0: f64,
    period: f64,
    options: &SummaryOptions,
) -> Result<OrbitSummary, OrbitError> {
    if options.samples < 3 {
        return Err(OrbitError::invalid("an orbit summary needs at least 3 samples"));
    }
    let info = model.info();
    let locomotion = options.locomotion.as_ref().unwrap_or(&info.locomotion);
    let roles = resolve_roles(info, locomotion)?;
    let ng = info.group_names.len();
    let path = reconstruct_path(
        model,
        state0,
        &vec![0.0; ng],
        t0,
        period,
        options.samples,
        &options.integration,
    )?;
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

    let turning = match (roles.heading_rate, roles.heading) {
        (Some(i), _) => Some((mean[i], info.state_names[i].clone())),
        (None, Some(g)) => {
            let first = path.group.first().map_or(0.0, |v| v[g]);
            let last = path.group.last().map_or(0.0, |v| v[g]);
            Some(((last - first) / period, info.group_names[g].clone()))
        }
        (None, None) => None,
    };
    let (turning_rate, turning_source) = turning.unzip();
    let heading_change = turning_rate.map(|w| w * period);
    let observables = gait_observables(model, &path, period, locomotion, heading_change, options.straight_tol);
    let mean_speed = observables.mean_speed;
    let gait = turning_rate.zip(heading_change).map(|(rate, change)| {
        if change.abs() <= options.straight_tol {
            Gait::Straight
        } else {
            Gait::Turning {
                radius: mean_speed.map(|v| v / rate.abs()),
            }
        }
    });
    Ok(OrbitSummary {
        energy_range,
        mean,
        turning_rate,
        turning_source,
        heading_change,
        mean_speed,
        gait,
        observables,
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

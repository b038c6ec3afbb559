//! User zeros (AUTO's `UZ`): where an observable of the orbits of a branch takes a value the
//! user chose.
//!
//! An observable `phi(x, p)` of the orbit through `x` at the parameters `p` is one of: the
//! continued parameter, a state component of the section state, a gait observable per return
//! time ([`super::observables`]: mean or forward speed, net displacement, heading change,
//! turning radius, mean input power, cost of transport), the period mean of a declared output,
//! the largest `|lambda_j|` of a constraint over the period, or the friction utilisation
//! `max_j max_t |lambda_j(t)| / (mu N)`, which is 1 where the gait starts to slip on a contact
//! of friction coefficient `mu` under the normal load `N`. A test `phi - v` is continuous along
//! a branch wherever the observable is defined (a turning radius is not, on a straight gait:
//! there the test has no value and no sign change is seen).
//!
//! Detection and location, as for the multiplier tests of [`super::branch`]: a sign change of
//! `phi - v` between consecutive orbits of the branch is a zero in that step; it is located on
//! the pseudo-arclength of the step by the Illinois method, every trial orbit corrected onto
//! the branch at the tight tolerances of the special points before the observable is evaluated
//! on it ([`super::locate`]). The branch keeps no tangents, so the arclength hyperplanes are
//! normal to the chord of the step, which the branch crosses once: the continuation bounds the
//! angle between consecutive tangents (`max_tangent_angle`, 0.5 rad).
//!
//! Reference: E. J. Doedel et al., AUTO-07p manual (2007), user-defined functions `UZR`.

use super::bifurcation::OrbitSpecialKind;
use super::branch::{OrbitBranch, OrbitContinuationOptions, OrbitSpecialPoint, crosses};
use super::error::OrbitError;
use super::locate::locate_zero_on_arclength;
use super::problem::OrbitProblem;
use super::summary::{OrbitSummary, SummaryOptions, summarize_state};
use sleigh_generated::{Model, ModelInfo};

/// The gait observables by name, as `orbit --json` reports them.
pub const GAIT_OBSERVABLES: [&str; 7] = [
    "mean_speed",
    "forward_speed",
    "net_displacement",
    "heading_change",
    "turning_radius",
    "mean_input_power",
    "cost_of_transport",
];

/// What a user zero measures on an orbit.
#[derive(Clone, Debug, PartialEq)]
pub enum Observable {
    /// The continued parameter (of a curve in two parameters: the first).
    Param,
    /// A component of the section state.
    State(usize),
    /// The gait observable `GAIT_OBSERVABLES[i]`; the cost of transport at `weight`.
    Gait {
        /// Index in [`GAIT_OBSERVABLES`].
        index: usize,
        /// The weight of the cost of transport.
        weight: f64,
    },
    /// The period mean of an output.
    OutputMean(usize),
    /// The largest `|lambda|` of a constraint over the period.
    ConstraintForceMax(usize),
    /// `max_j max_t |lambda_j| / limit`, `limit = mu N`.
    FrictionUtilisation {
        /// The friction limit `mu N`.
        limit: f64,
    },
}

/// A user's test: where `observable` equals `value`.
#[derive(Clone, Debug, PartialEq)]
pub struct UserZero {
    /// The name the user gave (`mean_speed`, `output_means.x`, ...).
    pub name: String,
    /// The value looked for.
    pub value: f64,
    /// What is measured.
    pub observable: Observable,
}

impl Observable {
    /// Every name [`Observable::by_name`] accepts on a model described by `info` (the friction
    /// utilisation only when a friction limit is given).
    pub fn names(info: &ModelInfo, friction: bool) -> Vec<String> {
        let mut names = vec!["param".to_string()];
        names.extend(info.state_names.iter().cloned());
        names.extend(GAIT_OBSERVABLES.iter().map(|s| s.to_string()));
        names.extend(info.output_names.iter().map(|o| format!("output_means.{o}")));
        names.extend(
            info.constraint_names
                .iter()
                .map(|c| format!("constraint_force_max.{c}")),
        );
        if friction {
            names.push("friction_utilisation".into());
        }
        names
    }

    /// The observable called `name` on a model described by `info`, with the weight of the cost
    /// of transport and the friction limit `mu N` (if one was given); the error lists the
    /// names there are.
    pub fn by_name(info: &ModelInfo, name: &str, weight: f64, friction_limit: Option<f64>) -> Result<Self, String> {
        let index_in = |list: &[String], prefix: &str| {
            name.strip_prefix(prefix)
                .and_then(|rest| list.iter().position(|n| n == rest))
        };
        let found = if name == "param" {
            Some(Observable::Param)
        } else if let Some(i) = info.state_index(name) {
            Some(Observable::State(i))
        } else if let Some(index) = GAIT_OBSERVABLES.iter().position(|g| *g == name) {
            Some(Observable::Gait { index, weight })
        } else if let Some(i) = index_in(&info.output_names, "output_means.") {
            Some(Observable::OutputMean(i))
        } else if let Some(i) = index_in(&info.constraint_names, "constraint_force_max.") {
            Some(Observable::ConstraintForceMax(i))
        } else if name == "friction_utilisation" && !info.constraint_names.is_empty() {
            friction_limit.map(|limit| Observable::FrictionUtilisation { limit })
        } else {
            None
        };
        found.ok_or_else(|| {
            let friction = if name == "friction_utilisation" {
                if info.constraint_names.is_empty() {
                    format!(" (`{}` has no constraints, hence no friction utilisation)", info.name)
                } else {
                    " (it needs --friction MU and --normal-load N)".into()
                }
            } else {
                String::new()
            };
            format!(
                "`{name}` is not an observable of `{}`{friction}; the observables are: {}",
                info.name,
                Observable::names(info, friction_limit.is_some() && !info.constraint_names.is_empty()).join(", ")
            )
        })
    }

    /// Whether the value needs the orbit's summary (an integration over the period).
    pub fn needs_summary(&self) -> bool {
        !matches!(self, Observable::Param | Observable::State(_))
    }

    /// The value on the orbit `y = (x, p)` with its summary (`None`: needed but not given, or
    /// the observable is not defined on this orbit).
    pub fn pick(&self, y: &[f64], summary: Option<&OrbitSummary>) -> Option<f64> {
        let n = y.len() - 1;
        let o = summary.map(|s| &s.observables);
        match self {
            Observable::Param => Some(y[n]),
            Observable::State(i) => Some(y[*i]),
            Observable::Gait { index, weight } => {
                let o = o?;
                match *index {
                    0 => o.mean_speed,
                    1 => o.forward_speed,
                    2 => o.net_displacement,
                    3 => o.heading_change,
                    4 => o.turning_radius,
                    5 => Some(o.mean_input_power),
                    _ => o.cost_of_transport(*weight),
                }
            }
            Observable::OutputMean(i) => o?.output_means.get(*i).copied(),
            Observable::ConstraintForceMax(i) => o?.constraint_force_max.get(*i).map(|p| p.max_abs),
            Observable::FrictionUtilisation { limit } => o?
                .constraint_force_max
                .iter()
                .map(|p| p.max_abs / limit)
                .reduce(f64::max),
        }
    }

    /// The value on the orbit through `y = (x, p)` of `model` (at its current parameters, those
    /// of the orbit) with section time `t0` and return time `period`; NaN where it is not
    /// defined.
    pub fn evaluate<M: Model + ?Sized>(
        &self,
        model: &M,
        y: &[f64],
        t0: f64,
        period: f64,
        summary: &SummaryOptions,
    ) -> Result<f64, OrbitError> {
        let s = if self.needs_summary() {
            Some(summarize_state(model, &y[..y.len() - 1], t0, period, summary)?)
        } else {
            None
        };
        Ok(self.pick(y, s.as_ref()).unwrap_or(f64::NAN))
    }
}

/// `NAME=VALUE` (the command line's `--zero`, `spelled`) as a user zero on a model described
/// by `info` (see [`Observable::by_name`]).
pub fn parse_zero(
    info: &ModelInfo,
    text: &str,
    weight: f64,
    friction_limit: Option<f64>,
    spelled: &str,
) -> Result<UserZero, String> {
    let Some((name, value)) = text.split_once('=') else {
        return Err(format!(
            "{spelled} {text}: expected NAME=VALUE, e.g. {spelled} mean_speed=0.5"
        ));
    };
    let (name, value) = (name.trim(), value.trim());
    let value: f64 = value
        .parse()
        .ok()
        .filter(|v: &f64| v.is_finite())
        .ok_or_else(|| format!("{spelled} {text}: `{value}` is not a finite number"))?;
    let observable = Observable::by_name(info, name, weight, friction_limit).map_err(|e| format!("{spelled}: {e}"))?;
    Ok(UserZero {
        name: name.into(),
        value,
        observable,
    })
}

/// Detect and locate the zeros of every test of `zeros` on `branch` (computed with `options`),
/// each observable evaluated with the sampling `summary`, and add them to its special points
/// (kind `UZ(i)` for `zeros[i]`, in arclength order). `model` is left with its parameters as
/// they were on entry. Returns how many were added.
pub fn locate_user_zeros<M: Model + ?Sized>(
    model: &mut M,
    branch: &mut OrbitBranch,
    zeros: &[UserZero],
    options: &OrbitContinuationOptions,
    summary: &SummaryOptions,
) -> Result<usize, OrbitError> {
    if zeros.is_empty() || branch.points.len() < 2 {
        return Ok(0);
    }
    let saved = model.params().to_vec();
    let found = scan(model, branch, zeros, options, summary);
    model.set_params(&saved);
    let found = found?;
    let added = found.len();
    branch.special_points.extend(found);
    branch
        .special_points
        .sort_by(|a, b| a.arclength.total_cmp(&b.arclength));
    Ok(added)
}

fn scan<M: Model + ?Sized>(
    model: &mut M,
    branch: &OrbitBranch,
    zeros: &[UserZero],
    options: &OrbitContinuationOptions,
    summary: &SummaryOptions,
) -> Result<Vec<OrbitSpecialPoint>, OrbitError> {
    let k = branch.param_index;
    let mut problem = OrbitProblem::new(model, k, &options.orbit.clone().with_periods(branch.periods))?;
    let point = |i: usize| {
        let p = &branch.points[i];
        let mut y = p.state0.clone();
        y.push(p.param);
        y
    };
    // The tests at every point of the branch, one summary per point.
    let needs_summary = zeros.iter().any(|z| z.observable.needs_summary());
    let mut tests = Vec::with_capacity(branch.points.len());
    for i in 0..branch.points.len() {
        let y = point(i);
        problem.model_mut().set_param(k, y[y.len() - 1]);
        let s = if needs_summary {
            let model = problem.model();
            problem
                .strobe()
                .return_time(model)
                .and_then(|period| summarize_state(model, &y[..y.len() - 1], problem.strobe().t0(), period, summary))
                .ok()
        } else {
            None
        };
        let values: Vec<f64> = zeros
            .iter()
            .map(|z| z.observable.pick(&y, s.as_ref()).map_or(f64::NAN, |v| v - z.value))
            .collect();
        tests.push(values);
    }
    let c = &options.continuation;
    let mut found = Vec::new();
    for i in 0..branch.points.len() - 1 {
        for (j, zero) in zeros.iter().enumerate() {
            let (psi_a, psi_b) = (tests[i][j], tests[i + 1][j]);
            if !crosses(psi_a, psi_b) {
                continue;
            }
            let (a, b) = (point(i), point(i + 1));
            let chord: Vec<f64> = b.iter().zip(&a).map(|(q, p)| q - p).collect();
            let length = chord.iter().map(|d| d * d).sum::<f64>().sqrt();
            let normal: Vec<f64> = chord.iter().map(|d| d / length).collect();
            let test = |problem: &mut OrbitProblem<'_, M>, y: &[f64]| -> Result<f64, String> {
                // The corrector's last evaluation was at `y`: the model is at its parameter.
                problem.eval(y).map_err(|e| e.to_string())?;
                let model = problem.model();
                let period = problem.strobe().return_time(model).map_err(|e| e.to_string())?;
                let v = zero
                    .observable
                    .evaluate(model, y, problem.strobe().t0(), period, summary)
                    .map_err(|e| e.to_string())?;
                Ok(v - zero.value)
            };
            let located = locate_zero_on_arclength(
                &mut problem,
                &a,
                &normal,
                &b,
                (psi_a, psi_b),
                test,
                c.location_tol,
                c.max_location_evaluations,
                &options.location_corrector,
            );
            let fl = problem.floquet_at(&located.y).ok();
            let (sa, sb) = (branch.points[i].arclength, branch.points[i + 1].arclength);
            let n = located.y.len() - 1;
            found.push(OrbitSpecialPoint {
                kind: OrbitSpecialKind::UZ(j),
                param: located.y[n],
                state0: located.y[..n].to_vec(),
                multipliers: fl.as_ref().map(|f| f.multipliers.clone()).unwrap_or_default(),
                stable: fl.as_ref().is_some_and(|f| f.stable),
                arclength: sa + located.fraction * (sb - sa),
                test_value: located.test_value,
                located: located.converged,
                polish_shift: None,
                symmetry_breaking: false,
                note: Some(format!("{} = {}: {}", zero.name, zero.value, located.note)),
            });
        }
    }
    Ok(found)
}

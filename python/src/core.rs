//! Every call into `sleigh-analysis` (and the library's model loading and basin maps) that the
//! Python front makes, in plain Rust: no Python types here. Each function does what the
//! command of the same name does (src/cli/), with the same defaults and the same checks, so its
//! numbers are the command's bit for bit. When the analysis API changes, this file is the one
//! to adapt; the Python names (functions.rs, python/sleigh/) are the contract and stay.

use model_spec::Diagnostic;
use sleigh::basin::{Basin, BasinAxis, BasinError, BasinSettings};
use sleigh::continued::{self, Front};
use sleigh::cycle_start::{CycleFrom, CycleStart, StartError, start_cycle};
use sleigh::equilibrium_curve::{CurveError, CurveSettings, equilibrium_curve};
use sleigh::forcing::{self, ForcingError};
use sleigh::regime::{Regime, RegimeSettings};
use sleigh::report::{self, ContinueBifurcationReport, ContinueOrbitReport, ObservablesReport, OrbitReport};
use sleigh::simulation;
use sleigh::sweep::{self, Task};
use sleigh_analysis::cycle::{
    Cycle, CycleBranch, CycleContinuationOptions, CycleOptions, continue_cycle as analysis_continue_cycle, find_cycle,
};
use sleigh_analysis::equilibria::{
    EquilibriumBranch, EquilibriumError, FamilyOptions, SearchOptions, SearchReport,
    continue_equilibria as analysis_continue_equilibria, continue_equilibrium, find_equilibria, polish_equilibrium,
};
use sleigh_analysis::integrate::{IntegrationError, Integrator, Options};
use sleigh_analysis::lyapunov::{LyapunovError, LyapunovOptions, Spectrum as LyapunovSpectrum, lyapunov_spectrum};
use sleigh_analysis::periodic::{
    CurveKind, CurveOptions, OrbitContinuationOptions, OrbitError, continue_bifurcation as analysis_bifurcation,
    continue_orbit as analysis_continue_orbit, find_orbit as analysis_find_orbit,
};
use sleigh_analysis::reconstruct::Reconstructed;
use sleigh_analysis::steady::{
    BranchOptions, SteadyBranch, SteadyCurve, SteadyError, SteadyOptions, SteadySpecialPoint, SteadyState,
    continue_steady as analysis_continue_steady, find_equilibrium,
};
use sleigh_generated::{Model, Parts};
use std::path::Path;

/// Why a computation failed: bad input (a `ValueError`), a bad spec (`SpecError`), or numbers
/// that failed (`NumericalError`).
#[derive(Debug)]
pub enum Failure {
    Input(String),
    Spec(Diagnostic),
    Numerical(String),
}

impl From<OrbitError> for Failure {
    fn from(e: OrbitError) -> Self {
        match e {
            OrbitError::InvalidInput { .. } | OrbitError::UnknownParameter { .. } => Failure::Input(e.to_string()),
            other => Failure::Numerical(other.to_string()),
        }
    }
}

impl From<EquilibriumError> for Failure {
    fn from(e: EquilibriumError) -> Self {
        match e {
            EquilibriumError::InvalidInput { message } => Failure::Input(format!("equilibria: {message}")),
            other => Failure::Numerical(other.to_string()),
        }
    }
}

impl From<SteadyError> for Failure {
    fn from(e: SteadyError) -> Self {
        match e {
            SteadyError::InvalidInput { .. } | SteadyError::TimeDependent { .. } => Failure::Input(e.to_string()),
            other => Failure::Numerical(other.to_string()),
        }
    }
}

impl From<ForcingError> for Failure {
    fn from(e: ForcingError) -> Self {
        match e {
            ForcingError::Input(m) => Failure::Input(m),
            ForcingError::Numerical(m) => Failure::Numerical(m),
        }
    }
}

impl From<BasinError> for Failure {
    fn from(e: BasinError) -> Self {
        match e {
            BasinError::Input(m) => Failure::Input(m),
            BasinError::Numerical(m) => Failure::Numerical(m),
        }
    }
}

impl From<LyapunovError> for Failure {
    fn from(e: LyapunovError) -> Self {
        match e {
            LyapunovError::InvalidInput { .. } => Failure::Input(e.to_string()),
            other => Failure::Numerical(other.to_string()),
        }
    }
}

impl From<StartError> for Failure {
    fn from(e: StartError) -> Self {
        match e {
            StartError::Steady(e) => e.into(),
            StartError::Cycle(e) => e.into(),
            StartError::Input(m) => Failure::Input(m),
            StartError::Numerical(m) => Failure::Numerical(m),
        }
    }
}

impl From<CurveError> for Failure {
    fn from(e: CurveError) -> Self {
        match e {
            CurveError::Steady(e) => e.into(),
            CurveError::Input(m) => Failure::Input(m),
            CurveError::Numerical(m) => Failure::Numerical(m),
        }
    }
}

/// A setting as spelt in Python: the keyword argument.
pub fn keyword(setting: &str) -> String {
    format!("{setting}=")
}

/// How to make a fresh copy of a loaded model (compiled models by name, specs from the
/// program interpreted once).
#[derive(Clone)]
pub enum Source {
    Compiled(String),
    Interpreted(codegen::Interpreted),
}

impl Source {
    pub fn instance(&self) -> Box<dyn Model> {
        match self {
            // The name was resolved when the source was made.
            Source::Compiled(name) => {
                sleigh::models::by_name(name).unwrap_or_else(|| unreachable!("compiled model {name}"))
            }
            Source::Interpreted(model) => Box::new(model.clone()),
        }
    }
}

/// A compiled model by name, else a spec file by path; a spec's error keeps its location.
pub fn load(name_or_path: &str) -> Result<Source, Failure> {
    if sleigh::models::by_name(name_or_path).is_some() {
        return Ok(Source::Compiled(name_or_path.to_string()));
    }
    let path = Path::new(name_or_path);
    if !path.exists() {
        // The library's message: it lists the compiled models.
        return Err(Failure::Input(
            sleigh::source::load(name_or_path)
                .err()
                .map_or_else(String::new, |e| e.0),
        ));
    }
    let spec = model_spec::Spec::from_path(path).map_err(Failure::Spec)?;
    interpret(&spec)
}

/// A spec given as text (`file` names it in error messages).
pub fn loads(text: &str, file: &str) -> Result<Source, Failure> {
    let spec = model_spec::Spec::parse(file, text).map_err(Failure::Spec)?;
    interpret(&spec)
}

fn interpret(spec: &model_spec::Spec) -> Result<Source, Failure> {
    Ok(Source::Interpreted(codegen::interpret(spec).map_err(Failure::Spec)?))
}

/// Samples of a trajectory: `samples + 1` rows of the state, group coordinates and energy.
#[derive(Default)]
pub struct Trajectory {
    pub t: Vec<f64>,
    /// Row-major, `dim` columns.
    pub states: Vec<f64>,
    /// Row-major, one column per group coordinate.
    pub group: Vec<f64>,
    pub energy: Vec<f64>,
    pub steps: usize,
}

/// `sleigh simulate --csv`: the reduced state and its reconstruction sampled at `samples + 1`
/// evenly spaced times from 0 to `t_end`: the samples, and the failure if the run stopped
/// before the end (the samples are then those up to it).
pub struct Simulation {
    pub x0: Vec<f64>,
    pub group0: Vec<f64>,
    pub t_end: f64,
    pub samples: usize,
    pub rtol: f64,
    pub atol: f64,
    pub max_steps: usize,
    pub conservative: bool,
}

pub fn simulate<M: Model>(mut model: M, s: &Simulation) -> (Trajectory, Option<Failure>) {
    let settings = simulation::Settings {
        t_end: s.t_end,
        samples: s.samples,
        rtol: s.rtol,
        atol: s.atol,
        group0: &s.group0,
    };
    if let Err(m) = simulation::check(model.info(), &settings, Front::Python) {
        return (Trajectory::default(), Some(Failure::Input(m)));
    }
    if s.conservative {
        model.set_parts(Parts::CONSERVATIVE);
    }
    let model = Reconstructed::new(model);
    let n = model.reduced_dim();
    let mut start = s.x0.clone();
    start.extend(&s.group0);
    let opts = Options {
        max_steps: s.max_steps,
        ..Options::with_tol(s.rtol, s.atol)
    };
    let mut out = Trajectory::default();
    let mut integrator = Integrator::for_model(&model);
    let result = integrator.sample_evenly(&model, 0.0, &start, s.t_end, s.samples, &opts, |t, x| {
        out.t.push(t);
        out.states.extend(&x[..n]);
        out.group.extend(&x[n..]);
        out.energy.push(model.energy_at(t, x));
        true
    });
    match result {
        Ok(flow) => {
            out.steps = flow.stats.accepted_steps;
            (out, None)
        }
        Err(e) => {
            let failure = match e {
                IntegrationError::InvalidInput { .. } => Failure::Input(format!("simulate: {e}")),
                _ => Failure::Numerical(format!("simulate {}: {e}", model.inner.info().name)),
            };
            (out, Some(failure))
        }
    }
}

/// `sleigh orbit --weight W`: the report and its observables.
pub fn find_orbit(
    model: &dyn Model,
    guess: &[f64],
    periods: usize,
    forcing_param: Option<&str>,
    weight: &str,
) -> Result<(OrbitReport, ObservablesReport), Failure> {
    let weight = report::weight(model, weight, "weight=").map_err(Failure::Input)?;
    let options = forcing::orbit_options(model, guess, periods, forcing_param, "forcing_param=")?;
    let orbit = analysis_find_orbit(model, guess, &options)?;
    let r = OrbitReport::compute(model, &orbit)?;
    let observables = ObservablesReport::new(model.info(), &r.observables, weight);
    Ok((r, observables))
}

/// The index of the model parameter `param`, whose current value `range` must contain; the
/// messages name the two by `keywords` and end with `hints`.
fn parameter_in_range(
    model: &dyn Model,
    param: &str,
    range: (f64, f64),
    keywords: (&str, &str),
    hints: (&str, &str),
) -> Result<usize, Failure> {
    continued::parameter_in_range(
        model.info(),
        model.params(),
        param,
        range,
        Front::Python,
        keywords,
        hints,
    )
    .map_err(Failure::Input)
}

/// `sleigh continue-orbit`, with the largest Liouville defects of the branch (relative,
/// absolute).
pub struct OrbitBranchResult {
    pub report: ContinueOrbitReport,
    pub max_liouville_defect: f64,
    pub max_liouville_defect_absolute: f64,
}

pub fn continue_orbit(
    model: &mut dyn Model,
    guess: &[f64],
    param: &str,
    range: (f64, f64),
    periods: usize,
    forcing_param: Option<&str>,
) -> Result<OrbitBranchResult, Failure> {
    parameter_in_range(model, param, range, ("param", "range"), ("", ""))?;
    let orbit = forcing::orbit_options(model, guess, periods, forcing_param, "forcing_param=")?;
    let options = OrbitContinuationOptions::default()
        .with_orbit(orbit)
        .with_range(range.0, range.1);
    let branch = analysis_continue_orbit(model, guess, param, &options)?;
    Ok(OrbitBranchResult {
        report: ContinueOrbitReport::new(&branch),
        max_liouville_defect: branch.max_liouville_defect(),
        max_liouville_defect_absolute: branch.max_liouville_defect_absolute(),
    })
}

/// The start of a curve: a special point of a branch in `param`.
pub struct CurveStart<'a> {
    pub kind: &'a str,
    pub param: &'a str,
    pub value: f64,
    pub state0: &'a [f64],
}

/// `sleigh continue-bifurcation` from a special point of a branch; the label of the curve
/// and its report.
#[allow(clippy::too_many_arguments)]
pub fn continue_bifurcation(
    model: &mut dyn Model,
    start: &CurveStart<'_>,
    param2: &str,
    range: (f64, f64),
    range2: (f64, f64),
    periods: usize,
    forcing_param: Option<&str>,
) -> Result<(String, ContinueBifurcationReport), Failure> {
    let kind = match start.kind {
        "LP" => CurveKind::LP,
        "PD" => CurveKind::PD,
        "NS" => CurveKind::NS,
        other => {
            return Err(Failure::Input(format!(
                "a curve starts at an LP, PD or NS point, not at a `{other}` point"
            )));
        }
    };
    if start.param == param2 {
        return Err(Failure::Input(format!(
            "param2: `{param2}` is the branch's parameter; a curve needs two different parameters"
        )));
    }
    parameter_in_range(model, start.param, range, ("param", "range"), ("", ""))?;
    parameter_in_range(model, param2, range2, ("param2", "range2"), ("", ""))?;
    let orbit = forcing::orbit_options(model, start.state0, periods, forcing_param, "forcing_param=")?;
    let options = CurveOptions::default().with_orbit(orbit).with_ranges(range, range2);
    let from = sleigh_analysis::periodic::CurveStart {
        kind,
        param: start.param.to_string(),
        value: start.value,
        state0: start.state0.to_vec(),
    };
    let curve = analysis_bifurcation(model, &from, param2, &options)?;
    Ok((curve.kind.label().to_string(), ContinueBifurcationReport::new(&curve)))
}

/// The search options with every shape variable in `shape_box` (an interval checked by the
/// caller).
fn search_options(model: &dyn Model, shape_box: Option<(f64, f64)>) -> SearchOptions {
    let mut options = SearchOptions::default();
    if let Some((lo, hi)) = shape_box {
        let shapes = model.dim() - model.info().velocity_indices.len();
        options.shape_ranges = vec![(lo, hi); shapes];
    }
    options
}

/// `sleigh equilibria`, with the search box used (`None`: the default `[-pi, pi]`).
pub fn equilibria(model: &mut dyn Model, energy: f64, shape_box: Option<(f64, f64)>) -> Result<SearchReport, Failure> {
    let options = search_options(model, shape_box);
    Ok(find_equilibria(model, energy, &options)?)
}

/// `sleigh continue-equilibria`: every family of the level, or the one through `start`.
pub fn continue_equilibria(
    model: &mut dyn Model,
    energy: f64,
    param: &str,
    range: (f64, f64),
    start: Option<&[f64]>,
    shape_box: Option<(f64, f64)>,
) -> Result<Vec<EquilibriumBranch>, Failure> {
    continued::family_parameter(&*model, energy, param, range, Front::Python, ("param", "range"))
        .map_err(Failure::Input)?;
    let options = FamilyOptions::default().with_range(range.0, range.1);
    Ok(match start {
        Some(guess) => {
            let eq = polish_equilibrium(model, guess, energy, &Default::default(), options.stability_tol)?;
            vec![continue_equilibrium(model, &eq.state, energy, param, &options)?]
        }
        None => {
            let search = search_options(model, shape_box);
            analysis_continue_equilibria(model, energy, param, &search, &options)?
        }
    })
}

/// `sleigh equilibrium`: the equilibrium of the full system near `guess`.
pub fn equilibrium(model: &dyn Model, guess: &[f64]) -> Result<SteadyState, Failure> {
    Ok(find_equilibrium(model, guess, &SteadyOptions::default())?)
}

/// A failure of [`continue_steady`], with the equilibrium the branch was to start from once
/// it is known.
pub type SteadyFailure = (Failure, Option<Box<SteadyState>>);

/// `sleigh continue-equilibria` without `--energy`: the equilibrium near `start` and its branch
/// in `param` over `range`. When the continuation fails, the equilibrium it started from is
/// the partial result.
pub fn continue_steady(
    model: &mut dyn Model,
    start: &[f64],
    param: &str,
    range: (f64, f64),
) -> Result<(SteadyState, SteadyBranch), SteadyFailure> {
    let set_it = format!("; set it with model.with_params({param}=...)");
    let k = parameter_in_range(
        model,
        param,
        range,
        ("param", "range"),
        ("; `energy` needs energy=", &set_it),
    )
    .map_err(|f| (f, None))?;
    let eq = equilibrium(model, start).map_err(|f| (f, None))?;
    match analysis_continue_steady(model, &eq.state, k, range, &BranchOptions::default()) {
        Ok(branch) => Ok((eq, branch)),
        Err(e) => Err((e.into(), Some(Box::new(eq)))),
    }
}

/// `sleigh basin --task-id I --tasks N`: the shard file's text and the warning about failed
/// cells, if any.
#[allow(clippy::too_many_arguments)]
pub fn basin_shard(
    model: &dyn Model,
    base: Vec<f64>,
    x: BasinAxis,
    y: BasinAxis,
    periods: usize,
    observe: Option<&str>,
    threshold: f64,
    forcing_param: Option<&str>,
    max_steps: usize,
    task: (usize, usize),
    threads: usize,
) -> Result<(String, Option<String>), Failure> {
    let settings = BasinSettings {
        base,
        x,
        y,
        periods,
        observe: observe.map(str::to_string),
        threshold,
        forcing_param: forcing_param.map(str::to_string),
        max_steps,
    };
    let basin = Basin::new(model, settings, keyword)?;
    let task = Task::new(task.0, task.1).map_err(|e| Failure::Input(e.to_string()))?;
    // Python callers see no progress line: a notebook's stderr is not the user's terminal.
    let shard = basin.shard(model, task, threads, true)?;
    let warning = shard.warning(keyword, max_steps);
    Ok((shard.text, warning))
}

/// `sleigh merge`, on the shards' texts (named for the messages).
pub fn merge(shards: &[(String, String)]) -> Result<String, Failure> {
    sweep::merge_texts(shards).map_err(|e| Failure::Input(e.to_string()))
}

/// `sleigh cycle`.
pub fn cycle(model: &dyn Model, guess: &[f64], period: Option<f64>, segments: usize) -> Result<Cycle, Failure> {
    Ok(find_cycle(
        model,
        guess,
        period,
        &CycleOptions::default().with_segments(segments),
    )?)
}

/// `sleigh continue-cycle`: the first cycle and its branch in `param` over `range`.
pub fn continue_cycle(
    model: &mut dyn Model,
    from: CycleFrom<'_>,
    param: &str,
    range: (f64, f64),
    segments: usize,
) -> Result<(CycleStart, CycleBranch), Failure> {
    let hint = format!("; set it with model.with_params({param}=...)");
    let k = parameter_in_range(model, param, range, ("param", "range"), ("", &hint))?;
    let mut options = CycleContinuationOptions::default().with_range(range.0, range.1);
    options.cycle = CycleOptions::default().with_segments(segments);
    let start = start_cycle(model, from, k, range, &mut options, Front::Python)?;
    let branch = analysis_continue_cycle(model, &start.cycle, k, &options)?;
    Ok((start, branch))
}

/// `sleigh lyapunov` (the running estimate in full) and the warning about its accuracy, if any.
pub fn lyapunov(
    model: &dyn Model,
    state: &[f64],
    options: &LyapunovOptions,
) -> Result<(LyapunovSpectrum, Option<String>), Failure> {
    let s = lyapunov_spectrum(model, state, options)?;
    let warning = report::liouville_warning(&s, "rtol= and atol=");
    Ok((s, warning))
}

/// `sleigh regime --task-id I --tasks N`: the shard file's text and the warning about failed
/// cells, if any; each worker thread's model comes from `make`.
pub fn regime_shard<'m>(
    model: &dyn Model,
    make: &(dyn Fn() -> Box<dyn Model + 'm> + Sync),
    settings: RegimeSettings,
    task: (usize, usize),
    threads: usize,
) -> Result<(String, Option<String>), Failure> {
    let regime = Regime::new(model, settings, keyword).map_err(Failure::Input)?;
    let task = Task::new(task.0, task.1).map_err(|e| Failure::Input(e.to_string()))?;
    let shard = regime.shard(make, task, threads, true).map_err(Failure::Numerical)?;
    let warning = shard.warning();
    Ok((shard.text, warning))
}

/// `sleigh continue-equilibrium-curve`: the point the curve starts from and the curve.
pub fn continue_equilibrium_curve(
    model: &mut dyn Model,
    settings: &CurveSettings<'_>,
) -> Result<(SteadySpecialPoint, SteadyCurve), Failure> {
    Ok(equilibrium_curve(model, settings, Front::Python)?)
}

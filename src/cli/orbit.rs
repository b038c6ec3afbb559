//! `sleigh orbit`, `continue-orbit`, `continue-bifurcation`: periodic orbits of the forced
//! system as fixed points of the stroboscopic map, their Floquet multipliers, their branches in a
//! parameter, and curves of folds and flips in two parameters.

use super::args::{ContinueBifurcationArgs, ContinueOrbitArgs, FrictionArgs, OrbitArgs};
use super::out::{note, outln};
use super::{Failure, Outcome, json};
use serde_json::{Value, json};
use sleigh::continued::{self, Front};
use sleigh::forcing::{self, ForcingError};
use sleigh::report::{self, ContinueBifurcationReport, ContinueOrbitReport, ObservablesReport, OrbitReport};
use sleigh::{overrides, progress, source, sweep};
use sleigh_analysis::periodic::{
    AsymmetricPair, CurveOptions, CurveStart, GaitObservables, OrbitBranch, OrbitContinuationOptions, OrbitError,
    OrbitOptions, OrbitSpecialKind, SummaryOptions, SymmetryBreaking, UserZero, continue_bifurcation_with_spare,
    continue_orbit_from, continue_orbit_with_spare, find_orbit, find_orbit_multiple, half_period_symmetry,
    is_symmetric, locate_user_zeros, parse_zero, pitchforks_on_branch, switch_at_symmetry_breaking,
};
use sleigh_generated::{Model, ModelInfo};

pub(super) fn failure(e: OrbitError) -> Failure {
    match e {
        OrbitError::InvalidInput { .. } | OrbitError::UnknownParameter { .. } => Failure::Input(e.to_string()),
        other => Failure::Numerical(other.to_string()),
    }
}

pub(super) fn prepare(model: &str, set: &str) -> Result<Box<dyn Model>, Failure> {
    let mut loaded = source::load(model)?;
    let params = overrides::apply_set(loaded.model.info(), loaded.model.params(), set).map_err(Failure::Input)?;
    loaded.model.set_params(&params);
    Ok(loaded.model)
}

/// A second copy of the model (same parameters) for a second thread, when `threads` (0: all
/// cores) allows one.
fn spare(model: &str, set: &str, threads: usize) -> Result<Option<Box<dyn Model>>, Failure> {
    let threads = if threads == 0 {
        sweep::default_threads()
    } else {
        threads
    };
    if threads >= 2 {
        prepare(model, set).map(Some)
    } else {
        Ok(None)
    }
}

pub(super) fn orbit_options(
    model: &dyn Model,
    guess: &[f64],
    periods: usize,
    forcing: Option<&str>,
) -> Result<OrbitOptions, Failure> {
    forcing::orbit_options(model, guess, periods, forcing, "--forcing-param").map_err(forcing_failure)
}

pub fn forcing_failure(e: ForcingError) -> Failure {
    match e {
        ForcingError::Input(m) => Failure::Input(m),
        ForcingError::Numerical(m) => Failure::Numerical(m),
    }
}

/// `--weight`, as a number.
pub(super) fn weight(model: &dyn Model, text: &str) -> Result<f64, Failure> {
    report::weight(model, text, "--weight").map_err(Failure::Input)
}

/// `--friction MU --normal-load N`: `(mu, N)`, for a model with constraints.
pub(super) fn friction(model: &dyn Model, a: &FrictionArgs) -> Result<Option<(f64, f64)>, Failure> {
    let (Some(mu), Some(load)) = (&a.friction, &a.normal_load) else {
        return Ok(None);
    };
    let info = model.info();
    if info.constraint_names.is_empty() {
        return Err(Failure::Input(format!(
            "--friction: `{}` has no constraints, so there is no constraint force to check against friction (a spec declares them as [[constraints]])",
            info.name
        )));
    }
    let setting = |text: &str, spelled: &str, what: &str| {
        report::positive_setting(model, text, spelled, what).map_err(Failure::Input)
    };
    let mu = setting(mu, "--friction", "the friction coefficient")?;
    let load = setting(load, "--normal-load", "the normal load")?;
    Ok(Some((mu, load)))
}

/// The JSON `friction` object: where `|lambda| > mu N` over the period, per constraint.
fn friction_report(info: &ModelInfo, o: &GaitObservables, (mu, load): (f64, f64)) -> Value {
    let limit = mu * load;
    let phases = o.slip_phases(limit);
    let by_name = |f: &dyn Fn(&[[f64; 2]]) -> Value| -> serde_json::Map<String, Value> {
        info.constraint_names
            .iter()
            .zip(&phases)
            .map(|(name, p)| (name.clone(), f(p)))
            .collect()
    };
    json!({
        "coefficient": mu,
        "normal_load": load,
        "limit": limit,
        "slips": phases.iter().any(|p| !p.is_empty()),
        "slip_phases": by_name(&|p| pairs(p)),
        "slip_fraction": by_name(&|p| json!(p.iter().map(|[a, b]| b - a).sum::<f64>())),
    })
}

/// The JSON `observables` object.
fn observables(info: &ModelInfo, o: &GaitObservables, weight: f64) -> Value {
    let r = ObservablesReport::new(info, o, weight);
    let outputs: serde_json::Map<String, Value> = r
        .output_means
        .iter()
        .map(|(name, v)| (name.clone(), json!(v)))
        .collect();
    let forces: serde_json::Map<String, Value> = r
        .constraint_force_max
        .iter()
        .map(|(name, max_abs, phase)| (name.clone(), json!({ "max_abs": max_abs, "phase": phase })))
        .collect();
    let mut v: serde_json::Map<String, Value> = r.values.iter().map(|(k, x)| (k.to_string(), json!(x))).collect();
    v.insert("weight".into(), json!(r.weight));
    v.insert("output_means".into(), Value::Object(outputs));
    v.insert("constraint_force_max".into(), Value::Object(forces));
    Value::Object(v)
}

/// `--zero NAME=VALUE`, each as a user zero (the cost of transport at `weight`, the friction
/// utilisation at `friction`).
pub(super) fn user_zeros(
    model: &dyn Model,
    texts: &[String],
    weight: f64,
    friction: Option<(f64, f64)>,
) -> Result<Vec<UserZero>, Failure> {
    let limit = friction.map(|(mu, load)| mu * load);
    texts
        .iter()
        .map(|t| parse_zero(model.info(), t, weight, limit, "--zero").map_err(Failure::Input))
        .collect()
}

pub(super) fn pairs(v: &[[f64; 2]]) -> Value {
    Value::Array(v.iter().map(|c| json!([c[0], c[1]])).collect())
}

pub fn run(a: OrbitArgs) -> Outcome {
    let model = prepare(&a.model.model, &a.model.set)?;
    let guess = overrides::parse_state(model.info(), &a.guess, "--guess").map_err(Failure::Input)?;
    let weight = weight(&*model, &a.weight)?;
    let friction = friction(&*model, &a.friction)?;
    let options = orbit_options(&*model, &guess, a.periods, a.forcing_param.as_deref())?;
    let orbit = if a.segments > 1 {
        find_orbit_multiple(&*model, &guess, a.segments, &options)
    } else {
        find_orbit(&*model, &guess, &options)
    }
    .map_err(failure)?;
    let r = OrbitReport::compute(&*model, &orbit).map_err(failure)?;
    let symmetric = is_symmetric(&*model, &orbit.state0, &options).map_err(failure)?;
    if !a.model.json {
        outln!(
            "{}-periodic orbit of {} (period {:.12}): {} after {} Newton iterations, residual {:.1e}",
            a.periods,
            model.info().name,
            r.period,
            if r.stable { "stable" } else { "unstable" },
            r.newton_iterations,
            r.residual
        )?;
        outln!("  state0 = {:?}", r.state0)?;
        if let (Some(s), Some(symmetry)) = (symmetric, &model.info().symmetry) {
            let verdict = if s { "symmetric" } else { "asymmetric" };
            outln!("  {verdict} under `{}`", symmetry.name)?;
        }
        let moduli: Vec<String> = r
            .multipliers
            .iter()
            .map(|m| format!("{:.6}", m[0].hypot(m[1])))
            .collect();
        outln!(
            "  |multipliers| = {}, Liouville defect {:.1e}",
            moduli.join(", "),
            r.liouville_defect
        )?;
        let info = model.info();
        let limit = friction.map(|(mu, load)| mu * load);
        let slips = limit.map(|l| r.observables.slip_phases(l));
        for (j, (name, p)) in info
            .constraint_names
            .iter()
            .zip(&r.observables.constraint_force_max)
            .enumerate()
        {
            let slip = match (&slips, limit) {
                (Some(s), Some(l)) if s[j].is_empty() => format!("; no slip at mu N = {l}"),
                (Some(s), Some(l)) => {
                    let spans: Vec<String> = s[j].iter().map(|[a, b]| format!("{a:.4}..{b:.4}")).collect();
                    format!("; slips (|lambda| > mu N = {l}) at phases {}", spans.join(", "))
                }
                _ => String::new(),
            };
            outln!(
                "  constraint force {name}: max |lambda| = {:.6e} at phase {:.4}{slip}",
                p.max_abs,
                p.phase
            )?;
        }
        for w in &r.warnings {
            note!("warning: {w}");
        }
        return Ok(());
    }
    json::print(&json!({
        "state_names": model.info().state_names,
        "params": json::params(model.info(), model.params()),
        "state0": r.state0,
        "period": r.period,
        "multipliers": pairs(&r.multipliers),
        "stable": r.stable,
        "energy_range": r.energy_range,
        "mean": r.mean,
        "liouville_defect": r.liouville_defect,
        "liouville_defect_absolute": r.liouville_defect_absolute,
        "newton_iterations": r.newton_iterations,
        "segments": orbit.segments,
        "residual": r.residual,
        "residual_history": r.residual_history,
        "turning_rate": r.turning_rate,
        "observables": observables(model.info(), &r.observables, weight),
        "friction": friction.map(|f| friction_report(model.info(), &r.observables, f)),
        "warnings": r.warnings,
        "symmetric": symmetric,
    }))?;
    Ok(())
}

fn continue_report(info: &ModelInfo, r: &ContinueOrbitReport, weight: f64) -> Value {
    json!({
        "points": r.points.iter().map(|p| {
            let mut v = json!({
                "param": p.param, "state0": p.state0, "multipliers": pairs(&p.multipliers), "stable": p.stable,
                "symmetric": p.symmetric,
            });
            if let Some(o) = &p.observables {
                v["observables"] = observables(info, o, weight);
            }
            v
        }).collect::<Vec<_>>(),
        "special_points": r.special_points.iter().map(|s| {
            let mut v = json!({
                "type": s.kind, "param": s.param, "state0": s.state0, "multipliers": pairs(&s.multipliers),
                "note": s.note, "located": s.located, "symmetry_breaking": s.symmetry_breaking,
            });
            if let Some((name, value)) = &s.zero {
                v["zero"] = json!({"name": name, "value": value});
            }
            v
        }).collect::<Vec<_>>(),
        "left_symmetric_family": r.left_symmetric_family,
        "symmetric_subspace": r.symmetric_subspace,
    })
}

/// Where the asymmetric branch of `--switch-at` starts: the orbit and its partner.
struct Switched {
    /// The pitchfork switched at.
    bp: SymmetryBreaking,
    pair: AsymmetricPair,
    /// The heading change per period of the start orbit and of its partner (null without a
    /// heading).
    heading_change: (Option<f64>, Option<f64>),
}

/// `--switch-at K`: the asymmetric branch born at the K-th symmetry-breaking BP of `branch`,
/// reached `offset` along the antisymmetric direction and continued over the same range (the
/// branch, and where it starts).
fn switch(
    model: &mut dyn Model,
    branch: &OrbitBranch,
    k: usize,
    offset: f64,
    options: &OrbitContinuationOptions,
) -> Result<(OrbitBranch, Switched), Failure> {
    // The pitchforks again, for their antisymmetric directions (Newton starts at the roots).
    let found = pitchforks_on_branch(&mut *model, branch, &options.orbit).map_err(failure)?;
    let Some(bp) = found.get(k - 1).cloned() else {
        return Err(Failure::Numerical(format!(
            "--switch-at {k}: the branch has {} located symmetry-breaking BP point(s): nothing to switch at",
            found.len()
        )));
    };
    let index = branch.param_index;
    let saved = model.params().to_vec();
    let pair = switch_at_symmetry_breaking(&mut *model, index, &bp, offset, &options.orbit).map_err(failure)?;
    model.set_param(index, pair.param);
    let heading = |orbit| {
        OrbitReport::compute(&*model, orbit)
            .map(|r| r.observables.heading_change)
            .map_err(failure)
    };
    let heading_change = (heading(&pair.first)?, heading(&pair.second)?);
    let along = options.clone().on_symmetric_subspace(false);
    let asymmetric = continue_orbit_from(&mut *model, &pair.first.state0, &branch.param_name, &along);
    model.set_params(&saved);
    Ok((
        asymmetric.map_err(failure)?,
        Switched {
            bp,
            pair,
            heading_change,
        },
    ))
}

pub fn run_continue(a: ContinueOrbitArgs) -> Outcome {
    let mut model = prepare(&a.model.model, &a.model.set)?;
    let guess = overrides::parse_state(model.info(), &a.guess, "--guess").map_err(Failure::Input)?;
    let range = overrides::parse_range(&a.range, "--range").map_err(Failure::Input)?;
    continued::parameter_in_range(
        model.info(),
        model.params(),
        &a.param,
        range,
        Front::Cli,
        ("--param", "--range"),
        ("", ""),
    )
    .map_err(Failure::Input)?;
    let weight = weight(&*model, &a.weight)?;
    let friction = friction(&*model, &a.friction)?;
    let zeros = user_zeros(&*model, &a.zero, weight, friction)?;
    let orbit = orbit_options(&*model, &guess, a.periods, a.forcing_param.as_deref())?;
    let mut options = OrbitContinuationOptions::default()
        .with_orbit(orbit)
        .with_range(range.0, range.1)
        .on_symmetric_subspace(a.symmetric);
    options.continuation.max_points = a.max_points;
    if a.switch_at.is_some() && !(a.switch_offset.is_finite() && a.switch_offset != 0.0) {
        return Err(Failure::Input(format!(
            "--switch-offset {}: the offset along the antisymmetric direction must be a finite nonzero number",
            a.switch_offset
        )));
    }
    if a.symmetric || a.switch_at.is_some() {
        // Before any shooting: a model without the symmetry has no subspace and no pitchfork.
        let spelled = if a.symmetric { "--symmetric" } else { "--switch-at" };
        half_period_symmetry(&*model).map_err(|e| Failure::Input(format!("{spelled}: {e}")))?;
        if a.periods != 1 {
            return Err(Failure::Input(format!(
                "{spelled} with --periods {}: the symmetric orbits are those of one forcing period (their half-period \
                 map composed with the reflection is the symmetry); use --periods 1",
                a.periods
            )));
        }
    }
    let mut spare = spare(&a.model.model, &a.model.set, a.threads)?;
    let mut branch = progress::observed("continue-orbit", a.quiet, |observer| {
        options.continuation.observer = observer;
        continue_orbit_with_spare(&mut *model, spare.as_deref_mut(), &guess, &a.param, &options)
    })
    .map_err(failure)?;
    let switched = match a.switch_at {
        Some(k) => {
            let (asymmetric, start) = switch(&mut *model, &branch, k, a.switch_offset, &options)?;
            branch = asymmetric;
            Some(start)
        }
        None => None,
    };
    locate_user_zeros(&mut *model, &mut branch, &zeros, &options, &SummaryOptions::default()).map_err(failure)?;
    let branch = &branch;
    let mut r = ContinueOrbitReport::new(branch).with_zeros(branch, &zeros);
    if !a.model.json {
        outln!(
            "{} points of the branch in {} over [{}, {}]",
            r.points.len(),
            a.param,
            range.0,
            range.1
        )?;
        for s in &r.special_points {
            let moduli: Vec<String> = s
                .multipliers
                .iter()
                .map(|m| format!("{:.6}", m[0].hypot(m[1])))
                .collect();
            let zero = s
                .zero
                .as_ref()
                .map_or(String::new(), |(name, value)| format!(" ({name} = {value})"));
            outln!(
                "  {:<2} at {} = {:.12}{zero}, |multipliers| {}{}",
                s.kind,
                a.param,
                s.param,
                moduli.join(", "),
                if s.symmetry_breaking {
                    " (symmetry-breaking)"
                } else {
                    ""
                }
            )?;
        }
        for p in &r.left_symmetric_family {
            outln!(
                "  the branch left the symmetric family at {} = {p:.12} with no pitchfork located",
                a.param
            )?;
        }
        if let Some(s) = &switched {
            outln!(
                "  switched at the symmetry-breaking BP at {} = {:.12} onto the asymmetric orbit at {} = {:.12}; its partner G(x): {:?}",
                a.param,
                s.bp.param,
                a.param,
                s.pair.param,
                s.pair.second.state0
            )?;
        }
        return Ok(());
    }
    r.observe(
        &mut *model,
        spare.as_deref_mut(),
        branch,
        &options.orbit,
        options.point_tolerances(),
    )
    .map_err(failure)?;
    let mut v = continue_report(model.info(), &r, weight);
    v["switch"] = switched.as_ref().map_or(Value::Null, |s| {
        json!({
            "from": {"param": s.bp.param, "state0": s.bp.state},
            "param": s.pair.param,
            "state0": s.pair.first.state0,
            "heading_change": s.heading_change.0,
            "partner": {
                "state0": s.pair.second.state0,
                "multipliers": pairs(&sleigh_analysis::linalg::pairs(&s.pair.second.floquet.multipliers)),
                "heading_change": s.heading_change.1,
            },
        })
    });
    v["param"] = json!(a.param);
    v["state_names"] = json!(model.info().state_names);
    v["max_liouville_defect"] = json!(branch.max_liouville_defect());
    v["max_liouville_defect_absolute"] = json!(branch.max_liouville_defect_absolute());
    // The points and the special points are integrated at different tolerances: say which.
    let special = options.orbit.integration.tol;
    let points = options.point_tolerances();
    v["integration_tolerances"] = json!({
        "points": {"rtol": points.rtol, "atol": points.atol},
        "special_points": {"rtol": special.rtol, "atol": special.atol},
    });
    json::print(&v)?;
    Ok(())
}

/// The intervals of a curve in `params = (P, Q)` given as `ranges` (`--range`, `--range2`) and
/// `--curve-range` (default: `--range`): `[range, range2, curve_range]`, each parameter a
/// parameter of `model` whose current value lies in its interval.
pub(super) fn curve_ranges(
    model: &dyn Model,
    params: (&str, &str),
    ranges: (&str, &str),
    curve_range: Option<&str>,
) -> Result<[(f64, f64); 3], Failure> {
    let range = overrides::parse_range(ranges.0, "--range").map_err(Failure::Input)?;
    let range2 = overrides::parse_range(ranges.1, "--range2").map_err(Failure::Input)?;
    if params.0 == params.1 {
        return Err(Failure::Input(format!(
            "--param and --param2 are both `{}`: a curve needs two different parameters",
            params.0
        )));
    }
    for (name, r, spelled) in [
        (params.0, range, ("--param", "--range")),
        (params.1, range2, ("--param2", "--range2")),
    ] {
        continued::parameter_in_range(model.info(), model.params(), name, r, Front::Cli, spelled, ("", ""))
            .map_err(Failure::Input)?;
    }
    let curve_range = match curve_range {
        Some(text) => overrides::parse_range(text, "--curve-range").map_err(Failure::Input)?,
        None => range,
    };
    Ok([range, range2, curve_range])
}

/// The settings of the branch a curve starts on (over `range`, at most `branch_max_points`
/// points per direction) and of the curve (over `curve_range` and `range2`, at most
/// `max_points`), both with the map settings `orbit`.
pub(super) fn curve_run_options(
    orbit: OrbitOptions,
    [range, range2, curve_range]: [(f64, f64); 3],
    branch_max_points: usize,
    max_points: usize,
) -> (OrbitContinuationOptions, CurveOptions) {
    let mut options = OrbitContinuationOptions::default()
        .with_orbit(orbit.clone())
        .with_range(range.0, range.1);
    options.continuation.max_points = branch_max_points;
    let mut curve_options = CurveOptions::default()
        .with_orbit(orbit)
        .with_ranges(curve_range, range2);
    curve_options.continuation.max_points = max_points;
    (options, curve_options)
}

/// The `special`-th point of kind `wanted` (called `what`) of `branch`, continued over
/// `range`, where a curve starts: within `curve_range`.
/// The `special`-th (from 1) of a branch's candidate starts of a curve, `values` their values of
/// the branch parameter `param`, which must lie in `curve_range` (`what` names their kind in the
/// messages; `range` is the branch's).
pub(super) fn nth_start(
    param: &str,
    values: &[f64],
    what: &str,
    special: usize,
    range: (f64, f64),
    curve_range: (f64, f64),
) -> Result<usize, Failure> {
    let index = special - 1;
    let Some(&value) = values.get(index) else {
        return Err(Failure::Numerical(format!(
            "--special {special}: the branch in {param} over [{}, {}] has {} {what} point(s): nothing to follow",
            range.0,
            range.1,
            values.len()
        )));
    };
    if !(curve_range.0 <= value && value <= curve_range.1) {
        return Err(Failure::Input(format!(
            "--curve-range {}:{} does not contain the {what} point at {param} = {value}",
            curve_range.0, curve_range.1
        )));
    }
    Ok(index)
}

pub fn run_bifurcation(a: ContinueBifurcationArgs) -> Outcome {
    let mut model = prepare(&a.model.model, &a.model.set)?;
    let guess = overrides::parse_state(model.info(), &a.curve.guess, "--guess").map_err(Failure::Input)?;
    // None: the symmetry-breaking pitchfork, found on the branch by its own test.
    let wanted = match a.kind.as_str() {
        "LP" => Some(OrbitSpecialKind::LP),
        "PD" => Some(OrbitSpecialKind::PD),
        "NS" => Some(OrbitSpecialKind::NS),
        "BP" => {
            half_period_symmetry(&*model).map_err(|e| Failure::Input(format!("--type BP: {e}")))?;
            None
        }
        other => {
            return Err(Failure::Input(format!(
                "--type: `{other}` is not one of LP, PD, NS, BP"
            )));
        }
    };
    let [range, range2, curve_range] = curve_ranges(
        &*model,
        (&a.curve.param, &a.curve.param2),
        (&a.curve.range, &a.curve.range2),
        a.curve.curve_range.as_deref(),
    )?;
    let orbit = orbit_options(&*model, &guess, a.curve.periods, a.curve.forcing_param.as_deref())?;
    let (mut options, mut curve_options) = curve_run_options(
        orbit,
        [range, range2, curve_range],
        a.curve.branch_max_points,
        a.curve.max_points,
    );
    let mut spare = spare(&a.model.model, &a.model.set, a.threads)?;
    // One progress line for both runs: the branch, then the curve from its special point.
    let (start, curve) = progress::observed("continue-bifurcation", a.curve.quiet, |observer| {
        options.continuation.observer = observer.clone();
        curve_options.continuation.observer = observer;
        let branch = continue_orbit_with_spare(&mut *model, spare.as_deref_mut(), &guess, &a.curve.param, &options)
            .map_err(failure)?;
        let starts = match wanted {
            Some(kind) => branch
                .special(kind)
                .map(|special| CurveStart::at(&branch, special))
                .collect::<Result<Vec<_>, _>>(),
            None => pitchforks_on_branch(&mut *model, &branch, &curve_options.orbit).map(|found| {
                found
                    .iter()
                    .map(|bp| CurveStart::pitchfork(&a.curve.param, bp))
                    .collect()
            }),
        }
        .map_err(failure)?;
        let values: Vec<f64> = starts.iter().map(|start| start.value).collect();
        let start = &starts[nth_start(&a.curve.param, &values, &a.kind, a.curve.special, range, curve_range)?];
        let curve = continue_bifurcation_with_spare(
            &mut *model,
            spare.as_deref_mut(),
            start,
            &a.curve.param2,
            &curve_options,
        )
        .map_err(failure)?;
        Ok::<_, Failure>((start.clone(), curve))
    })?;
    let r = ContinueBifurcationReport::new(&curve);
    if !a.model.json {
        outln!(
            "{} curve through {} = {:.12}: {} points in ({}, {})",
            a.kind,
            a.curve.param,
            start.value,
            r.curve.len(),
            a.curve.param,
            a.curve.param2
        )?;
        for s in &r.special_points {
            outln!(
                "  {} at {} = {:.9}, {} = {:.9}",
                s.kind,
                a.curve.param,
                s.param,
                a.curve.param2,
                s.param2
            )?;
        }
        return Ok(());
    }
    json::print(&json!({
        "type": curve.kind.label(),
        "param": a.curve.param,
        "param2": a.curve.param2,
        "start": {"param": start.value, "state0": start.state0},
        "curve": r.curve.iter().map(|p| {
            let mut v = json!({
                "param": p.param, "param2": p.param2, "state0": p.state0, "multipliers": pairs(&p.multipliers),
            });
            if let Some(kappa) = p.cos_theta {
                v["cos_theta"] = json!(kappa);
            }
            if let Some(d) = p.first_lyapunov {
                v["first_lyapunov_coefficient"] = json!(d);
            }
            v
        }).collect::<Vec<_>>(),
        "special_points": r.special_points.iter().map(|s| json!({
            "type": s.kind, "param": s.param, "param2": s.param2, "note": s.note,
        })).collect::<Vec<_>>(),
    }))?;
    Ok(())
}

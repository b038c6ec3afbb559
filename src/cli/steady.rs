//! `sleigh equilibrium` and `sleigh continue-equilibria` without `--energy`: equilibria of the
//! full system (every part of the model on), their spectrum, and their branches in a parameter
//! with LP, BP and H points (and neutral saddles, NSA), the first Lyapunov coefficient at each H;
//! `sleigh continue-equilibrium-curve`: an LP or H point of such a branch followed in two
//! parameters.

use super::args::{ContinueEquilibriaArgs, ContinueEquilibriumCurveArgs, EquilibriumArgs, ModelArgs};
use super::equilibria::complex;
use super::out::outln;
use super::{Failure, Outcome, json};
use serde_json::{Value, json};
use sleigh::continued::{self, Front};
use sleigh::equilibrium_curve::{CurveError, CurveSettings, equilibrium_curve, level_equilibrium_curve};
use sleigh::{overrides, source};
use sleigh_analysis::steady::lyapunov::criticality;
use sleigh_analysis::steady::{
    BranchOptions, Spectrum, SteadyBranch, SteadyError, SteadyOptions, SteadySpecialPoint, continue_steady,
    find_equilibrium,
};

pub(super) fn failure(e: SteadyError) -> Failure {
    match e {
        SteadyError::InvalidInput { .. } | SteadyError::TimeDependent { .. } => Failure::Input(e.to_string()),
        other => Failure::Numerical(other.to_string()),
    }
}

/// The model with the `--set` overrides applied.
pub(super) fn load(a: &ModelArgs) -> Result<source::LoadedModel, Failure> {
    let mut loaded = source::load(&a.model)?;
    let params = overrides::apply_set(loaded.model.info(), loaded.model.params(), &a.set).map_err(Failure::Input)?;
    loaded.model.set_params(&params);
    Ok(loaded)
}

fn half_planes(s: &Spectrum) -> Value {
    json!({"left": s.left, "axis": s.axis, "right": s.right})
}

pub fn run(a: EquilibriumArgs) -> Outcome {
    let mut loaded = load(&a.model)?;
    let m = &mut loaded.model;
    let guess = overrides::parse_state(m.info(), &a.guess, "--guess").map_err(Failure::Input)?;
    let eq = find_equilibrium(&**m, &guess, &SteadyOptions::default()).map_err(failure)?;
    let info = m.info();
    let s = &eq.spectrum;
    if !a.model.json {
        let ev: Vec<String> = s
            .eigenvalues
            .iter()
            .map(|c| format!("{:.6}{:+.6}i", c.re, c.im))
            .collect();
        outln!("equilibrium of {}: {:?}", info.name, eq.state)?;
        outln!(
            "  {} ({} eigenvalues left, {} on the axis, {} right): [{}]",
            s.kind.label(),
            s.left,
            s.axis,
            s.right,
            ev.join(", ")
        )?;
        return Ok(());
    }
    json::print(&json!({
        "model": info.name,
        "state_names": info.state_names,
        "params": json::params(info, m.params()),
        "state": eq.state,
        "residual": eq.residual,
        "newton_iterations": eq.newton_iterations,
        "eigenvalues": complex(&s.eigenvalues),
        "stable": s.kind.is_stable(),
        "stability": s.kind.label(),
        "half_planes": half_planes(s),
    }))?;
    Ok(())
}

pub(super) fn special_json(s: &SteadySpecialPoint) -> Value {
    let mut v = json!({
        "type": s.kind.label(),
        "param": s.param,
        "state": s.state,
        "eigenvalues": complex(&s.spectrum.eigenvalues),
        "stability": s.spectrum.kind.label(),
        "residual": s.residual,
        "test_value": s.test_value,
        "converged": s.converged,
        "note": s.note,
    });
    if let Some(h) = &s.hopf {
        v["frequency"] = json!(h.frequency);
        v["first_lyapunov_coefficient"] = json!(h.lyapunov.as_ref().ok());
        v["criticality"] = json!(h.criticality());
    }
    v
}

fn branch_json(b: &SteadyBranch) -> Value {
    let points: Vec<Value> = b
        .points
        .iter()
        .map(|p| {
            json!({
                "param": p.param,
                "state": p.state,
                "stable": p.spectrum.kind.is_stable(),
                "stability": p.spectrum.kind.label(),
                "eigenvalues": complex(&p.spectrum.eigenvalues),
            })
        })
        .collect();
    json!({
        "points": points,
        "special_points": b.special_points.iter().map(special_json).collect::<Vec<_>>(),
    })
}

/// The general form of `continue-equilibria` (no `--energy`).
pub fn run_continue(a: ContinueEquilibriaArgs) -> Outcome {
    let Some(start) = &a.start else {
        return Err(Failure::Input(
            "continue-equilibria: give --start S to continue the equilibria of the full system through S, \
             or --energy E for the families of the conservative part on an energy level"
                .into(),
        ));
    };
    if a.shape_box.is_some() {
        return Err(Failure::Input(
            "continue-equilibria: --shape-box bounds the search on an energy level and needs --energy".into(),
        ));
    }
    let mut loaded = load(&a.model)?;
    let m = &mut loaded.model;
    let range = overrides::parse_range(&a.range, "--range").map_err(Failure::Input)?;
    let k = continued::parameter_in_range(
        m.info(),
        m.params(),
        &a.param,
        range,
        Front::Cli,
        ("--param", "--range"),
        (
            "; `energy` needs --energy",
            &format!("; set it with --set {}=VALUE", a.param),
        ),
    )
    .map_err(Failure::Input)?;
    let guess = overrides::parse_state(m.info(), start, "--start").map_err(Failure::Input)?;
    let eq = find_equilibrium(&**m, &guess, &SteadyOptions::default()).map_err(failure)?;
    let branch = continue_steady(&mut **m, &eq.state, k, range, &BranchOptions::default()).map_err(failure)?;
    let info = m.info();
    if !a.model.json {
        outln!(
            "equilibria of {} through {:?}, {} in [{}, {}]: {} points",
            info.name,
            eq.state,
            a.param,
            range.0,
            range.1,
            branch.points.len()
        )?;
        for s in &branch.special_points {
            let l1 = match s.hopf.as_ref().map(|h| &h.lyapunov) {
                Some(Ok(l1)) => format!(" l1 = {l1:.6e} ({})", criticality(*l1)),
                Some(Err(why)) => format!(" l1 unknown: {why}"),
                None => String::new(),
            };
            outln!(
                "  {} at {} = {:.12} state {:?} ({}){l1}",
                s.kind.label(),
                a.param,
                s.param,
                s.state,
                s.spectrum.kind.label()
            )?;
        }
        return Ok(());
    }
    json::print(&json!({
        "model": info.name,
        "state_names": info.state_names,
        "params": json::params(info, m.params()),
        "param": a.param,
        "range": [range.0, range.1],
        "branches": [branch_json(&branch)],
    }))?;
    Ok(())
}

/// `continue-equilibrium-curve`: the branch through `--start` in `--param`, its first point of
/// `--type`, and the curve of such points in (`--param`, `--param2`).
pub fn run_curve(a: ContinueEquilibriumCurveArgs) -> Outcome {
    let mut loaded = load(&a.model)?;
    let m = &mut loaded.model;
    let range = overrides::parse_range(&a.range, "--range").map_err(Failure::Input)?;
    let range2 = overrides::parse_range(&a.range2, "--range2").map_err(Failure::Input)?;
    let guess = overrides::parse_state(m.info(), &a.start, "--start").map_err(Failure::Input)?;
    let settings = CurveSettings {
        start: &guess,
        param: &a.param,
        param2: &a.param2,
        kind: &a.kind,
        range,
        range2,
    };
    let error = |e| match e {
        CurveError::Steady(e) => failure(e),
        CurveError::Input(m) => Failure::Input(m),
        CurveError::Numerical(m) => Failure::Numerical(m),
    };
    let ((param, state), curve) = match a.energy {
        None => {
            let (start, curve) = equilibrium_curve(&mut **m, &settings, Front::Cli).map_err(error)?;
            ((start.param, start.state), curve)
        }
        Some(energy) => {
            let (start, curve) = level_equilibrium_curve(&mut **m, &settings, energy, Front::Cli).map_err(error)?;
            ((start.param, start.state), curve)
        }
    };
    let info = m.info();
    if !a.model.json {
        outln!(
            "{} curve of {} through {} = {:.12}: {} points in ({}, {})",
            a.kind,
            info.name,
            a.param,
            param,
            curve.points.len(),
            a.param,
            a.param2
        )?;
        for s in &curve.special_points {
            outln!(
                "  {} at {} = {:.9}, {} = {:.9}{}",
                s.kind.label(),
                a.param,
                s.param,
                a.param2,
                s.param2,
                s.note.as_deref().map(|n| format!(" ({n})")).unwrap_or_default()
            )?;
        }
        return Ok(());
    }
    let points: Vec<Value> = curve
        .points
        .iter()
        .map(|p| {
            let tests: serde_json::Map<String, Value> = curve
                .tests
                .iter()
                .zip(&p.tests)
                .map(|(t, v)| (t.label().to_string(), json!(v)))
                .collect();
            json!({
                "param": p.param,
                "param2": p.param2,
                "state": p.state,
                "eigenvalues": complex(&p.eigenvalues),
                "tests": tests,
            })
        })
        .collect();
    let specials: Vec<Value> = curve
        .special_points
        .iter()
        .map(|s| {
            json!({
                "type": s.kind.label(),
                "param": s.param,
                "param2": s.param2,
                "state": s.state,
                "eigenvalues": complex(&s.eigenvalues),
                "test_value": s.test_value,
                "located": s.located,
                "note": s.note,
            })
        })
        .collect();
    let mut out = json!({
        "model": info.name,
        "state_names": info.state_names,
        "params": json::params(info, m.params()),
        "type": curve.kind.label(),
        "param": a.param,
        "param2": a.param2,
        "start": {"param": param, "state": state},
        "curve": points,
        "special_points": specials,
    });
    if let Some(energy) = a.energy {
        out["energy"] = json!(energy);
    }
    json::print(&out)?;
    Ok(())
}

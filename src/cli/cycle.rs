//! `sleigh cycle` and `sleigh continue-cycle`: limit cycles of autonomous models by shooting
//! with the period free, their Floquet multipliers with the trivial one identified, and their
//! branches in a parameter, from a guess or from a Hopf point of an equilibrium branch.

use super::args::{ContinueCycleArgs, CycleArgs};
use super::orbit::{failure, pairs};
use super::out::{note, outln};
use super::steady::{self, special_json};
use super::{Failure, Outcome, json};
use serde_json::{Value, json};
use sleigh::continued::{self, Front};
use sleigh::cycle_start::{CycleFrom, StartError, start_cycle};
use sleigh::overrides;
use sleigh_analysis::cycle::{
    Cycle, CycleBranch, CycleContinuationOptions, CycleOptions, CyclePoint, continue_cycle, find_cycle,
};
use sleigh_generated::Model;

fn cycle_json(model: &dyn Model, c: &Cycle) -> Value {
    let f = &c.floquet;
    json!({
        "model": model.info().name,
        "state_names": model.info().state_names,
        "params": json::params(model.info(), &c.params),
        "state0": c.state0,
        "period": c.period,
        "multipliers": pairs(&f.floquet.pairs()),
        "trivial_multiplier": f.trivial,
        "trivial_defect": f.trivial_defect,
        "eigenvector_defect": f.eigenvector_defect,
        "stable": c.stable(),
        "liouville_defect": f.floquet.liouville_defect,
        "liouville_defect_absolute": f.floquet.liouville_defect_absolute,
        "segments": c.segments,
        "newton_iterations": c.newton_iterations,
        "residual": c.residual,
        "residual_history": c.residual_history,
        "warnings": f.floquet.warnings,
    })
}

/// A failure of the first cycle, classified as its analysis's errors are elsewhere.
fn start_failure(e: StartError) -> Failure {
    match e {
        StartError::Steady(e) => steady::failure(e),
        StartError::Cycle(e) => failure(e),
        StartError::Input(m) => Failure::Input(m),
        StartError::Numerical(m) => Failure::Numerical(m),
    }
}

fn options(segments: usize) -> CycleOptions {
    CycleOptions::default().with_segments(segments)
}

pub fn run(a: CycleArgs) -> Outcome {
    if let Some(energy) = a.energy {
        return super::level_cycle::run(a, energy);
    }
    let loaded = steady::load(&a.model)?;
    let m = &*loaded.model;
    let guess = overrides::parse_state(m.info(), &a.guess, "--guess").map_err(Failure::Input)?;
    let c = find_cycle(m, &guess, a.period, &options(a.segments)).map_err(failure)?;
    if a.model.json {
        return json::print(&cycle_json(m, &c));
    }
    let f = &c.floquet;
    outln!(
        "cycle of {} (period {:.12}): {} after {} Newton iterations, residual {:.1e}",
        m.info().name,
        c.period,
        if c.stable() { "stable" } else { "unstable" },
        c.newton_iterations,
        c.residual
    )?;
    outln!("  state0 = {:?}", c.state0)?;
    let moduli: Vec<String> = f
        .nontrivial()
        .iter()
        .map(|v| format!("{:.6}", v.re.hypot(v.im)))
        .collect();
    outln!(
        "  |non-trivial multipliers| = [{}], trivial multiplier 1 {:+.1e}, Liouville defect {:.1e}",
        moduli.join(", "),
        f.trivial_defect,
        f.floquet.liouville_defect
    )?;
    for w in &f.floquet.warnings {
        note!("warning: {w}");
    }
    Ok(())
}

fn point_json(p: &CyclePoint) -> Value {
    json!({
        "param": p.param,
        "period": p.period,
        "state0": p.state0,
        "multipliers": pairs(&p.multipliers.iter().map(|m| [m.re, m.im]).collect::<Vec<_>>()),
        "trivial_multiplier": p.trivial,
        "trivial_defect": p.trivial_defect,
        "stable": p.stable,
    })
}

fn branch_json(b: &CycleBranch) -> Value {
    json!({
        "points": b.points.iter().map(point_json).collect::<Vec<_>>(),
        "special_points": b.special_points.iter().map(|s| {
            let mut v = point_json(&s.point);
            v["type"] = json!(s.kind.label());
            v["located"] = json!(s.located);
            v["note"] = json!(s.note);
            v
        }).collect::<Vec<_>>(),
        "evaluations": b.evaluations,
    })
}

pub fn run_continue(a: ContinueCycleArgs) -> Outcome {
    if let Some(energy) = a.energy {
        return super::level_cycle::run_continue(a, energy);
    }
    let mut loaded = steady::load(&a.model)?;
    let m = &mut *loaded.model;
    let range = overrides::parse_range(&a.range, "--range").map_err(Failure::Input)?;
    let hint = format!("; set it with --set {}=VALUE", a.param);
    let k = continued::parameter_in_range(
        m.info(),
        m.params(),
        &a.param,
        range,
        Front::Cli,
        ("--param", "--range"),
        ("", &hint),
    )
    .map_err(Failure::Input)?;
    let mut copts = CycleContinuationOptions::default().with_range(range.0, range.1);
    copts.cycle = options(a.segments);
    let (guess, hopf_start);
    let from = match (a.from_hopf, &a.guess) {
        (Some(_), Some(_)) | (None, None) => {
            return Err(Failure::Input(
                "continue-cycle: give either --guess S (with --period T) for a cycle, or --from-hopf K with --start S \
                 for the cycles born at the K-th H point of an equilibrium branch"
                    .into(),
            ));
        }
        (None, Some(g)) => {
            guess = overrides::parse_state(m.info(), g, "--guess").map_err(Failure::Input)?;
            CycleFrom::Guess {
                guess: &guess,
                period: a.period,
            }
        }
        (Some(kh), None) => {
            let Some(start) = &a.start else {
                return Err(Failure::Input(
                    "continue-cycle --from-hopf: give --start S, the equilibrium whose branch in --param has the H \
                     point"
                        .into(),
                ));
            };
            hopf_start = overrides::parse_state(m.info(), start, "--start").map_err(Failure::Input)?;
            CycleFrom::Hopf {
                k: kh,
                start: &hopf_start,
                amplitude: a.amplitude,
            }
        }
    };
    let started = start_cycle(m, from, k, range, &mut copts, Front::Cli).map_err(start_failure)?;
    let start = started.cycle;
    let hopf = match &started.hopf {
        None => Value::Null,
        Some((h, hc)) => {
            let mut v = special_json(h);
            v["start_param"] = json!(hc.param_value);
            v["amplitude"] = json!(hc.amplitude);
            v["transversality"] = json!(hc.transversality);
            v["predicted_period"] = json!(hc.predicted_period);
            v
        }
    };
    let branch = continue_cycle(m, &start, k, &copts).map_err(failure)?;
    if a.model.json {
        return json::print(&json!({
            "model": m.info().name,
            "state_names": m.info().state_names,
            "params": json::params(m.info(), &start.params),
            "param": a.param,
            "range": [range.0, range.1],
            "hopf": hopf,
            "start": cycle_json(m, &start),
            "branch": branch_json(&branch),
        }));
    }
    outln!(
        "cycles of {} from {} = {} (period {:.9}), {} in [{}, {}]: {} points",
        m.info().name,
        a.param,
        start.params[k],
        start.period,
        a.param,
        range.0,
        range.1,
        branch.points.len()
    )?;
    for s in &branch.special_points {
        let stability = if s.point.stable { "stable" } else { "unstable" };
        let p = &s.point;
        outln!(
            "{}",
            special_line(
                s.kind.label(),
                &a.param,
                p.param,
                p.period,
                &p.state0,
                stability,
                &s.note
            )
        )?;
    }
    Ok(())
}

/// The text line of a special point of a cycle branch.
pub(super) fn special_line(
    label: &str,
    param: &str,
    value: f64,
    period: f64,
    state0: &[f64],
    stability: &str,
    note: &Option<String>,
) -> String {
    format!(
        "  {label} at {param} = {value:.12} period {period:.9} state0 {state0:?} ({stability}){}",
        note.as_ref().map(|n| format!(": {n}")).unwrap_or_default()
    )
}

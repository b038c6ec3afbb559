//! `sleigh equilibria` and `sleigh continue-equilibria`: fixed points of the conservative part
//! of a model on an energy level, and their families in a parameter or in the energy.

use super::args::{ContinueEquilibriaArgs, EquilibriaArgs};
use super::out::{note, outln};
use super::{Failure, Outcome, json};
use serde_json::{Value, json};
use sleigh::continued::{self, Front};
use sleigh::{overrides, progress, source};
use sleigh_analysis::continuation::EndReason;
use sleigh_analysis::equilibria::EquilibriumError;
use sleigh_analysis::equilibria::polish_equilibrium;
use sleigh_analysis::equilibria::{EquilibriumBranch, FamilyOptions, continue_equilibria, continue_equilibrium};
use sleigh_analysis::equilibria::{SearchOptions, SearchReport, find_equilibria};
use sleigh_analysis::linalg::{c64, pairs};
use sleigh_generated::Model;

pub(super) fn complex(v: &[c64]) -> Value {
    json!(pairs(v))
}

fn failure(e: EquilibriumError) -> Failure {
    match e {
        EquilibriumError::InvalidInput { message } => Failure::Input(format!("equilibria: {message}")),
        other => Failure::Numerical(other.to_string()),
    }
}

fn energy_level(e: f64) -> Result<f64, Failure> {
    if e.is_finite() {
        Ok(e)
    } else {
        Err(Failure::Input(format!("--energy: {e} is not a finite number")))
    }
}

fn search_options(model: &dyn Model, box_: Option<&str>) -> Result<SearchOptions, Failure> {
    let mut options = SearchOptions::default();
    if let Some(text) = box_ {
        let (lo, hi) = overrides::parse_range(text, "--shape-box").map_err(Failure::Input)?;
        let shapes = model.dim() - model.info().velocity_indices.len();
        options.shape_ranges = vec![(lo, hi); shapes];
    }
    Ok(options)
}

pub fn run(a: EquilibriaArgs) -> Outcome {
    let mut loaded = source::load(&a.model.model)?;
    let m = &mut loaded.model;
    let params = overrides::apply_set(m.info(), m.params(), &a.model.set).map_err(Failure::Input)?;
    m.set_params(&params);
    let energy = energy_level(a.energy)?;
    let options = search_options(&**m, a.shape_box.as_deref())?;
    let report = find_equilibria(&mut **m, energy, &options).map_err(failure)?;
    let info = m.info();
    if report.equilibria.is_empty() {
        note!("{}", why_none(&report, energy));
    }
    if !a.model.json {
        outln!(
            "{} equilibria of {} on E = {energy} ({} starts, {} converged):",
            report.equilibria.len(),
            info.name,
            report.starts,
            report.converged
        )?;
        for e in &report.equilibria {
            let ev: Vec<String> = e
                .eigenvalues
                .iter()
                .map(|c| format!("{:.6}{:+.6}i", c.re, c.im))
                .collect();
            outln!("  {:?} {} [{}]", e.state, e.stability.label(), ev.join(", "))?;
        }
        return Ok(());
    }
    let list: Vec<Value> = report
        .equilibria
        .iter()
        .map(|e| {
            json!({
                "state": e.state,
                "energy": e.energy,
                "eigenvalues": complex(&e.eigenvalues),
                "stable": e.stable,
                "stability": e.stability.label(),
                "residual": e.residual,
                "energy_residual": e.energy_residual,
            })
        })
        .collect();
    json::print(&json!({
        "model": info.name,
        "state_names": info.state_names,
        "params": json::params(info, m.params()),
        "energy": energy,
        "equilibria": list,
        "search": {
            "method": "damped Newton on rhs + mu grad E = 0, E = E0 from a grid of shape values times \
                       unit velocity directions scaled onto the level; deduplicated",
            "starts": report.starts,
            "converged": report.converged,
            "outside_shape_box": report.outside,
            "shape_box": options.shape_ranges.first().map(|r| json!([r.0, r.1])).unwrap_or(json!([-std::f64::consts::PI, std::f64::consts::PI])),
        },
    }))?;
    Ok(())
}

/// Why a search found nothing, from what it did.
fn why_none(report: &SearchReport, energy: f64) -> String {
    let what = if report.starts == 0 {
        "no start lies on the level: it is below the energy of every shape in the box, or so far \
         above it that the velocities reaching it overflow"
            .to_string()
    } else if report.converged == 0 {
        format!(
            "Newton converged from none of the {} starts on the level (at very high or low energies the \
             velocities are extreme and the search may fail)",
            report.starts
        )
    } else {
        format!(
            "{} of {} starts converged, to {} equilibria outside the shape box",
            report.converged, report.starts, report.outside
        )
    };
    format!("warning: no equilibria on E = {energy}: {what}; try another --energy or a wider --shape-box")
}

fn end_text(reason: &EndReason) -> String {
    reason.to_string()
}

fn branch_json(b: &EquilibriumBranch) -> Value {
    let points: Vec<Value> = b
        .points
        .iter()
        .map(
            |p| json!({"param": p.param, "state": p.state, "stable": p.stable, "eigenvalues": complex(&p.eigenvalues)}),
        )
        .collect();
    let mut special: Vec<Value> = b
        .special_points
        .iter()
        .map(|s| {
            json!({
                "type": s.kind.label(),
                "param": s.param,
                "state": s.state,
                "eigenvalues": complex(&s.eigenvalues),
                "residual": s.residual,
                "test_value": s.test_value,
                "converged": s.converged,
                "note": s.note,
            })
        })
        .collect();
    // Each side's end is an EP point, carrying why the branch stopped there.
    for end in &b.ends {
        let last = match end.direction {
            sleigh_analysis::continuation::Direction::Backward => b.points.first(),
            _ => b.points.last(),
        };
        if let Some(p) = last {
            special.push(json!({"type": "EP", "param": p.param, "state": p.state, "note": end_text(&end.reason)}));
        }
    }
    let changes: Vec<Value> = b
        .stability_changes
        .iter()
        .map(|c| json!({"param": c.param, "from": c.from.label(), "to": c.to.label()}))
        .collect();
    json!({"points": points, "special_points": special, "stability_changes": changes, "energy": b.energy})
}

pub fn run_continue(a: ContinueEquilibriaArgs) -> Outcome {
    let Some(energy) = a.energy else {
        return super::steady::run_continue(a);
    };
    let mut loaded = source::load(&a.model.model)?;
    let m = &mut loaded.model;
    let params = overrides::apply_set(m.info(), m.params(), &a.model.set).map_err(Failure::Input)?;
    m.set_params(&params);
    let energy = energy_level(energy)?;
    let range = overrides::parse_range(&a.range, "--range").map_err(Failure::Input)?;
    continued::family_parameter(&**m, energy, &a.param, range, Front::Cli, ("--param", "--range"))
        .map_err(Failure::Input)?;
    let mut options = FamilyOptions::default().with_range(range.0, range.1);
    let branches = progress::observed("continue-equilibria", a.quiet, |observer| {
        options.continuation.observer = observer;
        Ok::<_, Failure>(match &a.start {
            Some(text) => {
                let guess = overrides::parse_state(m.info(), text, "--start").map_err(Failure::Input)?;
                let eq = polish_equilibrium(&mut **m, &guess, energy, &Default::default(), options.stability_tol)
                    .map_err(failure)?;
                vec![continue_equilibrium(&mut **m, &eq.state, energy, &a.param, &options).map_err(failure)?]
            }
            None => {
                let search = search_options(&**m, a.shape_box.as_deref())?;
                continue_equilibria(&mut **m, energy, &a.param, &search, &options).map_err(failure)?
            }
        })
    })?;
    let info = m.info();
    if !a.model.json {
        outln!(
            "{} branches of {} on E = {energy}, {} in [{}, {}]:",
            branches.len(),
            info.name,
            a.param,
            range.0,
            range.1
        )?;
        for (i, b) in branches.iter().enumerate() {
            outln!("  branch {i}: {} points", b.points.len())?;
            for s in &b.special_points {
                outln!(
                    "    {} at {} = {:.12} state {:?}",
                    s.kind.label(),
                    a.param,
                    s.param,
                    s.state
                )?;
            }
        }
        return Ok(());
    }
    json::print(&json!({
        "model": info.name,
        "state_names": info.state_names,
        "param": a.param,
        "energy": energy,
        "range": [range.0, range.1],
        "branches": branches.iter().map(branch_json).collect::<Vec<_>>(),
    }))?;
    Ok(())
}

//! `sleigh cycle --energy` and `sleigh continue-cycle --energy`: cycles of the conservative part
//! of a model on an energy level (the period free, the energy fixed), their multipliers
//! restricted to the level, their families in a parameter or in the energy, and the start at an
//! H point of the level's equilibria.

use super::args::{ContinueCycleArgs, CycleArgs};
use super::cycle::special_line;
use super::equilibria::complex;
use super::orbit::failure;
use super::out::{note, outln};
use super::{Failure, Outcome, json, steady};
use serde_json::{Value, json};
use sleigh::continued::{self, Front};
use sleigh::overrides;
use sleigh_analysis::continuation::{Direction, SpecialKind};
use sleigh_analysis::cycle::CycleContinuationOptions;
use sleigh_analysis::cycle::CycleOptions;
use sleigh_analysis::cycle::level::{
    LevelCycle, LevelCycleBranch, LevelCyclePoint, LevelHopfPoint, continue_level_cycle, find_level_cycle,
    level_cycle_from_hopf,
};
use sleigh_analysis::equilibria::{
    EquilibriumError, FamilyOptions, FamilyParameter, continue_equilibrium, polish_equilibrium,
};
use sleigh_generated::Model;

fn level(e: f64) -> Result<f64, Failure> {
    if e.is_finite() {
        Ok(e)
    } else {
        Err(Failure::Input(format!("--energy: {e} is not a finite number")))
    }
}

fn cycle_json(model: &dyn Model, c: &LevelCycle) -> Value {
    let f = &c.floquet;
    let r = &f.restricted;
    json!({
        "model": model.info().name,
        "state_names": model.info().state_names,
        "params": json::params(model.info(), &c.params),
        "energy": c.energy,
        "state0": c.state0,
        "period": c.period,
        "sigma": c.sigma,
        "multipliers": complex(&r.floquet.multipliers),
        "trivial_multiplier": r.trivial,
        "trivial_defect": r.trivial_defect,
        "level_multiplier": f.level_multiplier,
        "level_defect": f.level_defect,
        "stability": f.stability.label(),
        "stable": f.stability == sleigh_analysis::equilibria::StabilityKind::Stable,
        "liouville_defect": r.floquet.liouville_defect,
        "segments": c.segments,
        "newton_iterations": c.newton_iterations,
        "residual": c.residual,
        "residual_history": c.residual_history,
        "warnings": r.floquet.warnings,
    })
}

pub fn run(a: CycleArgs, energy: f64) -> Outcome {
    let energy = level(energy)?;
    let mut loaded = steady::load(&a.model)?;
    let m = &mut *loaded.model;
    let guess = overrides::parse_state(m.info(), &a.guess, "--guess").map_err(Failure::Input)?;
    let options = CycleOptions::default().with_segments(a.segments);
    let c = find_level_cycle(m, energy, &guess, a.period, &options).map_err(failure)?;
    if a.model.json {
        return json::print(&cycle_json(m, &c));
    }
    let f = &c.floquet;
    outln!(
        "cycle of {} on E = {} (period {:.12}): {} on the level after {} Newton iterations, residual {:.1e}, \
         sigma {:.1e}",
        m.info().name,
        c.energy,
        c.period,
        f.stability.label(),
        c.newton_iterations,
        c.residual,
        c.sigma
    )?;
    outln!("  state0 = {:?}", c.state0)?;
    let moduli: Vec<String> = f.nontrivial().iter().map(|v| format!("{:.6}", v.norm())).collect();
    outln!(
        "  |restricted multipliers| = [{}], along the flow 1 {:+.1e}, across the levels 1 {:+.1e}",
        moduli.join(", "),
        f.restricted.trivial_defect,
        f.level_defect
    )?;
    for w in &f.restricted.floquet.warnings {
        note!("warning: {w}");
    }
    Ok(())
}

fn point_json(p: &LevelCyclePoint) -> Value {
    json!({
        "param": p.param,
        "energy": p.energy,
        "period": p.period,
        "state0": p.state0,
        "sigma": p.sigma,
        "multipliers": complex(&p.multipliers),
        "trivial_multiplier": p.trivial,
        "trivial_defect": p.trivial_defect,
        "level_defect": p.level_defect,
        "stability": p.stability.label(),
    })
}

fn branch_json(b: &LevelCycleBranch) -> Value {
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

fn equilibrium_failure(e: EquilibriumError) -> Failure {
    match e {
        EquilibriumError::InvalidInput { message } => Failure::Input(format!("continue-cycle --from-hopf: {message}")),
        other => Failure::Numerical(other.to_string()),
    }
}

/// The K-th H point of the equilibrium family through `--start` on the level, in `--param`
/// over `--range`, with its description; the model's parameters are left at the point's.
fn hopf_point(
    model: &mut dyn Model,
    a: &ContinueCycleArgs,
    energy: f64,
    parameter: FamilyParameter,
    k: usize,
    range: (f64, f64),
) -> Result<(LevelHopfPoint, f64, Value), Failure> {
    let Some(start) = &a.start else {
        return Err(Failure::Input(
            "continue-cycle --energy --from-hopf: give --start S, an equilibrium of the level whose family in \
             --param has the H point"
                .into(),
        ));
    };
    let guess = overrides::parse_state(model.info(), start, "--start").map_err(Failure::Input)?;
    let options = FamilyOptions::default().with_range(range.0, range.1);
    let eq = polish_equilibrium(model, &guess, energy, &Default::default(), options.stability_tol)
        .map_err(equilibrium_failure)?;
    let branch = continue_equilibrium(model, &eq.state, energy, &a.param, &options).map_err(equilibrium_failure)?;
    let hs: Vec<_> = branch
        .special_points
        .iter()
        .filter(|s| s.kind == SpecialKind::User("H".into()))
        .collect();
    let Some(h) = hs.get(k - 1) else {
        return Err(Failure::Input(format!(
            "continue-cycle --from-hopf {k}: the family of equilibria through {:?} on E = {energy} in {} over [{}, \
             {}] has {} H point(s); see them with `sleigh continue-equilibria --energy {energy} --start`",
            eq.state,
            a.param,
            range.0,
            range.1,
            hs.len()
        )));
    };
    let omega = h
        .eigenvalues
        .iter()
        .filter(|v| v.im > 0.0)
        .min_by(|x, y| x.re.abs().total_cmp(&y.re.abs()))
        .map(|v| v.im)
        .ok_or_else(|| Failure::Numerical(format!("the H point at {} = {} has no complex pair", a.param, h.param)))?;
    let level = match parameter {
        FamilyParameter::Model(i) => {
            model.set_param(i, h.param);
            energy
        }
        FamilyParameter::Energy => h.param,
    };
    let described = json!({
        "param": h.param,
        "state": h.state,
        "eigenvalues": complex(&h.eigenvalues),
        "frequency": omega,
    });
    let point = LevelHopfPoint {
        state: h.state.clone(),
        parameter,
        energy: level,
        omega,
    };
    Ok((point, h.param, described))
}

pub fn run_continue(a: ContinueCycleArgs, energy: f64) -> Outcome {
    let energy = level(energy)?;
    let mut loaded = steady::load(&a.model)?;
    let m = &mut *loaded.model;
    let range = overrides::parse_range(&a.range, "--range").map_err(Failure::Input)?;
    let parameter = continued::family_parameter(&*m, energy, &a.param, range, Front::Cli, ("--param", "--range"))
        .map_err(Failure::Input)?;
    let mut copts = CycleContinuationOptions::default().with_range(range.0, range.1);
    copts.cycle = CycleOptions::default().with_segments(a.segments);
    let (start, hopf) = match (a.from_hopf, &a.guess) {
        (Some(_), Some(_)) | (None, None) => {
            return Err(Failure::Input(
                "continue-cycle --energy: give either --guess S (with --period T) for a cycle on the level, or \
                 --from-hopf K with --start S for the cycles born at the K-th H point of the level's equilibria"
                    .into(),
            ));
        }
        (None, Some(g)) => {
            let guess = overrides::parse_state(m.info(), g, "--guess").map_err(Failure::Input)?;
            (
                find_level_cycle(m, energy, &guess, a.period, &copts.cycle).map_err(failure)?,
                Value::Null,
            )
        }
        (Some(kh), None) => {
            let (h, at, described) = hopf_point(m, &a, energy, parameter, kh, range)?;
            let amplitude = a
                .amplitude
                .unwrap_or(0.01 * (1.0 + h.state.iter().fold(0.0, |s: f64, v| s.max(v.abs()))));
            let c = level_cycle_from_hopf(m, &h, amplitude, &copts.cycle).map_err(failure)?;
            let first = match parameter {
                FamilyParameter::Model(i) => c.params[i],
                FamilyParameter::Energy => c.energy,
            };
            if !(range.0 <= first && first <= range.1) {
                return Err(Failure::Input(format!(
                    "continue-cycle --from-hopf: the first cycle (amplitude {amplitude}) lies at {} = {first}, \
                     outside --range {}:{}; widen the range or lower --amplitude",
                    a.param, range.0, range.1
                )));
            }
            // Away from the H point: towards larger cycles.
            copts.continuation.direction = if first > at {
                Direction::Forward
            } else {
                Direction::Backward
            };
            let mut v = described;
            v["start_param"] = json!(first);
            v["amplitude"] = json!(amplitude);
            v["predicted_period"] = json!(2.0 * std::f64::consts::PI / h.omega);
            (c, v)
        }
    };
    let branch = continue_level_cycle(m, &start, parameter, &copts).map_err(failure)?;
    if a.model.json {
        return json::print(&json!({
            "model": m.info().name,
            "state_names": m.info().state_names,
            "params": json::params(m.info(), &start.params),
            "param": a.param,
            "energy": energy,
            "range": [range.0, range.1],
            "hopf": hopf,
            "start": cycle_json(m, &start),
            "branch": branch_json(&branch),
        }));
    }
    outln!(
        "cycles of {} on E = {} from {} = {} (period {:.9}), {} in [{}, {}]: {} points",
        m.info().name,
        start.energy,
        a.param,
        branch.points.get(branch.start_index).map_or(f64::NAN, |p| p.param),
        start.period,
        a.param,
        range.0,
        range.1,
        branch.points.len()
    )?;
    for s in &branch.special_points {
        let p = &s.point;
        let line = special_line(
            s.kind.label(),
            &a.param,
            p.param,
            p.period,
            &p.state0,
            p.stability.label(),
            &s.note,
        );
        outln!("{line}")?;
    }
    Ok(())
}

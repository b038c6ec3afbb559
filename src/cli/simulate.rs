//! `sleigh simulate MODEL --state S --t-end T`: one trajectory of the reduced system with its
//! reconstruction in the plane, optionally sampled to CSV.

use super::args::SimulateArgs;
use super::{Failure, Outcome, json};
use serde_json::json;
use sleigh::{overrides, source};
use sleigh_analysis::integrate::{Integrator, Options};
use sleigh_analysis::reconstruct::Reconstructed;
use sleigh_generated::{Model, Parts};
use std::fmt::Write as _;

pub fn run(a: SimulateArgs) -> Outcome {
    let mut loaded = source::load(&a.model.model)?;
    let params =
        overrides::apply_set(loaded.model.info(), loaded.model.params(), &a.model.set).map_err(Failure::Input)?;
    loaded.model.set_params(&params);
    if a.conservative {
        loaded.model.set_parts(Parts::CONSERVATIVE);
    }
    let x0 = overrides::parse_state(loaded.model.info(), &a.state, "--state").map_err(Failure::Input)?;
    let groups = loaded.model.info().group_names.len();
    let g0 = match &a.group {
        Some(text) => {
            let v: Vec<f64> = text
                .split(',')
                .map(|s| overrides::parse_number(s, "--group"))
                .collect::<Result<_, _>>()
                .map_err(Failure::Input)?;
            if v.len() != groups {
                return Err(Failure::Input(format!(
                    "--group: {} values given, but the model has {groups} group coordinates ({})",
                    v.len(),
                    loaded.model.info().group_names.join(", ")
                )));
            }
            v
        }
        None => vec![0.0; groups],
    };
    if !(a.t_end.is_finite() && a.t_end > 0.0) {
        return Err(Failure::Input(format!(
            "--t-end: {} must be a positive number",
            a.t_end
        )));
    }
    if !(a.rtol > 0.0 && a.rtol < 1.0 && a.atol > 0.0) {
        return Err(Failure::Input(
            "--rtol must lie in (0, 1) and --atol be positive".into(),
        ));
    }
    let samples = a.samples.max(1);
    let model = Reconstructed::new(loaded.model);
    let n = model.reduced_dim();
    let outputs = model.inner.info().output_names.len();
    let mut start = x0.clone();
    start.extend(&g0);
    let opts = Options {
        max_steps: a.max_steps,
        ..Options::with_tol(a.rtol, a.atol)
    };
    let mut integrator = Integrator::for_model(&model);
    let mut csv = String::new();
    let mut row = vec![0.0; outputs];
    if a.csv.is_some() {
        let info = model.info();
        let _ = writeln!(
            csv,
            "t,{},{}energy",
            info.state_names.join(","),
            model
                .inner
                .info()
                .output_names
                .iter()
                .map(|o| format!("{o},"))
                .collect::<String>()
        );
    }
    let times: Vec<f64> = (0..=samples).map(|k| a.t_end * k as f64 / samples as f64).collect();
    let record = a.csv.is_some();
    let result = integrator.sample(&model, 0.0, &start, &times, &opts, |t, x| {
        if record {
            model.outputs_at(x, &mut row);
            let values: Vec<String> = x.iter().chain(&row).map(|v| format!("{v:e}")).collect();
            let _ = writeln!(csv, "{t:e},{},{:e}", values.join(","), model.energy(x));
        }
    });
    let flow = result.map_err(|e| Failure::Numerical(format!("simulate {}: {e}", model.inner.info().name)))?;
    if let Some(path) = &a.csv {
        std::fs::write(path, &csv).map_err(|e| Failure::Input(format!("cannot write {}: {e}", path.display())))?;
    }
    let e0 = model.energy(&start);
    let e1 = model.energy(&flow.x);
    let drift = (e1 - e0).abs() / e0.abs().max(f64::MIN_POSITIVE);
    let mut path = vec![0.0; outputs];
    model.outputs_at(&flow.x, &mut path);
    if !a.model.json {
        println!(
            "{} from t = 0 to {}: {} steps",
            model.inner.info().name,
            a.t_end,
            flow.stats.accepted_steps
        );
        println!("  state_end = {:?}", &flow.x[..n]);
        println!("  energy {e0:.12e} -> {e1:.12e} (relative drift {drift:.2e})");
        return Ok(());
    }
    json::print(&json!({
        "t_end": flow.t,
        "state_end": &flow.x[..n],
        "group_end": &flow.x[n..],
        "energy_start": e0,
        "energy_end": e1,
        "energy_drift": drift,
        "path_end": path,
        "output_names": model.inner.info().output_names,
        "steps": flow.stats.accepted_steps,
        "rejected_steps": flow.stats.rejected_steps,
        "rhs_evaluations": flow.stats.rhs_evals,
        "parts": if a.conservative { "conservative" } else { "all" },
    }));
    Ok(())
}

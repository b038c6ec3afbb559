//! `sleigh simulate MODEL --state S --t-end T`: one trajectory of the reduced system with its
//! reconstruction in the plane, optionally sampled to CSV.

use super::args::SimulateArgs;
use super::out::{self, outln};
use super::{Failure, Outcome, json};
use serde_json::json;
use sleigh::continued::Front;
use sleigh::output_file::OutputFile;
use sleigh::simulation;
use sleigh::{overrides, source};
use sleigh_analysis::integrate::IntegrationError;
use sleigh_analysis::integrate::{Integrator, Options};
use sleigh_analysis::reconstruct::Reconstructed;
use sleigh_generated::{Model, Parts};
use std::io::Write;

pub fn run(a: SimulateArgs) -> Outcome {
    let mut loaded = source::load(&a.model.model)?;
    let params =
        overrides::apply_set(loaded.model.info(), loaded.model.params(), &a.model.set).map_err(Failure::Input)?;
    loaded.model.set_params(&params);
    if a.conservative {
        loaded.model.set_parts(Parts::CONSERVATIVE);
    }
    let x0 = overrides::parse_state(loaded.model.info(), &a.state, "--state").map_err(Failure::Input)?;
    let g0 = overrides::parse_group(loaded.model.info(), a.group.as_deref(), "--group").map_err(Failure::Input)?;
    let settings = simulation::Settings {
        t_end: a.t_end,
        samples: a.samples,
        rtol: a.rtol,
        atol: a.atol,
        group0: &g0,
    };
    simulation::check(loaded.model.info(), &settings, Front::Cli).map_err(Failure::Input)?;
    if let (Some(path), sleigh::source::Origin::Interpreted(spec)) = (&a.csv, &loaded.origin) {
        out::refuse_overwrite(path, "--csv", &[spec])?;
    }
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
    let flow = match &a.csv {
        None => integrator.flow(&model, 0.0, &start, a.t_end, &opts),
        Some(path) => {
            // Rows are written as they are computed (any --samples in constant memory), to a
            // file that appears only once the run has succeeded.
            let mut csv = OutputFile::create(path).map_err(|e| out::file_failure(path, e))?;
            let info = model.info();
            let constraints = &model.inner.info().constraint_names;
            let header = writeln!(
                csv,
                "t,{},{}energy{}",
                info.state_names.join(","),
                model
                    .inner
                    .info()
                    .output_names
                    .iter()
                    .map(|o| format!("{o},"))
                    .collect::<String>(),
                constraints.iter().map(|c| format!(",lambda_{c}")).collect::<String>()
            );
            let mut failed = header.err();
            let mut row = vec![0.0; outputs];
            let mut lambda = vec![0.0; constraints.len()];
            let result = integrator.sample_evenly(&model, 0.0, &start, a.t_end, a.samples, &opts, |t, x| {
                model.outputs_at(x, &mut row);
                model.inner.constraint_forces(t, &x[..n], &x[n..], &mut lambda);
                let written = write_row(&mut csv, t, x, &row, model.energy_at(t, x), &lambda);
                failed = written.err();
                failed.is_none()
            });
            if let Some(e) = failed {
                return Err(out::file_failure(path, e));
            }
            let flow = result.map_err(|e| simulate_failure(&model, e))?;
            csv.commit().map_err(|e| out::file_failure(path, e))?;
            Ok(flow)
        }
    };
    let flow = flow.map_err(|e| simulate_failure(&model, e))?;
    let e0 = model.energy_at(0.0, &start);
    let e1 = model.energy_at(flow.t, &flow.x);
    let drift = (e1 - e0).abs() / e0.abs().max(f64::MIN_POSITIVE);
    let mut path = vec![0.0; outputs];
    model.outputs_at(&flow.x, &mut path);
    if !a.model.json {
        outln!(
            "{} from t = 0 to {}: {} steps",
            model.inner.info().name,
            a.t_end,
            flow.stats.accepted_steps
        )?;
        outln!("  state_end = {:?}", &flow.x[..n])?;
        outln!("  energy {e0:.12e} -> {e1:.12e} (relative drift {drift:.2e})")?;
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
    }))?;
    Ok(())
}

fn write_row(
    csv: &mut impl Write,
    t: f64,
    x: &[f64],
    outputs: &[f64],
    energy: f64,
    lambda: &[f64],
) -> std::io::Result<()> {
    write!(csv, "{t:e}")?;
    for v in x.iter().chain(outputs).chain([&energy]).chain(lambda) {
        write!(csv, ",{v:e}")?;
    }
    writeln!(csv)
}

fn simulate_failure(model: &Reconstructed<Box<dyn sleigh_generated::Model>>, e: IntegrationError) -> Failure {
    Failure::Numerical(format!("simulate {}: {e}", model.inner.info().name))
}

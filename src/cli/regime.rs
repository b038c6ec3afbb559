//! `sleigh regime`: a map in two parameters of the largest Lyapunov exponent and the period of
//! the attractor ([`sleigh::regime`]), a sharded sweep like `sleigh basin` (`sleigh merge`
//! joins the shards).

use super::args::RegimeArgs;
use super::out::{self, note, out};
use super::{Failure, Outcome};
use sleigh::regime::{Regime, RegimeSettings};
use sleigh::sweep::Task;
use sleigh::{overrides, source};
use sleigh_generated::Model;

/// A setting as spelt on the command line.
fn flag(setting: &str) -> String {
    format!("--{}", setting.replace('_', "-"))
}

pub fn run(a: RegimeArgs) -> Outcome {
    let loaded = source::load(&a.model.model)?;
    let params =
        overrides::apply_set(loaded.model.info(), loaded.model.params(), &a.model.set).map_err(Failure::Input)?;
    let (mut model, origin) = (loaded.model, loaded.origin);
    model.set_params(&params);
    let settings = RegimeSettings {
        base: overrides::parse_state(model.info(), &a.state, "--state").map_err(Failure::Input)?,
        x: overrides::parse_axis(&a.x, "--x").map_err(Failure::Input)?,
        y: overrides::parse_axis(&a.y, "--y").map_err(Failure::Input)?,
        transient: a.transient,
        periods: a.periods,
        max_period: a.max_period,
        subdivisions: a.subdivisions,
        threshold: a.threshold,
        forcing_param: a.forcing_param.clone(),
        max_steps: a.max_steps,
    };
    let regime = Regime::new(&*model, settings, flag).map_err(Failure::Input)?;
    if let (Some(path), sleigh::source::Origin::Interpreted(spec)) = (&a.output, &origin) {
        out::refuse_overwrite(path, "-o", &[spec])?;
    }
    let task = Task::new(a.shard.task_id, a.shard.tasks).map_err(|e| Failure::Input(e.to_string()))?;
    // Each worker thread gets its own model (the cells set its parameters); the one loaded
    // above goes first, the others are loaded the same way with the same overrides.
    let first = std::sync::Mutex::new(Some(model));
    let make = || -> Box<dyn Model> {
        if let Some(m) = first.lock().ok().and_then(|mut f| f.take()) {
            return m;
        }
        let mut m = match source::load(&a.model.model) {
            Ok(l) => l.model,
            Err(e) => panic!("the model loaded once failed to load again: {}", e.0),
        };
        m.set_params(&params);
        m
    };
    let shard = regime
        .shard(&make, task, a.shard.threads, a.quiet)
        .map_err(Failure::Numerical)?;
    if let Some(warning) = shard.warning() {
        note!("{warning}");
    }
    match &a.output {
        Some(path) => out::write_file(path, shard.text.as_bytes()),
        None => out!("{}", shard.text),
    }
}

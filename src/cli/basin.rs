//! `sleigh basin`: which gait each initial condition of a grid reaches ([`sleigh::basin`]). The
//! grid is a sharded sweep (`--task-id I --tasks N`, one shard per task, `sleigh merge` joins
//! them byte for byte).

use super::args::BasinArgs;
use super::out::{self, note, out};
use super::{Failure, Outcome};
use sleigh::basin::{Basin, BasinError, BasinSettings};
use sleigh::sweep::Task;
use sleigh::{overrides, source};

/// A setting as spelt on the command line.
fn flag(setting: &str) -> String {
    format!("--{}", setting.replace('_', "-"))
}

fn failure(e: BasinError) -> Failure {
    match e {
        BasinError::Input(m) => Failure::Input(m),
        BasinError::Numerical(m) => Failure::Numerical(m),
    }
}

pub fn run(a: BasinArgs) -> Outcome {
    let mut loaded = source::load(&a.model.model)?;
    let params =
        overrides::apply_set(loaded.model.info(), loaded.model.params(), &a.model.set).map_err(Failure::Input)?;
    loaded.model.set_params(&params);
    let (model, origin) = (loaded.model, loaded.origin);
    let settings = BasinSettings {
        base: overrides::parse_state(model.info(), &a.base, "--base").map_err(Failure::Input)?,
        x: overrides::parse_axis(&a.x, "--x").map_err(Failure::Input)?,
        y: overrides::parse_axis(&a.y, "--y").map_err(Failure::Input)?,
        periods: a.periods,
        observe: a.observe.clone(),
        threshold: a.threshold,
        forcing_param: a.forcing_param.clone(),
        max_steps: a.max_steps,
    };
    let basin = Basin::new(&*model, settings, flag).map_err(failure)?;
    if let (Some(path), sleigh::source::Origin::Interpreted(spec)) = (&a.output, &origin) {
        out::refuse_overwrite(path, "-o", &[spec])?;
    }
    let task = Task::new(a.shard.task_id, a.shard.tasks).map_err(|e| Failure::Input(e.to_string()))?;
    let shard = basin.shard(&*model, task, a.shard.threads, a.quiet).map_err(failure)?;
    if let Some(warning) = shard.warning(flag, a.max_steps) {
        note!("{warning}");
    }
    match &a.output {
        Some(path) => out::write_file(path, shard.text.as_bytes()),
        None => out!("{}", shard.text),
    }
}

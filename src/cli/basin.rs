//! `sleigh basin`: which gait each initial condition of a grid reaches ([`sleigh::basin`]). The
//! grid is a sharded sweep (`--task-id I --tasks N`, one shard per task, `sleigh merge` joins
//! them byte for byte).

use super::args::BasinArgs;
use super::out::{self, note, out};
use super::{Failure, Outcome};
use sleigh::basin::{Basin, BasinAxis, BasinError, BasinSettings};
use sleigh::sweep::Task;
use sleigh::{overrides, source};

/// `NAME=LO:HI:N`.
fn axis(text: &str, flag: &str) -> Result<BasinAxis, Failure> {
    let bad = || Failure::Input(format!("{flag}: `{text}` is not of the form NAME=LO:HI:N"));
    let (name, rest) = text.split_once('=').ok_or_else(bad)?;
    let parts: Vec<&str> = rest.split(':').collect();
    if parts.len() != 3 {
        return Err(bad());
    }
    let lo = overrides::parse_number(parts[0], flag).map_err(Failure::Input)?;
    let hi = overrides::parse_number(parts[1], flag).map_err(Failure::Input)?;
    let n: usize = parts[2].trim().parse().map_err(|_| bad())?;
    Ok(BasinAxis {
        state: name.trim().to_string(),
        lo,
        hi,
        n,
    })
}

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
        x: axis(&a.x, "--x")?,
        y: axis(&a.y, "--y")?,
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
    let shard = basin.shard(&*model, task, a.shard.threads).map_err(failure)?;
    if let Some(warning) = shard.warning(flag, a.max_steps) {
        note!("{warning}");
    }
    match &a.output {
        Some(path) => out::write_file(path, shard.text.as_bytes()),
        None => out!("{}", shard.text),
    }
}

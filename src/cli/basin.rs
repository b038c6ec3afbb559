//! `sleigh basin`: which gait each initial condition of a grid reaches. Each start is integrated
//! for K forcing periods, then the time average of one state component over one more period
//! classifies it (|mean| above a threshold: "turning", else "straight"). The grid is a sharded
//! sweep (`--task-id I --tasks N`, one shard per task, `sleigh merge` joins them byte for byte).

use super::args::BasinArgs;
use super::{Failure, Outcome};
use sleigh::sweep::{Axis, Cell, Grid, Sweep, Task};
use sleigh::{overrides, source};
use sleigh_analysis::integrate::Options;
use sleigh_analysis::periodic::settled_mean;
use sleigh_generated::Model;

/// `NAME=LO:HI:N`.
fn axis(text: &str, flag: &str) -> Result<(String, f64, f64, usize), Failure> {
    let bad = || Failure::Input(format!("{flag}: `{text}` is not of the form NAME=LO:HI:N"));
    let (name, rest) = text.split_once('=').ok_or_else(bad)?;
    let parts: Vec<&str> = rest.split(':').collect();
    if parts.len() != 3 {
        return Err(bad());
    }
    let lo = overrides::parse_number(parts[0], flag).map_err(Failure::Input)?;
    let hi = overrides::parse_number(parts[1], flag).map_err(Failure::Input)?;
    let n: usize = parts[2].trim().parse().map_err(|_| bad())?;
    if !(lo < hi) || n < 2 {
        return Err(Failure::Input(format!(
            "{flag}: need LO < HI and at least 2 points, got `{text}`"
        )));
    }
    Ok((name.trim().to_string(), lo, hi, n))
}

pub fn run(a: BasinArgs) -> Outcome {
    let mut loaded = source::load(&a.model.model)?;
    let params =
        overrides::apply_set(loaded.model.info(), loaded.model.params(), &a.model.set).map_err(Failure::Input)?;
    loaded.model.set_params(&params);
    let model = loaded.model;
    let info = model.info().clone();
    let base = overrides::parse_state(&info, &a.base, "--base").map_err(Failure::Input)?;
    let index = |name: &str, flag: &str| {
        info.state_index(name).ok_or_else(|| {
            Failure::Input(format!(
                "{flag}: `{name}` is not a state of `{}` ({})",
                info.name,
                info.state_names.join(", ")
            ))
        })
    };
    let (xn, xlo, xhi, xcount) = axis(&a.x, "--x")?;
    let (yn, ylo, yhi, ycount) = axis(&a.y, "--y")?;
    let (ix, iy) = (index(&xn, "--x")?, index(&yn, "--y")?);
    let observe = index(&a.observe, "--observe")?;
    let Some(omega) = info.parameter_index(&a.forcing_param).map(|k| model.params()[k]) else {
        return Err(Failure::Input(format!(
            "model `{}` has no parameter `{}`",
            info.name, a.forcing_param
        )));
    };
    if !(a.threshold.is_finite() && a.threshold >= 0.0) {
        return Err(Failure::Input(format!(
            "--threshold: {} must be a finite non-negative number",
            a.threshold
        )));
    }
    if !(omega > 0.0) || a.periods == 0 {
        return Err(Failure::Input(
            "the forcing frequency must be positive and --periods at least 1".into(),
        ));
    }
    let task = Task::new(a.shard.task_id, a.shard.tasks).map_err(|e| Failure::Input(e.to_string()))?;
    let grid = Grid::product(vec![
        Axis::linspace(&xn, xlo, xhi, xcount),
        Axis::linspace(&yn, ylo, yhi, ycount),
    ])
    .map_err(|e| Failure::Input(e.to_string()))?;
    let identity = format!(
        "basin {} params={:?} base={:?} periods={} observe={} threshold={:?}",
        info.name,
        model.params(),
        base,
        a.periods,
        a.observe,
        a.threshold
    );
    let columns = vec![format!("mean_{}", a.observe), "gait".to_string()];
    let sweep = Sweep::new(identity, grid, columns).map_err(|e| Failure::Input(e.to_string()))?;
    let period = 2.0 * std::f64::consts::PI / omega;
    let opts = Options::with_tol(1e-9, 1e-11);
    let classify = |p: &[f64]| -> Vec<Cell> {
        let mut x0 = base.clone();
        x0[ix] = p[0];
        x0[iy] = p[1];
        match settled_mean(&*model, &x0, period, a.periods, observe, 64, &opts) {
            Ok(mean) => {
                let gait = if mean.abs() > a.threshold {
                    "turning"
                } else {
                    "straight"
                };
                vec![Cell::Float(mean), Cell::Text(gait.into())]
            }
            Err(_) => vec![Cell::Float(f64::NAN), Cell::Text("failed".into())],
        }
    };
    let text = sweep
        .run(task, a.shard.threads, classify)
        .map_err(|e| Failure::Numerical(e.to_string()))?;
    match &a.output {
        Some(path) => {
            std::fs::write(path, text).map_err(|e| Failure::Input(format!("cannot write {}: {e}", path.display())))
        }
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

//! `sleigh basin`: which gait each initial condition of a grid reaches. Each start is integrated
//! for K forcing periods, then the time average of one state component over one more period
//! classifies it (|mean| above a threshold: "turning", else "straight"). The grid is a sharded
//! sweep (`--task-id I --tasks N`, one shard per task, `sleigh merge` joins them byte for byte).

use super::args::BasinArgs;
use super::orbit;
use super::out::{self, note, out};
use super::{Failure, Outcome};
use sleigh::sweep::{Axis, Cell, Grid, Sweep, Task};
use sleigh::{overrides, source};
use sleigh_analysis::integrate::{IntegrationError, Options};
use sleigh_analysis::periodic::settled_mean;
use sleigh_generated::Model;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Points along one axis at most: the axis values are kept in memory (8 bytes each), and a
/// million by a million cells is already beyond any cluster's time.
const MAX_AXIS_POINTS: usize = 1_000_000;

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
    if !(hi - lo).is_finite() {
        return Err(Failure::Input(format!(
            "{flag}: the width HI - LO of `{text}` overflows a float, so the grid points would be NaN; give a narrower range"
        )));
    }
    if n > MAX_AXIS_POINTS {
        return Err(Failure::Input(format!(
            "{flag}: {n} points along one axis is more than the {MAX_AXIS_POINTS} allowed; use fewer points"
        )));
    }
    Ok((name.trim().to_string(), lo, hi, n))
}

pub fn run(a: BasinArgs) -> Outcome {
    let mut loaded = source::load(&a.model.model)?;
    let params =
        overrides::apply_set(loaded.model.info(), loaded.model.params(), &a.model.set).map_err(Failure::Input)?;
    loaded.model.set_params(&params);
    let (model, origin) = (loaded.model, loaded.origin);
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
    // The forcing first: without one, no other setting of a basin means anything.
    let forcing = orbit::forcing_param(&*model, a.forcing_param.as_deref())?;
    let Some(omega) = info.parameter_index(&forcing).map(|k| model.params()[k]) else {
        return Err(Failure::Input(format!(
            "model `{}` has no forcing-frequency parameter `{forcing}`; a basin of gaits needs a periodically forced model (name its frequency with --forcing-param)",
            info.name
        )));
    };
    if !(omega > 0.0) || a.periods == 0 {
        return Err(Failure::Input(
            "the forcing frequency must be positive and --periods at least 1".into(),
        ));
    }
    orbit::check_forcing(&*model, &forcing, &base)?;
    let Some(observed) = a.observe.as_deref().or(info.locomotion.heading_rate.as_deref()) else {
        return Err(Failure::Input(format!(
            "--observe: model `{}` declares no heading rate ([locomotion] heading_rate in its spec); name the \
             state component whose mean classifies the gait ({})",
            info.name,
            info.state_names.join(", ")
        )));
    };
    let observe = index(observed, "--observe")?;
    if !(a.threshold.is_finite() && a.threshold >= 0.0) {
        return Err(Failure::Input(format!(
            "--threshold: {} must be a finite non-negative number",
            a.threshold
        )));
    }
    if let (Some(path), sleigh::source::Origin::Interpreted(spec)) = (&a.output, &origin) {
        out::refuse_overwrite(path, "-o", &[spec])?;
    }
    let task = Task::new(a.shard.task_id, a.shard.tasks).map_err(|e| Failure::Input(e.to_string()))?;
    let grid = Grid::product(vec![
        Axis::linspace(&xn, xlo, xhi, xcount),
        Axis::linspace(&yn, ylo, yhi, ycount),
    ])
    .map_err(|e| Failure::Input(e.to_string()))?;
    let identity = format!(
        "basin {} params={:?} base={:?} periods={} observe={} threshold={:?} max_steps={}",
        info.name,
        model.params(),
        base,
        a.periods,
        observed,
        a.threshold,
        a.max_steps
    );
    let columns = vec![format!("mean_{observed}"), "gait".to_string(), "failure".to_string()];
    let sweep = Sweep::new(identity, grid, columns).map_err(|e| Failure::Input(e.to_string()))?;
    let period = 2.0 * std::f64::consts::PI / omega;
    let opts = Options {
        max_steps: a.max_steps,
        ..Options::with_tol(1e-9, 1e-11)
    };
    let failures: [AtomicUsize; FAILURES.len()] = Default::default();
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
                vec![Cell::Float(mean), Cell::Text(gait.into()), Cell::Text(String::new())]
            }
            Err(e) => {
                let k = failure_kind(&e);
                failures[k].fetch_add(1, Ordering::Relaxed);
                vec![
                    Cell::Float(f64::NAN),
                    Cell::Text("failed".into()),
                    Cell::Text(FAILURES[k].0.into()),
                ]
            }
        }
    };
    let text = sweep
        .run(task, a.shard.threads, classify)
        .map_err(|e| Failure::Numerical(e.to_string()))?;
    let counts: Vec<usize> = failures.iter().map(|c| c.load(Ordering::Relaxed)).collect();
    let failed: usize = counts.iter().sum();
    if failed > 0 {
        let reasons: Vec<String> = counts
            .iter()
            .zip(FAILURES)
            .filter(|(c, _)| **c > 0)
            .map(|(c, (word, why))| format!("{c} {why} ({word})"))
            .collect();
        let hint = if counts[0] > 0 {
            format!("; raise --max-steps (now {}) or lower --periods", a.max_steps)
        } else {
            String::new()
        };
        note!(
            "warning: {failed} of the task's cells failed: {}{hint}; their gait is `failed` and the failure column says why",
            reasons.join(", ")
        );
    }
    match &a.output {
        Some(path) => out::write_file(path, text.as_bytes()),
        None => out!("{text}"),
    }
}

/// The failure column's words, and what they mean. The step limit comes first (see the hint).
const FAILURES: [(&str, &str); 4] = [
    ("step_limit", "hit the step limit"),
    ("step_underflow", "needed steps below the time resolution"),
    ("blow_up", "blew up (non-finite state)"),
    ("invalid", "could not be integrated"),
];

fn failure_kind(e: &IntegrationError) -> usize {
    match e {
        IntegrationError::MaxStepsExceeded { .. } => 0,
        IntegrationError::StepSizeUnderflow { .. } => 1,
        IntegrationError::NonFinite { .. } => 2,
        IntegrationError::InvalidInput { .. } => 3,
    }
}

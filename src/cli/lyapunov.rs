//! `sleigh lyapunov`: the Lyapunov spectrum along the trajectory from a state
//! ([`sleigh_analysis::lyapunov`]).

use super::args::LyapunovArgs;
use super::out::{note, outln};
use super::{Failure, Outcome, json};
use serde_json::json;
use sleigh::{overrides, report, source};
use sleigh_analysis::integrate::Options;
use sleigh_analysis::lyapunov::{Estimate, LyapunovError, LyapunovOptions, lyapunov_spectrum};

fn failure(e: LyapunovError) -> Failure {
    match e {
        LyapunovError::InvalidInput { .. } => Failure::Input(e.to_string()),
        other => Failure::Numerical(other.to_string()),
    }
}

/// At most `count` of `running`, evenly spread by index, the last one always among them.
pub(crate) fn subsample(running: &[Estimate], count: usize) -> Vec<&Estimate> {
    let n = running.len();
    if n <= count {
        return running.iter().collect();
    }
    (1..=count).map(|k| &running[k * n / count - 1]).collect()
}

pub fn run(a: LyapunovArgs) -> Outcome {
    let mut loaded = source::load(&a.model.model)?;
    let params =
        overrides::apply_set(loaded.model.info(), loaded.model.params(), &a.model.set).map_err(Failure::Input)?;
    loaded.model.set_params(&params);
    let m = &*loaded.model;
    let state = overrides::parse_state(m.info(), &a.state, "--state").map_err(Failure::Input)?;
    let options = LyapunovOptions {
        transient: a.transient,
        interval: a.interval,
        t_end: a.t_end,
        integration: Options {
            max_steps: a.max_steps,
            ..Options::with_tol(a.rtol, a.atol)
        },
    };
    let s = lyapunov_spectrum(m, &state, &options).map_err(failure)?;
    let info = m.info();
    if let Some(w) = report::liouville_warning(&s, "--rtol and --atol") {
        note!("{w}");
    }
    if !a.model.json {
        outln!(
            "Lyapunov exponents of {} over t = {}..{}: {:?}",
            info.name,
            a.transient,
            s.t,
            s.exponents
        )?;
        outln!(
            "  sum {:.10e}, mean trace of J {:.10e} (difference {:.2e})",
            s.sum,
            s.mean_trace,
            s.liouville_difference
        )?;
        if let Some(f) = s.flow {
            outln!(
                "  autonomous: exponent {} is the flow direction's (its own estimate {:.3e})",
                f.index,
                f.exponent
            )?;
        }
        return Ok(());
    }
    let running: Vec<_> = subsample(&s.running, a.running)
        .into_iter()
        .map(|e| json!({"t": e.t, "exponents": e.exponents}))
        .collect();
    json::print(&json!({
        "model": info.name,
        "state_names": info.state_names,
        "params": json::params(info, m.params()),
        "state": state,
        "transient": a.transient,
        "interval": a.interval,
        "t_end": a.t_end,
        "rtol": a.rtol,
        "atol": a.atol,
        "exponents": s.exponents,
        "sum": s.sum,
        "mean_trace": s.mean_trace,
        "liouville_difference": s.liouville_difference,
        "zero_exponent": s.flow.map(|f| json!({"index": f.index, "flow_exponent": f.exponent})),
        "final_state": s.state,
        "steps": s.steps,
        "running": running,
    }))?;
    Ok(())
}

//! `sleigh continue-zero`: a user zero of an orbit branch (an observable at a value, the slip
//! boundary `friction_utilisation=1` among them) followed as a curve in two parameters.

use super::args::ContinueZeroArgs;
use super::orbit::{
    curve_ranges, curve_run_options, failure, friction, nth_start, orbit_options, pairs, prepare, user_zeros, weight,
};
use super::out::outln;
use super::{Failure, Outcome, json};
use serde_json::json;
use sleigh::{overrides, progress};
use sleigh_analysis::linalg::pairs as complex_pairs;
use sleigh_analysis::periodic::{
    OrbitSpecialKind, SummaryOptions, ZeroStart, continue_orbit, continue_zero, locate_user_zeros,
};

pub fn run(a: ContinueZeroArgs) -> Outcome {
    let mut model = prepare(&a.model.model, &a.model.set)?;
    let guess = overrides::parse_state(model.info(), &a.curve.guess, "--guess").map_err(Failure::Input)?;
    let [range, range2, curve_range] = curve_ranges(
        &*model,
        (&a.curve.param, &a.curve.param2),
        (&a.curve.range, &a.curve.range2),
        a.curve.curve_range.as_deref(),
    )?;
    let weight = weight(&*model, &a.weight)?;
    let friction = friction(&*model, &a.friction)?;
    let zeros = user_zeros(&*model, std::slice::from_ref(&a.zero), weight, friction)?;
    let orbit = orbit_options(&*model, &guess, a.curve.periods, a.curve.forcing_param.as_deref())?;
    let (mut options, mut curve_options) = curve_run_options(
        orbit,
        [range, range2, curve_range],
        a.curve.branch_max_points,
        a.curve.max_points,
    );
    let summary = SummaryOptions::default();
    // One progress line for both runs: the branch, then the curve from its zero.
    let (start, curve) = progress::observed("continue-zero", a.curve.quiet, |observer| {
        options.continuation.observer = observer.clone();
        curve_options.continuation.observer = observer;
        let mut branch = continue_orbit(&mut *model, &guess, &a.curve.param, &options).map_err(failure)?;
        locate_user_zeros(&mut *model, &mut branch, &zeros, &options, &summary).map_err(failure)?;
        let what = format!("UZ ({} = {})", zeros[0].name, zeros[0].value);
        let candidates: Vec<_> = branch.special(OrbitSpecialKind::UZ(0)).collect();
        let values: Vec<f64> = candidates.iter().map(|special| special.param).collect();
        let special = candidates[nth_start(&a.curve.param, &values, &what, a.curve.special, range, curve_range)?];
        let start = ZeroStart::at(&branch, special).map_err(failure)?;
        let curve = continue_zero(
            &mut *model,
            &start,
            &a.curve.param2,
            &zeros[0],
            &curve_options,
            &summary,
        )
        .map_err(failure)?;
        Ok::<_, Failure>((start, curve))
    })?;
    let zero = &zeros[0];
    if !a.model.json {
        outln!(
            "curve of {} = {} through {} = {:.12}: {} points in ({}, {})",
            zero.name,
            zero.value,
            a.curve.param,
            start.value,
            curve.points.len(),
            a.curve.param,
            a.curve.param2
        )?;
        for e in &curve.ends {
            outln!(
                "  end at {} = {:.9}, {} = {:.9}: {}",
                a.curve.param,
                e.param,
                a.curve.param2,
                e.param2,
                e.note.as_deref().unwrap_or("")
            )?;
        }
        return Ok(());
    }
    json::print(&json!({
        "param": a.curve.param,
        "param2": a.curve.param2,
        "state_names": model.info().state_names,
        "zero": {"name": zero.name, "value": zero.value},
        "start": {"param": start.value, "state0": start.state0},
        "curve": curve.points.iter().map(|p| json!({
            "param": p.param, "param2": p.param2, "state0": p.state0, "observable": p.observable,
            "multipliers": pairs(&complex_pairs(&p.multipliers)), "stable": p.stable,
        })).collect::<Vec<_>>(),
        "ends": curve.ends.iter().map(|e| json!({
            "param": e.param, "param2": e.param2, "state0": e.state0, "note": e.note,
        })).collect::<Vec<_>>(),
    }))?;
    Ok(())
}

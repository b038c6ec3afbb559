//! Above the study's stability window: its Fig. 8 run (A = 1, Omega = 25, started at the
//! buckled fixed point) and its claim that there all tested initial conditions converge to
//! straight-motion cycles, tested against the turning gait of the branch's second stable
//! stretch (past the second fold) and a basin map at the same forcing.

use super::context::{Context, ReproduceError, csv};
use super::equilibria::buckled_locus;
use super::orbits::{Gaits, stable_stretches};
use super::study::{Ours, Printed, Reason};
use super::switching::{basin_map, gait, last_mean, stretch};
use crate::figures::{Figure, Series, Style};
use crate::models::two_link_sleigh::TwoLinkSleigh;
use sleigh_analysis::periodic::{OrbitOptions, OrbitSummary, SummaryOptions, find_orbit, summarize};
use sleigh_generated::Model;
use std::fmt::Write;

const OMEGA_INDEX: usize = 6;
/// The forcing frequency of the study's Fig. 8.
const OMEGA: f64 = 25.0;
/// The Fig. 8 run stops this many periods after it has fallen, or here.
const MAX_PERIODS: usize = 4000;
/// Basin cells integrated on to see where they end.
const CONFIRM: usize = 3;
/// A run ends on the turning gait when its mean w1 is within this fraction of the orbit's.
const ON_ORBIT: f64 = 0.01;

/// The Fig. 8 run, the turning gait at Omega = 25 and a basin map there.
pub fn above_window(cx: &mut Context, gaits: &Gaits) -> Result<String, ReproduceError> {
    let mut m = TwoLinkSleigh::default();
    let mut body = String::new();

    // The turning gait at Omega = 25, if a stable stretch of the branch covers it: Newton from
    // the branch point of that stretch nearest to 25.
    let stretch_25 = stable_stretches(&gaits.branch)
        .into_iter()
        .find(|r| r.from.min(r.to) < OMEGA && OMEGA < r.from.max(r.to));
    let turning = match stretch_25 {
        Some(r) => {
            let near = gaits
                .branch
                .points
                .iter()
                .filter(|p| p.stable && p.param >= r.from.min(r.to) && p.param <= r.from.max(r.to))
                .min_by(|a, b| (a.param - OMEGA).abs().total_cmp(&(b.param - OMEGA).abs()))
                .ok_or_else(|| cx.fail("the stable stretch through Ω = 25 has no points"))?;
            m.set_param(OMEGA_INDEX, OMEGA);
            let orbit = find_orbit(&m, &near.state0, &OrbitOptions::default()).map_err(|e| cx.fail(e))?;
            let summary = summarize(&m, &orbit, &SummaryOptions::default()).map_err(|e| cx.fail(e))?;
            let moduli: Vec<String> = orbit
                .floquet
                .multipliers
                .iter()
                .map(|c| format!("{:.6}", c.re.hypot(c.im)))
                .collect();
            let _ = writeln!(
                body,
                "The Ω branch of the turning gait (A = 1) has a stable stretch from Ω = {:.4} to {:.4}, past its \
                 second fold: the study's window ends below it. At Ω = {OMEGA} its orbit, by Newton from the branch \
                 point at Ω = {:.4}: state0 = ({:.6}, {:.6}, {:.6}, {:.6}), |μ| = {}, stable: **{}**, mean w1 = \
                 {:.4}, energy over the cycle [{:.3}, {:.3}].\n",
                r.from,
                r.to,
                near.param,
                orbit.state0[0],
                orbit.state0[1],
                orbit.state0[2],
                orbit.state0[3],
                moduli.join(", "),
                orbit.floquet.stable,
                turning_rate(&summary),
                summary.energy_range[0],
                summary.energy_range[1]
            );
            Some((orbit, summary))
        }
        None => {
            let _ = writeln!(body, "No stable stretch of the Ω branch covers Ω = {OMEGA}.\n");
            None
        }
    };

    // The study's Fig. 8 run: from the stable buckled fixed point of the conservative system
    // (E = 300), integrated at Omega = 25.
    let x0 = &gaits.buckled_start;
    let run = stretch(&mut m, OMEGA, 0.0, x0, MAX_PERIODS, true).map_err(|e| cx.fail(e))?;
    let end = last_mean(&run, 20);
    let _ = writeln!(
        body,
        "The study's Fig. 8 run (A = 1, Ω = {OMEGA}, started near the buckled fixed points): here from the stable \
         buckled fixed point of the conservative system at E = 300, ({:.6}, {:.6}, {:.6}, {:.6}) (the sources do \
         not give the study's initial condition), integrated for up to {MAX_PERIODS} periods. {}. Mean w1 over the \
         last 20 periods: {end:.4} ({} gait){}.\n",
        x0[0],
        x0[1],
        x0[2],
        x0[3],
        match run.fell_after {
            Some(p) => format!("It falls onto the straight gait after {p} periods of turning"),
            None => format!("It does not fall within {} periods", run.means.len()),
        },
        gait(end),
        match &turning {
            Some((_, s)) if run.fell_after.is_none() => {
                format!(", against {:.4} on the turning orbit at Ω = {OMEGA}", turning_rate(s))
            }
            _ => String::new(),
        }
    );
    cx.study.push(Printed {
        quantity: format!("the run of Fig. 8: at A = 1, Ω = {OMEGA} a run started near the buckled fixed points jumps to the straight gait (the gaits above the window)"),
        printed: "jumps to the straight gait".into(),
        ours: Ours::Claim {
            holds: run.fell_after.is_some(),
            finding: format!("from the buckled fixed point at E = 300 the run ends {} (mean w1 {end:.3})", gait(end)),
        },
        reason: Reason::ClaimFails,
        note: "the sources do not give the run's initial condition".into(),
    });
    cx.write(
        "data/fig8_run.csv",
        &csv(
            &["period", "t", "mean_w1", "u", "w1", "w2", "delta"],
            &run.means
                .iter()
                .zip(&run.strobe)
                .enumerate()
                .map(|(i, (p, x))| vec![(i + 1) as f64, p.0, p.1, x[0], x[1], x[2], x[3]])
                .collect::<Vec<_>>(),
        ),
    )?;
    let mut fig = Figure::new(
        format!("Fig. 8 of the study: a run at A = 1, Ω = {OMEGA} from the buckled fixed point"),
        "u",
        "w1 (rad/s)",
    );
    let (umin, umax) = run
        .strobe
        .iter()
        .fold((x0[0], x0[0]), |(a, b), x| (a.min(x[0]), b.max(x[0])));
    let locus: Vec<(f64, f64)> = buckled_locus(m.params(), (1..=400).map(|k| 0.1 * k as f64))
        .into_iter()
        .filter(|p| p[0] >= umin - 5.0 && p[0] <= umax + 5.0)
        .map(|p| (p[0], p[1]))
        .collect();
    fig = fig
        .with(Series::new(
            "buckled fixed points (c = 0, A = 0)",
            locus,
            Style::dashed(6).with_width(1),
        ))
        .with(Series::dots(
            "the run, once a period",
            run.strobe.iter().map(|x| (x[0], x[1])).collect(),
            0,
        ));
    body += &cx.figure(
        "fig8_run",
        &fig,
        &format!(
            "Fig. 8 of the study: the state once a forcing period, at A = 1, Ω = {OMEGA}, from the buckled fixed point; dashed: the locus of the conservative buckled fixed points"
        ),
    )?;

    // The claim, at Omega = 25: a basin map through the same code as at Omega = 21. With
    // c = 0.001 a run may turn for thousands of periods before it falls (the Fig. 8 run does),
    // so a cell that still turns after the map's 150 periods is only a candidate: the cells
    // nearest to the turning orbit's mean w1 are integrated on for up to MAX_PERIODS periods.
    let (basin_text, turning_cells) = basin_map(cx, OMEGA, 16, "basin_w1_delta_omega25", "basin_omega25")?;
    body += &basin_text;
    let mut confirmed = 0;
    let mut checks = String::new();
    if let Some((_, summary)) = &turning {
        let target = turning_rate(summary);
        let mut candidates = turning_cells.clone();
        candidates.sort_by(|a, b| (a[2].abs() - target).abs().total_cmp(&(b[2].abs() - target).abs()));
        for c in candidates.iter().take(CONFIRM) {
            let long =
                stretch(&mut m, OMEGA, 0.0, &[20.0, c[0], 0.0, c[1]], MAX_PERIODS, true).map_err(|e| cx.fail(e))?;
            let mean = last_mean(&long, 20);
            let on_orbit = long.fell_after.is_none() && (mean.abs() - target).abs() < ON_ORBIT * target;
            confirmed += on_orbit as usize;
            let _ = writeln!(
                checks,
                "| {:.4} | {:.4} | {:.4} | {} | {mean:.4} | {} |",
                c[0],
                c[1],
                c[2],
                long.means.len(),
                if on_orbit { "on the turning gait" } else { gait(mean) }
            );
        }
        let _ = writeln!(
            body,
            "\nThe turning cells after 150 periods have |mean w1| from {:.2} to {:.2}, against {target:.4} on the \
             turning orbit: most are still decaying along the buckled fixed points. The {} nearest to the orbit, \
             integrated on (until they fall, at most {MAX_PERIODS} periods; \"on the turning gait\": still turning \
             at the end, |mean w1| within {} % of the orbit's):\n\n\
             | w1(0) | δ(0) | mean w1 at 150 periods | periods run | mean w1 (last 20) | end |\n|---|---|---|---|---|---|\n{checks}",
            turning_cells.iter().map(|c| c[2].abs()).fold(f64::INFINITY, f64::min),
            turning_cells.iter().map(|c| c[2].abs()).fold(0.0, f64::max),
            candidates.len().min(CONFIRM),
            100.0 * ON_ORBIT
        );
    }
    let fig8_straight = gait(end) == "straight";
    let holds = confirmed == 0 && fig8_straight;
    let finding = format!(
        "at Ω = {OMEGA}: {confirmed} of the {} basin cells integrated on end on the stable turning gait (mean w1 {}), the Fig. 8 run ends {}",
        turning_cells.len().min(CONFIRM),
        turning
            .as_ref()
            .map_or("none".into(), |(_, s)| format!("{:.2}", turning_rate(s))),
        gait(end),
    );
    let _ = writeln!(
        body,
        "\nThe study's claim that above its window all tested initial conditions converge to straight-motion cycles, \
         at Ω = {OMEGA}: {}; {finding}.\n",
        if holds { "holds" } else { "does not hold" }
    );
    cx.study.push(Printed {
        quantity: format!("above the window all tested initial conditions converge to straight-motion cycles (tested at Ω = {OMEGA}: the gaits above the window)"),
        printed: "all converge to straight cycles".into(),
        ours: Ours::Claim { holds, finding },
        reason: Reason::ClaimFails,
        note: String::new(),
    });
    Ok(body)
}

/// The mean heading rate of an orbit of the sleigh, whose spec declares its heading rate (so
/// the summary has one); NaN, printed as such, if a spec without that role were given.
fn turning_rate(summary: &OrbitSummary) -> f64 {
    summary.turning_rate.unwrap_or(f64::NAN)
}

//! Beyond the study: multistability in time and in the initial conditions: what a stepped
//! forcing frequency Omega(t) does to the turning gait, and a basin map of which gait each
//! initial condition reaches. The report states what each run shows, computed, not assumed.

use super::context::{Context, ReproduceError};
use super::orbits::Gaits;
use crate::figures::{Figure, RefLine, Series};
use crate::models::two_link_sleigh::TwoLinkSleigh;
use crate::sweep::{Axis, Cell, Grid, Sweep, Task};
use sleigh_analysis::integrate::{Integrator, Options};
use sleigh_analysis::periodic::settled_mean;
use sleigh_generated::Model;
use std::fmt::Write;

const OMEGA_INDEX: usize = 6;

/// Integrates `periods` forcing periods at `omega` from `(t0, x0)`, appending (t, w1) samples
/// (16 per period) to `trace`; returns the end state.
fn run(
    m: &mut TwoLinkSleigh,
    omega: f64,
    t0: f64,
    x0: &[f64],
    periods: usize,
    trace: &mut Vec<(f64, f64)>,
) -> Result<(f64, Vec<f64>), String> {
    m.set_param(OMEGA_INDEX, omega);
    let period = 2.0 * std::f64::consts::PI / omega;
    let n = periods * 16;
    let times: Vec<f64> = (1..=n).map(|k| t0 + period * k as f64 / 16.0).collect();
    let mut integrator = Integrator::for_model(&*m);
    let flow = integrator
        .sample(&*m, t0, x0, &times, &Options::with_tol(1e-10, 1e-12), |t, x| {
            trace.push((t, x[1]))
        })
        .map_err(|e| e.to_string())?;
    Ok((flow.t, flow.x))
}

/// A run in which Omega is stepped 21 -> 17.5 -> 21, starting on the turning gait.
pub fn in_time(cx: &mut Context, gaits: &Gaits) -> Result<String, ReproduceError> {
    let mut m = TwoLinkSleigh::default();
    let below = 17.5;
    let mut trace = Vec::new();
    // On the turning gait at Omega = 21 for 50 periods, then Omega drops below the window's
    // lower fold, then returns to 21.
    let (t1, x1) = run(&mut m, 21.0, 0.0, &gaits.buckled.state0, 50, &mut trace).map_err(|e| cx.fail(e))?;
    let (t2, x2) = run(&mut m, below, t1, &x1, 400, &mut trace).map_err(|e| cx.fail(e))?;
    let (_, x3) = run(&mut m, 21.0, t2, &x2, 200, &mut trace).map_err(|e| cx.fail(e))?;
    let mean = |from: f64, to: f64| {
        let v: Vec<f64> = trace
            .iter()
            .filter(|(t, _)| *t > from && *t <= to)
            .map(|p| p.1)
            .collect();
        v.iter().sum::<f64>() / v.len().max(1) as f64
    };
    let t_end = trace.last().map(|p| p.0).unwrap_or(t2);
    let (m1, m2, m3) = (
        mean(0.0, t1),
        mean(t2 - 20.0 * 2.0 * std::f64::consts::PI / below, t2),
        mean(t_end - 5.0, t_end),
    );
    let mut fig = Figure::new("Stepping the forcing frequency: Ω = 21 → 17.5 → 21", "t", "w1 (rad/s)")
        .with(Series::line("w1", trace, 0));
    fig.ref_lines.push(RefLine::Vertical(t1));
    fig.ref_lines.push(RefLine::Vertical(t2));
    let gait = |mean: f64| if mean.abs() > 1.0 { "turning" } else { "straight" };
    let mut body = String::new();
    let _ = writeln!(
        body,
        "Starting on the T-periodic turning gait, Ω is stepped over time (16 samples per forcing period):\n\n\
         | phase | Ω | periods | mean w1 (end of phase) | gait |\n|---|---|---|---|---|\n\
         | 1 | 21 | 50 | {m1:.4} | {} |\n| 2 | {below} | 400 | {m2:.4} | {} |\n| 3 | 21 | 200 | {m3:.4} | {} |\n\n\
         Final state ({:.4}, {:.4}, {:.4}, {:.4}).\n",
        gait(m1),
        gait(m2),
        gait(m3),
        x3[0],
        x3[1],
        x3[2],
        x3[3]
    );
    if gait(m2) == "turning" {
        let _ = writeln!(
            body,
            "Below the lower fold of the T-periodic turning family (Ω < 18.6756) that orbit does not exist, yet in \
             this run the sleigh keeps turning: the motion it follows there is not T-periodic (no orbit of the \
             family to converge to) and is not analysed further here. The study's fall onto the straight gait \
             outside the window was not obtained with this protocol; it remains an open item of this reproduction.\n"
        );
    }
    body += &cx.figure(
        "omega_steps",
        &fig,
        "Turning rate w1(t) while Ω steps from 21 to 17.5 and back (vertical lines: the steps)",
    )?;
    Ok(body)
}

/// Which gait each initial condition (w1, delta) reaches at Omega = 21, with u = 20, w2 = 0.
pub fn basin(cx: &mut Context) -> Result<String, ReproduceError> {
    let m = TwoLinkSleigh::default();
    let (nw, nd, periods) = (24, 24, 150);
    let grid = Grid::product(vec![
        Axis::linspace("w1", -30.0, 30.0, nw),
        Axis::linspace("delta", -2.5, 2.5, nd),
    ])
    .map_err(|e| cx.fail(e))?;
    let sweep = Sweep::new(
        format!("reproduce basin u=20 w2=0 Omega=21 periods={periods}"),
        grid.clone(),
        vec!["mean_w1".into(), "gait".into()],
    )
    .map_err(|e| cx.fail(e))?;
    let period = 2.0 * std::f64::consts::PI / 21.0;
    let opts = Options::with_tol(1e-9, 1e-11);
    let text = sweep
        .run(Task::whole(), cx.options.threads, |p| {
            match settled_mean(&m, &[20.0, p[0], 0.0, p[1]], period, periods, 1, 32, &opts) {
                Ok(mean) => {
                    let gait = if mean > 1.0 {
                        "left"
                    } else if mean < -1.0 {
                        "right"
                    } else {
                        "straight"
                    };
                    vec![Cell::Float(mean), Cell::Text(gait.into())]
                }
                Err(_) => vec![Cell::Float(f64::NAN), Cell::Text("failed".into())],
            }
        })
        .map_err(|e| cx.fail(e))?;
    cx.write("data/basin_w1_delta.csv", &text)?;
    let mut classes: [Vec<(f64, f64)>; 4] = Default::default();
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() < 5 {
            continue;
        }
        let (w1, delta) = (
            cells[1].parse().unwrap_or(f64::NAN),
            cells[2].parse().unwrap_or(f64::NAN),
        );
        let k = match cells[4] {
            "straight" => 0,
            "left" => 1,
            "right" => 2,
            _ => 3,
        };
        classes[k].push((w1, delta));
    }
    let names = ["straight gait", "turning left", "turning right", "failed"];
    let mut fig = Figure::new(
        "Basins of the gaits at Ω = 21, A = 1 (u = 20, w2 = 0 at t = 0)",
        "w1(0) (rad/s)",
        "δ(0) (rad)",
    );
    let mut counts = String::new();
    for (k, pts) in classes.into_iter().enumerate() {
        let _ = write!(counts, "{}: {}; ", names[k], pts.len());
        if !pts.is_empty() {
            fig = fig.with(Series::dots(names[k], pts, k));
        }
    }
    let mut body = String::new();
    let _ = writeln!(
        body,
        "A {nw} x {nd} grid of initial conditions (w1, δ) with u = 20, w2 = 0 was integrated for {periods} forcing \
         periods at Ω = 21 and classified by the mean of w1 over one more period (|mean| > 1: turning). Counts: \
         {counts}. The grid runs as a sweep (all cores; `sleigh basin ... --task-id I --tasks N` splits the same kind \
         of grid across machines, `sleigh merge` joins the shards byte for byte); data in data/basin_w1_delta.csv.\n"
    );
    body += &cx.figure(
        "basin",
        &fig,
        "Which gait each initial condition reaches (dots: grid points, coloured by gait)",
    )?;
    Ok(body)
}

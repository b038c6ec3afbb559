//! Beyond the study: multistability in time and in the initial conditions: what lowering the
//! forcing frequency below the window does to the turning gait (the fall onto the straight gait,
//! after a slow passage through the ghost of the fold), a gait switch driven by Omega(t) alone,
//! and a basin map of which gait each initial condition reaches. The report states what each run
//! shows, computed, not assumed.

use super::context::{Context, ReproduceError, csv};
use super::orbits::Gaits;
use crate::figures::{Figure, RefLine, Series};
use crate::models::two_link_sleigh::TwoLinkSleigh;
use crate::progress::Progress;
use crate::sweep::{Axis, Cell, Grid, Sweep, Task};
use sleigh_analysis::integrate::{Integrator, Options};
use sleigh_analysis::periodic::{OrbitSpecialKind, settled_mean};
use sleigh_generated::Model;
use std::fmt::Write;

const OMEGA_INDEX: usize = 6;
/// Samples per forcing period for the period means of w1.
const SAMPLES: usize = 16;
/// A run has fallen onto the straight gait once `|mean w1|` over a period stays below
/// [`TURNING`] for this many periods in a row.
const SETTLED: usize = 20;
/// `|mean w1|` above which a period counts as turning (the turning gait has `mean w1 ~ 20`,
/// the straight one `~ 1e-13`).
pub(super) const TURNING: f64 = 1.0;

/// A stretch of a run at one forcing frequency.
pub(super) struct Stretch {
    /// `(t at the end of the period, mean w1 over it)`, one per forcing period.
    pub means: Vec<(f64, f64)>,
    /// The state at the end of every period (the stroboscopic points).
    pub strobe: Vec<Vec<f64>>,
    pub t: f64,
    pub x: Vec<f64>,
    /// Periods before the first of [`SETTLED`] straight periods in a row, if that happened.
    pub fell_after: Option<usize>,
}

/// Integrates up to `max_periods` forcing periods at `omega` from `(t0, x0)`; with
/// `stop_on_fall`, stops [`SETTLED`] periods after the run has fallen onto the straight gait.
pub(super) fn stretch(
    m: &mut TwoLinkSleigh,
    omega: f64,
    t0: f64,
    x0: &[f64],
    max_periods: usize,
    stop_on_fall: bool,
) -> Result<Stretch, String> {
    m.set_param(OMEGA_INDEX, omega);
    let period = 2.0 * std::f64::consts::PI / omega;
    let mut integrator = Integrator::for_model(&*m);
    let options = Options::with_tol(1e-10, 1e-12);
    let mut out = Stretch {
        means: Vec::with_capacity(max_periods),
        strobe: Vec::with_capacity(max_periods),
        t: t0,
        x: x0.to_vec(),
        fell_after: None,
    };
    let mut straight_run = 0;
    // Chunks of 100 periods, so that a run that has fallen stops soon after.
    while out.means.len() < max_periods {
        let periods = (max_periods - out.means.len()).min(100);
        let base = out.t;
        let times: Vec<f64> = (1..=periods * SAMPLES)
            .map(|k| base + period * k as f64 / SAMPLES as f64)
            .collect();
        let mut sum = 0.0;
        let mut count = 0;
        let mut means = Vec::with_capacity(periods);
        let strobe = &mut out.strobe;
        let flow = integrator
            .sample(&*m, base, &out.x, &times, &options, |t, x| {
                sum += x[1];
                count += 1;
                if count == SAMPLES {
                    means.push((t, sum / SAMPLES as f64));
                    strobe.push(x.to_vec());
                    (sum, count) = (0.0, 0);
                }
            })
            .map_err(|e| e.to_string())?;
        for &(t, mean) in &means {
            out.means.push((t, mean));
            straight_run = if mean.abs() < TURNING { straight_run + 1 } else { 0 };
            if straight_run == SETTLED && out.fell_after.is_none() {
                out.fell_after = Some(out.means.len() - SETTLED);
            }
        }
        (out.t, out.x) = (flow.t, flow.x);
        if stop_on_fall && out.fell_after.is_some() {
            break;
        }
    }
    Ok(out)
}

/// `(a, b)` minimising `sum (a + b x_i - y_i)^2`.
fn least_squares_line(xs: &[f64], ys: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    let b = sxy / sxx;
    (my - b * mx, b)
}

pub(super) fn gait(mean: f64) -> &'static str {
    if mean.abs() > TURNING { "turning" } else { "straight" }
}

/// Mean of w1 over the last `k` periods of a stretch.
pub(super) fn last_mean(s: &Stretch, k: usize) -> f64 {
    let tail = &s.means[s.means.len().saturating_sub(k)..];
    tail.iter().map(|p| p.1).sum::<f64>() / tail.len().max(1) as f64
}

/// Below the window's lower fold: how long the sleigh keeps turning, and a run in which only
/// Omega(t) changes, 21 -> 17.5 -> 21, which switches the gait for good.
pub fn in_time(cx: &mut Context, gaits: &Gaits) -> Result<String, ReproduceError> {
    let mut m = TwoLinkSleigh::default();
    let fold = gaits
        .branch
        .special(OrbitSpecialKind::LP)
        .map(|s| s.param)
        .fold(f64::INFINITY, f64::min);
    let max_periods = 40_000;
    let mut body = String::new();
    let _ = writeln!(
        body,
        "Below the lower fold of the turning family (Ω_LP = {fold:.10}) its T-periodic orbit no longer exists. \
         Each run below starts on the turning orbit of Ω = 21 and is integrated at a lower Ω until the mean of w1 \
         over a forcing period has stayed below {TURNING} for {SETTLED} periods in a row (at most {max_periods} \
         periods; {SAMPLES} samples per period):\n\n\
         | Ω | Ω_LP − Ω | periods turning before the fall | time | mean w1 after |\n|---|---|---|---|---|"
    );
    let mut fall_fig = Figure::new(
        "Falling from the turning to the straight gait below the fold",
        "periods after Ω is lowered",
        "mean of w1 over a period (rad/s)",
    );
    let mut passages = Vec::new();
    let mut rows = Vec::new();
    for (k, omega) in [17.5, 18.0, 18.4, 18.6].into_iter().enumerate() {
        if omega >= fold {
            continue;
        }
        let run = stretch(&mut m, omega, 0.0, &gaits.buckled.state0, max_periods, true).map_err(|e| cx.fail(e))?;
        let period = 2.0 * std::f64::consts::PI / omega;
        let _ = writeln!(
            body,
            "| {omega} | {:.4} | {} | {} | {:.3e} |",
            fold - omega,
            run.fell_after
                .map_or(format!("> {max_periods} (no fall)"), |p| p.to_string()),
            run.fell_after
                .map_or("".to_string(), |p| format!("{:.0}", p as f64 * period)),
            last_mean(&run, SETTLED)
        );
        if let Some(p) = run.fell_after {
            passages.push((fold - omega, p as f64));
        }
        rows.extend(
            run.means
                .iter()
                .enumerate()
                .map(|(i, p)| vec![omega, (i + 1) as f64, p.0, p.1]),
        );
        let series: Vec<(f64, f64)> = run
            .means
            .iter()
            .enumerate()
            .map(|(i, p)| ((i + 1) as f64, p.1))
            .collect();
        fall_fig = fall_fig.with(Series::line(format!("Ω = {omega}"), series, k));
    }
    // Passage through the ghost of a saddle-node: its duration grows like (Omega_LP - Omega)^(-1/2),
    // on top of the approach to the ghost and the fall itself, which hardly depend on Omega.
    if passages.len() >= 3 {
        let xs: Vec<f64> = passages.iter().map(|p| p.0.powf(-0.5)).collect();
        let ys: Vec<f64> = passages.iter().map(|p| p.1).collect();
        let (a, b) = least_squares_line(&xs, &ys);
        let worst = xs
            .iter()
            .zip(&ys)
            .map(|(x, y)| ((a + b * x) / y - 1.0).abs())
            .fold(0.0, f64::max);
        let _ = writeln!(
            body,
            "\nThe sleigh does fall onto the straight gait, as the study says, but only after a long passage: the \
             turning orbit vanished in a saddle-node, and the flow stays slow where it was (its \"ghost\": a \
             multiplier stays close to 1, and with damping c = 0.001 nothing else is fast). The passage through the \
             ghost of a saddle-node lasts ~ (Ω_LP − Ω)^(-1/2); a least-squares fit of the counts above, periods = a + \
             b (Ω_LP − Ω)^(-1/2), gives a = {a:.0} (the approach and the fall, which hardly depend on Ω) and b = \
             {b:.0}, with every count within {:.1} % of the fit. A run of a few hundred periods does not show the \
             fall at all.\n",
            100.0 * worst
        );
    }
    cx.write(
        "data/fall_below_fold.csv",
        &csv(&["Omega", "period", "t", "mean_w1"], &rows),
    )?;
    body += &cx.figure(
        "fall_below_fold",
        &fall_fig,
        "Period means of w1 after Ω is lowered below the fold, starting on the turning orbit of Ω = 21",
    )?;

    // Omega stepped in time: 21 (turning) -> 17.5 (until the fall) -> back to 21.
    let below = 17.5;
    let one = stretch(&mut m, 21.0, 0.0, &gaits.buckled.state0, 50, false).map_err(|e| cx.fail(e))?;
    let two = stretch(&mut m, below, one.t, &one.x, max_periods, true).map_err(|e| cx.fail(e))?;
    let three = stretch(&mut m, 21.0, two.t, &two.x, 400, false).map_err(|e| cx.fail(e))?;
    let (m1, m2, m3) = (last_mean(&one, 10), last_mean(&two, 10), last_mean(&three, 10));
    let _ = writeln!(
        body,
        "\nA gait switch driven only by Ω(t): on the turning orbit at Ω = 21 for {} periods, then Ω = {below} for \
         {} periods (until the fall), then Ω = 21 again for {} periods:\n\n\
         | phase | Ω | periods | mean w1 (last 10 periods) | gait |\n|---|---|---|---|---|\n\
         | 1 | 21 | {} | {m1:.4} | {} |\n| 2 | {below} | {} | {m2:.3e} | {} |\n| 3 | 21 | {} | {m3:.3e} | {} |\n\n\
         Final state ({:.4}, {:.4}, {:.4}, {:.4}). Back at Ω = 21 the sleigh stays on the straight gait, although \
         the turning gait is stable there too: both coexist at Ω = 21, so the gait is set by the history of Ω, not by \
         its current value.\n",
        one.means.len(),
        two.means.len(),
        three.means.len(),
        one.means.len(),
        gait(m1),
        two.means.len(),
        gait(m2),
        three.means.len(),
        gait(m3),
        three.x[0],
        three.x[1],
        three.x[2],
        three.x[3]
    );
    let phases = [(21.0, &one), (below, &two), (21.0, &three)];
    let rows: Vec<Vec<f64>> = phases
        .iter()
        .flat_map(|(omega, s)| s.means.iter().map(move |p| vec![*omega, p.0, p.1]))
        .collect();
    cx.write("data/omega_steps.csv", &csv(&["Omega", "t", "mean_w1"], &rows))?;
    let trace: Vec<(f64, f64)> = rows.iter().map(|r| (r[1], r[2])).collect();
    let mut fig = Figure::new(
        format!("Stepping the forcing frequency: Ω = 21 → {below} → 21"),
        "t",
        "mean of w1 over a period (rad/s)",
    )
    .with(Series::line("w1", trace, 0));
    fig.ref_lines.push(RefLine::Vertical(one.t));
    fig.ref_lines.push(RefLine::Vertical(two.t));
    body += &cx.figure(
        "omega_steps",
        &fig,
        &format!("Period means of w1 while Ω steps from 21 to {below} and back (vertical lines: the steps)"),
    )?;
    Ok(body)
}

/// Which gait each initial condition (w1, delta) reaches at Omega = 21, with u = 20, w2 = 0.
pub fn basin(cx: &mut Context) -> Result<String, ReproduceError> {
    Ok(basin_map(cx, 21.0, 24, "basin_w1_delta", "basin")?.0)
}

/// The turning cells of a basin map, each as `(w1(0), delta(0), mean w1)`.
pub(super) type TurningCells = Vec<[f64; 3]>;

/// Which gait each initial condition (w1, delta) of an `n x n` grid seems to reach after 150
/// periods at `omega`, A = 1, with u = 20, w2 = 0: the section's text (data in
/// `data/{data}.csv`, figure `stem`) and the cells.
pub(super) fn basin_map(
    cx: &mut Context,
    omega: f64,
    n: usize,
    data: &str,
    stem: &str,
) -> Result<(String, TurningCells), ReproduceError> {
    let mut m = TwoLinkSleigh::default();
    m.set_param(OMEGA_INDEX, omega);
    let m = m;
    let (nw, nd, periods) = (n, n, 150);
    let grid = Grid::product(vec![
        Axis::linspace("w1", -30.0, 30.0, nw),
        Axis::linspace("delta", -2.5, 2.5, nd),
    ])
    .map_err(|e| cx.fail(e))?;
    let sweep = Sweep::new(
        format!("reproduce basin u=20 w2=0 Omega={omega} periods={periods}"),
        grid.clone(),
        vec!["mean_w1".into(), "gait".into()],
    )
    .map_err(|e| cx.fail(e))?;
    let period = 2.0 * std::f64::consts::PI / omega;
    let opts = Options::with_tol(1e-9, 1e-11);
    let progress = Progress::stderr("basins", Some(grid.len()), !cx.options.progress);
    let text = sweep
        .run(Task::whole(), cx.options.threads, |p| {
            match settled_mean(&m, &[20.0, p[0], 0.0, p[1]], period, periods, 1, 32, &opts) {
                Ok(mean) => {
                    progress.tick();
                    let gait = if mean > TURNING {
                        "left"
                    } else if mean < -TURNING {
                        "right"
                    } else {
                        "straight"
                    };
                    vec![Cell::Float(mean), Cell::Text(gait.into())]
                }
                Err(_) => {
                    progress.tick_failed();
                    vec![Cell::Float(f64::NAN), Cell::Text("failed".into())]
                }
            }
        })
        .map_err(|e| cx.fail(e))?;
    drop(progress);
    cx.write(&format!("data/{data}.csv"), &text)?;
    let mut classes: [Vec<(f64, f64)>; 4] = Default::default();
    let mut turning = Vec::new();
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
        if k == 1 || k == 2 {
            turning.push([w1, delta, cells[3].parse().unwrap_or(f64::NAN)]);
        }
        classes[k].push((w1, delta));
    }
    let names = ["straight gait", "turning left", "turning right", "failed"];
    let mut fig = Figure::new(
        format!("Basins of the gaits at Ω = {omega}, A = 1 (u = 20, w2 = 0 at t = 0)"),
        "w1(0) (rad/s)",
        "δ(0) (rad)",
    );
    let cell = (60.0 / (nw - 1) as f64, 5.0 / (nd - 1) as f64);
    fig.x_range = Some((-30.0 - 0.5 * cell.0, 30.0 + 0.5 * cell.0));
    fig.y_range = Some((-2.5 - 0.5 * cell.1, 2.5 + 0.5 * cell.1));
    let mut counts = String::new();
    for (k, pts) in classes.into_iter().enumerate() {
        let _ = write!(counts, "{}: {}; ", names[k], pts.len());
        if !pts.is_empty() {
            fig = fig.with(Series::cells(names[k], pts, cell, k));
        }
    }
    let mut body = String::new();
    let _ = writeln!(
        body,
        "A {nw} x {nd} grid of initial conditions (w1, δ) with u = 20, w2 = 0 was integrated for {periods} forcing \
         periods at Ω = {omega} and classified by the mean of w1 over one more period (|mean| > {TURNING}: turning). \
         Counts: {counts}. The grid runs as a sweep (all cores; `sleigh basin ... --task-id I --tasks N` splits the \
         same kind of grid across machines, `sleigh merge` joins the shards byte for byte); data in data/{data}.csv.\n"
    );
    body += &cx.figure(
        stem,
        &fig,
        &format!(
            "Which gait each initial condition reaches at Ω = {omega} (one cell per grid point, coloured by gait)"
        ),
    )?;
    Ok((body, turning))
}

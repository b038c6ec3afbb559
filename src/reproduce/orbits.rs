//! Items 2 and 3 of the study: the forced, damped sleigh. T-periodic orbits as fixed points of
//! the stroboscopic map, their Floquet multipliers, the Omega branch of the buckled (turning)
//! gait with its special points, the two gait families against the amplitude A, their paths in
//! the plane, and the fold curve in (Omega, A).

use super::context::{Context, ReproduceError, csv};
use super::equilibria::buckled_locus;
use super::study::{Ours, Printed, Reason};
use crate::figures::{Figure, Legend, Marker, Panels, RefLine, Series, Style, branch as stability_branch};
use crate::models::two_link_sleigh::TwoLinkSleigh;
use sleigh_analysis::equilibria::{SearchOptions, find_equilibria};
use sleigh_analysis::integrate::{Integrator, Options};
use sleigh_analysis::linalg::c64;
use sleigh_analysis::periodic::{CurveOptions, continue_bifurcation_from};
use sleigh_analysis::periodic::{
    Gait, Orbit, OrbitBranch, OrbitContinuationOptions, OrbitOptions, OrbitSpecialKind, OrbitSpecialPoint,
    SummaryOptions, continue_orbit_from, find_orbit, orbit_path, summarize,
};
use sleigh_generated::{Model, Parts};
use std::fmt::Write;

const A_INDEX: usize = 5;
const OMEGA_INDEX: usize = 6;

/// The two gaits at the study's forcing, and the Omega branch of the turning one; shared by the
/// later steps.
pub struct Gaits {
    /// The straight gait (a figure-8 path, no mean turning) at `A = 1`, `Omega = 21`, settled
    /// onto from near rest.
    pub straight: Orbit,
    /// The buckled (turning) gait at `A = 1`, `Omega = 21`.
    pub buckled: Orbit,
    /// The branch of the buckled gait continued in `Omega` over `[17, 27]`.
    pub branch: OrbitBranch,
    /// The stable buckled equilibrium of the conservative system at E = 300 turning left, from
    /// which the buckled gait was reached.
    pub buckled_start: Vec<f64>,
}

/// Settles onto an attracting orbit: integrate `periods` forcing periods from `x0`, then Newton.
fn settle(m: &TwoLinkSleigh, x0: &[f64], periods: usize) -> Result<Orbit, String> {
    let period = 2.0 * std::f64::consts::PI / m.params()[OMEGA_INDEX];
    let mut integrator = Integrator::for_model(m);
    let flow = integrator
        .flow(m, 0.0, x0, period * periods as f64, &Options::with_tol(1e-10, 1e-12))
        .map_err(|e| e.to_string())?;
    find_orbit(m, &flow.x, &OrbitOptions::default()).map_err(|e| e.to_string())
}

fn moduli(m: &[c64]) -> Vec<f64> {
    m.iter().map(|c| c.norm()).collect()
}

fn fmt_moduli(m: &[c64]) -> String {
    moduli(m)
        .iter()
        .map(|v| format!("{v:.6}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A row of the table of special points: type, parameter, |mu|, stable, how located.
fn special_row(s: &OrbitSpecialPoint) -> String {
    format!(
        "| {} | {:.10} | {} | {} | {} |\n",
        s.kind.label(),
        s.param,
        fmt_moduli(&s.multipliers),
        s.stable,
        s.note.clone().unwrap_or_default()
    )
}

/// A maximal stable stretch of a branch, in the branch's order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct StableStretch {
    /// The parameter at either end: the special point at which the stability changes, or the
    /// last stable point when none was located there (or the branch ends).
    pub from: f64,
    pub to: f64,
    /// Both ends are located special points.
    pub located: bool,
    /// The stretch holds the branch's start orbit.
    pub has_start: bool,
}

/// The parameter of the special point between points `i` and `j` of the branch (adjacent, of
/// different stability) nearest to point `i` in arclength.
fn change_between(branch: &OrbitBranch, i: usize, j: usize) -> Option<f64> {
    let (a, b) = (branch.points[i].arclength, branch.points[j].arclength);
    branch
        .special_points
        .iter()
        .filter(|s| s.kind != OrbitSpecialKind::EP && s.arclength >= a.min(b) && s.arclength <= a.max(b))
        .min_by(|x, y| (x.arclength - a).abs().total_cmp(&(y.arclength - a).abs()))
        .map(|s| s.param)
}

/// The stable stretches of a branch, each bounded by the special points where its stability
/// changes (not by its nearest continuation points, which may lie a step away).
pub(super) fn stable_stretches(branch: &OrbitBranch) -> Vec<StableStretch> {
    let n = branch.points.len();
    let mut out = Vec::new();
    let mut i = 0;
    while i < n {
        if !branch.points[i].stable {
            i += 1;
            continue;
        }
        let mut j = i;
        while j + 1 < n && branch.points[j + 1].stable {
            j += 1;
        }
        let from = if i > 0 { change_between(branch, i, i - 1) } else { None };
        let to = if j + 1 < n {
            change_between(branch, j, j + 1)
        } else {
            None
        };
        out.push(StableStretch {
            from: from.unwrap_or(branch.points[i].param),
            to: to.unwrap_or(branch.points[j].param),
            located: from.is_some() && to.is_some(),
            has_start: (i..=j).contains(&branch.start_index),
        });
        i = j + 1;
    }
    out
}

/// The stable stretches of the branch as text.
pub(super) fn stable_runs(branch: &OrbitBranch) -> String {
    stable_stretches(branch)
        .iter()
        .map(|r| {
            let end = if r.located {
                ""
            } else {
                " (an end at the last stable point: no special point located there)"
            };
            format!("Ω from {:.4} to {:.4}{end}", r.from, r.to)
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The branch's points with its special points (not its end points) put in their places along
/// it, as `(parameter, moduli of the multipliers, stable)`: drawn, a stretch then ends where the stability
/// changes. A special point takes the stability of the point after it, so that the segment
/// before it is drawn as the stretch it ends and the one after as the stretch it starts.
fn drawn_points(branch: &OrbitBranch) -> Vec<(f64, Vec<f64>, bool)> {
    let mut out = Vec::new();
    let mut specials = branch
        .special_points
        .iter()
        .filter(|s| s.kind != OrbitSpecialKind::EP)
        .peekable();
    for p in &branch.points {
        while let Some(s) = specials.next_if(|s| s.arclength < p.arclength) {
            out.push((s.param, moduli(&s.multipliers), p.stable));
        }
        out.push((p.param, moduli(&p.multipliers), p.stable));
    }
    out
}

/// How much shorter the largest step of the continuation drawn in a figure is than that of the
/// continuation whose points are the data.
const DRAWING_REFINEMENT: f64 = 10.0;

/// Finds both gaits at A = 1, Omega = 21 and continues the turning one in Omega over [17, 27].
pub fn gaits(cx: &mut Context) -> Result<(String, Gaits), ReproduceError> {
    let mut m = TwoLinkSleigh::default();
    // Starts: nearly at rest heading straight (the straight gait attracts it, at u ~ 15), and
    // the stable buckled equilibrium of the conservative system at E = 300 turning left; the
    // forced damped flow settles onto the attracting orbit near each.
    let report = find_equilibria(&mut m, 300.0, &SearchOptions::default()).map_err(|e| cx.fail(e))?;
    let pick = |buckled: bool| {
        report
            .equilibria
            .iter()
            .find(|e| e.stable && (e.state[1] > 1.0) == buckled && e.state[0] > 0.0)
            .map(|e| e.state.clone())
    };
    let Some(b0) = pick(true) else {
        return Err(cx.fail("no stable buckled equilibrium at E = 300"));
    };
    let s0 = vec![2.0, 0.0, 0.0, 0.0];
    m.set_parts(Parts::ALL);
    let straight = settle(&m, &s0, 400).map_err(|e| cx.fail(format!("straight gait: {e}")))?;
    let buckled = settle(&m, &b0, 400).map_err(|e| cx.fail(format!("buckled gait: {e}")))?;
    let options = OrbitContinuationOptions::default().with_range(17.0, 27.0);
    let branch = continue_orbit_from(&mut m, &buckled.state0, "Omega", &options).map_err(|e| cx.fail(e))?;

    let mut rows = Vec::new();
    let mut fig = Figure::new(
        "Fig. 7(a) of the study: Floquet moduli of the buckled gait along the Ω branch",
        "Ω (rad/s)",
        "|μ|",
    );
    let nmult = branch.points.first().map(|p| p.multipliers.len()).unwrap_or(0);
    // The figure is drawn from a second run of the same continuation with steps a tenth as long
    // (the first run's points are the data, equal to `sleigh continue-orbit`'s): its special
    // points are the same, and straight lines between its points follow the branch.
    let fine = options.clone().with_steps(
        options.continuation.initial_step,
        options.continuation.min_step,
        options.continuation.max_step / DRAWING_REFINEMENT,
    );
    let drawing = continue_orbit_from(&mut m, &buckled.state0, "Omega", &fine).map_err(|e| cx.fail(e))?;
    let drawn = drawn_points(&drawing);
    cx.write(
        "data/buckled_omega_branch_drawn.csv",
        &csv(
            &["Omega", "stable", "abs_mu1", "abs_mu2", "abs_mu3", "abs_mu4"][..2 + nmult.min(4)],
            &drawn
                .iter()
                .map(|(param, moduli, stable)| {
                    let mut row = vec![*param, *stable as u8 as f64];
                    row.extend(moduli.iter().take(4));
                    row
                })
                .collect::<Vec<_>>(),
        ),
    )?;
    for j in 0..nmult.min(3) {
        let pts = drawn.iter().map(|(param, mult, stable)| (*param, mult[j], *stable));
        fig = fig.with_all(stability_branch(&format!("|μ{}|", j + 1), j, pts));
    }
    fig.ref_lines.push(RefLine::Horizontal(1.0));
    let mut plane = Figure::complex_plane("Buckled gait: multipliers in the complex plane (Ω from 17 to 27)");
    let mut cloud = Vec::new();
    for p in &branch.points {
        let mut row = vec![p.param, p.stable as u8 as f64, p.liouville_defect];
        row.extend(&p.state0);
        for c in &p.multipliers {
            row.extend([c.re, c.im]);
            cloud.push((c.re, c.im));
        }
        rows.push(row);
    }
    plane = plane.with(Series::dots("μ", cloud, 0));
    let mut table = String::new();
    for s in &branch.special_points {
        if s.kind == OrbitSpecialKind::EP {
            continue;
        }
        let top = moduli(&s.multipliers).into_iter().fold(0.0, f64::max);
        fig = fig.with_marker(Marker::new(s.param, top, s.kind.label()));
        for c in &s.multipliers {
            if (c.re.hypot(c.im) - 1.0).abs() < 1e-6 {
                plane = plane.with_marker(Marker::new(c.re, c.im, s.kind.label()));
            }
        }
        table += &special_row(s);
    }
    fig = fig.stability_key();
    let mut header = vec![
        "Omega".to_string(),
        "stable".into(),
        "liouville_defect".into(),
        "u0".into(),
        "w1_0".into(),
        "w2_0".into(),
        "delta0".into(),
    ];
    for j in 0..nmult {
        header.push(format!("mu{}_re", j + 1));
        header.push(format!("mu{}_im", j + 1));
    }
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    cx.write("data/buckled_omega_branch.csv", &csv(&header, &rows))?;

    let stretches = stable_stretches(&branch);
    let Some(window) = stretches.iter().find(|r| r.has_start).copied() else {
        return Err(cx.fail("the turning gait at Ω = 21 is unstable: no stability window"));
    };
    // The next stable stretch in the branch's order, past the upper end of the window.
    let beyond = stretches
        .iter()
        .skip_while(|r| !r.has_start)
        .nth(1)
        .filter(|r| r.to > window.to);
    let window_note = |end: &str| {
        let mut note = format!(
            "ours: the {end} end of the stable stretch through Ω = 21, the special point where a multiplier leaves the unit circle; the source does not say how the study located it"
        );
        if let (Some(b), "upper") = (beyond, end) {
            let _ = write!(
                note,
                "; past it the branch folds back and is stable again from Ω = {:.4} to {:.4}, so a stable turning gait exists there too",
                b.from, b.to
            );
        }
        note
    };
    for (printed, ours, end) in [("18.71", window.from, "lower"), ("24.65", window.to, "upper")] {
        cx.study.push(Printed {
            quantity: format!("the {end} end of the stability window of the turning gait at A = 1 (the Omega branch)"),
            printed: printed.into(),
            ours: Ours::Number(ours),
            reason: Reason::Definition,
            note: window_note(end),
        });
    }
    let mut body = String::new();
    let describe = |o: &Orbit| {
        format!(
            "state0 = ({:.6}, {:.6}, {:.6}, {:.6}), |μ| = {}, Newton {} iterations, residual {:.1e}, Liouville defect {:.1e}",
            o.state0[0],
            o.state0[1],
            o.state0[2],
            o.state0[3],
            fmt_moduli(&o.floquet.multipliers),
            o.newton_iterations,
            o.residual,
            o.floquet.liouville_defect
        )
    };
    let _ = writeln!(
        body,
        "With forcing A sin(Ωt) (A = 1, Ω = 21) and damping c = 0.001, T-periodic orbits (T = 2π/Ω) are fixed \
         points of the stroboscopic map P: ξ(0) ↦ ξ(T), found by Newton shooting with the monodromy from the \
         variational equations (no phase condition, no trivial multiplier). Both gaits were reached from the stable \
         motion (from u = 2 at rest otherwise, and from the stable buckled equilibrium of the conservative system at E = 300) by integrating 400 forcing periods and then shooting:\n\n\
         - straight gait (figure-8): {}, stable: **{}**\n\
         - buckled (turning) gait: {}, stable: **{}**\n",
        describe(&straight),
        straight.floquet.stable,
        describe(&buckled),
        buckled.floquet.stable
    );
    let _ = writeln!(
        body,
        "The buckled orbit was continued in Ω over [17, 27] by pseudo-arclength continuation of P(x; Ω) - x = 0 \
         (the period change is exact: dP/dΩ includes rhs(T) dT/dΩ). Special points are detected by sign changes of \
         det(M - I) (LP), det(M + I) (PD) and ∏(μiμj - 1) (NS), which do not depend on which multiplier is closest \
         to the unit circle, and located by their extended systems; {} points (integrated at rtol {:.0e}, the special \
         points at {:.0e}), largest Liouville defect on the branch {:.1e} absolute (|det M - exp ∫tr J|), {:.1e} \
         relative (the relative error of the smallest multiplier, about 5e-8, which does not bear on stability).\n\n| type | Ω | |μ| | stable | how located |\n|---|---|---|---|---|\n{table}\n\
         Stable stretches of the branch (in the order of the branch, each bounded by the special points where \
         the stability changes): {}. The stability window, the stable stretch through Ω = 21, runs from \
         **{:.6}** to **{:.6}**; below the lower fold no T-periodic turning orbit exists (see the run with a \
         stepped Ω below).\n",
        branch.points.len(),
        options.point_tolerances().rtol,
        options.orbit.integration.tol.rtol,
        branch.max_liouville_defect_absolute(),
        branch.max_liouville_defect(),
        stable_runs(&branch),
        window.from,
        window.to
    );
    body += &cx.figure(
        "floquet_moduli_omega",
        &fig,
        "Counterpart of Fig. 7(a) of the study: the moduli of the Floquet multipliers along the Ω branch of the buckled (turning) gait at A = 1 (solid: stable, dashed: unstable), drawn from a run of the same continuation with steps a tenth as long (data/buckled_omega_branch_drawn.csv; the branch's data, as `sleigh continue-orbit` gives it, are in data/buckled_omega_branch.csv)",
    )?;
    body += &cx.figure(
        "floquet_complex_plane",
        &plane,
        "Floquet multipliers along the branch in the complex plane, with the unit circle and the crossings",
    )?;
    Ok((
        body,
        Gaits {
            straight,
            buckled,
            branch,
            buckled_start: b0,
        },
    ))
}

/// The state's names, and the pairs of its components (u, w1, delta) drawn as projections.
const STATE: [&str; 4] = ["u", "w1", "w2", "δ"];
const PROJECTIONS: [(usize, usize); 3] = [(0, 1), (0, 3), (1, 3)];

/// Both gait families for A = 0.8 ... 1.4 at Omega = 21: summaries, (u, w1, delta) projections,
/// paths.
pub fn amplitude(cx: &mut Context, gaits: &Gaits) -> Result<String, ReproduceError> {
    let mut m = TwoLinkSleigh::default();
    // The buckled family continued in A at Omega = 21 from A = 1, down to where it ends.
    let a_options = OrbitContinuationOptions::default().with_range(0.5, 1.5);
    let a_branch = continue_orbit_from(&mut m, &gaits.buckled.state0, "A", &a_options).map_err(|e| cx.fail(e))?;
    let a_end = a_branch
        .special_points
        .iter()
        .min_by(|x, y| x.param.total_cmp(&y.param))
        .cloned()
        .ok_or_else(|| cx.fail("the A branch of the buckled gait has no end point"))?;
    let mut a_table = String::new();
    for s in &a_branch.special_points {
        a_table += &special_row(s);
    }
    let a_rows: Vec<Vec<f64>> = a_branch
        .points
        .iter()
        .map(|p| {
            let mut row = vec![p.param, p.stable as u8 as f64];
            row.extend(&p.state0);
            row.extend(moduli(&p.multipliers));
            row
        })
        .collect();
    cx.write(
        "data/buckled_a_branch.csv",
        &csv(
            &[
                "A", "stable", "u0", "w1_0", "w2_0", "delta0", "mu1_abs", "mu2_abs", "mu3_abs", "mu4_abs",
            ],
            &a_rows,
        ),
    )?;
    let a_special: Vec<Vec<f64>> = a_branch
        .special_points
        .iter()
        .map(|s| {
            vec![
                s.param,
                s.stable as u8 as f64,
                (s.kind == OrbitSpecialKind::LP) as u8 as f64,
            ]
        })
        .collect();
    cx.write(
        "data/buckled_a_special_points.csv",
        &csv(&["A", "stable", "fold"], &a_special),
    )?;
    let a_fold = (a_end.kind == OrbitSpecialKind::LP).then_some(a_end.param);
    m.set_param(A_INDEX, 1.0);
    let amplitudes: Vec<f64> = (0..=6).map(|k| 0.8 + 0.1 * k as f64).collect();
    let mut table = String::new();
    let mut rows = Vec::new();
    let names = ["u", "w1 (rad/s)", "w2 (rad/s)", "δ (rad)"];
    let mut projections = ["Straight", "Buckled"].map(|family| {
        PROJECTIONS.map(|(x, y)| {
            Figure::new(
                format!("{family} gait: ({}, {})", STATE[x], STATE[y]),
                names[x],
                names[y],
            )
        })
    });
    let mut tails = ["Straight", "Buckled"]
        .map(|family| Figure::new(format!("{family} gait: joint oscillation"), "t / T", "δ (rad)"));
    let mut paths_straight = Figure::new("Straight gait: path of the knife edge", "x", "y");
    let mut paths_buckled = Figure::new("Buckled gait: path of the knife edge", "x", "y");
    paths_straight.aspect_equal = true;
    paths_buckled.aspect_equal = true;
    let mut energy_high = None;
    for (family, start) in [("straight", &gaits.straight), ("buckled", &gaits.buckled)] {
        // Natural-parameter stepping from A = 1 outwards in both directions.
        let mut found: Vec<(f64, Orbit)> = Vec::new();
        for dir in [-1.0, 1.0] {
            let mut guess = start.state0.clone();
            let mut list: Vec<f64> = amplitudes
                .iter()
                .copied()
                .filter(|a| if dir < 0.0 { *a <= 1.0 + 1e-9 } else { *a > 1.0 + 1e-9 })
                .collect();
            if dir < 0.0 {
                list.reverse();
            }
            for a in list {
                m.set_param(A_INDEX, a);
                match find_orbit(&m, &guess, &OrbitOptions::default()) {
                    Ok(o) => {
                        guess = o.state0.clone();
                        found.push((a, o));
                    }
                    Err(_) => break,
                }
            }
        }
        found.sort_by(|a, b| a.0.total_cmp(&b.0));
        for a in amplitudes.iter().filter(|a| !found.iter().any(|(f, _)| f == *a)) {
            let why = match a_fold {
                Some(fold) if *a < fold => {
                    format!("no T-periodic orbit of this family at Ω = 21: below its fold in A at A = {fold:.6}")
                }
                _ => "Newton shooting from the neighbouring orbit failed".to_string(),
            };
            let _ = writeln!(table, "| {family} | {a:.1} | | | | | {why} |");
        }
        for (i, (a, o)) in found.iter().enumerate() {
            m.set_param(A_INDEX, *a);
            let s = summarize(&m, o, &SummaryOptions::default()).map_err(|e| cx.fail(e))?;
            let (Some(turning_rate), Some(gait)) = (s.turning_rate, &s.gait) else {
                return Err(cx.fail("the sleigh's spec declares no heading ([locomotion])"));
            };
            let gait = match gait {
                Gait::Straight => "straight on average".to_string(),
                Gait::Turning { radius } => match radius {
                    Some(r) => format!("turning, radius {r:.3}"),
                    None => "turning".to_string(),
                },
            };
            let _ = writeln!(
                table,
                "| {family} | {a:.1} | {} | [{:.3}, {:.3}] | {:.4} | {:.4} | {gait} |",
                o.floquet.stable, s.energy_range[0], s.energy_range[1], s.mean[0], turning_rate
            );
            rows.push(vec![
                if family == "straight" { 0.0 } else { 1.0 },
                *a,
                o.floquet.stable as u8 as f64,
                s.energy_range[0],
                s.energy_range[1],
                s.mean[0],
                s.mean[1],
                s.mean[3],
                turning_rate,
            ]);
            if family == "buckled" && (*a - 1.4).abs() < 1e-9 {
                energy_high = Some(s.energy_range);
            }
            let periods = if family == "straight" { 40 } else { 60 };
            let path = orbit_path(&m, o, periods, 40, &Options::with_tol(1e-10, 1e-12)).map_err(|e| cx.fail(e))?;
            if let Some(xy) = path.position(&m.info().locomotion) {
                let pts: Vec<(f64, f64)> = xy.iter().map(|p| (p[0], p[1])).collect();
                let name = format!("A = {a:.1}");
                if family == "straight" {
                    paths_straight = paths_straight.with(Series::line(name, pts, i));
                } else {
                    paths_buckled = paths_buckled.with(Series::line(name, pts, i));
                }
            }
            let one = orbit_path(&m, o, 1, 200, &Options::with_tol(1e-10, 1e-12)).map_err(|e| cx.fail(e))?;
            let f = (family == "buckled") as usize;
            for (panel, (x, y)) in projections[f].iter_mut().zip(PROJECTIONS) {
                panel.series.push(Series::line(
                    format!("A = {a:.1}"),
                    one.state.iter().map(|s| (s[x], s[y])).collect(),
                    i,
                ));
            }
            let t0 = one.t.first().copied().unwrap_or(0.0);
            tails[f].series.push(Series::line(
                format!("A = {a:.1}"),
                one.t
                    .iter()
                    .zip(&one.state)
                    .map(|(t, x)| ((t - t0) / o.period, x[3]))
                    .collect(),
                i,
            ));
        }
    }
    cx.write(
        "data/gaits_against_amplitude.csv",
        &csv(
            &[
                "family_buckled",
                "A",
                "stable",
                "E_min",
                "E_max",
                "mean_u",
                "mean_w1",
                "mean_delta",
                "turning_rate",
            ],
            &rows,
        ),
    )?;
    let end_text = match a_fold {
        Some(fold) => format!("ends at a fold in A at A = {fold:.6}"),
        None => format!("ends at A = {:.6} ({})", a_end.param, a_end.kind.label()),
    };
    cx.study.push(Printed {
        quantity: "energy of the buckled cycle at A = 0.8 (the gait families against the amplitude)".into(),
        printed: "297".into(),
        ours: match a_fold {
            Some(fold) if fold > 0.8 => Ours::Absent(format!("no buckled cycle at A = 0.8, Ω = 21: the family {end_text}")),
            _ => Ours::Absent("the buckled family at Ω = 21 was not reached at A = 0.8 by stepping in A".into()),
        },
        reason: Reason::Definition,
        note: "the sources do not say at which Ω the study computed its A = 0.8 and 0.9 cycles; the fold curves in (Ω, A) show where a turning gait exists at those A".into(),
    });
    if let Some([lo, hi]) = energy_high {
        cx.study.push(Printed {
            quantity: "energy of the buckled cycle at A = 1.4, Ω = 21 (min and max over the cycle; the gait families against the amplitude)".into(),
            printed: "317".into(),
            ours: Ours::Range(lo, hi),
            reason: Reason::Definition,
            note: String::new(),
        });
    }
    let mut body = String::new();
    let _ = writeln!(
        body,
        "The buckled family, continued in A at Ω = 21 from A = 1 over [0.5, 1.5] ({} points), {end_text}: \
         below it no T-periodic turning orbit of the family exists at Ω = 21. Of the study's buckled cycles at \
         A = 0.8 and 0.9, those below the end have no counterpart at this Ω: A = {} (data/buckled_a_branch.csv). \
         Its special points:\n\n\
         | type | A | |μ| | stable | how located |\n|---|---|---|---|---|\n{a_table}",
        a_branch.points.len(),
        [0.8, 0.9]
            .iter()
            .filter(|a| **a < a_end.param)
            .map(|a| format!("{a}"))
            .collect::<Vec<_>>()
            .join(" and ")
    );
    let _ = writeln!(
        body,
        "Both families were followed in A from A = 1 (Ω = 21) by Newton shooting from the previous orbit. Energy \
         range, time averages and the turning rate (mean of w1) are computed on the converged orbits (256 samples \
         of one period); the gait is \"straight\" when the heading returns after a period.\n\n\
         | family | A | stable | energy range | mean u | turning rate | gait |\n|---|---|---|---|---|---|---|\n{table}"
    );
    // The locus of the conservative fixed points through the cycles, dashed: the straight ones
    // (u, 0, 0, 0) along the u axis, the buckled ones in closed form.
    let locus_style = Style::dashed(6).with_width(1);
    let u_range = |f: &[Figure; 3]| {
        f[0].series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), u| (a.min(u), b.max(u)))
    };
    let (lo, hi) = u_range(&projections[0]);
    let straight_locus = [[lo - 1.0, 0.0, 0.0, 0.0], [hi + 1.0, 0.0, 0.0, 0.0]];
    let (lo, hi) = u_range(&projections[1]);
    let buckled_locus: Vec<[f64; 4]> = buckled_locus(m.params(), (1..=300).map(|k| 0.1 * k as f64))
        .into_iter()
        .filter(|p| p[0] >= lo - 1.0 && p[0] <= hi + 1.0)
        .map(|p| [p[0], p[1], 0.0, p[2]])
        .collect();
    for (f, locus) in [(0, &straight_locus[..]), (1, &buckled_locus[..])] {
        for (panel, (x, y)) in projections[f].iter_mut().zip(PROJECTIONS) {
            panel.series.push(Series::new(
                "conservative fixed points",
                locus.iter().map(|p| (p[x], p[y])).collect(),
                locus_style,
            ));
        }
    }
    tails[1]
        .ref_lines
        .push(RefLine::Horizontal(buckled_locus.first().map_or(f64::NAN, |p| p[3])));
    // One legend per image: the panels share their series.
    for panel in projections.iter_mut().flat_map(|f| f[1..].iter_mut()) {
        panel.legend = Legend::Hidden;
    }
    let [straight_panels, buckled_panels] = projections;
    let [straight_tail, buckled_tail] = tails;
    body += &cx.panels(
        "straight_cycles",
        &Panels::new("Fig. 5(a) of the study: the straight cycles in (u, w1, δ), A = 0.8 ... 1.4", 3, straight_panels.to_vec()),
        "Counterpart of Fig. 5(a) of the study: one period of each straight cycle (A = 0.8 ... 1.4, Ω = 21) projected on the (u, w1), (u, δ) and (w1, δ) planes, with the locus of the conservative straight fixed points (u, 0, 0, 0) dashed; the (u, w1) panel shows the figure-8 (u oscillates at 2Ω)",
    )?;
    body += &cx.panels(
        "buckled_cycles",
        &Panels::new("Fig. 6(a) of the study: the buckled cycles in (u, w1, δ), A = 1.0 ... 1.4", 3, buckled_panels.to_vec()),
        "Counterpart of Fig. 6(a) of the study: one period of each buckled cycle at Ω = 21 (A = 1.0 ... 1.4: below the fold in A there is none) projected on the (u, w1), (u, δ) and (w1, δ) planes, with the locus of the conservative buckled fixed points (δ = δ*, w2 = 0, g3 = 0) dashed",
    )?;
    body += &cx.figure(
        "straight_tail",
        &straight_tail,
        "Straight gait: the joint angle δ over one forcing period (the sources do not say what the study's Fig. 5 shows besides 5(a))",
    )?;
    body += &cx.figure(
        "buckled_tail",
        &buckled_tail,
        "Counterpart of Fig. 6(c) of the study: the joint oscillation about the buckled shape, δ over one forcing period of each buckled cycle at Ω = 21; the grey line is δ*",
    )?;
    body += &cx.figure(
        "straight_paths",
        &paths_straight,
        "Straight gait: the serpentine path of the knife edge over 40 periods",
    )?;
    body += &cx.figure(
        "buckled_paths",
        &paths_buckled,
        "Buckled gait: tight turns of the knife edge over 60 periods",
    )?;
    Ok(body)
}

/// Whether a curve in (Omega, A) crosses A = 1 within `tol` of `omega` (between two of its
/// points, by linear interpolation).
fn crosses_at(points: &[(f64, f64)], omega: f64, tol: f64) -> bool {
    points.windows(2).any(|w| {
        let ((o1, a1), (o2, a2)) = (w[0], w[1]);
        if (a1 - 1.0) * (a2 - 1.0) > 0.0 || a1 == a2 {
            return (a1 - 1.0).abs() < 1e-12 && (o1 - omega).abs() < tol;
        }
        let o = o1 + (1.0 - a1) / (a2 - a1) * (o2 - o1);
        (o - omega).abs() < tol
    })
}

/// The fold and flip curves through the special points of the Omega branch, in (Omega, A):
/// one curve per LP or PD point, unless an earlier curve already passes through it (two folds
/// joined by a cusp lie on one curve).
pub fn fold_curve(cx: &mut Context, gaits: &Gaits) -> Result<String, ReproduceError> {
    let mut m = TwoLinkSleigh::default();
    let mut body = String::new();
    let mut fig = Figure::new("Where the turning gait exists: fold curves in (Ω, A)", "Ω (rad/s)", "A");
    let mut table = String::new();
    let mut rows = Vec::new();
    let mut curves = 0;
    let mut drawn: Vec<(OrbitSpecialKind, Vec<(f64, f64)>)> = Vec::new();
    let starts = gaits
        .branch
        .special_points
        .iter()
        .filter(|s| matches!(s.kind, OrbitSpecialKind::LP | OrbitSpecialKind::PD));
    for start in starts {
        let label = start.kind;
        if drawn
            .iter()
            // Linear interpolation between curve points some 0.1 apart is good to ~1e-3 here;
            // distinct folds at A = 1 are much farther apart (0.06 for the closest pair).
            .any(|(k, pts)| *k == label && crosses_at(pts, start.param, 1e-2))
        {
            let _ = writeln!(
                body,
                "- {} at Ω = {:.9}: on the curve already drawn through an earlier point.",
                label.label(),
                start.param
            );
            continue;
        }
        let options = CurveOptions::default().with_ranges((17.0, 27.0), (0.5, 1.5));
        let curve = match continue_bifurcation_from(&mut m, &gaits.branch, start, "A", &options) {
            Ok(c) => c,
            Err(e) => {
                let _ = writeln!(
                    body,
                    "- the {} curve through Ω = {:.6} could not be followed: {e}\n",
                    label.label(),
                    start.param
                );
                continue;
            }
        };
        curves += 1;
        let points: Vec<(f64, f64)> = curve.points.iter().map(|p| (p.param, p.param2)).collect();
        let color = if label == OrbitSpecialKind::LP { 0 } else { 1 };
        fig = fig.with(Series::line(format!("{} curve", label.label()), points.clone(), color));
        drawn.push((label, points));
        for p in &curve.points {
            rows.push(vec![curves as f64, p.param, p.param2]);
        }
        for s in &curve.special_points {
            fig = fig.with_marker(Marker::new(s.param, s.param2, s.kind.label()));
            let _ = writeln!(
                table,
                "| {} | {} | {:.9} | {:.9} | {} |",
                label.label(),
                s.kind.label(),
                s.param,
                s.param2,
                s.note.clone().unwrap_or_default()
            );
        }
        let _ = writeln!(
            body,
            "- {} curve through Ω = {:.9} at A = 1: {} points, {} map evaluations.",
            label.label(),
            start.param,
            curve.points.len(),
            curve.map_evaluations
        );
    }
    fig.ref_lines.push(RefLine::Horizontal(1.0));
    fig.legend = Legend::LowerLeft;
    cx.write("data/bifurcation_curves.csv", &csv(&["curve", "Omega", "A"], &rows))?;
    let _ = writeln!(
        body,
        "\nSpecial points on the curves (CP: cusp, EP: end of the computed curve):\n\n| curve | type | Ω | A | note |\n|---|---|---|---|---|\n{table}"
    );
    body += &cx.figure("fold_curves", &fig, "Fold and flip curves of the turning gait in the (Ω, A) plane; the line A = 1 is the branch of the previous section")?;
    Ok(body)
}

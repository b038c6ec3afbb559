//! Beyond the study: where the turning gaits come from, and the map of the gaits in
//! (Omega, A).
//!
//! The reflection `R: (u, w1, w2, delta) -> (u, -w1, -w2, -delta)` with the half-period shift of
//! the forcing is a symmetry of the sleigh (declared in its spec, proved by the generator). The
//! straight gait (the figure-8) is a symmetric orbit, `R xi(t + T/2) = xi(t)`; the turning gaits
//! are an asymmetric pair, each the other's image. A turning pair can be born from the straight
//! family in only one generic way: a symmetry-breaking pitchfork of the straight orbit, where
//! the half-period map composed with the reflection, `G`, has an eigenvalue `-1`
//! (`sleigh_analysis::periodic::symmetric`; Swift & Wiesenfeld 1984). Otherwise the pair is a
//! family of its own, bounded in the plane by the fold curves where each turning orbit meets
//! its unstable partner.
//!
//! Both gaits are continued in Omega at A = 1 and in A at Omega = 21 over a window several
//! times the study's, and the straight gait in A near its resonance (Omega about 4.7, where
//! its folds and its pitchfork lie); every point where either gait changes stability is followed as a curve in
//! (Omega, A) (fold and flip curves of `P`, Neimark-Sacker curves, pitchfork curves: flips of
//! `G`), so that every boundary of the map is computed by continuation. The regions are named
//! along the two cuts, from the stable stretches of the four branches. The asymmetric branch
//! born at each pitchfork is followed too, in Omega at the pitchfork's A, and compared at
//! Omega = 21 with the turning family followed there in A.

use super::context::{Context, ReproduceError, csv};
use super::orbits::{Gaits, StableStretch, stable_stretches};
use crate::figures::{Figure, Legend, Marker, Panels, RefLine, Series, Style, branch as stability_branch};
use crate::models::two_link_sleigh::TwoLinkSleigh;
use sleigh_analysis::periodic::{
    CurveKind, CurveOptions, CurveStart, OrbitBranch, OrbitContinuationOptions, OrbitOptions, OrbitSpecialKind,
    Stroboscopic, SummaryOptions, continue_bifurcation, continue_orbit_from, find_orbit, half_map,
    pitchforks_on_branch, summarize_branch, switch_at_symmetry_breaking,
};
use sleigh_generated::Model;
use std::fmt::Write;

const A_INDEX: usize = 5;
const OMEGA_INDEX: usize = 6;
/// The window of the map: the study looked at Omega in [17, 27] and A in [0.8, 1.4].
const OMEGA_RANGE: (f64, f64) = (2.0, 45.0);
const A_RANGE: (f64, f64) = (0.05, 10.0);
/// Near the resonance of the straight gait, where it has folds and a pitchfork in A.
const LOW_OMEGA: f64 = 4.7;
/// The weight in the cost of transport: the scaled sleigh has mass 1; unit gravity.
const WEIGHT: f64 = 1.0;
/// Points per direction of a boundary curve: enough to cross the window.
const CURVE_POINTS: usize = 60;
/// Points per direction of a branch along a cut (the turning gait's Omega branch folds back
/// and forth above the window and would take its whole budget there).
const BRANCH_POINTS: usize = 150;

/// The two gaits' names, in the order of the branches.
const GAITS: [&str; 2] = ["straight", "turning"];

/// A boundary of the map: the curve through a point where one gait's stability changes.
struct Boundary {
    gait: &'static str,
    kind: CurveKind,
    /// `(Omega, A)` where it was started.
    start: (f64, f64),
    points: Vec<(f64, f64)>,
    /// The critical orbit's state at each point.
    states: Vec<Vec<f64>>,
    specials: Vec<(String, f64, f64)>,
}

/// The starts of the boundary curves on `branch`: its LP, PD and NS points at the ends of its
/// stable stretches (with the branch's parameter) and, on the straight branch, its pitchforks.
fn stability_changes(branch: &OrbitBranch) -> Vec<(CurveKind, CurveStart)> {
    let ends: Vec<f64> = stable_stretches(branch).iter().flat_map(|s| [s.from, s.to]).collect();
    branch
        .special_points
        .iter()
        .filter(|s| ends.contains(&s.param))
        .filter_map(|s| {
            let kind = CurveKind::of(s.kind)?;
            Some((kind, CurveStart::at(branch, s).ok()?))
        })
        .collect()
}

/// The intervals of a cut (between consecutive stretch ends) with which gaits are stable.
fn regions(range: (f64, f64), stretches: [&[StableStretch]; 2]) -> Vec<(f64, f64, &'static str)> {
    let mut cuts: Vec<f64> = stretches
        .iter()
        .flat_map(|s| s.iter().flat_map(|r| [r.from.min(r.to), r.from.max(r.to)]))
        .chain([range.0, range.1])
        .collect();
    cuts.sort_by(f64::total_cmp);
    cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let inside = |s: &[StableStretch], x: f64| s.iter().any(|r| r.from.min(r.to) < x && x < r.from.max(r.to));
    cuts.windows(2)
        .map(|w| {
            let mid = 0.5 * (w[0] + w[1]);
            let label = match (inside(stretches[0], mid), inside(stretches[1], mid)) {
                (true, true) => "both",
                (true, false) => "straight only",
                (false, true) => "turning only",
                (false, false) => "neither",
            };
            (w[0], w[1], label)
        })
        .fold(Vec::new(), |mut merged: Vec<(f64, f64, &'static str)>, r| {
            match merged.last_mut() {
                Some(last) if last.2 == r.2 => last.1 = r.1,
                _ => merged.push(r),
            }
            merged
        })
}

fn region_table(cut: &str, regions: &[(f64, f64, &str)]) -> String {
    regions
        .iter()
        .map(|(a, b, l)| format!("| {cut} | {a:.6} | {b:.6} | {l} |\n"))
        .collect()
}

/// A line of the plane along which the gaits are continued: `param` over `range` with the
/// other parameter at its value in the model.
struct Cut {
    label: String,
    param: &'static str,
    index: usize,
    range: (f64, f64),
    /// The other parameter's value.
    fixed: f64,
}

impl Cut {
    /// `(Omega, A)` of the point at `value` on the cut.
    fn at(&self, value: f64) -> (f64, f64) {
        if self.index == OMEGA_INDEX {
            (value, self.fixed)
        } else {
            (self.fixed, value)
        }
    }
}

/// The gait map: the branches, the boundary curves, the regions, the wheel force and the cost
/// of transport.
pub fn gait_map(cx: &mut Context, gaits: &Gaits) -> Result<String, ReproduceError> {
    let mut m = TwoLinkSleigh::default();
    let defaults = m.params().to_vec();
    let orbit = OrbitOptions::default();
    // The branch along `cut` from the orbit through `state` at `from` on it.
    let continue_on = |m: &mut TwoLinkSleigh, cut: &Cut, state: &[f64], from: f64| {
        m.set_params(&defaults);
        let other = if cut.index == OMEGA_INDEX { A_INDEX } else { OMEGA_INDEX };
        m.set_param(other, cut.fixed);
        m.set_param(cut.index, from);
        let mut options = OrbitContinuationOptions::default().with_range(cut.range.0, cut.range.1);
        options.continuation.max_points = BRANCH_POINTS;
        let branch = continue_orbit_from(m, state, cut.param, &options);
        m.set_params(&defaults);
        branch
    };
    let omega_cut = Cut {
        label: "Ω at A = 1".into(),
        param: "Omega",
        index: OMEGA_INDEX,
        range: OMEGA_RANGE,
        fixed: 1.0,
    };
    let a_cut = Cut {
        label: "A at Ω = 21".into(),
        param: "A",
        index: A_INDEX,
        range: A_RANGE,
        fixed: 21.0,
    };
    let mut branches = Vec::new();
    for cut in [&omega_cut, &a_cut] {
        let mut pair = Vec::new();
        for start in [&gaits.straight, &gaits.buckled] {
            pair.push(continue_on(&mut m, cut, &start.state0, defaults[cut.index]).map_err(|e| cx.fail(e))?);
        }
        branches.push(pair);
    }
    // The resonance of the straight gait: a third cut in A through the straight orbit of the
    // Omega branch nearest to LOW_OMEGA.
    let low = branches[0][0]
        .points
        .iter()
        .min_by(|a, b| (a.param - LOW_OMEGA).abs().total_cmp(&(b.param - LOW_OMEGA).abs()))
        .ok_or_else(|| cx.fail("the straight gait's Ω branch has no points"))?
        .clone();
    let low_cut = Cut {
        label: format!("A at Ω = {:.4}", low.param),
        param: "A",
        index: A_INDEX,
        range: A_RANGE,
        fixed: low.param,
    };
    let low_branch = continue_on(&mut m, &low_cut, &low.state0, defaults[A_INDEX]).map_err(|e| cx.fail(e))?;
    let cuts = [omega_cut, a_cut, low_cut];
    let mut on_cuts: Vec<(usize, &'static str, &OrbitBranch)> = Vec::new();
    for (k, pair) in branches.iter().enumerate() {
        for (g, b) in pair.iter().enumerate() {
            on_cuts.push((k, GAITS[g], b));
        }
    }
    on_cuts.push((2, GAITS[0], &low_branch));

    let mut body = String::new();
    let mut special_table = String::new();
    for (k, gait, branch) in &on_cuts {
        for s in branch.special_points.iter().filter(|s| s.kind != OrbitSpecialKind::EP) {
            let _ = writeln!(
                special_table,
                "| {gait} | {} | {} | {:.9} | {} |",
                cuts[*k].label,
                s.kind.label(),
                s.param,
                s.stable
            );
        }
    }

    // The pitchforks of the straight gait, and the asymmetric branches born there.
    let mut pitchforks = Vec::new();
    let mut born = String::new();
    let mut connected = Vec::new();
    for (k, gait, branch) in &on_cuts {
        if *gait != GAITS[0] {
            continue;
        }
        let cut = &cuts[*k];
        m.set_params(&defaults);
        let other = if cut.index == OMEGA_INDEX { A_INDEX } else { OMEGA_INDEX };
        m.set_param(other, cut.fixed);
        let found = pitchforks_on_branch(&mut m, branch, &orbit).map_err(|e| cx.fail(e))?;
        for bp in found {
            let (o, a) = cut.at(bp.param);
            let _ = writeln!(
                born,
                "- a pitchfork of the straight gait on the cut {} at (Ω, A) = ({o:.9}, {a:.9})",
                cut.label
            );
            let pair = switch_at_symmetry_breaking(&mut m, cut.index, &bp, 1e-2, &orbit);
            match pair {
                Ok(pair) => {
                    // The asymmetric orbit born there, followed in Omega at the pitchfork's A
                    // across Omega = 21, and compared there with the turning family followed in
                    // A at Omega = 21 across the same A.
                    let across_a = if cut.index == OMEGA_INDEX {
                        cut.fixed
                    } else {
                        pair.param
                    };
                    let across = Cut {
                        label: String::new(),
                        param: "Omega",
                        index: OMEGA_INDEX,
                        range: OMEGA_RANGE,
                        fixed: across_a,
                    };
                    let from = if cut.index == OMEGA_INDEX { pair.param } else { o };
                    let asym = continue_on(&mut m, &across, &pair.first.state0, from);
                    let verdict = match &asym {
                        Ok(b) => {
                            let (lo, hi) = b.points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
                                (l.min(p.param), h.max(p.param))
                            });
                            let met =
                                same_orbit_at(&mut m, b, &branches[1][1], (21.0, across_a)).map_err(|e| cx.fail(e))?;
                            connected.push(Some(met));
                            let there = if hi < 21.0 {
                                "it does not reach Ω = 21".to_string()
                            } else {
                                format!(
                                    "at Ω = 21 it {} the turning family continued from the study's gait in A",
                                    if met { "meets" } else { "does not meet" }
                                )
                            };
                            format!("{} points over Ω in [{lo:.4}, {hi:.4}]: {there}", b.points.len())
                        }
                        Err(e) => {
                            connected.push(None);
                            format!("could not be continued: {e}")
                        }
                    };
                    let _ = writeln!(
                        born,
                        "  - the asymmetric pair born there, continued in Ω at A = {across_a:.6}: {verdict}"
                    );
                }
                Err(e) => {
                    let _ = writeln!(born, "  - no switch onto the asymmetric pair: {e}");
                }
            }
            m.set_params(&defaults);
            pitchforks.push((*k, bp));
        }
    }

    // Every boundary by continuation in (Omega, A).
    let mut starts: Vec<(&'static str, usize, CurveKind, CurveStart)> = Vec::new();
    for (k, gait, branch) in &on_cuts {
        for (kind, start) in stability_changes(branch) {
            starts.push((gait, *k, kind, start));
        }
    }
    for (k, bp) in &pitchforks {
        starts.push((GAITS[0], *k, CurveKind::BP, CurveStart::pitchfork(cuts[*k].param, bp)));
    }
    let mut boundaries: Vec<Boundary> = Vec::new();
    let mut skipped = String::new();
    for (gait, k, kind, start) in starts {
        let cut = &cuts[k];
        let at = cut.at(start.value);
        // A start on a curve already drawn (two stability changes on one curve).
        if boundaries
            .iter()
            .any(|b| b.gait == gait && b.kind == kind && passes(&b.points, at))
        {
            continue;
        }
        let (other, p_range, q_range) = if cut.index == OMEGA_INDEX {
            ("A", OMEGA_RANGE, A_RANGE)
        } else {
            ("Omega", A_RANGE, OMEGA_RANGE)
        };
        m.set_params(&defaults);
        m.set_param(if cut.index == OMEGA_INDEX { A_INDEX } else { OMEGA_INDEX }, cut.fixed);
        let mut options = CurveOptions::default()
            .with_orbit(orbit.clone())
            .with_ranges(p_range, q_range);
        options.continuation.max_points = CURVE_POINTS;
        let curve = continue_bifurcation(&mut m, &start, other, &options);
        m.set_params(&defaults);
        match curve {
            Ok(curve) => {
                let flip = cut.index != OMEGA_INDEX;
                let oa = |p: f64, q: f64| if flip { (q, p) } else { (p, q) };
                boundaries.push(Boundary {
                    gait,
                    kind,
                    start: at,
                    points: curve.points.iter().map(|p| oa(p.param, p.param2)).collect(),
                    states: curve.points.iter().map(|p| p.state0.clone()).collect(),
                    specials: curve
                        .special_points
                        .iter()
                        .filter(|s| s.kind.label() != "EP")
                        .map(|s| {
                            let (o, a) = oa(s.param, s.param2);
                            (s.kind.label().to_string(), o, a)
                        })
                        .collect(),
                });
            }
            Err(e) => {
                let _ = writeln!(
                    skipped,
                    "- the {} curve of the {gait} gait through (Ω, A) = ({:.6}, {:.6}) could not be followed: {e}",
                    kind.label(),
                    at.0,
                    at.1
                );
            }
        }
    }

    // The regions along the two cuts through the study's point.
    let omega_regions = regions(
        OMEGA_RANGE,
        [&stable_stretches(&branches[0][0]), &stable_stretches(&branches[0][1])],
    );
    let a_regions = regions(
        A_RANGE,
        [&stable_stretches(&branches[1][0]), &stable_stretches(&branches[1][1])],
    );

    // The figure of the map.
    let mut fig = Figure::new("Which gaits are stable in (Ω, A)", "Ω (rad/s)", "A");
    let mut rows = Vec::new();
    let mut curve_table = String::new();
    for (i, b) in boundaries.iter().enumerate() {
        let color = match b.kind {
            CurveKind::LP => 0,
            CurveKind::PD => 1,
            CurveKind::NS => 2,
            CurveKind::BP => 3,
        };
        let name = format!("{} gait: {} curve", b.gait, b.kind.label());
        let series = if b.gait == GAITS[0] {
            Series::line(name, b.points.clone(), color)
        } else {
            Series::new(name, b.points.clone(), Style::dashed(color))
        };
        fig = fig.with(series);
        for (&(o, a), x) in b.points.iter().zip(&b.states) {
            let mut row = vec![i as f64, color as f64, o, a];
            row.extend(x);
            rows.push(row);
        }
        for (label, o, a) in &b.specials {
            fig = fig.with_marker(Marker::new(*o, *a, label.clone()));
        }
        let (o_lo, o_hi, a_lo, a_hi) = b.points.iter().fold(
            (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY),
            |(a, b2, c, d), p| (a.min(p.0), b2.max(p.0), c.min(p.1), d.max(p.1)),
        );
        let _ = writeln!(
            curve_table,
            "| {} | {} | ({:.6}, {:.6}) | {} | [{o_lo:.4}, {o_hi:.4}] | [{a_lo:.4}, {a_hi:.4}] | {} |",
            b.gait,
            b.kind.label(),
            b.start.0,
            b.start.1,
            b.points.len(),
            b.specials
                .iter()
                .map(|(l, o, a)| format!("{l} at ({o:.4}, {a:.4})"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    for (lo, hi, label) in &omega_regions {
        fig = fig.with_marker(Marker::new(0.5 * (lo + hi), 1.0, *label));
    }
    for (lo, hi, label) in &a_regions {
        fig = fig.with_marker(Marker::new(21.0, 0.5 * (lo + hi), *label));
    }
    fig.ref_lines.push(RefLine::Horizontal(1.0));
    fig.ref_lines.push(RefLine::Vertical(21.0));
    fig.legend = Legend::UpperRight;
    cx.write(
        "data/gait_map_curves.csv",
        &csv(
            &[
                "curve",
                "kind_LP0_PD1_NS2_BP3",
                "Omega",
                "A",
                "u0",
                "w1_0",
                "w2_0",
                "delta0",
            ],
            &rows,
        ),
    )?;

    // The wheel force and the cost of transport of both gaits along the two cuts through the
    // study's point.
    let mut panels = Vec::new();
    let mut mech_rows = Vec::new();
    for (k, pair) in branches.iter().enumerate() {
        let cut = &cuts[k];
        let mut force = Figure::new(format!("Largest knife-edge force, {}", cut.label), cut.param, "max |λ|");
        let mut cost = Figure::new(format!("Cost of transport, {}", cut.label), cut.param, "P_in / (W v)");
        for (g, branch) in pair.iter().enumerate() {
            m.set_params(&defaults);
            let summaries =
                summarize_branch(&mut m, branch, &orbit, &SummaryOptions::default()).map_err(|e| cx.fail(e))?;
            let mut f_pts = Vec::new();
            let mut c_pts = Vec::new();
            for (p, s) in branch.points.iter().zip(&summaries) {
                let lambda = s
                    .observables
                    .constraint_force_max
                    .first()
                    .map_or(f64::NAN, |f| f.max_abs);
                let cot = s.observables.cost_of_transport(WEIGHT).unwrap_or(f64::NAN);
                f_pts.push((p.param, lambda, p.stable));
                c_pts.push((p.param, cot, p.stable));
                mech_rows.push(vec![k as f64, g as f64, p.param, p.stable as u8 as f64, lambda, cot]);
            }
            force.series.extend(stability_branch(GAITS[g], g, f_pts));
            cost.series.extend(stability_branch(GAITS[g], g, c_pts));
        }
        panels.push(force.stability_key());
        panels.push(cost.stability_key());
    }
    m.set_params(&defaults);
    cx.write(
        "data/gait_mechanics.csv",
        &csv(
            &[
                "cut_Omega0_A1",
                "gait_straight0_turning1",
                "param",
                "stable",
                "max_knife_edge_force",
                "cost_of_transport",
            ],
            &mech_rows,
        ),
    )?;

    let origin = if connected.contains(&Some(true)) {
        "The turning gaits of the study are born from the straight family: the asymmetric pair of one of its pitchforks, \
         followed across Ω = 21, meets the turning family."
    } else if connected.is_empty() {
        "No pitchfork of the straight gait was found on the cuts: nothing connects the turning gaits to it here."
    } else if connected.contains(&None) {
        "Whether the turning gaits are born from the straight family is not settled here: an asymmetric branch born at \
         a pitchfork could not be followed to Ω = 21."
    } else {
        "Along these paths the turning gaits of the study are not the pair born at the straight gait's pitchfork: \
         the asymmetric orbits born there, followed in Ω at the pitchfork's A, do not meet the turning family at \
         Ω = 21; the turning family is bounded in the plane by its own fold curves (below). This computation does not \
         exclude a connection along another path of the plane."
    };
    let _ = writeln!(
        body,
        "Both gaits continued in Ω over [{}, {}] at A = 1 and in A over [{}, {}] at Ω = 21 (the study: Ω in [17, 27], \
         A in [0.8, 1.4]), and the straight gait in A at the resonance Ω = {:.4}; their special points (the straight gait \
         is symmetric, the turning gaits an asymmetric pair):\n\n\
         | gait | cut | type | value | stable |\n|---|---|---|---|---|\n{special_table}",
        OMEGA_RANGE.0, OMEGA_RANGE.1, A_RANGE.0, A_RANGE.1, cuts[2].fixed
    );
    let _ = writeln!(
        body,
        "Symmetry-breaking pitchforks of the straight gait (det(DG + I) changing sign between symmetric points of \
         its branches, located on the flip system of G):\n\n{}\n{origin}\n",
        if born.is_empty() {
            "- none on the cuts\n".to_string()
        } else {
            born.clone()
        }
    );
    let _ = writeln!(
        body,
        "Every boundary of the map, continued in (Ω, A) from the point where a gait's stability changes on a cut \
         (solid: the straight gait's, dashed: the turning gaits'; LP folds, PD flips, NS Neimark-Sacker, BP \
         pitchforks; the codimension-two points on them as they were detected):\n\n\
         | gait | kind | from (Ω, A) | points | Ω | A | codimension-two points |\n|---|---|---|---|---|---|---|\n{curve_table}\n{skipped}"
    );
    let _ = writeln!(
        body,
        "The regions along the two cuts through the study's point (between consecutive changes of stability of either \
         gait):\n\n| cut | from | to | stable gaits |\n|---|---|---|---|\n{}{}",
        region_table(&cuts[0].label, &omega_regions),
        region_table(&cuts[1].label, &a_regions)
    );
    body += &cx.figure(
        "gait_map",
        &fig,
        "the map of the gaits in (Ω, A): the curves that bound the regions, each computed by continuation; the labels on \
         the lines A = 1 and Ω = 21 name the region (which gaits are stable) on each interval of the cuts",
    )?;
    body += &cx.panels(
        "gait_mechanics",
        &Panels::new("Wheel force and cost of transport of the two gaits", 2, panels),
        &format!(
            "the largest knife-edge force max |λ| over a period and the cost of transport (weight {WEIGHT}: unit mass, \
             unit gravity) of both gaits along the two cuts through the study's point (data/gait_mechanics.csv)"
        ),
    )?;
    Ok(body)
}

/// Whether the polyline `points` passes within `1e-2` of `at` (its points are some 0.1
/// apart: a start on the curve lies within about 1e-3 of it; distinct stability changes on a
/// cut lie farther apart).
fn passes(points: &[(f64, f64)], at: (f64, f64)) -> bool {
    points.windows(2).any(|w| {
        let ((x1, y1), (x2, y2)) = (w[0], w[1]);
        let (dx, dy) = (x2 - x1, y2 - y1);
        let len2 = dx * dx + dy * dy;
        let t = if len2 > 0.0 {
            (((at.0 - x1) * dx + (at.1 - y1) * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (x1 + t * dx - at.0).hypot(y1 + t * dy - at.1) < 1e-2
    })
}

/// Whether the branches `a` and `b` (in either parameter) hold the same orbit, or mirror
/// images, at `(Omega, A) = at`: the orbits shooting finds there from the points of each
/// branch next to it are compared, each with the other's image under `G` too.
fn same_orbit_at(m: &mut TwoLinkSleigh, a: &OrbitBranch, b: &OrbitBranch, at: (f64, f64)) -> Result<bool, String> {
    let orbit = OrbitOptions::default();
    let defaults = m.params().to_vec();
    m.set_param(OMEGA_INDEX, at.0);
    m.set_param(A_INDEX, at.1);
    let result = (|| {
        let crossing = |branch: &OrbitBranch| -> Vec<Vec<f64>> {
            let target = if branch.param_index == OMEGA_INDEX { at.0 } else { at.1 };
            branch
                .points
                .windows(2)
                .filter(|w| (w[0].param - target) * (w[1].param - target) <= 0.0)
                .filter_map(|w| find_orbit(&*m, &w[0].state0, &orbit).ok().map(|o| o.state0))
                .collect()
        };
        let (xs, ys) = (crossing(a), crossing(b));
        let mut strobe = Stroboscopic::new(&*m, &orbit).map_err(|e| e.to_string())?;
        let distance = |p: &[f64], q: &[f64]| p.iter().zip(q).fold(0.0_f64, |d, (x, y)| d.max((x - y).abs()));
        for x in &xs {
            let mirror = half_map(&mut strobe, &*m, x, None).map_err(|e| e.to_string())?.image;
            if ys.iter().any(|y| distance(x, y) < 1e-6 || distance(&mirror, y) < 1e-6) {
                return Ok(true);
            }
        }
        Ok(false)
    })();
    m.set_params(&defaults);
    result
}

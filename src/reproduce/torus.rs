//! Beyond the study: the period-2 gait born at the flip of the turning gait, its
//! Neimark-Sacker (torus) points, where a pair of multipliers crosses the unit circle and a
//! quasi-periodic gait appears, and the curves of those points in (Omega, A).

use super::context::{Context, ReproduceError, csv};
use super::orbits::{Gaits, stable_runs};
use crate::figures::{Figure, Legend, Marker, RefLine, Series};
use crate::models::two_link_sleigh::TwoLinkSleigh;
use sleigh_analysis::periodic::{
    CurveKind, CurveOptions, CurveStart, OrbitContinuationOptions, OrbitOptions, OrbitSpecialKind,
    continue_bifurcation, continue_period_doubled,
};
use std::fmt::Write;

/// Two NS points of the doubled branch closer than this are one (the two sides of the switch,
/// `x` and `P(x)`, are one orbit and give the same points to about 1e-10).
const SAME_POINT: f64 = 1e-7;

/// Switches onto the period-2 branch at the first flip of the Omega branch, and follows every
/// NS point on it as a curve in (Omega, A).
pub fn torus_curves(cx: &mut Context, gaits: &Gaits) -> Result<String, ReproduceError> {
    let mut m = TwoLinkSleigh::default();
    let mut body = String::new();
    let options = OrbitContinuationOptions::default().with_range(17.0, 27.0);
    let Some(pd) = gaits.branch.special(OrbitSpecialKind::PD).next().cloned() else {
        let _ = writeln!(body, "The Ω branch has no flip, so no period-2 gait to follow.");
        return Ok(body);
    };
    let (start, doubled) =
        continue_period_doubled(&mut m, &gaits.branch, &pd, &options, 1e-3).map_err(|e| cx.fail(e))?;
    let _ = writeln!(
        body,
        "At the flip Ω = {:.10} the turning gait loses stability to a gait of period 2T (switched onto by the \
         critical eigenvector, {:.1e} from the primary orbit); its branch, continued over Ω in [17, 27] \
         ({} points): stable for {}.\n",
        pd.param,
        start.distance_from_primary,
        doubled.points.len(),
        stable_runs(&doubled)
    );
    let mut ns: Vec<(f64, Vec<f64>, f64)> = Vec::new();
    let mut table = String::new();
    for s in doubled.special_points.iter().filter(|s| s.kind != OrbitSpecialKind::EP) {
        if s.kind == OrbitSpecialKind::NS && !ns.iter().any(|(p, _, _)| (p - s.param).abs() < SAME_POINT) {
            // The angle of the pair on the unit circle (the one of positive imaginary part).
            let theta = s
                .multipliers
                .iter()
                .filter(|m| m.im > 0.0)
                .min_by(|a, b| {
                    (a.re.hypot(a.im) - 1.0)
                        .abs()
                        .total_cmp(&(b.re.hypot(b.im) - 1.0).abs())
                })
                .map_or(f64::NAN, |m| m.im.atan2(m.re));
            ns.push((s.param, s.state0.clone(), theta));
        }
        let _ = writeln!(
            table,
            "| {} | {:.10} | {:.4} | {} |",
            s.kind.label(),
            s.param,
            s.arclength,
            s.note.clone().unwrap_or_default()
        );
    }
    let _ = writeln!(
        body,
        "| type | Ω | arclength | how located |\n|---|---|---|---|\n{table}\n\
         (Both sides of the switch are one orbit, x and P(x), so each point appears twice.)\n"
    );

    let mut fig = Figure::new(
        "Where the period-2 gait is born and where it loses stability to a torus",
        "Ω (rad/s)",
        "A",
    );
    let mut rows = Vec::new();
    // The flip curve of the turning gait, where the period-2 gait is born (also in the fold
    // and flip figure): the period-2 gait lives on one side of it.
    let flip_options = CurveOptions::default().with_ranges((17.0, 27.0), (0.5, 1.5));
    let flip_start = CurveStart {
        kind: CurveKind::PD,
        param: "Omega".into(),
        value: pd.param,
        state0: pd.state0.clone(),
    };
    match continue_bifurcation(&mut m, &flip_start, "A", &flip_options) {
        Ok(flip) => {
            let points: Vec<(f64, f64)> = flip.points.iter().map(|p| (p.param, p.param2)).collect();
            fig = fig.with(Series::line("PD curve (period-2 gait born)", points, 2));
        }
        Err(e) => {
            let _ = writeln!(
                body,
                "- the flip curve through Ω = {:.6} could not be followed: {e}",
                pd.param
            );
        }
    }
    for (k, (param, state0, theta)) in ns.iter().enumerate() {
        let curve_options = CurveOptions::default()
            .with_orbit(OrbitOptions::default().with_periods(2))
            .with_ranges((17.0, 27.0), (0.5, 1.5));
        let start = CurveStart {
            kind: CurveKind::NS,
            param: "Omega".into(),
            value: *param,
            state0: state0.clone(),
        };
        let curve = match continue_bifurcation(&mut m, &start, "A", &curve_options) {
            Ok(c) => c,
            Err(e) => {
                let _ = writeln!(body, "- the NS curve through Ω = {param:.6} could not be followed: {e}");
                continue;
            }
        };
        let at_start = curve
            .points
            .iter()
            .find(|p| p.param2 == 1.0)
            .and_then(|p| p.first_lyapunov)
            .unwrap_or(f64::NAN);
        let (lo, hi) = curve
            .points
            .iter()
            .filter_map(|p| p.first_lyapunov)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), d| (a.min(d), b.max(d)));
        let _ = writeln!(
            body,
            "- NS at Ω = {param:.10} (A = 1), the pair at angle θ = {theta:.6} rad (a rotation number θ/2π = {:.5} \
             per 2T), first Lyapunov coefficient d = {at_start:.3e} ({}: the invariant torus born there {}); a curve \
             of {} points, {} map evaluations, d from {lo:.3e} to {hi:.3e} along it; {}.",
            theta / std::f64::consts::TAU,
            if at_start < 0.0 { "supercritical" } else { "subcritical" },
            if at_start < 0.0 {
                "attracts: a quasi-periodic gait on the unstable side"
            } else {
                "repels: no small quasi-periodic gait takes over, the motion jumps away"
            },
            curve.points.len(),
            curve.map_evaluations,
            curve
                .special_points
                .iter()
                .map(|s| format!("{} at (Ω, A) = ({:.6}, {:.6})", s.kind.label(), s.param, s.param2))
                .collect::<Vec<_>>()
                .join(", ")
        );
        let points: Vec<(f64, f64)> = curve.points.iter().map(|p| (p.param, p.param2)).collect();
        fig = fig.with(Series::line(format!("NS curve {}", k + 1), points, k));
        for s in curve.special_points.iter().filter(|s| s.kind.label() != "EP") {
            fig = fig.with_marker(Marker::new(s.param, s.param2, s.kind.label()));
        }
        for p in &curve.points {
            rows.push(vec![(k + 1) as f64, p.param, p.param2, p.kappa.unwrap_or(f64::NAN)]);
        }
    }
    fig.ref_lines.push(RefLine::Horizontal(1.0));
    fig.legend = Legend::LowerLeft;
    cx.write("data/ns_curves.csv", &csv(&["curve", "Omega", "A", "cos_theta"], &rows))?;
    body.push('\n');
    body += &cx.figure(
        "ns_curves",
        &fig,
        "Neimark-Sacker curves of the period-2 gait (each point has a pair of multipliers on the unit circle) and the flip curve of the turning gait where the period-2 gait is born, in the (Ω, A) plane; the line A = 1 is the branch above",
    )?;
    Ok(body)
}

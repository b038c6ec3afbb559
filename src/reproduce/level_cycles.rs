//! Beyond the study: the periodic orbits of the conservative sleigh (c = 0, A = 0) born at the
//! H points of its stable buckled equilibria on the level E = 300, as cycles on the energy
//! level (`sleigh continue-cycle --energy`): the family in eps at fixed E, the family in E at
//! fixed eps, the period at birth against 2 pi / Im(lambda) of the H point, the stability from
//! the multipliers restricted to the level, and what the sleigh does along them.

use super::context::{Context, ReproduceError, csv};
use crate::models::two_link_sleigh::TwoLinkSleigh;
use sleigh_analysis::continuation::SpecialKind;
use sleigh_analysis::cycle::CycleContinuationOptions;
use sleigh_analysis::cycle::CycleOptions;
use sleigh_analysis::cycle::level::{LevelCycle, LevelHopfPoint, continue_level_cycle, level_cycle_from_hopf};
use sleigh_analysis::equilibria::{FamilyOptions, FamilyParameter, continue_equilibrium, polish_equilibrium};
use sleigh_analysis::periodic::{SummaryOptions, summarize_state};
use sleigh_generated::{Model, Parts};
use std::f64::consts::PI;
use std::fmt::Write;

const ENERGY: f64 = 300.0;

/// The mean turning rate and forward speed along a cycle of the conservative sleigh.
fn motion(m: &mut TwoLinkSleigh, c: &LevelCycle) -> Result<(f64, f64), String> {
    let parts = m.parts();
    let saved = m.params().to_vec();
    m.set_params(&c.params);
    m.set_parts(Parts::CONSERVATIVE);
    let s = summarize_state(&*m, &c.state0, 0.0, c.period, &SummaryOptions::default());
    m.set_parts(parts);
    m.set_params(&saved);
    let s = s.map_err(|e| e.to_string())?;
    Ok((s.turning_rate.unwrap_or(f64::NAN), s.mean[0]))
}

pub fn hopf_families(cx: &mut Context) -> Result<String, ReproduceError> {
    let mut m = TwoLinkSleigh::default();
    let eps = m
        .info()
        .parameter_index("eps")
        .ok_or_else(|| cx.fail("no parameter eps"))?;
    // The stable buckled equilibrium turning left at eps = 0.15 (the search of the buckled
    // section finds it), continued in eps to its H points.
    let eq = polish_equilibrium(&mut m, &[19.9, 23.4, 0.0, 1.965], ENERGY, &Default::default(), 1e-8)
        .map_err(|e| cx.fail(e))?;
    let branch = continue_equilibrium(
        &mut m,
        &eq.state,
        ENERGY,
        "eps",
        &FamilyOptions::default().with_range(0.005, 0.28),
    )
    .map_err(|e| cx.fail(e))?;
    let hs: Vec<_> = branch
        .special_points
        .iter()
        .filter(|s| s.kind == SpecialKind::User("H".into()))
        .collect();
    if hs.len() < 2 {
        return Err(cx.fail(format!(
            "expected two H points on the buckled family at E = {ENERGY}, found {}",
            hs.len()
        )));
    }
    let options = CycleOptions::default();
    let mut births = String::new();
    let mut starts = Vec::new();
    for h in &hs[..2] {
        let omega = h
            .eigenvalues
            .iter()
            .filter(|v| v.im > 0.0)
            .min_by(|a, b| a.re.abs().total_cmp(&b.re.abs()))
            .map_or(f64::NAN, |v| v.im);
        m.set_param(eps, h.param);
        let point = LevelHopfPoint {
            state: h.state.clone(),
            parameter: FamilyParameter::Model(eps),
            energy: ENERGY,
            omega,
        };
        let a = 0.01 * (1.0 + h.state.iter().fold(0.0, |s: f64, v| s.max(v.abs())));
        let big = level_cycle_from_hopf(&mut m, &point, a, &options).map_err(|e| cx.fail(e))?;
        let small = level_cycle_from_hopf(&mut m, &point, a / 2.0, &options).map_err(|e| cx.fail(e))?;
        // T(a) = T0 + c a^2 + O(a^4): the extrapolation to a = 0 against 2 pi / omega.
        let extrapolated = (4.0 * small.period - big.period) / 3.0;
        let predicted = 2.0 * PI / omega;
        let _ = writeln!(
            births,
            "| {:.9} | {omega:.6} | {predicted:.9} | {:.9} | {:.9} | {:.9} | {:.1e} | {:.6} | {:.1e} |",
            h.param,
            big.period,
            small.period,
            extrapolated,
            (extrapolated - predicted).abs() / predicted,
            big.params[eps],
            big.sigma.abs().max(small.sigma.abs()),
        );
        starts.push((point, big));
    }
    // The family from the first H point in eps at fixed E, and in E at fixed eps.
    let (h1, first) = &starts[0];
    let mut copts = CycleContinuationOptions::default().with_range(0.005, 0.28);
    copts.continuation.max_points = 80;
    copts.continuation.direction = if first.params[eps] > hs[0].param {
        sleigh_analysis::continuation::Direction::Forward
    } else {
        sleigh_analysis::continuation::Direction::Backward
    };
    let in_eps = continue_level_cycle(&mut m, first, FamilyParameter::Model(eps), &copts).map_err(|e| cx.fail(e))?;
    m.set_param(eps, hs[0].param);
    let in_energy_start = level_cycle_from_hopf(
        &mut m,
        &LevelHopfPoint {
            parameter: FamilyParameter::Energy,
            ..h1.clone()
        },
        0.01 * (1.0 + h1.state.iter().fold(0.0, |s: f64, v| s.max(v.abs()))),
        &options,
    )
    .map_err(|e| cx.fail(e))?;
    let mut copts_e = CycleContinuationOptions::default().with_range(ENERGY - 100.0, ENERGY + 100.0);
    copts_e.continuation.max_points = 40;
    copts_e.continuation.max_step = 5.0;
    let in_energy =
        continue_level_cycle(&mut m, &in_energy_start, FamilyParameter::Energy, &copts_e).map_err(|e| cx.fail(e))?;
    let mut rows = Vec::new();
    let mut table = String::new();
    let step = (in_eps.points.len() / 6).max(1);
    for (i, p) in in_eps.points.iter().enumerate() {
        let modulus = p
            .multipliers
            .iter()
            .enumerate()
            .filter(|&(k, _)| k != p.trivial)
            .map(|(_, v)| v.norm())
            .fold(0.0, f64::max);
        let mut row = vec![p.param, p.energy, p.period, modulus, p.sigma];
        row.extend(&p.state0);
        rows.push(row);
        if i % step == 0 || i + 1 == in_eps.points.len() {
            let mut c = first.clone();
            c.state0 = p.state0.clone();
            c.period = p.period;
            c.params[eps] = p.param;
            let (turning, speed) = motion(&mut m, &c).map_err(|e| cx.fail(e))?;
            let _ = writeln!(
                table,
                "| {:.6} | {:.6} | {modulus:.6} | {} | {turning:.4} | {speed:.4} |",
                p.param,
                p.period,
                p.stability.label()
            );
        }
    }
    cx.write(
        "data/level_cycles_eps.csv",
        &csv(
            &[
                "eps",
                "E",
                "period",
                "max_restricted_modulus",
                "sigma",
                "u0",
                "w1_0",
                "w2_0",
                "delta0",
            ],
            &rows,
        ),
    )?;
    let ends: Vec<String> = in_eps
        .special_points
        .iter()
        .filter(|s| s.kind.label() == "EP")
        .map(|s| format!("ε = {:.6} ({})", s.point.param, s.note.clone().unwrap_or_default()))
        .collect();
    let e_range = in_energy
        .points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.energy), hi.max(p.energy))
        });
    let e_stable = in_energy
        .points
        .iter()
        .filter(|p| p.stability.label() == "stable")
        .count();
    let (turning1, speed1) = motion(&mut m, first).map_err(|e| cx.fail(e))?;
    let far_end = in_eps
        .special_points
        .iter()
        .filter(|s| s.kind.label() == "EP")
        .map(|s| (s.point.param - hs[1].param).abs())
        .fold(f64::INFINITY, f64::min);
    let joins = if far_end < 1e-3 {
        format!(
            "The family joins the two H points: the cycles born at ε = {:.4} shrink back onto the equilibrium \
             at ε = {:.4} (its far end lies {far_end:.1e} from it, where the shooting becomes singular with the \
             cycle's amplitude).",
            hs[0].param, hs[1].param
        )
    } else {
        format!("The family does not reach the second H point (its ends lie {far_end:.3} from it in ε).")
    };
    let mut body = String::new();
    let _ = writeln!(
        body,
        "At the H points of the stable buckled family on E = {ENERGY} (previous section) a complex pair \
         of restricted eigenvalues crosses the imaginary axis, and periodic orbits of the conservative \
         sleigh are born on the energy level. They were computed as cycles on the level \
         (`sleigh continue-cycle two_link_sleigh --energy 300 --param eps --range 0.005:0.28 --from-hopf 1 \
         --start 19.9,23.4,0,1.965`): shooting with the period free, the field unfolded to f + σ∇E \
         (σ = 0 on every cycle: the largest |σ| is in the table) and E(x0) = E as an equation; the first \
         cycle from the linearisation on the level, x* + a Re q with the amplitude along Re q held and ε free. \
         The period at birth, T(a) at a = 0.01 (1 + |x*|) and a/2 extrapolated to a = 0 as (4 T(a/2) - T(a))/3, \
         against 2π/Im λ of the H point:\n\n\
         | ε at H | Im λ | 2π/Im λ | T(a) | T(a/2) | extrapolated | relative difference | ε of T(a) | max abs(σ) |\n\
         |---|---|---|---|---|---|---|---|---|\n{births}\n\
         The family born at the first H point, continued in ε at E = {ENERGY} ({} cycles, {} variational runs), \
         with the largest modulus of the two multipliers restricted to the level (the trivial ones along the \
         flow and across the levels left out), the mean turning rate and the mean forward speed of the sleigh \
         on the cycle:\n\n\
         | ε | period | max abs(μ) on the level | stability | mean turning rate | mean u |\n|---|---|---|---|---|---|\n{table}\n\
         Its ends: {}. {joins} On them the sleigh turns about as on the buckled equilibrium (at birth: mean \
         turning rate {turning1:.4} against w1* = {:.4} of the H point, mean u {speed1:.4} against u* = {:.4}), \
         with the shape δ oscillating about δ*: a buckled, turning gait of the unforced, undamped sleigh. Continued in the energy at ε = {:.6} from the first H point, the family \
         has {} cycles over E in [{:.1}, {:.1}], {e_stable} of them stable on the level.\n",
        in_eps.points.len(),
        in_eps.evaluations,
        ends.join("; "),
        hs[0].state[1],
        hs[0].state[0],
        hs[0].param,
        in_energy.points.len(),
        e_range.0,
        e_range.1,
    );
    Ok(body)
}

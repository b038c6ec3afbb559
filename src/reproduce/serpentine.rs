//! `sleigh reproduce --target serpentine`: serpentine gaits of N-link sleigh chains driven by a
//! travelling wave of joint torques (issue 13; the mathematics and the findings are in
//! docs/serpentine.md).
//!
//! The chain of [`crate::chain`] with [`Drive::Wave`] has the torque `A sin(Omega t - j lag)` at
//! joint `j`. A gait is a `T`-periodic orbit, `T = 2 pi / Omega`: a fixed point of the
//! stroboscopic map `P`, found by single shooting (Newton on `P(x) - x` with the monodromy
//! `Phi = dP/dx` from the variational equations), from rest. Its Floquet multipliers are the
//! eigenvalues of `Phi`; Liouville's formula `det Phi = exp(int_0^T tr J dt)` checks them.
//! The speed of a gait is the speed of its averaged motion in the plane over a period
//! (`observables.forward_speed` of `sleigh orbit --json`). The steps:
//!
//! - the gaits from rest at the reference lag of each N (`sleigh orbit` with its defaults); from
//!   [`BY_AMPLITUDE_FROM`] links on, where single shooting from rest at `A = 1` does not converge
//!   (the forward speed grows as `A^2` with a multiplier near 1, so rest is a poor guess long
//!   before `A = 1`), by continuation in the amplitude from nearly rest, `A = 1e-3`, where the
//!   gait is nearly rest (`sleigh continue-orbit --param A`), then one shooting at `A = 1`;
//! - the speed against the lag for N = 4 and 8: the branch of the gait continued in `lag` by
//!   pseudo-arclength (`sleigh continue-orbit`), with its folds (LP) and branch points (BP);
//! - the speed against N at a fixed total wave `(N - 1) lag = PHI` along the body: the chains
//!   of every N have the same length and mass ([`crate::chain::ChainDefaults::study`]), so a
//!   fixed total wave is the same body wave sampled at more joints, while a fixed lag per
//!   joint would put `N - 1` times as many radians on the same body.
//!
//! The chain specs are generated at run time from the template and interpreted (the structured
//! form from 8 bodies on), so every number is that of `sleigh new chain --links N --wave`
//! followed by the command the report names.

use super::Options;
use super::context::{Context, ReproduceError, csv};
use super::report;
use crate::chain::{Drive, chain_spec_driven};
use crate::figures::{Figure, Legend, RefLine, Series, branch as stability_branch};
use crate::report::{ContinueOrbitReport, OrbitReport};
use sleigh_analysis::periodic::{Orbit, OrbitBranch, OrbitContinuationOptions, OrbitSpecialKind, find_orbit};
use sleigh_analysis::periodic::{OrbitOptions, continue_orbit_with_spare};
use sleigh_generated::Model;
use std::fmt::Write;
use std::path::PathBuf;
use std::time::Instant;

/// The total phase of the torque wave along the body, `(N - 1) lag`, at which the gaits of the
/// chains of every length are compared (the 4-link chain at `lag = 0.5`).
pub const TOTAL_WAVE: f64 = 1.5;

/// The chains of the comparison in N.
pub const LINKS: [usize; 7] = [2, 3, 4, 5, 6, 8, 16];

/// From this many links on the gait is reached by [`gait_by_amplitude`]: single shooting from
/// rest does not converge at 16 links (BENCHMARKS.md, "Serpentine study").
pub const BY_AMPLITUDE_FROM: usize = 9;

/// The amplitude where [`gait_by_amplitude`] starts, the gait there within about `1e-3` of rest.
const NEAR_REST: f64 = 1e-3;

/// The chains whose gait is continued in the lag, with the range of the lag: both directions
/// of the wave for 4 links; for 8 links the stable stretch through the gait of the total wave
/// (through lag = 0 the branch folds twice and its points cost minutes, see docs/serpentine.md).
const BRANCHES: [(usize, (f64, f64)); 2] = [(4, (-1.0, 1.0)), (8, (0.15, 0.6))];

/// The phase lag per joint of the N-link chain at the total wave [`TOTAL_WAVE`] (any value for
/// one joint, where the lag only shifts the forcing in time).
pub fn lag_for(links: usize) -> f64 {
    TOTAL_WAVE / (links.max(2) - 1) as f64
}

/// The wave-driven chain of `links` links: the spec of `sleigh new chain --links N --wave`,
/// interpreted.
pub fn wave_chain(links: usize) -> Result<Box<dyn Model>, String> {
    let text = chain_spec_driven(links, Drive::Wave)?;
    let spec = model_spec::Spec::parse(&format!("sleigh_wave_{links}.toml"), &text).map_err(|d| d.to_string())?;
    let model = codegen::interpret(&spec).map_err(|d| d.to_string())?;
    Ok(Box::new(model))
}

/// Sets the parameter `name` of `model` to `value`.
fn set(model: &mut dyn Model, name: &str, value: f64) -> Result<(), String> {
    let k = model
        .info()
        .parameter_index(name)
        .ok_or_else(|| format!("model `{}` has no parameter `{name}`", model.info().name))?;
    let mut p = model.params().to_vec();
    p[k] = value;
    model.set_params(&p);
    Ok(())
}

/// The shooting settings of `sleigh orbit MODEL --guess 0,...,0` (one forcing period, the
/// declared forcing frequency).
fn orbit_options(model: &dyn Model) -> Result<OrbitOptions, String> {
    let rest = vec![0.0; model.dim()];
    crate::forcing::orbit_options(model, &rest, 1, None, "--forcing-param").map_err(|e| e.to_string())
}

/// A gait found from rest, with its report and the seconds it took.
pub struct Gait {
    /// The chain's number of links.
    pub links: usize,
    /// The phase lag per joint.
    pub lag: f64,
    /// The orbit.
    pub orbit: Orbit,
    /// What `sleigh orbit --json` reports of it.
    pub report: OrbitReport,
    /// Wall time of the shooting and the multipliers.
    pub seconds: f64,
    /// The shooting settings it was found with.
    pub options: OrbitOptions,
}

impl Gait {
    /// The gait `orbit` of `model`, found since `t0` with `options`, with its report.
    fn found(
        model: &dyn Model,
        links: usize,
        lag: f64,
        orbit: Orbit,
        t0: Instant,
        options: OrbitOptions,
    ) -> Result<Gait, String> {
        let seconds = t0.elapsed().as_secs_f64();
        let report = OrbitReport::compute(model, &orbit).map_err(|e| e.to_string())?;
        Ok(Gait {
            links,
            lag,
            orbit,
            report,
            seconds,
            options,
        })
    }

    /// The forward speed of the averaged motion.
    pub fn speed(&self) -> f64 {
        self.report.observables.forward_speed.unwrap_or(f64::NAN)
    }
}

/// The gait of `model` at the phase lag `lag` by single shooting from rest: the orbit and the
/// report of `sleigh orbit SPEC --guess 0,...,0 --set lag=LAG --json`, bit for bit.
pub fn gait(model: &mut dyn Model, links: usize, lag: f64) -> Result<Gait, String> {
    set(model, "lag", lag)?;
    let options = orbit_options(model)?;
    let t0 = Instant::now();
    let orbit = find_orbit(&*model, &vec![0.0; model.dim()], &options).map_err(|e| e.to_string())?;
    Gait::found(model, links, lag, orbit, t0, options)
}

/// The gait of `model` at the phase lag `lag` and its amplitude `A`, by continuation in `A` from
/// `A = 0.001` (from rest there) up to `A`, then single shooting at `A` from the end of that
/// branch: `sleigh continue-orbit SPEC --guess 0,...,0 --set A=0.001,lag=LAG --param A --range
/// 0.001:A`, then `sleigh orbit SPEC --guess END --set lag=LAG`. The time includes both.
pub fn gait_by_amplitude(model: &mut dyn Model, links: usize, lag: f64) -> Result<Gait, String> {
    set(model, "lag", lag)?;
    let a = model
        .info()
        .parameter_index("A")
        .ok_or_else(|| format!("model `{}` has no amplitude `A`", model.info().name))?;
    let amplitude = model.params()[a];
    let t0 = Instant::now();
    set(model, "A", NEAR_REST)?;
    let options = orbit_options(model)?;
    let along = OrbitContinuationOptions::default()
        .with_orbit(options.clone())
        .with_range(NEAR_REST, amplitude);
    let branch = continue_orbit_with_spare(model, None, &vec![0.0; model.dim()], "A", &along);
    set(model, "A", amplitude)?;
    let branch = branch.map_err(|e| format!("the branch in A from {NEAR_REST}: {e}"))?;
    let end = branch
        .special(OrbitSpecialKind::EP)
        .find(|s| (s.param - amplitude).abs() <= 1e-9 * amplitude.abs().max(1.0))
        .ok_or_else(|| format!("the branch in A from {NEAR_REST} ended before A = {amplitude}"))?;
    let orbit = find_orbit(&*model, &end.state0, &options).map_err(|e| e.to_string())?;
    Gait::found(model, links, lag, orbit, t0, options)
}

/// The branch of `gait` continued in the lag over `range`, with the observables of its points:
/// `sleigh continue-orbit SPEC --guess STATE0 --set lag=LAG --param lag --range LO:HI --json`.
pub fn lag_branch<M: Model + ?Sized>(
    model: &mut M,
    spare: Option<&mut M>,
    gait: &Gait,
    range: (f64, f64),
) -> Result<(OrbitBranch, ContinueOrbitReport), String> {
    let orbit = gait.options.clone();
    let options = OrbitContinuationOptions::default()
        .with_orbit(orbit)
        .with_range(range.0, range.1);
    let mut spare = spare;
    let branch = continue_orbit_with_spare(model, spare.as_deref_mut(), &gait.orbit.state0, "lag", &options)
        .map_err(|e| e.to_string())?;
    let mut report = ContinueOrbitReport::new(&branch);
    report
        .observe(model, spare, &branch, &options.orbit, options.point_tolerances())
        .map_err(|e| e.to_string())?;
    Ok((branch, report))
}

fn max_modulus(m: &[[f64; 2]]) -> f64 {
    m.iter().map(|c| c[0].hypot(c[1])).fold(0.0, f64::max)
}

fn min_modulus(m: &[[f64; 2]]) -> f64 {
    m.iter().map(|c| c[0].hypot(c[1])).fold(f64::INFINITY, f64::min)
}

/// The command that computes a gait of the report on its own.
fn orbit_command(g: &Gait) -> String {
    let rest = vec!["0"; g.orbit.state0.len()].join(",");
    format!(
        "sleigh new chain --links {n} --wave --out w{n}.toml && sleigh orbit w{n}.toml --guess {rest} --set lag={:?} --json",
        g.lag,
        n = g.links
    )
}

/// The gaits from rest at the total wave, their table, data and multiplier figure.
fn gaits(cx: &mut Context, models: &mut [(usize, Box<dyn Model>)]) -> Result<(String, Vec<Gait>), ReproduceError> {
    let mut gaits = Vec::new();
    for (links, model) in models.iter_mut() {
        let found = if *links >= BY_AMPLITUDE_FROM {
            gait_by_amplitude(&mut **model, *links, lag_for(*links))
        } else {
            gait(&mut **model, *links, lag_for(*links))
        };
        let g = found.map_err(|e| cx.fail(format!("{links} links: {e}")))?;
        gaits.push(g);
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Each gait by single shooting from rest (`sleigh orbit` with its defaults: DOP853 at rtol = atol = \
         1e-12, damped Newton to |P(x) - x| <= 1e-11) at the total wave (N - 1) lag = {TOTAL_WAVE}; from \
         {BY_AMPLITUDE_FROM} links on by continuation in A from {NEAR_REST} (nearly rest) to 1, then one shooting at \
         A = 1 (its Newton column counts only that shooting, its time both). Speed: the \
         speed of the averaged motion of the knife edge; displacement: per period T = 2π/Ω. The Liouville \
         defect is |det Φ exp(-∫ tr J dt) - 1| of the monodromy Φ. Time: the shooting and the multipliers, \
         interpreted (structured from 8 links), in this run.\n"
    );
    let _ = writeln!(
        s,
        "| N | lag | Newton | time (s) | speed | displacement / period | max abs(μ) | min abs(μ) | Liouville defect | stable |"
    );
    let _ = writeln!(
        s,
        "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |"
    );
    let mut rows = Vec::new();
    for g in &gaits {
        let r = &g.report;
        let row = vec![
            g.links as f64,
            g.lag,
            r.newton_iterations as f64,
            g.seconds,
            g.speed(),
            r.observables.net_displacement.unwrap_or(f64::NAN),
            max_modulus(&r.multipliers),
            min_modulus(&r.multipliers),
            r.liouville_defect,
            r.stable as u8 as f64,
        ];
        let _ = writeln!(
            s,
            "| {} | {:.4} | {} | {:.1} | {:.4} | {:.4} | {:.5} | {:.2e} | {:.1e} | {} |",
            g.links, row[1], r.newton_iterations, row[3], row[4], row[5], row[6], row[7], row[8], r.stable
        );
        rows.push(row);
        let mut mult = Vec::new();
        for m in &r.multipliers {
            mult.push(vec![m[0], m[1], m[0].hypot(m[1])]);
        }
        cx.write(
            &format!("data/serpentine_multipliers_{}.csv", g.links),
            &csv(&["re", "im", "abs"], &mult),
        )?;
    }
    cx.write(
        "data/serpentine_gaits.csv",
        &csv(
            &[
                "links",
                "lag",
                "newton_iterations",
                "seconds",
                "forward_speed",
                "net_displacement",
                "max_abs_mu",
                "min_abs_mu",
                "liouville_defect",
                "stable",
            ],
            &rows,
        ),
    )?;
    if let Some(g) = gaits.first() {
        let _ = writeln!(
            s,
            "\nEach row on its own, e.g. N = {}: `{}`.\n",
            g.links,
            orbit_command(g)
        );
    }
    let mut plane = Figure::complex_plane("Floquet multipliers of the serpentine gaits");
    for (i, g) in gaits.iter().enumerate().filter(|(_, g)| [4, 8, 16].contains(&g.links)) {
        let pts = g.report.multipliers.iter().map(|m| (m[0], m[1])).collect();
        plane = plane.with(Series::dots(format!("N = {}", g.links), pts, i));
    }
    plane.legend = Legend::UpperLeft;
    s += &cx.figure(
        "serpentine_multipliers",
        &plane,
        "Floquet multipliers of the gaits of 4, 8 and 16 links at the total wave 1.5 rad",
    )?;
    let mut speed = Figure::new(
        format!("Speed against the number of links at (N - 1) lag = {TOTAL_WAVE}"),
        "N (links)",
        "forward speed",
    );
    let pts: Vec<(f64, f64)> = gaits.iter().map(|g| (g.links as f64, g.speed())).collect();
    speed = speed
        .with(Series::line("", pts.clone(), 0))
        .with(Series::dots("", pts, 0));
    speed.legend = Legend::Hidden;
    s += &cx.figure(
        "serpentine_speed_n",
        &speed,
        "forward speed of the gait against the number of links N, at a fixed total wave",
    )?;
    Ok((s, gaits))
}

/// The lag branches of the chains of [`BRANCHES`], from their gaits at the total wave.
fn branches(
    cx: &mut Context,
    models: &mut [(usize, Box<dyn Model>)],
    gaits: &[Gait],
) -> Result<String, ReproduceError> {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Each gait continued in the lag by pseudo-arclength (`sleigh continue-orbit` with its defaults; \
         points at rtol = 1e-10, special points located at 1e-12). Solid: stable; dashed: unstable.\n"
    );
    let mut fig = Figure::new(
        "Forward speed of the serpentine gait against the phase lag",
        "lag (rad)",
        "forward speed",
    );
    fig.ref_lines.push(RefLine::Vertical(0.0));
    fig.ref_lines.push(RefLine::Horizontal(0.0));
    let _ = writeln!(
        s,
        "| N | lag range | points | special points (type at lag) | speed at the ends |"
    );
    let _ = writeln!(s, "| ---: | --- | ---: | --- | --- |");
    for (color, &(links, range)) in BRANCHES.iter().enumerate() {
        let (Some((_, model)), Some(g)) = (
            models.iter_mut().find(|(n, _)| *n == links),
            gaits.iter().find(|g| g.links == links),
        ) else {
            continue;
        };
        let mut spare = if cx.options.threads >= 2 {
            let mut m = wave_chain(links).map_err(|e| cx.fail(e))?;
            set(&mut *m, "lag", g.lag).map_err(|e| cx.fail(e))?;
            Some(m)
        } else {
            None
        };
        let (branch, report) = lag_branch(&mut **model, spare.as_deref_mut(), g, range)
            .map_err(|e| cx.fail(format!("{links} links: {e}")))?;
        let speed =
            |p: &crate::report::PointReport| p.observables.as_ref().and_then(|o| o.forward_speed).unwrap_or(f64::NAN);
        let rows: Vec<Vec<f64>> = report
            .points
            .iter()
            .map(|p| {
                let disp = p.observables.as_ref().and_then(|o| o.net_displacement);
                vec![
                    p.param,
                    speed(p),
                    disp.unwrap_or(f64::NAN),
                    max_modulus(&p.multipliers),
                    p.stable as u8 as f64,
                ]
            })
            .collect();
        cx.write(
            &format!("data/serpentine_lag_branch_{links}.csv"),
            &csv(
                &["lag", "forward_speed", "net_displacement", "max_abs_mu", "stable"],
                &rows,
            ),
        )?;
        fig = fig.with_all(stability_branch(
            &format!("N = {links}"),
            color,
            report.points.iter().map(|p| (p.param, speed(p), p.stable)),
        ));
        let specials: Vec<String> = branch
            .special_points
            .iter()
            .filter(|p| p.kind != OrbitSpecialKind::EP)
            .map(|p| format!("{} at {:.4}", p.kind.label(), p.param))
            .collect();
        let ends: Vec<String> = [report.points.first(), report.points.last()]
            .into_iter()
            .flatten()
            .map(|p| format!("{:.3} at lag {:.3}", speed(p), p.param))
            .collect();
        let _ = writeln!(
            s,
            "| {links} | {} to {} | {} | {} | {} |",
            range.0,
            range.1,
            report.points.len(),
            specials.join(", "),
            ends.join("; ")
        );
    }
    fig = fig.stability_key();
    s += "\n";
    s += &cx.figure(
        "serpentine_speed_lag",
        &fig,
        "forward speed of the serpentine gait against the phase lag per joint, continued in the lag",
    )?;
    Ok(s)
}

/// Runs the serpentine study and writes its `report.md`; returns the report's path.
pub fn run(options: &Options) -> Result<PathBuf, ReproduceError> {
    let mut cx = Context::create(options)?;
    let mut models = Vec::new();
    for links in LINKS {
        let model = wave_chain(links).map_err(|e| cx.fail(e))?;
        models.push((links, model));
    }
    let mut found = Vec::new();
    let mut sections = vec![
        cx.step("gaits from rest, their multipliers, the speed against N", |cx| {
            let (body, g) = gaits(cx, &mut models)?;
            found = g;
            Ok(body)
        })?,
    ];
    sections.push(cx.step("the speed against the phase lag", |cx| {
        branches(cx, &mut models, &found)
    })?);
    let intro = format!(
        "Generated by `sleigh reproduce --target serpentine` in {:.1} s. Every number below was computed in \
         this run; data in `data/`, figures (PNG and SVG) in `figures/`. The chains are those of `sleigh new \
         chain --links N --wave` (total length 2, mass 1, the two-link sleigh's tail and its head split into \
         N - 1 links; springs k = 10, dampers 0.001), driven by A sin(Ω t - j lag) at joint j with A = 1, \
         Ω = 21. See docs/serpentine.md for the mathematics.\n",
        cx.elapsed()
    );
    report::write_document(
        &cx,
        "Serpentine gaits of sleigh chains: reproduction",
        &intro,
        &sections,
        None,
    )
}

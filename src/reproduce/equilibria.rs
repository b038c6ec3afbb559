//! Item 1 of the study: the conservative sleigh (c = 0, A = 0). Equilibria on energy levels,
//! their stability on the level, and the buckled families against eps with their folds.

use super::context::{Context, ReproduceError, csv};
use super::study::{Ours, Printed, Reason};
use crate::figures::{Figure, Marker, RefLine, Series, branch};
use crate::models::two_link_sleigh::TwoLinkSleigh;
use sleigh_analysis::equilibria::polish_equilibrium;
use sleigh_analysis::equilibria::{EquilibriumBranch, FamilyOptions, continue_equilibrium};
use sleigh_analysis::equilibria::{SearchOptions, find_equilibria};
use sleigh_analysis::linalg::c64;
use sleigh_generated::Model;
use std::fmt::Write;

/// The buckled angle delta* > 0 of the study's scaling: cos(delta*) = -(m1 b + m2 a)/(m2 d),
/// with m1 = b = eps, m2 = d = 1 - eps, a = 2 eps.
fn buckled_angle(eps: f64) -> f64 {
    (-(eps * eps + (1.0 - eps) * 2.0 * eps) / ((1.0 - eps) * (1.0 - eps))).acos()
}

/// The locus of the buckled fixed points of the conservative system turning left, as points
/// (u, w1, delta) at the given w1 > 0: delta = delta*, w2 = 0, and g3 = 0 gives
/// u = -(m2 a d sin(delta) w1^2 + K delta) / (m2 d cos(delta) w1) (g1 and g2 vanish for every
/// (u, w1) at delta*). `params` are the model's (eps first, alpha fourth).
pub(super) fn buckled_locus(params: &[f64], w1: impl IntoIterator<Item = f64>) -> Vec<[f64; 3]> {
    let (eps, alpha) = (params[0], params[3]);
    let (m2, a, d, k) = (1.0 - eps, 2.0 * eps, 1.0 - eps, alpha * alpha);
    let delta = buckled_angle(eps);
    w1.into_iter()
        .map(|w| {
            let u = -(m2 * a * d * delta.sin() * w * w + k * delta) / (m2 * d * delta.cos() * w);
            [u, w, delta]
        })
        .collect()
}

/// Largest real part of a spectrum.
fn leading(ev: &[c64]) -> f64 {
    ev.iter().map(|e| e.re).fold(f64::NEG_INFINITY, f64::max)
}

/// Stability of the straight motions (u, 0, 0, 0), u = +-sqrt(2E/m), for 0 < E < 1000.
pub fn straight(cx: &mut Context) -> Result<String, ReproduceError> {
    let mut m = TwoLinkSleigh::default();
    let mut rows = Vec::new();
    let (mut fwd, mut bwd, mut fwd_im) = (Vec::new(), Vec::new(), Vec::new());
    let mut all_forward_stable = true;
    let mut all_backward_unstable = true;
    let mut table = String::new();
    for k in 1..=100 {
        let energy = 10.0 * k as f64;
        let u = (2.0 * energy).sqrt(); // total mass 1
        let mut spectra = Vec::new();
        for sign in [1.0, -1.0] {
            let eq = polish_equilibrium(&mut m, &[sign * u, 0.0, 0.0, 0.0], energy, &Default::default(), 1e-8)
                .map_err(|e| cx.fail(e))?;
            spectra.push(eq);
        }
        let (f, b) = (&spectra[0], &spectra[1]);
        all_forward_stable &= f.stable;
        all_backward_unstable &= !b.stable;
        let lf = leading(&f.eigenvalues);
        let lb = leading(&b.eigenvalues);
        let im = f.eigenvalues.iter().map(|e| e.im.abs()).fold(0.0, f64::max);
        fwd.push((energy, lf, f.stable));
        bwd.push((energy, lb, b.stable));
        fwd_im.push((energy, im));
        let mut row = vec![energy, f.state[0]];
        row.extend(f.eigenvalues.iter().flat_map(|e| [e.re, e.im]));
        row.extend(b.eigenvalues.iter().flat_map(|e| [e.re, e.im]));
        rows.push(row);
        if [100.0, 300.0, 1000.0].contains(&energy) {
            let ev: Vec<String> = f
                .eigenvalues
                .iter()
                .map(|c| format!("{:.4} {:+.4}i", c.re, c.im))
                .collect();
            let _ = writeln!(
                table,
                "| {energy} | {:.6} | {} | {:.4} |",
                f.state[0],
                ev.join(", "),
                lb
            );
        }
    }
    cx.write(
        "data/straight_equilibria.csv",
        &csv(
            &[
                "E", "u", "fwd_re1", "fwd_im1", "fwd_re2", "fwd_im2", "fwd_re3", "fwd_im3", "bwd_re1", "bwd_im1",
                "bwd_re2", "bwd_im2", "bwd_re3", "bwd_im3",
            ],
            &rows,
        ),
    )?;
    let fig = Figure::new("Straight motions: leading restricted eigenvalue", "E", "max Re λ")
        .with_all(branch("forward (u > 0)", 0, fwd.iter().copied()))
        .with_all(branch("backward (u < 0)", 1, bwd.iter().copied()))
        .stability_key();
    let mut fig = fig;
    fig.ref_lines.push(RefLine::Horizontal(0.0));
    let mut body = String::new();
    let _ = writeln!(
        body,
        "The straight motions (u, 0, 0, 0) with u = ±sqrt(2E/m) are equilibria of the conservative \
         system for every energy. Their stability on the energy level is given by the three \
         eigenvalues of the Jacobian restricted to the level (the trivial zero of the family \
         direction removed, as Q^T J Q with Q an orthonormal basis of ker ∇E). Computed for \
         E = 10, 20, ..., 1000 at eps = 0.15.\n"
    );
    let _ = writeln!(
        body,
        "- forward motion stable at every E computed: **{all_forward_stable}**; backward motion unstable at every E: **{all_backward_unstable}**.\n\
         - Without any damping the forward motion is *asymptotically* stable on its level (negative real parts): \
           the nonholonomic constraint does not preserve volume.\n"
    );
    let _ = writeln!(
        body,
        "| E | u | restricted eigenvalues (forward) | max Re λ (backward) |\n|---|---|---|---|\n{table}"
    );
    body += &cx.figure(
        "straight_stability",
        &fig,
        "Leading restricted eigenvalue of the straight motions against the energy (solid: stable, dashed: unstable)",
    )?;
    let im = Figure::new(
        "Forward straight motion: oscillation frequency",
        "E",
        "max |Im λ| (rad/s)",
    )
    .with(Series::line("forward", fwd_im, 0));
    body += &cx.figure(
        "straight_frequency",
        &im,
        "Imaginary part of the complex pair of the forward straight motion",
    )?;
    Ok(body)
}

struct Family {
    energy: f64,
    branch: EquilibriumBranch,
}

/// Buckled equilibria (u*, w1*) against eps at E = 100, 200, 300, 400 with their folds eps_l(E).
pub fn buckled(cx: &mut Context) -> Result<String, ReproduceError> {
    let mut m = TwoLinkSleigh::default();
    let energies = [100.0, 200.0, 300.0, 400.0];
    let mut families = Vec::new();
    let mut closed_form_error: f64 = 0.0;
    let mut counts = String::new();
    for &energy in &energies {
        let report = find_equilibria(&mut m, energy, &SearchOptions::default()).map_err(|e| cx.fail(e))?;
        let delta_star = buckled_angle(m.params()[0]);
        for e in &report.equilibria {
            if e.state[1] != 0.0 {
                closed_form_error = closed_form_error.max((e.state[3].abs() - delta_star).abs());
            }
        }
        let stable = report.equilibria.iter().filter(|e| e.stable).count();
        let _ = writeln!(counts, "| {energy} | {} | {stable} |", report.equilibria.len());
        // The stable buckled equilibrium turning left (u > 0, delta > 0): its family folds back
        // into the unstable partner it collides with at eps_l(E).
        let start = report
            .equilibria
            .iter()
            .find(|e| e.stable && e.state[0] > 0.0 && e.state[3] > 0.0)
            .ok_or_else(|| cx.fail(format!("no stable buckled equilibrium at E = {energy}")))?;
        if energy == 300.0 {
            let frequency = |e: &[c64]| e.iter().map(|e| e.im.abs()).fold(0.0, f64::max);
            let straight = report
                .equilibria
                .iter()
                .find(|e| e.stable && e.state[1] == 0.0)
                .map_or(f64::NAN, |e| frequency(&e.eigenvalues));
            cx.study.push(Printed {
                quantity: "natural frequency Im μ1 at E = 300 (buckled equilibria: the complex pair of the stable buckled equilibrium)".into(),
                printed: "20.8".into(),
                ours: Ours::Number(frequency(&start.eigenvalues)),
                reason: Reason::Definition,
                note: format!(
                    "the source does not say of which equilibrium; the forward straight motion's pair has Im λ = {straight:.4}"
                ),
            });
        }
        let branch = continue_equilibrium(
            &mut m,
            &start.state,
            energy,
            "eps",
            &FamilyOptions::default().with_range(0.005, 0.28),
        )
        .map_err(|e| cx.fail(e))?;
        families.push(Family { energy, branch });
    }
    let mut rows = Vec::new();
    let (mut fig_u, mut fig_w, mut fig_l) = (
        Figure::new("Buckled equilibria: forward speed", "ε", "u*"),
        Figure::new("Buckled equilibria: turning rate", "ε", "w1* (rad/s)"),
        Figure::new("Buckled equilibria: leading restricted eigenvalue", "ε", "max Re λ"),
    );
    let mut folds = String::new();
    let mut hopf = String::new();
    for (f, printed) in families.iter().zip(["0.134", "0.053", "0.034", "0.025"]) {
        if let Some(lp) = f.branch.special_points.iter().find(|s| s.kind.label() == "LP") {
            cx.study.push(Printed {
                quantity: format!(
                    "fold ε_l(E) of the buckled equilibria at E = {} (buckled equilibria)",
                    f.energy
                ),
                printed: printed.into(),
                ours: Ours::Number(lp.param),
                reason: Reason::Erratum,
                note: String::new(),
            });
        }
    }
    for (i, f) in families.iter().enumerate() {
        let name = format!("E = {}", f.energy);
        let pts = &f.branch.points;
        fig_u = fig_u.with_all(branch(&name, i, pts.iter().map(|p| (p.param, p.state[0], p.stable))));
        fig_w = fig_w.with_all(branch(&name, i, pts.iter().map(|p| (p.param, p.state[1], p.stable))));
        fig_l = fig_l.with_all(branch(
            &name,
            i,
            pts.iter().map(|p| (p.param, leading(&p.eigenvalues), p.stable)),
        ));
        for p in pts {
            rows.push(vec![
                f.energy,
                p.param,
                p.state[0],
                p.state[1],
                p.state[2],
                p.state[3],
                p.stable as u8 as f64,
                leading(&p.eigenvalues),
            ]);
        }
        for s in &f.branch.special_points {
            match s.kind.label() {
                "LP" => {
                    fig_u = fig_u.with_marker(Marker::new(s.param, s.state[0], "LP"));
                    fig_w = fig_w.with_marker(Marker::new(s.param, s.state[1], "LP"));
                    let _ = writeln!(
                        folds,
                        "| {} | {:.12} | {:.6} | {:.6} | {:.6} | {:.1e} |",
                        f.energy, s.param, s.state[0], s.state[1], s.state[3], s.residual
                    );
                }
                "H" => {
                    fig_l = fig_l.with_marker(Marker::new(s.param, 0.0, "H"));
                    let _ = writeln!(
                        hopf,
                        "| {} | {:.9} | {:.6} | {:.6} |",
                        f.energy, s.param, s.state[0], s.state[1]
                    );
                }
                _ => {}
            }
        }
    }
    fig_u = fig_u.stability_key();
    fig_w = fig_w.stability_key();
    fig_l.ref_lines.push(RefLine::Horizontal(0.0));
    cx.write(
        "data/buckled_families.csv",
        &csv(
            &["E", "eps", "u", "w1", "w2", "delta", "stable", "max_re_lambda"],
            &rows,
        ),
    )?;
    let mut body = String::new();
    let _ = writeln!(
        body,
        "Equilibria on each level were found by the systematic search of `sleigh equilibria` \
         (damped Newton on the unfolded system rhs + μ∇E = 0, E = E0 from 2834 starts covering \
         the level; shape box [-π, π]). The buckled equilibria have w2 = 0 and cos δ* = -(m1 b + m2 a)/(m2 d); \
         the largest deviation of the computed |δ| from this closed form over all levels is {closed_form_error:.1e}.\n\n\
         | E | equilibria at ε = 0.15 | stable |\n|---|---|---|\n{counts}\n\
         The stable buckled family (u* > 0, δ* > 0) was continued in ε at fixed energy by pseudo-arclength \
         continuation of the unfolded system; it folds back at a lower bound ε_l(E), where it collides with \
         an unstable partner (a restricted eigenvalue crosses zero). The folds are located by the minimally \
         augmented system (residual in the last column):\n\n\
         | E | ε_l(E) | u* | w1* | δ* | residual |\n|---|---|---|---|---|---|\n{folds}"
    );
    if !hopf.is_empty() {
        let _ = writeln!(
            body,
            "\nAlong the stable branch a complex pair of restricted eigenvalues crosses the imaginary axis \
             (H: stability changes without a collision):\n\n| E | ε | u* | w1* |\n|---|---|---|---|\n{hopf}"
        );
    }
    body += &cx.figure(
        "buckled_u",
        &fig_u,
        "Buckled equilibria u* against ε (solid: stable, dashed: unstable; LP: fold)",
    )?;
    body += &cx.figure("buckled_w1", &fig_w, "Buckled equilibria w1* against ε")?;
    body += &cx.figure(
        "buckled_leading_eigenvalue",
        &fig_l,
        "Leading restricted eigenvalue along the buckled families",
    )?;
    Ok(body)
}

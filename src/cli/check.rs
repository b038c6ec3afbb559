//! `sleigh check SPEC`: validates a spec and prints what the derivation found.

use super::args::CheckArgs;
use super::out::{note, outln};
use super::{Failure, Outcome};

pub fn run(a: CheckArgs) -> Outcome {
    let spec = model_spec::Spec::from_path(&a.spec).map_err(|d| Failure::Input(d.to_string()))?;
    let derived = codegen::mechanics::derive(&spec).map_err(|d| Failure::Input(d.to_string()))?;
    let names = |s| derived.symbols.name(s).to_string();
    // Grouped by the state-dependent part with the parameters factored out: the raw canonical
    // sum repeats each parameter product once per kernel.
    let is_param = |s| derived.symbols.is_param(s);
    let show = |e: &codegen::symbolic::Expr| e.collect(&is_param).display(&names);
    let eq = &derived.equations;
    let list = |v: Vec<&str>| {
        if v.is_empty() {
            "(none)".to_string()
        } else {
            v.join(", ")
        }
    };
    outln!("{}: model `{}` is valid", spec.file, spec.name)?;
    outln!(
        "  coordinates:     {}",
        list(spec.coordinates.iter().map(|c| c.name.as_str()).collect())
    )?;
    outln!(
        "  quasi-velocities: {}",
        list(spec.reduction.velocities.iter().map(|v| v.name.as_str()).collect())
    )?;
    outln!(
        "  shape variables: {}",
        list(spec.reduction.shape.iter().map(|s| s.name.as_str()).collect())
    )?;
    let state: Vec<String> = eq.state.iter().map(|s| names(*s)).collect();
    outln!("  reduced state:   {}", state.join(", "))?;
    outln!(
        "  constraints:     {} (W S = 0 holds identically)",
        spec.constraints.len()
    )?;
    let group: Vec<String> = eq.group.iter().map(|s| names(*s)).collect();
    if group.is_empty() {
        outln!("  symmetry:        none declared")?;
    } else {
        outln!(
            "  symmetry:        {} drop out of N, g, f and E: the reduction is exact",
            group.join(", ")
        )?;
    }
    if let Some(r) = &derived.symmetry {
        outln!(
            "  discrete symmetry: `{}`, ({}) -> ({}){}: N, g and f commute with it identically",
            r.name,
            state.join(", "),
            r.matrix
                .iter()
                .map(|row| image(row, &state))
                .collect::<Vec<_>>()
                .join(", "),
            if r.time_shift == 0.5 {
                " with t -> t + half a forcing period"
            } else {
                ""
            }
        )?;
    }
    outln!("  N nonsingular at the parameter defaults")?;
    if let Some(example) = codegen::mechanics::not_positive_definite(&derived) {
        note!(
            "warning: the kinetic energy is not positive definite at the parameter defaults (N has a pivot {example}): a negative mass or inertia, or a mass-matrix entry missing a term?"
        );
    }
    outln!("reduced equations N(xi) xi' = g(xi) + f(t, xi):")?;
    let dim = eq.state.len();
    for i in 0..dim {
        for j in i..dim {
            if !eq.n[i][j].is_zero() {
                outln!("  N[{},{}] = {}", state[i], state[j], show(&eq.n[i][j]))?;
            }
        }
    }
    for i in 0..dim {
        let g = eq.g_conservative[i].add(&eq.g_dissipative[i]).add(&eq.g_applied[i]);
        outln!("  g[{}] = {}", state[i], show(&g))?;
        if !eq.f_time[i].is_zero() {
            outln!("  f[{}] = {}", state[i], show(&eq.f_time[i]))?;
        }
    }
    outln!("  E = {}", show(&eq.energy))?;
    Ok(())
}

/// A row of a symmetry's matrix as a combination of the state names (`-w1`, `x - 2*y`).
fn image(row: &[codegen::symbolic::Rational], state: &[String]) -> String {
    let mut text = String::new();
    for (c, name) in row.iter().zip(state) {
        let c = c.to_string();
        if c == "0" {
            continue;
        }
        let negative = c.starts_with('-');
        let sign = match (negative, text.is_empty()) {
            (true, true) => "-",
            (true, false) => " - ",
            (false, true) => "",
            (false, false) => " + ",
        };
        match c.trim_start_matches('-') {
            "1" => text.push_str(&format!("{sign}{name}")),
            magnitude => text.push_str(&format!("{sign}{magnitude}*{name}")),
        }
    }
    if text.is_empty() { "0".into() } else { text }
}

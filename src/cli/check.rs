//! `sleigh check SPEC`: validates a spec and prints what the derivation found.

use super::args::CheckArgs;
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
    println!("{}: model `{}` is valid", spec.file, spec.name);
    println!(
        "  coordinates:     {}",
        list(spec.coordinates.iter().map(|c| c.name.as_str()).collect())
    );
    println!(
        "  quasi-velocities: {}",
        list(spec.reduction.velocities.iter().map(|v| v.name.as_str()).collect())
    );
    println!(
        "  shape variables: {}",
        list(spec.reduction.shape.iter().map(|s| s.name.as_str()).collect())
    );
    let state: Vec<String> = eq.state.iter().map(|s| names(*s)).collect();
    println!("  reduced state:   {}", state.join(", "));
    println!(
        "  constraints:     {} (W S = 0 holds identically)",
        spec.constraints.len()
    );
    let group: Vec<String> = eq.group.iter().map(|s| names(*s)).collect();
    if group.is_empty() {
        println!("  symmetry:        none declared");
    } else {
        println!(
            "  symmetry:        {} drop out of N, g, f and E: the reduction is exact",
            group.join(", ")
        );
    }
    println!("  N nonsingular at the parameter defaults");
    println!("reduced equations N(xi) xi' = g(xi) + f(t, xi):");
    let dim = eq.state.len();
    for i in 0..dim {
        for j in i..dim {
            if !eq.n[i][j].is_zero() {
                println!("  N[{},{}] = {}", state[i], state[j], show(&eq.n[i][j]));
            }
        }
    }
    for i in 0..dim {
        let g = eq.g_conservative[i].add(&eq.g_dissipative[i]).add(&eq.g_applied[i]);
        println!("  g[{}] = {}", state[i], show(&g));
        if !eq.f_time[i].is_zero() {
            println!("  f[{}] = {}", state[i], show(&eq.f_time[i]));
        }
    }
    println!("  E = {}", show(&eq.energy));
    Ok(())
}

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
    outln!("  N nonsingular at the parameter defaults")?;
    if let Some(example) = not_positive_definite(&derived) {
        note!(
            "warning: the kinetic energy is not positive definite at the parameter defaults (N has a pivot {example}): a negative mass or inertia?"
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

/// Shapes at which the kinetic energy is tested; away from 0, where charts are singular.
const SHAPE_SAMPLES: [f64; 4] = [0.37, -1.13, 2.41, 0.83];

/// The velocity block of N tried by Cholesky at the parameter defaults and a few shapes: `None`
/// when it is positive definite at one of them at least (the kinetic energy is then positive
/// there; N may be singular elsewhere, at a chart singularity), else the first failing pivot and
/// where. A kinetic energy that is negative somewhere is allowed (a spec may mean it), but it is
/// worth a word.
fn not_positive_definite(derived: &codegen::mechanics::Derived) -> Option<String> {
    let eq = &derived.equations;
    let vel = &eq.velocity_indices;
    let k = vel.len();
    let mut example = None;
    for (sample, base) in SHAPE_SAMPLES.iter().enumerate() {
        let value = |s: codegen::symbolic::Symbol| {
            if derived.symbols.is_param(s) {
                return derived.parameter_defaults[s.0 as usize];
            }
            match eq.state.iter().position(|x| *x == s) {
                Some(i) if !vel.contains(&i) => base + 0.29 * (i * (sample + 1)) as f64,
                _ => 0.0,
            }
        };
        let a: Vec<f64> = vel
            .iter()
            .flat_map(|&i| vel.iter().map(move |&j| (i, j)))
            .map(|(i, j)| eq.n[i][j].eval(&value))
            .collect();
        let scale = (0..k).map(|i| a[i * k + i].abs()).fold(0.0f64, f64::max);
        // Cholesky, L L^T = N_vv: a pivot that is not positive means N_vv is not positive definite.
        let mut l = vec![0.0; k * k];
        let mut failed = None;
        for j in 0..k {
            let pivot = a[j * k + j] - (0..j).map(|p| l[j * k + p] * l[j * k + p]).sum::<f64>();
            if !(pivot > 1e-14 * scale) {
                failed = Some(pivot);
                break;
            }
            l[j * k + j] = pivot.sqrt();
            for i in j + 1..k {
                let dot: f64 = (0..j).map(|p| l[i * k + p] * l[j * k + p]).sum();
                l[i * k + j] = (a[i * k + j] - dot) / l[j * k + j];
            }
        }
        match failed {
            None => return None,
            Some(pivot) if example.is_none() => {
                let shapes: Vec<String> = (0..eq.state.len())
                    .filter(|i| !vel.contains(i))
                    .map(|i| format!("{} = {:.4}", derived.symbols.name(eq.state[i]), value(eq.state[i])))
                    .collect();
                let at = if shapes.is_empty() {
                    String::new()
                } else {
                    format!(" at {}", shapes.join(", "))
                };
                example = Some(format!("{pivot:.4e}{at}"));
            }
            Some(_) => {}
        }
    }
    example
}

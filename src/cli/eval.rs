//! `sleigh eval MODEL --state S [--t T] [--group G]`: every generated quantity at one point.

use super::args::EvalArgs;
use super::out::{note, outln};
use super::{Failure, Outcome, json};
use serde_json::json;
use sleigh::{overrides, source};

pub fn run(a: EvalArgs) -> Outcome {
    let mut loaded = source::load(&a.model.model)?;
    let m = &mut loaded.model;
    let params = overrides::apply_set(m.info(), m.params(), &a.model.set).map_err(Failure::Input)?;
    m.set_params(&params);
    let x = overrides::parse_state(m.info(), &a.state, "--state").map_err(Failure::Input)?;
    if !a.t.is_finite() {
        return Err(Failure::Input("--t: time must be a finite number".into()));
    }
    let group = overrides::parse_group(m.info(), a.group.as_deref(), "--group").map_err(Failure::Input)?;
    let n = m.dim();
    let (mut nm, mut g, mut f, mut rhs, mut jac) = (
        vec![0.0; n * n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n],
        vec![0.0; n * n],
    );
    m.mass_matrix(&x, &mut nm);
    m.autonomous_force(&x, &mut g);
    m.forcing(a.t, &x, &mut f);
    m.rhs_and_jacobian(a.t, &x, &mut rhs, &mut jac);
    let energy = m.energy_at(a.t, &x);
    let power = m.power(a.t, &x);
    let info = m.info();
    let mut lambda = vec![0.0; info.constraint_names.len()];
    m.constraint_forces(a.t, &x, &group, &mut lambda);
    // A singular N (a chart singularity: polar radius 0, Euler angle theta = 0) or a state
    // outside the domain of the equations has no answer: say where, instead of printing NaN.
    let not_finite = rhs
        .iter()
        .zip(&info.state_names)
        .map(|(v, name)| (*v, format!("rhs[{name}]")))
        .chain([(energy, "the energy".to_string()), (power, "the power".to_string())])
        .find(|(v, _)| !v.is_finite());
    if let Some((value, what)) = not_finite {
        let state: Vec<String> = info
            .state_names
            .iter()
            .zip(&x)
            .map(|(n, v)| format!("{n} = {v}"))
            .collect();
        return Err(Failure::Numerical(format!(
            "{what} is {value} at t = {}, {}: the reduced mass matrix N is singular there or the equations are not defined (a singularity of the coordinates?)",
            a.t,
            state.join(", ")
        )));
    }
    // The multipliers pass through the coordinates of the group, whose chart may be singular
    // where the reduced equations are not (Euler angles at theta = 0): say so, and go on.
    for (v, name) in lambda.iter().zip(&info.constraint_names) {
        if !v.is_finite() {
            note!(
                "note: the constraint force of `{name}` is {v} at the group coordinates {group:?} (a singularity of their chart?): give others with --group"
            );
        }
    }
    if !a.model.json {
        outln!("model {} at t = {}", info.name, a.t)?;
        for (i, name) in info.state_names.iter().enumerate() {
            outln!("  {name:>8} = {:>24.16e}   rhs = {:>24.16e}", x[i], rhs[i])?;
        }
        outln!("  energy = {energy:.16e}, power = {power:.16e}")?;
        for (name, v) in info.constraint_names.iter().zip(&lambda) {
            outln!("  constraint force {name} = {v:.16e}")?;
        }
        return Ok(());
    }
    let constraint_forces: serde_json::Map<String, serde_json::Value> = info
        .constraint_names
        .iter()
        .zip(&lambda)
        .map(|(name, v)| (name.clone(), json!(v)))
        .collect();
    json::print(&json!({
        "state_names": info.state_names,
        "params": json::params(info, m.params()),
        "t": a.t,
        "N": json::matrix(&nm, n),
        "g": g,
        "f": f,
        "rhs": rhs,
        "jacobian": json::matrix(&jac, n),
        "energy": energy,
        "power": power,
        "constraint_forces": constraint_forces,
    }))?;
    Ok(())
}

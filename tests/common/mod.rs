//! Shared helpers of the integration tests.
#![allow(dead_code)]

pub mod lagrange;
pub mod reference;

use sleigh_generated::Model;
use std::process::Command;

/// Runs the `sleigh` binary from the package root: (exit code, stdout, stderr).
pub fn sleigh(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_sleigh"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// `|a - b|_inf <= tol * (1 + |b|_inf)`: relative to the size of the quantity, so that entries
/// that cancel to near zero are judged against the terms they came from.
pub fn assert_close(what: &str, a: &[f64], b: &[f64], tol: f64) {
    assert_eq!(a.len(), b.len(), "{what}: lengths differ");
    let scale = 1.0 + b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= tol * scale,
            "{what}[{i}]: {x:e} vs {y:e} (difference {:e}, allowed {:e})",
            (x - y).abs(),
            tol * scale
        );
    }
}

/// Every trait output of a model at one point, flattened, for model-to-model comparisons.
pub fn all_outputs(m: &dyn Model, t: f64, x: &[f64], group: &[f64]) -> Vec<(String, Vec<f64>)> {
    let n = m.dim();
    let np = m.params().len();
    let info = m.info();
    let mut out = Vec::new();
    let mut v = vec![0.0; n * n];
    m.mass_matrix(x, &mut v);
    out.push(("N".into(), v.clone()));
    let mut g = vec![0.0; n];
    m.autonomous_force(x, &mut g);
    out.push(("g".into(), g.clone()));
    m.forcing(t, x, &mut g);
    out.push(("f".into(), g.clone()));
    m.rhs(t, x, &mut g);
    out.push(("rhs".into(), g.clone()));
    m.jacobian(t, x, &mut v);
    out.push(("jacobian".into(), v.clone()));
    let mut r2 = vec![0.0; n];
    let mut j2 = vec![0.0; n * n];
    m.rhs_and_jacobian(t, x, &mut r2, &mut j2);
    out.push(("rhs_and_jacobian.rhs".into(), r2));
    out.push(("rhs_and_jacobian.jac".into(), j2));
    let mut pj = vec![0.0; n * np];
    m.param_jacobian(t, x, &mut pj);
    out.push(("param_jacobian".into(), pj));
    let mut column = vec![0.0; n];
    let mut r = vec![0.0; n];
    m.rhs(t, x, &mut r);
    let columns = (0..np).flat_map(|k| {
        m.param_derivative(t, x, &r, k, &mut column);
        column.clone()
    });
    out.push(("param_derivative (columns)".into(), columns.collect()));
    out.push(("energy".into(), vec![m.energy(x)]));
    let mut grad = vec![0.0; n];
    m.energy_gradient(x, &mut grad);
    out.push(("energy_gradient".into(), grad));
    let mut hess = vec![0.0; n * n];
    m.energy_hessian(x, &mut hess);
    out.push(("energy_hessian".into(), hess));
    out.push(("power".into(), vec![m.power(t, x)]));
    let mut gr = vec![0.0; info.group_names.len()];
    m.group_rates(x, group, &mut gr);
    out.push(("group_rates".into(), gr));
    let mut o = vec![0.0; info.output_names.len()];
    m.outputs(x, group, &mut o);
    out.push(("outputs".into(), o));
    let mut lambda = vec![0.0; info.constraint_names.len()];
    m.constraint_forces(t, x, group, &mut lambda);
    out.push(("constraint_forces".into(), lambda));
    out
}

/// Classical fixed-step Runge-Kutta 4 of `y' = f(t, y)` from `t0`, `steps` steps of `h`, in
/// place: the physical-fact tests integrate with it, independently of the library's integrators.
pub fn rk4(f: impl Fn(f64, &[f64], &mut [f64]), t0: f64, y: &mut [f64], h: f64, steps: usize) {
    let n = y.len();
    let (mut k1, mut k2, mut k3, mut k4, mut tmp) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for step in 0..steps {
        let t = t0 + step as f64 * h;
        f(t, y, &mut k1);
        for i in 0..n {
            tmp[i] = y[i] + 0.5 * h * k1[i];
        }
        f(t + 0.5 * h, &tmp, &mut k2);
        for i in 0..n {
            tmp[i] = y[i] + 0.5 * h * k2[i];
        }
        f(t + 0.5 * h, &tmp, &mut k3);
        for i in 0..n {
            tmp[i] = y[i] + h * k3[i];
        }
        f(t + h, &tmp, &mut k4);
        for i in 0..n {
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
}

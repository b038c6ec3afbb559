//! Analytic derivatives of every compiled model against central finite differences, the power
//! identity dE/dt = power along the flow, and N as the Hessian of the kinetic energy.

mod common;

use common::assert_close;
use sleigh::models;
use sleigh_generated::Model;

/// A deterministic pseudo-random sequence (no test may depend on a seed it does not print).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn sample_states(m: &dyn Model, rng: &mut Lcg) -> Vec<f64> {
    (0..m.dim()).map(|_| rng.range(-2.0, 2.0)).collect()
}

fn rhs(m: &dyn Model, t: f64, x: &[f64]) -> Vec<f64> {
    let mut r = vec![0.0; m.dim()];
    m.rhs(t, x, &mut r);
    r
}

#[test]
fn jacobians_equal_central_differences() {
    let mut rng = Lcg(7);
    for name in models::NAMES {
        let m = models::by_name(name).unwrap();
        let n = m.dim();
        for _ in 0..50 {
            let x = sample_states(&*m, &mut rng);
            let t = rng.range(0.0, 5.0);
            let mut jac = vec![0.0; n * n];
            m.jacobian(t, &x, &mut jac);
            let mut fd = vec![0.0; n * n];
            for j in 0..n {
                let h = 1e-6 * (1.0 + x[j].abs());
                let (mut xp, mut xm) = (x.clone(), x.clone());
                xp[j] += h;
                xm[j] -= h;
                let (rp, rm) = (rhs(&*m, t, &xp), rhs(&*m, t, &xm));
                for i in 0..n {
                    fd[i * n + j] = (rp[i] - rm[i]) / (2.0 * h);
                }
            }
            assert_close(&format!("{name} jacobian"), &jac, &fd, 1e-7);
        }
    }
}

#[test]
fn parameter_derivatives_equal_central_differences() {
    let mut rng = Lcg(11);
    for name in models::NAMES {
        let mut m = models::by_name(name).unwrap();
        let n = m.dim();
        let p0 = m.params().to_vec();
        let np = p0.len();
        for _ in 0..30 {
            let x = sample_states(&*m, &mut rng);
            let t = rng.range(0.0, 5.0);
            m.set_params(&p0);
            let mut pj = vec![0.0; n * np];
            m.param_jacobian(t, &x, &mut pj);
            let mut fd = vec![0.0; n * np];
            for k in 0..np {
                let h = 1e-6 * (1.0 + p0[k].abs());
                let mut p = p0.clone();
                p[k] = p0[k] + h;
                m.set_params(&p);
                let rp = rhs(&*m, t, &x);
                p[k] = p0[k] - h;
                m.set_params(&p);
                let rm = rhs(&*m, t, &x);
                for i in 0..n {
                    fd[i * np + k] = (rp[i] - rm[i]) / (2.0 * h);
                }
            }
            assert_close(&format!("{name} d rhs/d p"), &pj, &fd, 1e-7);
        }
    }
}

#[test]
fn single_parameter_columns_equal_the_parameter_jacobian() {
    // Separate kernels (one per parameter, each with its own common subexpressions) must give
    // the columns of the whole matrix to rounding.
    let mut rng = Lcg(13);
    for name in models::NAMES {
        let m = models::by_name(name).unwrap();
        let n = m.dim();
        let np = m.params().len();
        for _ in 0..100 {
            let x = sample_states(&*m, &mut rng);
            let t = rng.range(0.0, 5.0);
            let mut pj = vec![0.0; n * np];
            m.param_jacobian(t, &x, &mut pj);
            let mut column = vec![0.0; n];
            let r = rhs(&*m, t, &x);
            for k in 0..np {
                m.param_derivative(t, &x, &r, k, &mut column);
                let expected: Vec<f64> = (0..n).map(|i| pj[i * np + k]).collect();
                assert_close(&format!("{name} d rhs/d p_{k}"), &column, &expected, 1e-13);
            }
            m.param_derivative(t, &x, &r, np, &mut column);
            assert!(
                column.iter().all(|v| v.is_nan()),
                "{name}: a parameter index out of range must give NaN"
            );
        }
    }
}

#[test]
fn energy_changes_at_the_rate_of_the_power() {
    let mut rng = Lcg(13);
    for name in models::NAMES {
        let m = models::by_name(name).unwrap();
        for _ in 0..50 {
            let x = sample_states(&*m, &mut rng);
            let t = rng.range(0.0, 5.0);
            let r = rhs(&*m, t, &x);
            // d/dt E(x(t)) = grad E . rhs, by a central difference along the flow direction.
            let h = 1e-6;
            let xp: Vec<f64> = x.iter().zip(&r).map(|(a, b)| a + h * b).collect();
            let xm: Vec<f64> = x.iter().zip(&r).map(|(a, b)| a - h * b).collect();
            let de = (m.energy(&xp) - m.energy(&xm)) / (2.0 * h);
            let scale = 1.0 + m.energy(&x).abs() * r.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            assert!(
                (de - m.power(t, &x)).abs() <= 1e-7 * scale,
                "{name}: dE/dt = {de:e} but power = {:e} at {x:?}",
                m.power(t, &x)
            );
        }
    }
}

#[test]
fn mass_matrix_is_the_hessian_of_the_kinetic_energy() {
    let mut rng = Lcg(17);
    for name in models::NAMES {
        let m = models::by_name(name).unwrap();
        let info = m.info().clone();
        let n = m.dim();
        let vel = &info.velocity_indices;
        for _ in 0..20 {
            let x = sample_states(&*m, &mut rng);
            let mut nm = vec![0.0; n * n];
            m.mass_matrix(&x, &mut nm);
            // E is quadratic in the velocities: second differences are exact up to rounding.
            let h = 0.5;
            let e = |dx: &[(usize, f64)]| {
                let mut y = x.clone();
                for &(i, d) in dx {
                    y[i] += d;
                }
                m.energy(&y)
            };
            for &a in vel {
                for &b in vel {
                    let hess = (e(&[(a, h), (b, h)]) - e(&[(a, h), (b, -h)]) - e(&[(a, -h), (b, h)])
                        + e(&[(a, -h), (b, -h)]))
                        / (4.0 * h * h);
                    assert_close(&format!("{name} N[{a},{b}]"), &[nm[a * n + b]], &[hess], 1e-12);
                }
            }
        }
    }
}

/// Checks the energy gradient and Hessian of `m` at `x`: against sixth-order differences of
/// the energy and central differences of the gradient itself, symmetric, with the velocity
/// block of the Hessian equal to `N_vv` (`E` is `1/2 v^T N_vv v + V`), and `grad E . rhs` equal
/// to the power at `t = 0` (for models whose energy does not depend on time).
fn check_energy_derivatives(what: &str, m: &dyn Model, x: &[f64]) {
    use sleigh_generated::difference;
    let n = m.dim();
    let (mut grad, mut hess) = (vec![0.0; n], vec![0.0; n * n]);
    m.energy_gradient(x, &mut grad);
    m.energy_hessian(x, &mut hess);
    let mut fd = vec![0.0; n];
    difference::energy_gradient(m, x, &mut fd);
    assert_close(&format!("{what} grad E"), &grad, &fd, 1e-10);
    let mut fd2 = vec![0.0; n * n];
    for j in 0..n {
        let h = 1e-5 * (1.0 + x[j].abs());
        let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
        xp[j] += h;
        xm[j] -= h;
        let (mut gp, mut gm) = (vec![0.0; n], vec![0.0; n]);
        m.energy_gradient(&xp, &mut gp);
        m.energy_gradient(&xm, &mut gm);
        for i in 0..n {
            fd2[i * n + j] = (gp[i] - gm[i]) / (2.0 * h);
        }
    }
    assert_close(&format!("{what} Hess E vs d(grad E)"), &hess, &fd2, 1e-8);
    difference::energy_hessian(m, x, &mut fd2);
    assert_close(&format!("{what} Hess E vs second differences of E"), &hess, &fd2, 1e-5);
    let transposed: Vec<f64> = (0..n * n).map(|k| hess[(k % n) * n + k / n]).collect();
    assert_close(&format!("{what} Hess E symmetric"), &hess, &transposed, 1e-14);
    let mut nm = vec![0.0; n * n];
    m.mass_matrix(x, &mut nm);
    for &a in &m.info().velocity_indices {
        for &b in &m.info().velocity_indices {
            let (h, e) = (hess[a * n + b], nm[a * n + b]);
            assert_close(&format!("{what} Hess E[{a},{b}] = N[{a},{b}]"), &[h], &[e], 1e-12);
        }
    }
    let r = rhs(m, 0.0, x);
    let along: f64 = grad.iter().zip(&r).map(|(g, v)| g * v).sum();
    let scale = grad.iter().zip(&r).fold(0.0f64, |s, (g, v)| s.max((g * v).abs()));
    assert_close(
        &format!("{what} grad E . rhs = power"),
        &[along / (1.0 + scale)],
        &[m.power(0.0, x) / (1.0 + scale)],
        1e-12,
    );
}

#[test]
fn energy_gradients_and_hessians_are_the_derivatives_of_the_energy() {
    let mut rng = Lcg(23);
    for name in models::NAMES {
        let m = models::by_name(name).unwrap();
        for _ in 0..20 {
            let x = sample_states(&*m, &mut rng);
            check_energy_derivatives(name, &*m, &x);
        }
    }
    // Chains, in the expanded form (symbolic derivatives) and the structured one (hyper-duals
    // over the per-body pieces).
    for (links, strategy) in [
        (3, codegen::Strategy::Expanded),
        (3, codegen::Strategy::Structured),
        (6, codegen::Strategy::Structured),
    ] {
        let text = sleigh::chain::chain_spec(links).unwrap();
        let spec = model_spec::Spec::parse(&format!("sleigh_chain_{links}.toml"), &text).unwrap();
        let m = codegen::interpret_with(&spec, strategy).unwrap();
        for _ in 0..5 {
            let x = sample_states(&m, &mut rng);
            check_energy_derivatives(&format!("{links}-link chain ({strategy})"), &m, &x);
        }
    }
}

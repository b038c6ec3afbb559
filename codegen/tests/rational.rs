//! Correct specs that the canonical form alone cannot verify: state-dependent denominators that
//! cancel, quasi-velocities on SO(3), radicals of squares, chart singularities. Each must be
//! accepted and give the equations of an independent derivation typed in here.

use codegen::Interpreted;
use sleigh_generated::Model;
use std::path::Path;

fn model(file: &str) -> Interpreted {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/good").join(file);
    let spec = model_spec::Spec::from_path(&path).unwrap_or_else(|d| panic!("{file} must parse: {d}"));
    codegen::interpret(&spec).unwrap_or_else(|d| panic!("{file} must be accepted: {d}"))
}

/// Deterministic pseudo-random numbers in [lo, hi).
struct Lcg(u64);

impl Lcg {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn rhs(m: &dyn Model, x: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; m.dim()];
    m.rhs(0.0, x, &mut out);
    out
}

fn assert_close(a: &[f64], b: &[f64], what: &str) {
    let scale = a.iter().chain(b).fold(1.0f64, |m, v| m.max(v.abs()));
    for (x, y) in a.iter().zip(b) {
        assert!((x - y).abs() <= 1e-12 * scale, "{what}: {a:?} vs {b:?}");
    }
}

/// Euler-Poincare-Suslov: I Omega' = (I Omega) x Omega + lambda e3 at Omega = (w1, w2, 0), whose
/// first two rows do not involve lambda.
#[test]
fn suslov_problem_reduces_to_euler_poincare_suslov() {
    let mut m = model("suslov.toml");
    let mut rng = Lcg(11);
    for _ in 0..50 {
        let p: Vec<f64> = (0..5)
            .map(|i| {
                if i < 3 {
                    rng.uniform(1.0, 4.0)
                } else {
                    rng.uniform(-0.5, 0.5)
                }
            })
            .collect();
        m.set_params(&p);
        let (i11, i22, i13, i23) = (p[0], p[1], p[3], p[4]);
        let (w1, w2) = (rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
        let i_omega = [i11 * w1, i22 * w2, i13 * w1 + i23 * w2];
        // (I Omega) x Omega with Omega = (w1, w2, 0).
        let torque = [-i_omega[2] * w2, i_omega[2] * w1];
        let mut n = vec![0.0; 4];
        m.mass_matrix(&[w1, w2], &mut n);
        assert_close(&n, &[i11, 0.0, 0.0, i22], "N");
        assert_close(&rhs(&m, &[w1, w2]), &[torque[0] / i11, torque[1] / i22], "rhs");
        let energy = 0.5 * (i11 * w1 * w1 + i22 * w2 * w2);
        assert_close(&[m.energy(&[w1, w2])], &[energy], "energy");
    }
}

#[test]
fn a_factor_sin_over_sin_is_one() {
    let m = model("sin_over_sin.toml");
    let mut n = vec![0.0; 9];
    m.mass_matrix(&[0.3, -0.2, 0.7], &mut n);
    assert_close(&n[..2], &[2.0, 0.0], "N");
}

/// The spring's length is |x|: at x = -1 the energy is k/2 (1 - L0)^2 = 0.125 and the force
/// pushes the bead back towards |x| = L0, i.e. towards the origin (positive).
#[test]
fn the_square_root_of_a_square_is_the_absolute_value() {
    let m = model("bead_spring.toml");
    assert_close(&[m.energy(&[0.0, -1.0])], &[0.125], "energy at x = -1");
    assert_close(&[m.energy(&[0.0, 1.0])], &[0.125], "energy at x = 1");
    assert_close(&rhs(&m, &[0.0, -1.0]), &[0.5, 0.0], "rhs at x = -1");
    assert_close(&rhs(&m, &[0.0, 1.0]), &[-0.5, 0.0], "rhs at x = 1");
}

/// N = diag(m, m r^2) is singular at r = 0 only: the spec is accepted, and the centrifugal and
/// Coriolis terms are those of the textbook: r'' = r phi'^2, (r^2 phi')' = 0.
#[test]
fn a_chart_singularity_does_not_block_a_correct_spec() {
    let m = model("polar_particle.toml");
    let (vr, w, r) = (0.4, -1.3, 0.8);
    assert_close(&rhs(&m, &[vr, w, r]), &[r * w * w, -2.0 * vr * w / r, vr], "rhs");
}

/// The mass matrix of this T, its second derivatives in the velocities, is constant as a function
/// but not in form: it keeps x_dot and y_dot, which N = S^T M S never replaces by the kinematics,
/// so N (and the right-hand side) come out NaN at every state while the spec is accepted.
#[test]
fn a_kinetic_energy_under_a_radical_of_a_square() {
    let m = model("sqrt_of_square_kinetic.toml");
    let mut n = vec![0.0; 4];
    m.mass_matrix(&[1.0, 2.0], &mut n);
    assert_close(&n, &[1.0, 0.0, 0.0, 1.0], "N");
    assert_close(&rhs(&m, &[1.0, 2.0]), &[0.0, 0.0], "rhs");
}

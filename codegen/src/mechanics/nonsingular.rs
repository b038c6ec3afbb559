//! `N` must be invertible where the model is used. The check is numerical, at the parameter
//! defaults, on a fixed set of sample shape values (deterministic): relative pivots of an LU
//! factorization below `1e-12` mean singular. `N` depends on the shape variables only, so the
//! velocities need no sampling.

use super::Derived;
use model_spec::{Diagnostic, Spec};
use sleigh_generated::linalg::lu_factor;

const SAMPLES: [f64; 4] = [0.0, 0.37, -1.13, 2.41];

pub fn check(spec: &Spec, d: &Derived) -> Result<(), Diagnostic> {
    let eq = &d.equations;
    let dim = eq.state.len();
    let shape_positions: Vec<usize> = (0..dim).filter(|i| !eq.velocity_indices.contains(i)).collect();
    for (sample, base) in SAMPLES.iter().enumerate() {
        let value = |s: crate::symbolic::Symbol| {
            if d.symbols.is_param(s) {
                return d.parameter_defaults[s.0 as usize];
            }
            match shape_positions.iter().position(|&i| eq.state[i] == s) {
                Some(j) => base + 0.29 * j as f64 * (sample as f64 + 1.0),
                None => 0.0,
            }
        };
        let mut n: Vec<f64> = eq.n.iter().flatten().map(|e| e.eval(&value)).collect();
        let scale = n.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut piv = vec![0; dim];
        let regular = lu_factor(&mut n, dim, &mut piv);
        let smallest = (0..dim).map(|i| n[i * dim + i].abs()).fold(f64::INFINITY, f64::min);
        if !regular || !smallest.is_finite() || !(smallest > 1e-12 * scale) {
            return Err(spec.diagnostic(
                super::kinetic_span(spec),
                "the reduced mass matrix N is singular at the parameter defaults",
                Some("the kinetic energy must involve every quasi-velocity independently (check the kinematics and masses)".into()),
            ));
        }
    }
    Ok(())
}

//! `N` must be invertible where the model is used. The check is numerical, at the parameter
//! defaults, at pseudo-random shape values (deterministic, the samples of [`super::identity`]):
//! relative pivots of an LU factorization below `1e-12` mean singular, after `N` is scaled
//! symmetrically by its diagonal (`D^-1/2 N D^-1/2`), so that units do not decide: a mass of
//! 1e7 beside one of 1e-7 is regular. `N` depends on the shape
//! variables only, so the velocities need no sampling.
//!
//! A spec is refused only when `N` is singular at every sample: then it is singular everywhere
//! (the determinant is analytic in the shapes, and a nonzero one vanishes only on a thin set), and
//! the kinematics or the masses are wrong. Singular at some samples only is a singularity of the
//! chart (polar radius 0, Euler angle theta = 0), which a correct spec may have; the generated
//! model reports it at run time where a state meets it.

use super::Derived;
use super::identity::Identities;
use model_spec::{Diagnostic, Spec};
use sleigh_generated::linalg::lu_factor;

/// Shape samples tried.
const SAMPLES: u64 = 8;

pub fn check(spec: &Spec, d: &Derived) -> Result<(), Diagnostic> {
    let identities = Identities::new(&d.symbols, d.parameter_defaults.clone());
    let eq = &d.equations;
    let dim = eq.state.len();
    let mut example = None;
    for sample in 0..SAMPLES {
        let value = |s: crate::symbolic::Symbol| {
            if d.symbols.is_param(s) {
                d.parameter_defaults[s.0 as usize]
            } else {
                identities.sample(s, sample)
            }
        };
        let mut n: Vec<f64> = eq.n.iter().flatten().map(|e| e.eval(&value)).collect();
        equilibrate(&mut n, dim);
        let scale = n.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut piv = vec![0; dim];
        let regular = lu_factor(&mut n, dim, &mut piv);
        let smallest = (0..dim).map(|i| n[i * dim + i].abs()).fold(f64::INFINITY, f64::min);
        if regular && smallest.is_finite() && smallest > 1e-12 * scale {
            return Ok(());
        }
        if example.is_none() {
            let shapes: Vec<String> = (0..dim)
                .filter(|i| !eq.velocity_indices.contains(i))
                .map(|i| format!("{} = {:.6}", d.symbols.name(eq.state[i]), value(eq.state[i])))
                .collect();
            example = Some(shapes.join(", "));
        }
    }
    let at = match example.as_deref() {
        Some("") | None => String::new(),
        Some(shapes) => format!(" (for example at {shapes})"),
    };
    Err(spec.diagnostic(
        super::kinetic_span(spec),
        format!("the reduced mass matrix N is singular at the parameter defaults for every shape tried{at}"),
        Some(
            "the kinetic energy must involve every quasi-velocity independently (check the kinematics and masses)"
                .into(),
        ),
    ))
}

/// `N <- D^-1/2 N D^-1/2` with `D` the magnitudes of the diagonal (entries with a zero or
/// non-finite diagonal are left unscaled).
fn equilibrate(n: &mut [f64], dim: usize) {
    let scale: Vec<f64> = (0..dim)
        .map(|i| {
            let d = n[i * dim + i].abs();
            if d > 0.0 && d.is_finite() {
                d.sqrt().recip()
            } else {
                1.0
            }
        })
        .collect();
    for i in 0..dim {
        for j in 0..dim {
            n[i * dim + j] *= scale[i] * scale[j];
        }
    }
}

//! `N` must be invertible where the model is used. The check is numerical, at the parameter
//! defaults, at pseudo-random shape values (deterministic, the samples of [`super::identity`]):
//! relative pivots of an LU factorization below `1e-12` mean singular, after `N` is scaled
//! symmetrically by its diagonal (`D^-1/2 N D^-1/2`), so that units do not decide: a mass of
//! 1e7 beside one of 1e-7 is regular. `N` depends on the shape
//! variables only, so the velocities need no sampling.
//!
//! A spec is refused only when `N` is singular at every sample: then it is singular everywhere
//! (the determinant is analytic in the shapes, and a nonzero one vanishes only on a thin set), and
//! the kinematics or the masses are wrong.
//!
//! Singular at some samples only is a singularity of the chart (polar radius 0, Euler angle
//! theta = 0), which a correct spec may have; the generated model reports it at run time where a
//! state meets it.
//!
//! The same samples tell whether the kinetic energy is positive ([`not_positive_definite`], a
//! Cholesky of the velocity block). A chart singularity makes the block semidefinite (a zero
//! pivot), never indefinite: a clearly negative pivot at any one sample is a kinetic energy that
//! is negative for some velocities there (a negative mass or inertia, or a mistyped entry that
//! only bites at some shapes, such as a mass-matrix entry missing a term), and `sleigh check`
//! warns with that shape as the witness.

use super::Derived;
use super::identity::Identities;
use model_spec::{Diagnostic, Spec};
use sleigh_generated::linalg::lu_factor;

/// Shape samples tried.
pub(crate) const SAMPLES: u64 = 8;

/// `N` (dim x dim, row-major) at shape sample `k` and the parameter defaults, with the shapes
/// of that sample as text (`delta = 0.3`) for messages.
fn n_at(d: &Derived, identities: &Identities, k: u64) -> (Vec<f64>, String) {
    let eq = &d.equations;
    let value = |s: crate::symbolic::Symbol| identities.at_defaults(s, k);
    let n = eq.n.iter().flatten().map(|e| e.eval(&value)).collect();
    let shapes: Vec<String> = (0..eq.state.len())
        .filter(|i| !eq.velocity_indices.contains(i))
        .map(|i| format!("{} = {:.6}", d.symbols.name(eq.state[i]), value(eq.state[i])))
        .collect();
    (n, shapes.join(", "))
}

fn identities(d: &Derived) -> Identities<'_> {
    Identities::new(&d.symbols, d.parameter_defaults.clone())
}

pub fn check(spec: &Spec, d: &Derived) -> Result<(), Diagnostic> {
    let identities = identities(d);
    let dim = d.equations.state.len();
    regular_somewhere(spec, dim, (0..SAMPLES).map(|sample| n_at(d, &identities, sample)))
}

/// `Ok` when one of the samples `(N, its shapes as text)` (dim x dim) is regular, else the
/// diagnostic of a mass matrix singular everywhere.
pub fn regular_somewhere(
    spec: &Spec,
    dim: usize,
    samples: impl Iterator<Item = (Vec<f64>, String)>,
) -> Result<(), Diagnostic> {
    let mut example = None;
    for (mut n, shapes) in samples {
        equilibrate(&mut n, dim);
        let scale = n.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut piv = vec![0; dim];
        let regular = lu_factor(&mut n, dim, &mut piv);
        let smallest = (0..dim).map(|i| n[i * dim + i].abs()).fold(f64::INFINITY, f64::min);
        if regular && smallest.is_finite() && smallest > 1e-12 * scale {
            return Ok(());
        }
        example.get_or_insert(shapes);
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

/// Where the kinetic energy is indefinite at the parameter defaults: `None` when the velocity
/// block of `N` has no clearly negative Cholesky pivot (below `-1e-12` of its largest diagonal
/// entry) at any shape sample, else the first such pivot and its shapes. A zero pivot is left
/// alone (a chart singularity, see the module doc). A kinetic energy that is negative somewhere is
/// allowed (a spec may mean it), but it is worth a word.
pub fn not_positive_definite(d: &Derived) -> Option<String> {
    let identities = identities(d);
    let (dim, vel) = (d.equations.state.len(), &d.equations.velocity_indices);
    let k = vel.len();
    (0..SAMPLES).find_map(|sample| {
        let (n, shapes) = n_at(d, &identities, sample);
        let n = &n;
        let a: Vec<f64> = vel
            .iter()
            .flat_map(|&i| vel.iter().map(move |&j| n[i * dim + j]))
            .collect();
        let scale = (0..k).map(|i| a[i * k + i].abs()).fold(0.0f64, f64::max);
        let pivot = first_nonpositive_pivot(&a, k, 1e-14 * scale)?;
        if !(pivot < -1e-12 * scale) && !pivot.is_nan() {
            return None;
        }
        let at = if shapes.is_empty() {
            String::new()
        } else {
            format!(" at {shapes}")
        };
        Some(format!("{pivot:.4e}{at}"))
    })
}

/// Cholesky `L L^T = a` (`k x k`, row-major) up to the first pivot not above `floor`: that
/// pivot (the Schur complement of the leading block, negative exactly when `a` is indefinite
/// there), or `None` when every pivot is.
fn first_nonpositive_pivot(a: &[f64], k: usize, floor: f64) -> Option<f64> {
    let mut l = vec![0.0; k * k];
    for j in 0..k {
        let pivot = a[j * k + j] - (0..j).map(|p| l[j * k + p] * l[j * k + p]).sum::<f64>();
        if !(pivot > floor) {
            return Some(pivot);
        }
        l[j * k + j] = pivot.sqrt();
        for i in j + 1..k {
            let dot: f64 = (0..j).map(|p| l[i * k + p] * l[j * k + p]).sum();
            l[i * k + j] = (a[i * k + j] - dot) / l[j * k + j];
        }
    }
    None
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

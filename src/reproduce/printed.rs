//! The study's printed N22, run: could the erratum have reached the study's numbers?
//!
//! The printed N22 lacks the `gamma r^2` that N23 and N33 carry. In the study's own coordinates
//! (models/two_link_sleigh_study.toml) the tail's inertia `I1` enters the reduced mass matrix
//! only through N22 (the kinetic energy holds `I1 theta1_dot^2 / 2` and `theta1_dot = w1`), so
//! the printed equations are that spec with `I1` lowered by `gamma r^2`, interpreted here at run
//! time. A kinetic energy must be positive definite; the velocity block `N_vv(delta)` is so
//! exactly where its leading minors `1`, `N11 N22 - N12^2` and `det N_vv` are positive. The
//! scan checks the 2 x 2 minor (it stays positive at the defaults, printed or not), so the sign
//! of the determinant decides, and its zeros, found by bisection, bound where the printed
//! kinetic energy is positive. Where it is not, the
//! printed equations have no mechanical meaning, and where it vanishes they cannot be
//! integrated: a run of them is followed from the start of the buckled gait until it stops.

use super::context::{Context, ReproduceError};
use super::orbits::Gaits;
use sleigh_analysis::integrate::{IntegrationError, Integrator, Options};
use sleigh_generated::Model;
use std::f64::consts::PI;
use std::fmt::Write;

/// The shipped spec in the study's coordinates, whose `I1` line the printed variant changes.
const STUDY_SPEC: &str = include_str!("../../models/two_link_sleigh_study.toml");
const CONSISTENT_I1: &str = "I1 = \"gamma*m1*(16*eps^2 + r^2)\"";
const PRINTED_I1: &str = "I1 = \"gamma*m1*(16*eps^2 + r^2) - gamma*r^2\"";
/// Shapes scanned on `[0, pi]` for sign changes of `det N_vv`.
const SCAN: usize = 720;
/// Forcing periods the run of the printed equations is followed for at most.
const MAX_PERIODS: usize = 2000;

/// `det` of the leading `k x k` block of `n` (row-major, `dim` columns), from its LU factors.
fn leading_det(n: &[f64], dim: usize, k: usize) -> f64 {
    let mut a: Vec<f64> = (0..k).flat_map(|i| n[i * dim..i * dim + k].to_vec()).collect();
    let mut piv = vec![0; k];
    sleigh_generated::linalg::lu_factor(&mut a, k, &mut piv);
    (0..k).fold(1.0, |det, j| {
        if piv[j] == j {
            det * a[j * k + j]
        } else {
            -det * a[j * k + j]
        }
    })
}

/// `det N_vv` of `model` at the joint angle `delta` (the other state entries do not enter `N`).
fn velocity_det(model: &dyn Model, delta: f64) -> f64 {
    let dim = model.dim();
    let mut state = vec![0.0; dim];
    state[dim - 1] = delta;
    let mut n = vec![0.0; dim * dim];
    model.mass_matrix(&state, &mut n);
    leading_det(&n, dim, dim - 1)
}

/// The sign changes of `f` on `[0, pi]`, each located by bisection to rounding.
fn sign_changes(f: impl Fn(f64) -> f64) -> Vec<f64> {
    let mut roots = Vec::new();
    let at = |k: usize| PI * k as f64 / SCAN as f64;
    for k in 0..SCAN {
        let (mut a, mut b) = (at(k), at(k + 1));
        let (fa, fb) = (f(a), f(b));
        if fa.signum() == fb.signum() {
            continue;
        }
        let positive_at_a = fa > 0.0;
        for _ in 0..60 {
            let mid = 0.5 * (a + b);
            if (f(mid) > 0.0) == positive_at_a {
                a = mid;
            } else {
                b = mid;
            }
        }
        roots.push(0.5 * (a + b));
    }
    roots
}

pub fn printed_n22(cx: &mut Context, gaits: &Gaits) -> Result<String, ReproduceError> {
    if !STUDY_SPEC.contains(CONSISTENT_I1) {
        return Err(cx.fail(format!(
            "models/two_link_sleigh_study.toml no longer defines {CONSISTENT_I1}"
        )));
    }
    let model_of = |text: &str, file: &str| -> Result<codegen::Interpreted, String> {
        let spec = model_spec::Spec::parse(file, text).map_err(|d| d.to_string())?;
        codegen::interpret(&spec).map_err(|d| d.to_string())
    };
    let consistent = model_of(STUDY_SPEC, "two_link_sleigh_study.toml").map_err(|e| cx.fail(e))?;
    let printed =
        model_of(&STUDY_SPEC.replace(CONSISTENT_I1, PRINTED_I1), "printed_n22.toml").map_err(|e| cx.fail(e))?;

    let min_det = |m: &dyn Model| {
        (0..=SCAN)
            .map(|k| velocity_det(m, PI * k as f64 / SCAN as f64))
            .fold(f64::INFINITY, f64::min)
    };
    let minor = |m: &dyn Model, k: usize| {
        let dim = m.dim();
        let mut state = vec![0.0; dim];
        state[dim - 1] = PI * k as f64 / SCAN as f64;
        let mut n = vec![0.0; dim * dim];
        m.mass_matrix(&state, &mut n);
        leading_det(&n, dim, 2)
    };
    let smallest_minor = (0..=SCAN).map(|k| minor(&printed, k)).fold(f64::INFINITY, f64::min);
    if !(smallest_minor > 0.0) {
        return Err(cx.fail(format!(
            "the 2 x 2 leading minor of the printed N is {smallest_minor:.3e} somewhere on [0, pi]: the sign of det N_vv no longer decides"
        )));
    }
    let roots = sign_changes(|d| velocity_det(&printed, d));
    let mut body = String::new();
    let _ = writeln!(
        body,
        "The printed N22 lacks the `+ gamma r^2` of N23 and N33 (see the last section). Interpreted at run time \
         (the study spec with the tail inertia I1 lowered by gamma r^2, which changes N22 alone), its kinetic energy \
         is not positive definite at the study's parameters: over δ in [0, π], det N_vv is {:.4e} at δ = 0 and \
         {:.4e} at δ = π/2 (consistent model: {:.4e} and {:.4e}, smallest {:.4e}; the 2 × 2 leading minor of the printed one stays \
         above {smallest_minor:.4}, so the determinant's sign decides); it vanishes at δ = {} (mod 2π, and \
         symmetrically below 0), and the printed kinetic energy is positive only between.",
        velocity_det(&printed, 0.0),
        velocity_det(&printed, PI / 2.0),
        velocity_det(&consistent, 0.0),
        velocity_det(&consistent, PI / 2.0),
        min_det(&consistent),
        if roots.is_empty() {
            "no shape".to_string()
        } else {
            roots
                .iter()
                .map(|r| format!("{r:.6}"))
                .collect::<Vec<_>>()
                .join(" and ")
        }
    );
    let positive = |d: f64| velocity_det(&printed, d) > 0.0;
    let straight_delta = gaits.straight.state0[3];
    let buckled_delta = gaits.buckled.state0[3];
    let _ = writeln!(
        body,
        "\nThe straight gait's joint angle at the section is δ = {straight_delta:.3e} (the kinetic energy of the printed \
         equations is {} there) and the turning gait's δ = {buckled_delta:.4} ({}).",
        if positive(straight_delta) {
            "positive"
        } else {
            "indefinite"
        },
        if positive(buckled_delta) {
            "positive"
        } else {
            "indefinite"
        },
    );

    // A run of the printed equations from the start of the buckled gait, at A = 1, Omega = 21.
    let omega_index = sleigh_analysis::parameter::parameter_index(&printed, "Omega").map_err(|e| cx.fail(e))?;
    let omega = printed.params()[omega_index];
    let period = 2.0 * PI / omega;
    let mut integrator = Integrator::for_model(&printed);
    let options = Options::with_tol(1e-10, 1e-12);
    let (mut t, mut x) = (0.0, gaits.buckled_start.clone());
    let mut stopped = None;
    for k in 1..=MAX_PERIODS {
        match integrator.flow(&printed, t, &x, period * k as f64, &options) {
            Ok(flow) => (t, x) = (flow.t, flow.x),
            Err(e) => {
                let (te, xe) = e.last_good().map(|(t, x)| (t, x.to_vec())).unwrap_or((t, x.clone()));
                let why = match e {
                    IntegrationError::StepSizeUnderflow { .. } => "the step size underflows".to_string(),
                    IntegrationError::NonFinite { .. } => "the state stops being finite".to_string(),
                    other => other.to_string(),
                };
                stopped = Some((k, te, xe, why));
                break;
            }
        }
    }
    match stopped {
        Some((k, te, xe, why)) => {
            let _ = writeln!(
                body,
                "\nStarted at the buckled fixed point at E = 300, ({:.6}, {:.6}, {:.6}, {:.6}), a run of the printed \
                 equations at A = 1, Ω = {omega} stops in forcing period {k}, at t = {te:.4}, where δ = {:.6} and det \
                 N_vv = {:.3e}: {} there.\n",
                gaits.buckled_start[0],
                gaits.buckled_start[1],
                gaits.buckled_start[2],
                gaits.buckled_start[3],
                xe[xe.len() - 1],
                velocity_det(&printed, xe[xe.len() - 1]),
                why.split(':').next().unwrap_or(&why)
            );
        }
        None => {
            let _ = writeln!(
                body,
                "\nStarted at the buckled fixed point at E = 300, a run of the printed equations at A = 1, Ω = {omega} \
                 integrates for all {MAX_PERIODS} periods, ending at δ = {:.6}.\n",
                x[x.len() - 1]
            );
        }
    }
    let _ = writeln!(
        body,
        "So the printed N22 cannot have produced the study's straight gaits, nor its runs that fall onto them \
         (Fig. 8): those need the kinetic energy at δ near 0, where the printed one is indefinite. The study's \
         straight-gait numbers were computed with an N22 other than the printed one (the consistent one, as far \
         as the agreement of the table shows). `sleigh check` on the printed spec warns of it, naming a shape \
         where it happens.\n"
    );
    Ok(body)
}

//! The mechanics of a gait per period: how far and how fast it goes, how sharply it turns, and
//! what the forcing pays for it.
//!
//! From the samples of one return time `T_r = K T` of an orbit with its group coordinates
//! ([`super::path`]), `t_k = t0 + k T_r / N`:
//!
//! - net displacement `d = |P(T_r) - P(0)|`, `P` the point the locomotion roles name as the
//!   position;
//! - heading change `dtheta` per return time (from [`super::summary`]);
//! - turning radius. The reduced system is invariant under the planar group `SE(2)`, so the
//!   motion over each return time is the one of the first moved rigidly:
//!   `P(t + T_r) = c + Rot(dtheta) (P(t) - c)` for every `t`, a rotation by `dtheta` about a
//!   fixed centre `c = (I - Rot(dtheta))^-1 (P(T_r) - Rot(dtheta) P(0))` when `dtheta` is not a
//!   multiple of `2 pi`. In the frame turning about `c` at the mean rate `omega = dtheta / T_r`
//!   the point moves periodically, `q(t) = Rot(-omega (t - t0)) (P(t) - c)`; the turning radius
//!   is the distance of its mean from the centre, `R = |(1/T_r) int q dt|`, the radius of the
//!   circle the averaged body runs on. It does not depend on the section time (the chord
//!   `|P(T_r) - P(0)| = 2 |P(0) - c| |sin(dtheta / 2)|` does: the stroboscopic points lie on a
//!   circle through `P(t0)`, which wiggles). None for a straight gait (`|dtheta|` within the
//!   straight tolerance);
//! - forward speed: the speed of the averaged motion, `R |omega|` when turning and `d / T_r`
//!   when straight; the mean speed, the path length of `P` per return time, is at least that
//!   (it includes the wiggle);
//! - mean input power of the forcing `(1/T_r) int f(t, xi) . v dt`: the reduced forcing of a
//!   velocity row is `S^T Q` (`S` the kinematics, `Q` the applied force), so `f . v = Q . q'`,
//!   the power of the time-dependent applied forces (the rows of the shape variables carry no
//!   force);
//! - cost of transport `P_in / (W v_f)`, `W` the weight (a caller's choice: the models carry no
//!   gravity), `v_f` the forward speed: the energy paid per unit weight and unit distance;
//! - the time average of every declared output.
//!
//! The averages are the trapezoidal rule over the `N` samples of a periodic function,
//! spectrally accurate for a smooth orbit.
//!
//! References: the reconstruction of the net motion from the shape cycle in S. D. Kelly and
//! R. M. Murray, "Geometric phases and robotic locomotion", J. Robotic Systems 12 (1995)
//! 417-431; the cost of transport as in V. A. Tucker, "The energetic cost of moving about",
//! American Scientist 63 (1975) 413-419.

use super::path::Path;
use sleigh_generated::{Locomotion, Model};

/// The gait observables of one orbit (each `None` when the locomotion roles do not name what
/// it needs).
#[derive(Clone, Debug, PartialEq)]
pub struct GaitObservables {
    /// `|P(T_r) - P(0)|`.
    pub net_displacement: Option<f64>,
    /// Path length of `P` per return time, over the return time.
    pub mean_speed: Option<f64>,
    /// The speed of the averaged motion (see the module doc).
    pub forward_speed: Option<f64>,
    /// Heading change per return time.
    pub heading_change: Option<f64>,
    /// Radius of the circle of the averaged motion (see the module doc); `None` for a straight
    /// gait.
    pub turning_radius: Option<f64>,
    /// Time average of the power of the time-dependent applied forces.
    pub mean_input_power: f64,
    /// Time average of each output, in [`sleigh_generated::ModelInfo::output_names`] order.
    pub output_means: Vec<f64>,
}

impl GaitObservables {
    /// `P_in / (weight v_f)`; `None` without a forward speed, or when it is not positive.
    pub fn cost_of_transport(&self, weight: f64) -> Option<f64> {
        self.forward_speed
            .filter(|v| *v > 0.0)
            .map(|v| self.mean_input_power / (weight * v))
    }
}

/// `R = |mean of Rot(-omega (t - t0)) (P(t) - c)|` over the samples `p` at times `t` (both
/// ends), `c` the centre of the rotation by `dtheta` that maps `P(t0)` to `P(t0 + T_r)`; `None`
/// when that rotation is (numerically) a translation.
fn mean_radius(p: &[[f64; 2]], t: &[f64], dtheta: f64, period: f64) -> Option<f64> {
    let (first, last) = (p.first()?, p.last()?);
    let (sin, cos) = dtheta.sin_cos();
    // (I - Rot) c = P(T_r) - Rot P(0); det (I - Rot) = 4 sin^2(dtheta / 2).
    let det = 2.0 * (1.0 - cos);
    if det < 1e-12 {
        return None;
    }
    let rx = last[0] - (cos * first[0] - sin * first[1]);
    let ry = last[1] - (sin * first[0] + cos * first[1]);
    let c = [((1.0 - cos) * rx - sin * ry) / det, (sin * rx + (1.0 - cos) * ry) / det];
    let omega = dtheta / period;
    let count = p.len() - 1;
    let mut mean = [0.0, 0.0];
    for (q, tk) in p.iter().zip(t).take(count) {
        let (s, co) = (-omega * (tk - t[0])).sin_cos();
        let (dx, dy) = (q[0] - c[0], q[1] - c[1]);
        mean[0] += co * dx - s * dy;
        mean[1] += s * dx + co * dy;
    }
    Some(mean[0].hypot(mean[1]) / count as f64)
}

/// The observables from `path`, one return time `period` sampled at `path.t.len() - 1`
/// intervals (both ends included), with the heading change the summary found and the
/// tolerance below which the gait is straight.
pub(crate) fn gait_observables<M: Model + ?Sized>(
    model: &M,
    path: &Path,
    period: f64,
    roles: &Locomotion,
    heading_change: Option<f64>,
    straight_tol: f64,
) -> GaitObservables {
    let count = path.t.len().saturating_sub(1).max(1);
    let info = model.info();
    let position = path.position(roles);
    let net_displacement = position.as_ref().and_then(|p| {
        let (a, b) = (p.first()?, p.last()?);
        Some((b[0] - a[0]).hypot(b[1] - a[1]))
    });
    let mean_speed = position.as_ref().map(|p| {
        let length: f64 = p.windows(2).map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1])).sum();
        length / period
    });
    let turning = heading_change.filter(|h| h.abs() > straight_tol);
    let turning_radius = turning
        .zip(position.as_deref())
        .and_then(|(h, p)| mean_radius(p, &path.t, h, period));
    let forward_speed = match (heading_change, turning_radius) {
        (Some(h), Some(r)) => Some(r * h.abs() / period),
        (Some(_), None) => net_displacement.map(|d| d / period),
        (None, _) => None,
    };
    let n = model.dim();
    let mut force = vec![0.0; n];
    let mut power = 0.0;
    for (t, x) in path.t.iter().zip(&path.state).take(count) {
        model.forcing(*t, x, &mut force);
        power += info.velocity_indices.iter().map(|&i| force[i] * x[i]).sum::<f64>();
    }
    let mut output_means = vec![0.0; info.output_names.len()];
    for o in path.outputs.iter().take(count) {
        for (m, v) in output_means.iter_mut().zip(o) {
            *m += v;
        }
    }
    for m in &mut output_means {
        *m /= count as f64;
    }
    GaitObservables {
        net_displacement,
        mean_speed,
        forward_speed,
        heading_change,
        turning_radius,
        mean_input_power: power / count as f64,
        output_means,
    }
}

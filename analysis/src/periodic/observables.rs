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
//! - the time average of every declared output;
//! - the constraint forces: the multiplier `lambda_j(t_k, xi(t_k), q_G(t_k))` of every constraint
//!   (`Model::constraint_forces`) at the samples, the largest `|lambda_j|` over the return time
//!   and its phase, both refined by the vertex of the parabola through the largest sample and
//!   its neighbours (the error of the phase is third order in the spacing of the samples, that of
//!   the maximum fourth order); and the friction check: the phases where `|lambda_j| > mu N`
//!   (the gait would slip on a contact with friction coefficient `mu` under the normal load `N`),
//!   each end where the samples cross the limit, by linear interpolation.
//!
//! The averages are the trapezoidal rule over the `N` samples of a periodic function,
//! spectrally accurate for a smooth orbit.
//!
//! References: the reconstruction of the net motion from the shape cycle in S. D. Kelly and
//! R. M. Murray, "Geometric phases and robotic locomotion", J. Robotic Systems 12 (1995)
//! 417-431; the cost of transport as in V. A. Tucker, "The energetic cost of moving about",
//! American Scientist 63 (1975) 413-419.

use super::path::Path;
use super::summary::refined_peak;
use sleigh_generated::{Locomotion, Model};

/// The largest force of one constraint over a return time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForcePeak {
    /// `max |lambda|`.
    pub max_abs: f64,
    /// Where, as a fraction of the return time after the section time, in `[0, 1)`.
    pub phase: f64,
}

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
    /// The multiplier of each constraint (in [`sleigh_generated::ModelInfo::constraint_names`]
    /// order) at the samples `t0 + k T_r / N`, `k < N`.
    pub constraint_forces: Vec<Vec<f64>>,
    /// The largest `|lambda|` of each constraint and its phase.
    pub constraint_force_max: Vec<ForcePeak>,
}

impl GaitObservables {
    /// For each constraint, the phase intervals `[start, end]` of the return time (fractions,
    /// `0 <= start < 1`, `end > start`, an interval through the section time ending after 1)
    /// where `|lambda| > limit`: where a contact of friction limit `mu N = limit` would slip.
    pub fn slip_phases(&self, limit: f64) -> Vec<Vec<[f64; 2]>> {
        self.constraint_forces.iter().map(|f| above(f, limit)).collect()
    }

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
    let mut constraint_forces = vec![Vec::with_capacity(count); info.constraint_names.len()];
    let mut lambda = vec![0.0; info.constraint_names.len()];
    for ((t, x), g) in path.t.iter().zip(&path.state).zip(&path.group).take(count) {
        model.constraint_forces(*t, x, g, &mut lambda);
        for (f, l) in constraint_forces.iter_mut().zip(&lambda) {
            f.push(*l);
        }
    }
    let constraint_force_max = constraint_forces
        .iter()
        .map(|f| {
            let magnitude: Vec<f64> = f.iter().map(|l| l.abs()).collect();
            let (at, max_abs) = refined_peak(&magnitude, true);
            ForcePeak {
                max_abs,
                phase: at / count as f64,
            }
        })
        .collect();
    GaitObservables {
        constraint_forces,
        constraint_force_max,
        net_displacement,
        mean_speed,
        forward_speed,
        heading_change,
        turning_radius,
        mean_input_power: power / count as f64,
        output_means,
    }
}

/// The phase intervals where the periodic samples `|f|` exceed `limit` (see
/// [`GaitObservables::slip_phases`]); `[[0, 1]]` when they exceed it everywhere.
fn above(f: &[f64], limit: f64) -> Vec<[f64; 2]> {
    let n = f.len();
    let over = |k: usize| f[k % n].abs() > limit;
    let Some(start) = (0..n).find(|&k| !over(k)) else {
        return if n == 0 { Vec::new() } else { vec![[0.0, 1.0]] };
    };
    // Where |f| crosses the limit between samples k and k + 1, in samples.
    let crossing = |k: usize| {
        let (a, b) = (f[k % n].abs(), f[(k + 1) % n].abs());
        k as f64 + (limit - a) / (b - a)
    };
    let mut intervals = Vec::new();
    let mut begin = None;
    // One turn from a sample below the limit: every interval is entered and left in it.
    for k in start..start + n {
        match (over(k), over(k + 1), begin) {
            (false, true, _) => begin = Some(crossing(k)),
            (true, false, Some(b)) => {
                let (b, e) = (b / n as f64, crossing(k) / n as f64);
                let shift = b.floor();
                intervals.push([b - shift, e - shift]);
                begin = None;
            }
            _ => {}
        }
    }
    intervals.sort_by(|a, b| a[0].total_cmp(&b[0]));
    intervals
}

#[cfg(test)]
mod tests {
    use super::above;

    #[test]
    fn slip_phases_are_where_the_samples_cross_the_limit() {
        // |sin| of 2 pi k / 8 over 1/sqrt(2) + 0.1: two intervals about phases 1/4 and 3/4,
        // linear interpolation between the samples.
        let f: Vec<f64> = (0..8).map(|k| (std::f64::consts::TAU * k as f64 / 8.0).sin()).collect();
        let limit = 0.8;
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let x = (limit - s) / (1.0 - s) / 8.0;
        let got = above(&f, limit);
        let expected = [[0.125 + x, 0.375 - x], [0.625 + x, 0.875 - x]];
        assert_eq!(got.len(), 2);
        for (g, e) in got.iter().zip(&expected) {
            assert!((g[0] - e[0]).abs() < 1e-15 && (g[1] - e[1]).abs() < 1e-15, "{got:?}");
        }
        // An interval through the section time ends after 1; none below the limit, all above it.
        let shifted: Vec<f64> = (0..8).map(|k| f[(k + 2) % 8]).collect();
        let got = above(&shifted, limit);
        assert!(
            (got[1][0] - (0.875 + x)).abs() < 1e-15 && (got[1][1] - (1.125 - x)).abs() < 1e-15,
            "{got:?}"
        );
        assert!(above(&f, 2.0).is_empty());
        assert_eq!(above(&f, -1.0), vec![[0.0, 1.0]]);
    }
}

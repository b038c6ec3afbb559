//! Shooting for a cycle of an autonomous system: the period free, one phase condition.
//!
//! The period `T` is cut into `M` equal segments (`M = 1`: single shooting), with unknowns
//! `z = (x_0, ..., x_(M-1), T)` in `R^(n M + 1)` and, with `phi_tau` the flow over `tau = T/M`,
//!
//! ```text
//!     phi_tau(x_j) - x_(j+1) = 0   (j = 0..M-1, x_M = x_0),     f(x_ref) . (x_0 - x_ref) / |f(x_ref)| = 0.
//! ```
//!
//! The last equation is the Poincaré-type phase condition: `x_0` lies on the hyperplane through
//! a reference point `x_ref` normal to the flow there (the guess for Newton; the previous point
//! of a branch for continuation). Without it every point of the cycle would solve the matching
//! equations (the shift along the cycle is a direction of `ker`); with it the Jacobian
//!
//! ```text
//!     [ Phi_0  -I              f(phi_tau(x_0))/M     ]
//!     [        ...   -I        ...                   ]
//!     [ -I          Phi_(M-1)  f(phi_tau(x_(M-1)))/M ]
//!     [ f_ref^T/|f_ref|  0 ... 0                     ]
//! ```
//!
//! is regular at a cycle whose trivial multiplier is simple (the column of `T` supplies the
//! direction `f` that `Phi - I` lacks, the phase row removes the shift). Each `Phi_j` comes from
//! the variational equations on the steps of the state ([`crate::periodic::Stroboscopic`] over
//! the time `tau`, with its step-size cap and Liouville refinement), so the Jacobian is that of
//! the numerical map and Newton converges quadratically. `dT` enters only through the end time
//! of every segment, whence the columns `f(x_(j+1)^-)/M`. With `M > 1` each segment spans
//! `T/M`: for a strongly unstable cycle the growth within a segment is `max |mu|^(1/M)`, and the
//! block system stays well conditioned where single shooting's does not.
//!
//! Refusals: a guess where `f` (nearly) vanishes is an equilibrium (no phase condition, no
//! trivial direction); a period that leaves `[T_guess / r, r T_guess]` during Newton (it
//! collapses to 0 as the iterates fall onto an equilibrium, or grows without bound towards a
//! homoclinic orbit or no cycle at all); a converged point where `f` vanishes. Without a period
//! guess, the first return of the trajectory from the guess to the section provides it.

use super::floquet::{CycleFloquet, cycle_floquet};
use super::options::CycleOptions;
use crate::integrate::Crossing;
use crate::linalg::dense::matmul;
use crate::newton::solve;
use crate::periodic::{MapEval, OrbitError, OrbitOptions, Stroboscopic};
use crate::steady::autonomy::check_autonomous;
use sleigh_generated::Model;

/// A converged cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct Cycle {
    /// The state on the cycle where the phase condition holds.
    pub state0: Vec<f64>,
    /// The period `T`.
    pub period: f64,
    /// The model's parameters when the cycle was computed.
    pub params: Vec<f64>,
    /// `Phi(T)` at `state0`, row-major (the product of the segments').
    pub monodromy: Vec<f64>,
    /// The Floquet multipliers with the trivial one identified.
    pub floquet: CycleFloquet,
    /// Newton iterations taken.
    pub newton_iterations: usize,
    /// `|residual|_inf` of the shooting equations.
    pub residual: f64,
    /// The same at every Newton iterate, the guess first.
    pub residual_history: Vec<f64>,
    /// Shooting segments used (1: single shooting).
    pub segments: usize,
}

impl Cycle {
    /// Whether the non-trivial multipliers are inside the unit circle.
    pub fn stable(&self) -> bool {
        self.floquet.floquet.stable
    }
}

pub(crate) fn max_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m: f64, x| m.max(x.abs()))
}

/// The vector field of an autonomous model at `x`.
pub(crate) fn field<M: Model + ?Sized>(model: &M, x: &[f64]) -> Vec<f64> {
    let mut f = vec![0.0; x.len()];
    model.rhs(0.0, x, &mut f);
    f
}

/// The phase condition `u . (x_0 - x_ref) = 0` with `u = f(x_ref)/|f(x_ref)|`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Phase {
    pub point: Vec<f64>,
    pub normal: Vec<f64>,
}

impl Phase {
    /// Through `x`, normal to the flow there; refused where `x` is an equilibrium.
    pub fn at<M: Model + ?Sized>(model: &M, x: &[f64], options: &CycleOptions) -> Result<Phase, OrbitError> {
        let f = field(model, x);
        let size = max_norm(&f);
        if !f.iter().all(|v| v.is_finite()) {
            return Err(OrbitError::invalid(format!("the vector field is not finite at {x:?}")));
        }
        if size <= options.equilibrium_tol * (1.0 + max_norm(x)) {
            return Err(OrbitError::invalid(format!(
                "the state {x:?} is an equilibrium (|f(x)| = {size:.2e}), not a point of a cycle: give a \
                 state on the cycle (e.g. the end of a simulation after its transient), or use `sleigh \
                 equilibrium` / `continue-cycle --from-hopf` for the equilibrium and the cycles born at its \
                 Hopf points"
            )));
        }
        let norm = f.iter().map(|v| v * v).sum::<f64>().sqrt();
        Ok(Phase {
            point: x.to_vec(),
            normal: f.iter().map(|v| v / norm).collect(),
        })
    }

    pub fn value(&self, x: &[f64]) -> f64 {
        self.normal
            .iter()
            .zip(x.iter().zip(&self.point))
            .map(|(u, (a, b))| u * (a - b))
            .sum()
    }
}

/// The segment runs at one `z = (x_0, ..., x_(M-1), T)`.
pub(crate) struct Shooting {
    strobe: Stroboscopic,
    n: usize,
    m: usize,
    /// `z` (and the parameter value) of `evals`.
    at: Vec<f64>,
    param: Option<usize>,
    evals: Vec<MapEval>,
    /// `f` at the end of every segment.
    ends: Vec<Vec<f64>>,
    /// Variational runs done.
    pub evaluations: usize,
}

impl Shooting {
    pub fn new<M: Model + ?Sized>(model: &M, options: &CycleOptions) -> Result<Shooting, OrbitError> {
        options.validate().map_err(OrbitError::invalid)?;
        Ok(Shooting {
            strobe: Stroboscopic::autonomous(model, &options.orbit, 1.0)?,
            n: model.dim(),
            m: options.segments,
            at: Vec::new(),
            param: None,
            evals: Vec::new(),
            ends: Vec::new(),
            evaluations: 0,
        })
    }

    /// Unknowns of the shooting equations, `n M + 1`.
    pub fn size(&self) -> usize {
        self.n * self.m + 1
    }

    pub fn segments(&self) -> usize {
        self.m
    }

    /// Runs the segments at `z` (the parameter sensitivity of `param` too), unless done.
    pub fn evaluate<M: Model + ?Sized>(
        &mut self,
        model: &M,
        z: &[f64],
        param: Option<usize>,
    ) -> Result<(), OrbitError> {
        let (n, m) = (self.n, self.m);
        let key: Vec<f64> = z.iter().copied().chain(param.map(|k| model.params()[k])).collect();
        if self.at == key && self.param == param && self.evals.len() == m {
            return Ok(());
        }
        self.at.clear();
        self.evals.clear();
        self.ends.clear();
        self.strobe.set_span(z[n * m] / m as f64)?;
        for j in 0..m {
            let e = self.strobe.map_with_variations(model, &z[j * n..(j + 1) * n], param)?;
            self.evaluations += 1;
            let f = field(model, &e.x1);
            if !f.iter().all(|v| v.is_finite()) {
                return Err(OrbitError::invalid(format!(
                    "the vector field is not finite at the end of segment {j} ({:?})",
                    e.x1
                )));
            }
            self.ends.push(f);
            self.evals.push(e);
        }
        self.at = key;
        self.param = param;
        Ok(())
    }

    /// The shooting residual (`n M` matching rows, then the phase row) and, with `jac` (row
    /// stride `stride >= n M + 1`), its Jacobian in `z` and, in column `n M + 1`, in the
    /// parameter of the last [`Shooting::evaluate`].
    pub fn fill(&self, z: &[f64], phase: &Phase, h: &mut [f64], jac: Option<(&mut [f64], usize)>) {
        let (n, m) = (self.n, self.m);
        let size = n * m;
        for j in 0..m {
            let next = (j + 1) % m;
            for i in 0..n {
                h[j * n + i] = self.evals[j].x1[i] - z[next * n + i];
            }
        }
        h[size] = phase.value(&z[..n]);
        let Some((jac, stride)) = jac else { return };
        jac[..(size + 1) * stride].fill(0.0);
        for j in 0..m {
            let next = (j + 1) % m;
            let e = &self.evals[j];
            for r in 0..n {
                let row = &mut jac[(j * n + r) * stride..(j * n + r + 1) * stride];
                for c in 0..n {
                    row[j * n + c] += e.monodromy[r * n + c];
                }
                row[next * n + r] -= 1.0;
                row[size] = self.ends[j][r] / m as f64;
                if let Some(dp) = &e.dp
                    && stride > size + 1
                {
                    row[size + 1] = dp[r];
                }
            }
        }
        jac[size * stride..size * stride + n].copy_from_slice(&phase.normal);
    }

    /// At the last evaluation: the monodromy over the whole period (the product of the
    /// segments'), its relative Liouville defect, the trace integral, and `f` at the end of the
    /// last segment (`f(x_0)` on a converged cycle).
    pub fn monodromy(&self) -> (Vec<f64>, f64, f64, &[f64]) {
        let n = self.n;
        let mut phi = self.evals[0].monodromy.clone();
        let mut factor = 1.0 + self.evals[0].liouville_defect;
        let mut trace = self.evals[0].trace_integral;
        for e in &self.evals[1..] {
            phi = matmul(&e.monodromy, &phi, n);
            factor *= 1.0 + e.liouville_defect;
            trace += e.trace_integral;
        }
        (phi, (factor - 1.0).abs(), trace, &self.ends[self.m - 1])
    }

    /// The monodromy over the whole period and the Floquet analysis at the last evaluation.
    pub fn floquet(&self, orbit: &OrbitOptions) -> Result<(Vec<f64>, CycleFloquet), OrbitError> {
        let (phi, defect, trace, f0) = self.monodromy();
        let fl = cycle_floquet(&phi, self.n, f0, defect, trace, orbit)?;
        Ok((phi, fl))
    }

    /// The unknowns `(x_0, ..., x_(M-1), T)` of a cycle through `x` with period `period`: `x`
    /// and its images over `T/M, 2T/M, ...`; a segment start that cannot be integrated stays
    /// at `x` (Newton then reports what fails).
    pub fn starts<M: Model + ?Sized>(&mut self, model: &M, x: &[f64], period: f64) -> Result<Vec<f64>, OrbitError> {
        let m = self.m;
        let mut z = Vec::with_capacity(self.size());
        let mut y = x.to_vec();
        for j in 0..m {
            z.extend_from_slice(&y);
            if j + 1 < m {
                self.strobe.set_span(period * (j + 1) as f64 / m as f64)?;
                if let Ok(next) = self.strobe.map(model, x) {
                    y = next;
                }
            }
        }
        z.push(period);
        Ok(z)
    }
}

/// The first return time of the trajectory from `x` to the section of `phase` (crossing it in
/// the direction of the flow), up to `max_time`.
pub(crate) fn first_return<M: Model + ?Sized>(
    model: &M,
    phase: &Phase,
    options: &CycleOptions,
) -> Result<f64, OrbitError> {
    let mut integrator = crate::integrate::Integrator::for_model(model);
    let run = integrator
        .flow_until_event(
            model,
            0.0,
            &phase.point,
            options.max_return_time,
            &options.orbit.integration,
            Crossing::Rising,
            |_, x| phase.value(x),
        )
        .map_err(|error| match error {
            // The integrator's own advice (raise max_steps, loosen tolerances) names settings the
            // command line does not have; what the user can change is the guess.
            crate::integrate::IntegrationError::MaxStepsExceeded { t, x, max_steps } => OrbitError::NoCycle {
                message: format!(
                    "the trajectory from {:?}, followed to the first return to the section through it (the \
                     hyperplane normal to the flow there, to guess the period), took {max_steps} steps up to \
                     t = {t} without returning (it was at {x:?}): the guess is far from any cycle, or on a fast \
                     or stiff transient; give a state on the cycle (e.g. the end of `sleigh simulate` after the \
                     transient) and its period with --period",
                    phase.point
                ),
            },
            error => OrbitError::Integration {
                context: format!("the first return to the section through {:?}", phase.point),
                error,
            },
        })?;
    if run.event {
        Ok(run.t)
    } else {
        Err(OrbitError::NoCycle {
            message: format!(
                "the trajectory from {:?} does not return to the section through it within t = {}: it is not near \
             a cycle; give a state on the cycle and its period (--period)",
                phase.point, options.max_return_time
            ),
        })
    }
}

/// The cycle of the autonomous `model` through (near) `guess`, with period near `period` (by
/// default the first return time to the section through `guess`).
pub fn find_cycle<M: Model + ?Sized>(
    model: &M,
    guess: &[f64],
    period: Option<f64>,
    options: &CycleOptions,
) -> Result<Cycle, OrbitError> {
    let n = model.dim();
    if guess.len() != n || !guess.iter().all(|v| v.is_finite()) {
        return Err(OrbitError::invalid(format!(
            "the guess {guess:?} must be {n} finite values ({})",
            model.info().state_names.join(", ")
        )));
    }
    check_autonomous(model, guess).map_err(|e| {
        OrbitError::invalid(format!(
            "{e}; a cycle with a free period needs an autonomous model (switch the forcing off, e.g. --set \
             its amplitude to 0, or use `sleigh orbit` for forced orbits)"
        ))
    })?;
    let phase = Phase::at(model, guess, options)?;
    let t_guess = match period {
        Some(t) if t.is_finite() && t > 0.0 => t,
        Some(t) => {
            return Err(OrbitError::invalid(format!(
                "the period guess {t} must be finite and positive"
            )));
        }
        None => first_return(model, &phase, options)?,
    };
    let mut shooting = Shooting::new(model, options)?;
    let m = shooting.segments();
    let z = shooting.starts(model, guess, t_guess)?;
    let (lo, hi) = (t_guess / options.period_ratio, t_guess * options.period_ratio);
    let stride = shooting.size();
    let result = solve(
        |z: &[f64], h: &mut [f64], jac: Option<&mut [f64]>| -> Result<(), String> {
            let t = z[n * m];
            if !(t > lo && t < hi) {
                return Err(format!(
                    "the period {t:.6e} left [{lo:.3e}, {hi:.3e}] (from the guess {t_guess:.6e}): it {} — the \
                     guess is not near a cycle",
                    if t <= lo { "collapses towards 0" } else { "blows up" }
                ));
            }
            shooting.evaluate(model, z, None).map_err(|e| e.to_string())?;
            shooting.fill(z, &phase, h, jac.map(|j| (j, stride)));
            Ok(())
        },
        &z,
        &options.orbit.newton,
    );
    let sol = result.map_err(|error| OrbitError::Newton {
        context: format!("shooting for a cycle over {m} segment(s) from {guess:?} with period {t_guess}"),
        error,
    })?;
    shooting.evaluate(model, &sol.x, None)?;
    let state0 = sol.x[..n].to_vec();
    Phase::at(model, &state0, options).map_err(|_| OrbitError::NoCycle {
        message: format!(
            "shooting converged onto an equilibrium ({state0:?}), not a cycle: start from a state on the cycle"
        ),
    })?;
    let (monodromy, floquet) = shooting.floquet(&options.orbit)?;
    Ok(Cycle {
        state0,
        period: sol.x[n * m],
        params: model.params().to_vec(),
        monodromy,
        floquet,
        newton_iterations: sol.iterations,
        residual: sol.residual_norm,
        residual_history: sol.history,
        segments: m,
    })
}

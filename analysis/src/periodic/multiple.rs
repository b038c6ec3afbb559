//! Multiple shooting over `M` segments of the return time.
//!
//! The return time `[t0, t0 + K T]` is cut at `t_j = t0 + j K T / M`, `j = 0..M`, and each
//! segment start is an unknown: `X = (x_0, ..., x_(M-1))` in `R^(n M)`. With
//! `phi_j(x) = phi(t_(j+1); t_j, x)` the periodic orbit solves
//!
//! ```text
//!     phi_j(x_j) - x_(j+1) = 0    (j = 0..M-2),      phi_(M-1)(x_(M-1)) - x_0 = 0,
//! ```
//!
//! whose Jacobian is block cyclic bidiagonal, `Phi_j = dphi_j/dx` on the diagonal and `-I` to
//! its right (cyclically):
//!
//! ```text
//!     [ Phi_0  -I                ]
//!     [        Phi_1  -I         ]
//!     [               ...    -I  ]
//!     [ -I                Phi_M-1]
//! ```
//!
//! Each segment integrates over `K T / M` only, so a perturbation grows by at most
//! `max |mu|^(1/M)` within a segment: for strongly contracting or expanding orbits the
//! segment Jacobians stay well conditioned where `Phi - I` of single shooting mixes scales of
//! `max |mu| / min |mu|`. The block system (`n M` unknowns) is solved by faer's LU with partial
//! pivoting inside Newton's method ([`crate::newton::solve()`]).
//!
//! The monodromy is `Phi = Phi_(M-1) ... Phi_0` (its eigenvalues are the multipliers); the
//! Liouville defect is that of the product, `|prod_j det Phi_j exp(-sum_j tau_j) - 1|`, each
//! factor close to 1 so nothing overflows.

use super::error::OrbitError;
use super::floquet::floquet;
use super::options::OrbitOptions;
use super::shooting::{Orbit, at_noise_floor};
use super::stroboscopic::Stroboscopic;
use crate::integrate::VariationalFlow;
use crate::linalg::dense;
use crate::newton::{NewtonSolution, solve};
use sleigh_generated::Model;

/// The segment times `t_0 < ... < t_M`.
fn segment_times(t0: f64, span: f64, m: usize) -> Vec<f64> {
    // From t0 directly, so that rounding does not accumulate, and the last one exact.
    (0..=m)
        .map(|j| {
            if j == m {
                t0 + span
            } else {
                t0 + span * (j as f64 / m as f64)
            }
        })
        .collect()
}

/// The `K T`-periodic orbit near `guess` by multiple shooting over `segments` segments. The
/// segment starts are initialised by integrating from `guess` (where that fails, by `guess`
/// itself).
pub fn find_orbit_multiple<M: Model + ?Sized>(
    model: &M,
    guess: &[f64],
    segments: usize,
    options: &OrbitOptions,
) -> Result<Orbit, OrbitError> {
    let n = model.dim();
    if guess.len() != n {
        return Err(OrbitError::invalid(format!(
            "the guess has {} components, the model's state {n}",
            guess.len()
        )));
    }
    if segments == 0 {
        return Err(OrbitError::invalid("multiple shooting needs at least one segment"));
    }
    let mut strobe = Stroboscopic::new(model, options)?;
    let span = strobe.return_time(model)?;
    let times = segment_times(strobe.t0(), span, segments);
    let mut x0 = Vec::with_capacity(n * segments);
    let mut x = guess.to_vec();
    for j in 0..segments {
        x0.extend_from_slice(&x);
        if j + 1 < segments {
            match strobe.segment(model, times[j], &x, times[j + 1], None) {
                Ok(flow) => x = flow.x,
                Err(_) => x = guess.to_vec(),
            }
        }
    }
    find_orbit_multiple_from(&mut strobe, model, &x0, segments, options)
}

/// Multiple shooting from given segment starts `starts` (`n * segments` values, segment by
/// segment).
pub fn find_orbit_multiple_from<M: Model + ?Sized>(
    strobe: &mut Stroboscopic,
    model: &M,
    starts: &[f64],
    segments: usize,
    options: &OrbitOptions,
) -> Result<Orbit, OrbitError> {
    let n = model.dim();
    if segments == 0 || starts.len() != n * segments {
        return Err(OrbitError::invalid(format!(
            "multiple shooting over {segments} segments needs {} start values, got {}",
            n * segments,
            starts.len()
        )));
    }
    let span = strobe.return_time(model)?;
    let times = segment_times(strobe.t0(), span, segments);
    let size = n * segments;
    // The segment flows at the last evaluated point, kept for the monodromy.
    let mut flows: Vec<VariationalFlow> = Vec::new();
    let mut flows_at: Vec<f64> = Vec::new();
    let mut eval_all = |x: &[f64], flows: &mut Vec<VariationalFlow>| -> Result<(), OrbitError> {
        flows.clear();
        for j in 0..segments {
            let xj = &x[j * n..(j + 1) * n];
            flows.push(strobe.segment(model, times[j], xj, times[j + 1], None)?);
        }
        Ok(())
    };
    let result = solve(
        |x: &[f64], f: &mut [f64], jac: Option<&mut [f64]>| -> Result<(), String> {
            if flows_at.as_slice() != x || flows.len() != segments {
                flows_at.clear();
                eval_all(x, &mut flows).map_err(|e| e.to_string())?;
                flows_at.extend_from_slice(x);
            }
            for j in 0..segments {
                let next = (j + 1) % segments;
                for i in 0..n {
                    f[j * n + i] = flows[j].x[i] - x[next * n + i];
                }
            }
            if let Some(jac) = jac {
                jac[..size * size].fill(0.0);
                for j in 0..segments {
                    let next = (j + 1) % segments;
                    for r in 0..n {
                        let row = (j * n + r) * size;
                        for c in 0..n {
                            jac[row + j * n + c] += flows[j].phi[r * n + c];
                        }
                        // With one segment the -I lands on the same block: Phi - I.
                        jac[row + next * n + r] -= 1.0;
                    }
                }
            }
            Ok(())
        },
        starts,
        &options.newton,
    );
    let sol = match result {
        Ok(sol) => sol,
        Err(error) if at_noise_floor(&error, &options.newton) => NewtonSolution::accepted(error),
        Err(error) => {
            return Err(OrbitError::Newton {
                context: format!("multiple shooting over {segments} segments"),
                error,
            });
        }
    };
    if flows_at != sol.x || flows.len() != segments {
        eval_all(&sol.x, &mut flows)?;
    }
    let mut monodromy = flows[0].phi.clone();
    let mut factor = 1.0;
    for (j, flow) in flows.iter().enumerate() {
        if j > 0 {
            monodromy = dense::matmul(&flow.phi, &monodromy, n);
        }
        factor *= 1.0 + flow.liouville_defect();
    }
    let fl = floquet(
        &monodromy,
        n,
        (factor - 1.0).abs(),
        flows.iter().map(|f| f.trace_integral).sum(),
        options.spread_limit,
        options.liouville_limit,
    )?;
    Ok(Orbit {
        state0: sol.x[..n].to_vec(),
        t0: strobe.t0(),
        period: span,
        periods: strobe.periods(),
        params: model.params().to_vec(),
        monodromy,
        floquet: fl,
        newton_iterations: sol.iterations,
        residual: sol.residual_norm,
        residual_history: sol.history,
        segments,
    })
}

//! The systematic search for every equilibrium on an energy level.

use super::equilibrium::{Equilibrium, polish_conservative};
use super::error::EquilibriumError;
use super::starts::{DEFAULT_SHAPE_RANGE, level_starts};
use crate::newton::NewtonOptions;
use sleigh_generated::{Model, Parts};
use std::cmp::Ordering;

/// Settings of [`find_equilibria`].
#[derive(Clone, Debug, PartialEq)]
pub struct SearchOptions {
    /// Grid values per shape variable.
    pub shape_points: usize,
    /// Grid values per axis of the direction cube in velocity space.
    pub direction_levels: usize,
    /// Search interval of each shape variable, in state order of the shape variables (default
    /// `[-pi, pi]` for each). Equilibria whose shape lies outside are not reported: the box is
    /// part of the question (with a non-periodic potential, `delta` and `delta + 2 pi` are
    /// different states).
    pub shape_ranges: Vec<(f64, f64)>,
    /// Newton on the unfolded system from each start (damped).
    pub newton: NewtonOptions,
    /// Two solutions closer than `dedup_tol (1 + |x|_inf)` (max norm) are the same.
    pub dedup_tol: f64,
    /// Relative tolerance of the stability classification.
    pub stability_tol: f64,
    /// Refuse grids with more starts than this (an error, rather than a search that runs for
    /// hours on a large model).
    pub max_starts: usize,
}

impl Default for SearchOptions {
    fn default() -> Self {
        SearchOptions {
            shape_points: 13,
            direction_levels: 7,
            shape_ranges: Vec::new(),
            newton: NewtonOptions {
                max_iterations: 40,
                ..NewtonOptions::default()
            },
            dedup_tol: 1e-6,
            stability_tol: 1e-8,
            max_starts: 200_000,
        }
    }
}

/// What the search did and found.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchReport {
    /// Distinct equilibria, sorted lexicographically by state.
    pub equilibria: Vec<Equilibrium>,
    /// Starts tried.
    pub starts: usize,
    /// Starts whose Newton converged to an equilibrium (before deduplication).
    pub converged: usize,
    /// Distinct equilibria found outside the shape box (not reported).
    pub outside: usize,
}

fn lexicographic(a: &[f64], b: &[f64]) -> Ordering {
    a.iter()
        .zip(b)
        .map(|(x, y)| x.total_cmp(y))
        .find(|o| *o != Ordering::Equal)
        .unwrap_or(Ordering::Equal)
}

fn same(a: &[f64], b: &[f64], tol: f64) -> bool {
    let scale = 1.0 + a.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
    a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol * scale)
}

/// Every equilibrium of the conservative part of `model` on the level `E = energy` that Newton
/// reaches from the deterministic starts of [`super::starts`]. The model is switched to
/// [`Parts::CONSERVATIVE`] for the search and restored after.
pub fn find_equilibria<M: Model + ?Sized>(
    model: &mut M,
    energy: f64,
    options: &SearchOptions,
) -> Result<SearchReport, EquilibriumError> {
    if !energy.is_finite() {
        return Err(EquilibriumError::InvalidInput {
            message: format!("energy level {energy} is not finite"),
        });
    }
    if model.dim() == 0 {
        return Err(EquilibriumError::InvalidInput {
            message: "the model has no state".into(),
        });
    }
    let parts = model.parts();
    model.set_parts(Parts::CONSERVATIVE);
    let report = search(&*model, energy, options);
    model.set_parts(parts);
    report
}

fn search<M: Model + ?Sized>(
    model: &M,
    energy: f64,
    options: &SearchOptions,
) -> Result<SearchReport, EquilibriumError> {
    let n = model.dim();
    let declared = &model.info().velocity_indices;
    let shapes: Vec<usize> = if declared.is_empty() {
        Vec::new()
    } else {
        (0..n).filter(|i| !declared.contains(i)).collect()
    };
    let ranges: Vec<(f64, f64)> = (0..shapes.len())
        .map(|j| options.shape_ranges.get(j).copied().unwrap_or(DEFAULT_SHAPE_RANGE))
        .collect();
    let starts = level_starts(
        model,
        energy,
        &ranges,
        options.shape_points,
        options.direction_levels,
        options.max_starts,
    )
    .map_err(|message| EquilibriumError::InvalidInput { message })?;
    let mut found: Vec<Equilibrium> = Vec::new();
    let mut converged = 0;
    for start in &starts {
        let Ok(eq) = polish_conservative(model, start, energy, &options.newton, options.stability_tol) else {
            continue;
        };
        converged += 1;
        match found.iter_mut().find(|f| same(&f.state, &eq.state, options.dedup_tol)) {
            Some(f) => {
                if eq.residual < f.residual {
                    *f = eq;
                }
            }
            None => found.push(eq),
        }
    }
    let inside = |eq: &Equilibrium| {
        shapes.iter().zip(&ranges).all(|(&i, &(lo, hi))| {
            let slack = 1e-9 * (1.0 + lo.abs().max(hi.abs()));
            eq.state[i] >= lo - slack && eq.state[i] <= hi + slack
        })
    };
    let total = found.len();
    let mut equilibria: Vec<Equilibrium> = found.into_iter().filter(inside).collect();
    let outside = total - equilibria.len();
    equilibria.sort_by(|a, b| lexicographic(&a.state, &b.state));
    Ok(SearchReport {
        equilibria,
        starts: starts.len(),
        converged,
        outside,
    })
}

//! Deterministic starting points covering an energy level.
//!
//! The state splits into quasi-velocities `v` (the model's `velocity_indices`) and shape
//! variables `q` (the rest). Starts are the product of
//!
//! - a grid of `shape_points` equally spaced values (ends included) per shape variable over its
//!   search interval (default `[-pi, pi]`), and
//! - `direction_levels^k - (direction_levels - 2)^k` unit directions in velocity space (`k`
//!   quasi-velocities): the points of the boundary of the cube `[-1, 1]^k` on a grid of
//!   `direction_levels` values per axis, normalized (a deterministic, nearly even covering of
//!   the sphere that exists in every dimension),
//!
//! each scaled onto the level: `s > 0` with `E(q, s v) = E0`, found in a bracket `[0, s_hi]`
//! (`s_hi` doubled from 1 until `E >= E0`) by the Illinois method. For a mechanical energy
//! `E = s^2 T(q, v) + V(q)` this is the unique `s = sqrt((E0 - V(q)) / T(q, v))`; shape points
//! with `V(q) > E0` lie outside the energy surface and give no starts. With no declared
//! velocities, every component is treated as one (rays from the origin).

use crate::linalg::dense;
use crate::newton::illinois;
use sleigh_generated::Model;

/// The largest direction grid enumerated.
pub const MAX_CUBE: usize = 1 << 20;

/// Unit directions from the boundary of the grid cube `{-1, ..., 1}^k` with `levels` values per
/// axis, in lexicographic order.
pub fn cube_directions(k: usize, levels: usize) -> Vec<Vec<f64>> {
    if k == 0 {
        return vec![Vec::new()];
    }
    // Coarsen the grid in high dimension so that the cube has at most MAX_CUBE points; beyond
    // 2^20 corners, the 2k coordinate directions.
    // Start from the float estimate of the largest admissible level count, then correct it.
    let cap = ((MAX_CUBE as f64).powf(1.0 / k as f64).floor() as usize).max(2) + 1;
    let mut levels = levels.clamp(2, cap);
    while levels > 2 && levels.checked_pow(k as u32).is_none_or(|t| t > MAX_CUBE) {
        levels -= 1;
    }
    if levels.checked_pow(k as u32).is_none_or(|t| t > MAX_CUBE) {
        return (0..2 * k)
            .map(|c| {
                (0..k)
                    .map(|i| {
                        if i == c / 2 {
                            if c % 2 == 0 { 1.0 } else { -1.0 }
                        } else {
                            0.0
                        }
                    })
                    .collect()
            })
            .collect();
    }
    let value = |i: usize| -1.0 + 2.0 * i as f64 / (levels - 1) as f64;
    // Bounded by MAX_CUBE just above.
    let total = levels.pow(k as u32);
    let mut out = Vec::new();
    for code in 0..total {
        let mut c = code;
        let mut on_boundary = false;
        let mut v = Vec::with_capacity(k);
        for _ in 0..k {
            let i = c % levels;
            c /= levels;
            if i == 0 || i == levels - 1 {
                on_boundary = true;
            }
            v.push(value(i));
        }
        if on_boundary {
            let norm = dense::norm(&v);
            out.push(v.into_iter().map(|x| x / norm).collect());
        }
    }
    out
}

/// `points` equally spaced values over `[lo, hi]` (ends included; the midpoint for 1).
pub(crate) fn grid(lo: f64, hi: f64, points: usize) -> Vec<f64> {
    match points {
        0 => Vec::new(),
        1 => vec![0.5 * (lo + hi)],
        p => (0..p).map(|i| lo + (hi - lo) * i as f64 / (p - 1) as f64).collect(),
    }
}

/// The default search interval of a shape variable.
pub const DEFAULT_SHAPE_RANGE: (f64, f64) = (-std::f64::consts::PI, std::f64::consts::PI);

/// The seeds of one shape variable over `[lo, hi]`: the `points` equally spaced values, then
/// the values of the default box's grid (spacing `2 pi / (points - 1)`, continued past `+-pi`)
/// that lie inside and are not seeds yet. A box that contains the default box thus has every
/// seed of the default search (and finds at least what it finds), and a wide box is seeded as
/// densely as the default one instead of spreading `points` values thinly. At most `max` seeds.
pub(crate) fn shape_seeds(lo: f64, hi: f64, points: usize, max: usize) -> Result<Vec<f64>, String> {
    if points > max {
        return Err(format!(
            "{points} grid values per shape variable is more than the {max} starts allowed: lower shape_points"
        ));
    }
    let mut seeds = grid(lo, hi, points);
    if points < 2 {
        return Ok(seeds);
    }
    let (d_lo, d_hi) = DEFAULT_SHAPE_RANGE;
    let step = (d_hi - d_lo) / (points - 1) as f64;
    // Indices i of the lattice d_lo + (d_hi - d_lo) i / (points - 1) inside [lo, hi].
    let (first, last) = (((lo - d_lo) / step).ceil(), ((hi - d_lo) / step).floor());
    if !(first.is_finite() && last.is_finite()) || last - first > max as f64 {
        return Err(format!(
            "the shape interval [{lo:?}, {hi:?}] is too wide to search: seeding it as densely as the \
             default [-pi, pi] takes more than {max} values per shape variable; give a narrower box"
        ));
    }
    for i in first as i64..=last as i64 {
        let v = d_lo + (d_hi - d_lo) * i as f64 / (points - 1) as f64;
        if (lo..=hi).contains(&v) && !seeds[..points].contains(&v) {
            seeds.push(v);
        }
    }
    Ok(seeds)
}

/// The starts on the level `E = energy` (see the module doc).
pub fn level_starts<M: Model + ?Sized>(
    model: &M,
    energy: f64,
    shape_ranges: &[(f64, f64)],
    shape_points: usize,
    direction_levels: usize,
    max_starts: usize,
) -> Result<Vec<Vec<f64>>, String> {
    let n = model.dim();
    let declared = &model.info().velocity_indices;
    let velocities: Vec<usize> = if declared.is_empty() {
        (0..n).collect()
    } else {
        (0..n).filter(|i| declared.contains(i)).collect()
    };
    let shapes: Vec<usize> = (0..n).filter(|i| !velocities.contains(i)).collect();
    let directions = cube_directions(velocities.len(), direction_levels);
    // Refuse an oversized grid before building it.
    let grids: Vec<Vec<f64>> = shapes
        .iter()
        .enumerate()
        .map(|(j, _)| {
            let (lo, hi) = shape_ranges.get(j).copied().unwrap_or(DEFAULT_SHAPE_RANGE);
            shape_seeds(lo, hi, shape_points, max_starts)
        })
        .collect::<Result<_, _>>()?;
    let shape_count = grids.iter().try_fold(1usize, |n, g| n.checked_mul(g.len()));
    let planned = shape_count.and_then(|s| s.checked_mul(directions.len()));
    let Some(shape_count) = shape_count.filter(|_| planned.is_some_and(|p| p <= max_starts)) else {
        return Err(format!(
            "the search grid has more than {max_starts} starts ({} shape variables seeded with {} values, \
             {} directions): narrow the shape box, lower shape_points or direction_levels, or raise max_starts",
            shapes.len(),
            grids
                .iter()
                .map(|g| g.len().to_string())
                .collect::<Vec<_>>()
                .join(" x "),
            directions.len()
        ));
    };
    let mut starts = Vec::new();
    for code in 0..shape_count {
        let mut base = vec![0.0; n];
        let mut c = code;
        for (j, &i) in shapes.iter().enumerate() {
            base[i] = grids[j][c % grids[j].len()];
            c /= grids[j].len();
        }
        let e0 = model.energy(&base);
        if e0.is_nan() || e0 > energy {
            continue;
        }
        if e0 == energy {
            starts.push(base);
            continue;
        }
        for dir in &directions {
            let at = |s: f64| {
                let mut x = base.clone();
                for (k, &i) in velocities.iter().enumerate() {
                    x[i] = s * dir[k];
                }
                x
            };
            let mut hi = 1.0;
            let mut e_hi = model.energy(&at(hi));
            let mut doublings = 0;
            while e_hi.is_finite() && e_hi < energy && doublings < 64 {
                hi *= 2.0;
                e_hi = model.energy(&at(hi));
                doublings += 1;
            }
            if !(e_hi.is_finite() && e_hi >= energy) {
                continue;
            }
            let root = illinois(
                |s| Ok::<_, String>((model.energy(&at(s)) - energy, ())),
                0.0,
                e0 - energy,
                hi,
                e_hi - energy,
                1e-13 * hi,
                200,
            );
            let x = at(root.s);
            if x.iter().all(|v| v.is_finite()) {
                starts.push(x);
            }
        }
    }
    Ok(starts)
}

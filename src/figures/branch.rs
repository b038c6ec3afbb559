//! Branches of solutions drawn the way the field does: stable parts solid, unstable dashed.
//!
//! A continuation gives a sequence of points, each with a stability flag. The branch is cut
//! where the flag changes, and the point at which it changes (the first point of the new kind)
//! is the last point of one run and the first of the next, so the drawn curve has no gap; the
//! segment that crosses the change is drawn in the style of the run it leaves.

use super::{Series, Style};

/// A maximal stretch of a branch with one stability.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// Whether every point of the run is stable (drawn solid) or not (dashed).
    pub stable: bool,
    /// The points of the run in data coordinates, its boundary points shared with the neighbours.
    pub points: Vec<(f64, f64)>,
}

/// Splits `(x, y, stable)` points into runs of equal stability; consecutive runs share their
/// boundary point. No points give no runs; a single point gives one run of one point.
pub fn stability_runs(points: impl IntoIterator<Item = (f64, f64, bool)>) -> Vec<Run> {
    let mut runs: Vec<Run> = Vec::new();
    for (x, y, stable) in points {
        match runs.last_mut() {
            Some(run) if run.stable == stable => run.points.push((x, y)),
            Some(run) => {
                // The flag changes here: close the current run on this point and start the
                // next one from it, so the two runs meet.
                run.points.push((x, y));
                runs.push(Run {
                    stable,
                    points: vec![(x, y)],
                });
            }
            None => runs.push(Run {
                stable,
                points: vec![(x, y)],
            }),
        }
    }
    runs
}

/// The series of one branch in palette colour `color`: its stable runs solid, unstable runs
/// dashed, all named `name` (so the legend shows the branch once, by its colour: see
/// [`Series::legend_by_colour`]).
pub fn branch(name: &str, color: usize, points: impl IntoIterator<Item = (f64, f64, bool)>) -> Vec<Series> {
    stability_runs(points)
        .into_iter()
        .map(|run| {
            let style = if run.stable {
                Style::solid(color)
            } else {
                Style::dashed(color)
            };
            Series {
                legend_by_colour: true,
                ..Series::new(name, run.points, style)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_share_boundary_points() {
        let flags = [true, true, false, false, false, true];
        let pts = flags.iter().enumerate().map(|(i, &s)| (i as f64, 10.0 * i as f64, s));
        let runs = stability_runs(pts);
        let xs: Vec<(bool, Vec<f64>)> = runs
            .iter()
            .map(|r| (r.stable, r.points.iter().map(|p| p.0).collect()))
            .collect();
        assert_eq!(
            xs,
            vec![
                (true, vec![0.0, 1.0, 2.0]),
                (false, vec![2.0, 3.0, 4.0, 5.0]),
                (true, vec![5.0])
            ]
        );
        // Every point of the branch is drawn, and each boundary exactly twice.
        let total: usize = runs.iter().map(|r| r.points.len()).sum();
        assert_eq!(total, flags.len() + runs.len() - 1);
    }

    #[test]
    fn constant_and_empty_branches() {
        assert!(stability_runs(std::iter::empty()).is_empty());
        let one = stability_runs([(1.0, 2.0, false)]);
        assert_eq!(
            one,
            vec![Run {
                stable: false,
                points: vec![(1.0, 2.0)]
            }]
        );
        let all = stability_runs((0..4).map(|i| (i as f64, 0.0, true)));
        assert_eq!(all.len(), 1);
        assert_eq!(all[0].points.len(), 4);
    }

    #[test]
    fn alternating_flags_give_two_point_runs() {
        let runs = stability_runs((0..4).map(|i| (i as f64, 0.0, i % 2 == 0)));
        assert_eq!(runs.len(), 4);
        for (k, r) in runs.iter().enumerate().take(3) {
            assert_eq!(r.points, vec![(k as f64, 0.0), (k as f64 + 1.0, 0.0)]);
        }
    }

    #[test]
    fn branch_styles_follow_stability() {
        let s = branch(
            "periodic orbit",
            2,
            [(0.0, 0.0, true), (1.0, 1.0, false), (2.0, 0.0, false)],
        );
        assert_eq!(s.len(), 2);
        assert!(!s[0].style.dashed && s[1].style.dashed);
        assert!(
            s.iter()
                .all(|x| x.name == "periodic orbit" && x.style.color == 2 && x.legend_by_colour)
        );
    }
}

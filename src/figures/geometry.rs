//! The geometry a plot needs before anything is drawn: gaps at non-finite points, clipping of
//! polylines to the axis box (plotters draws outside the plot area otherwise), axis ranges that
//! fit the data, equal aspect, and tick labels.

/// An axis-aligned box `[x0, x1] x [y0, y1]` in data coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Bounds {
    pub x: (f64, f64),
    pub y: (f64, f64),
}

impl Bounds {
    pub fn contains(&self, (x, y): (f64, f64)) -> bool {
        x >= self.x.0 && x <= self.x.1 && y >= self.y.0 && y <= self.y.1
    }
}

/// Splits a polyline at every point with a non-finite coordinate: the maximal runs of finite
/// points, in order (the non-finite points themselves are dropped).
pub fn finite_runs(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    points
        .split(|p| !(p.0.is_finite() && p.1.is_finite()))
        .filter(|run| !run.is_empty())
        .map(<[_]>::to_vec)
        .collect()
}

/// Clips a polyline of finite points to the box `x0..=x1, y0..=y1`: the visible pieces, each
/// with at least two points. Segments that leave the box end on its edge, segments that enter
/// start on it.
pub fn clip_polyline(points: &[(f64, f64)], x: (f64, f64), y: (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let b = Bounds { x, y };
    let mut out = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    let mut flush = |current: &mut Vec<(f64, f64)>| {
        if current.len() >= 2 {
            out.push(std::mem::take(current));
        } else {
            current.clear();
        }
    };
    for w in points.windows(2) {
        match clip_segment(w[0], w[1], &b) {
            None => flush(&mut current),
            Some((a, c, a_moved, c_moved)) => {
                if a_moved || current.is_empty() {
                    flush(&mut current);
                    current.push(a);
                }
                current.push(c);
                if c_moved {
                    flush(&mut current);
                }
            }
        }
    }
    flush(&mut current);
    out
}

/// The visible part `a -> c` of a segment, and whether each end was moved onto the box edge.
type Clipped = ((f64, f64), (f64, f64), bool, bool);

/// Liang-Barsky clipping of the segment p -> q.
fn clip_segment(p: (f64, f64), q: (f64, f64), b: &Bounds) -> Option<Clipped> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let mut t0 = 0.0_f64;
    let mut t1 = 1.0_f64;
    for (den, num) in [
        (-dx, p.0 - b.x.0),
        (dx, b.x.1 - p.0),
        (-dy, p.1 - b.y.0),
        (dy, b.y.1 - p.1),
    ] {
        if den == 0.0 {
            if num < 0.0 {
                return None; // parallel to this edge and outside it
            }
        } else {
            let t = num / den;
            if den < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| (p.0 + t * dx, p.1 + t * dy);
    let a = if t0 > 0.0 { at(t0) } else { p };
    let c = if t1 < 1.0 { at(t1) } else { q };
    Some((a, c, t0 > 0.0, t1 < 1.0))
}

/// Checks a user-given range.
pub(crate) fn check_range(name: &str, r: (f64, f64)) -> Result<(f64, f64), String> {
    if !(r.0.is_finite() && r.1.is_finite()) || r.0 >= r.1 {
        return Err(format!("{name} range {r:?} must be finite with low < high"));
    }
    if !wide_enough(r) {
        return Err(format!(
            "{name} range {r:?} is too narrow to draw (relative width below 1e-9)"
        ));
    }
    Ok(r)
}

/// Wide enough for ticks in f64: relative width of at least 1e-9.
fn wide_enough((lo, hi): (f64, f64)) -> bool {
    hi - lo >= 1e-9 * lo.abs().max(hi.abs()) && hi - lo >= f64::MIN_POSITIVE * 1e6
}

/// A range that holds `lo..=hi` (the extent of the data, `None` for no finite data) with 5 %
/// margin on each side, widened when degenerate.
pub(crate) fn fit_range(extent: Option<(f64, f64)>) -> (f64, f64) {
    let Some((lo, hi)) = extent else { return (0.0, 1.0) };
    let w = hi - lo;
    let (lo, hi) = (lo - 0.05 * w, hi + 0.05 * w);
    if wide_enough((lo, hi)) && (hi - lo).is_finite() {
        return (lo, hi);
    }
    // A single value (or a width lost in rounding): a unit window, or 10 % of the magnitude.
    let c = 0.5 * (lo + hi);
    let half = if c.abs() > 1e-300 { 0.1 * c.abs() } else { 1.0 };
    (c - half, c + half)
}

/// The extent of finite values.
pub(crate) fn extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.filter(|v| v.is_finite()).fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// Widens one of the ranges about its centre so that a unit has the same length in pixels on
/// both axes of a plot area of `pw x ph` pixels.
pub(crate) fn equal_aspect(x: (f64, f64), y: (f64, f64), pw: u32, ph: u32) -> ((f64, f64), (f64, f64)) {
    let (pw, ph) = (f64::from(pw.max(1)), f64::from(ph.max(1)));
    let (sx, sy) = ((x.1 - x.0) / pw, (y.1 - y.0) / ph);
    let widen = |r: (f64, f64), half: f64| {
        let c = 0.5 * (r.0 + r.1);
        (c - half, c + half)
    };
    if sx > sy {
        (x, widen(y, 0.5 * sx * ph))
    } else {
        (widen(x, 0.5 * sy * pw), y)
    }
}

/// How tick values print: fixed decimals chosen from the tick spacing, or scientific notation
/// for very large or very small magnitudes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum TickFormat {
    Fixed(usize),
    Scientific(usize),
}

impl TickFormat {
    /// The format for ticks at `ticks` (as the drawing library places them).
    pub fn for_ticks(ticks: &[f64]) -> Self {
        let step = ticks
            .windows(2)
            .map(|w| (w[1] - w[0]).abs())
            .filter(|d| *d > 0.0)
            .fold(f64::INFINITY, f64::min);
        let mag = ticks.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
        let scientific = mag >= 1e5 || (mag != 0.0 && mag < 1e-3);
        let make = |d| {
            if scientific {
                TickFormat::Scientific(d)
            } else {
                TickFormat::Fixed(d)
            }
        };
        if !step.is_finite() {
            // One tick (or none): a few significant digits.
            return make(2);
        }
        // The fewest decimals that print every tick to within a millionth of the spacing (tick
        // values from the key-point search carry rounding noise such as 3.0000000000000004).
        let exact = |f: TickFormat| {
            ticks
                .iter()
                .all(|&t| f.format(t).parse::<f64>().is_ok_and(|p| (p - t).abs() <= 1e-6 * step))
        };
        (0..12).map(make).find(|&f| exact(f)).unwrap_or(make(12))
    }

    pub fn format(self, v: f64) -> String {
        let s = match self {
            TickFormat::Fixed(d) => format!("{v:.d$}"),
            TickFormat::Scientific(d) => format!("{v:.d$e}"),
        };
        // A tick that rounds to zero prints as "0", never "-0.00".
        if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
            return s[1..].to_string();
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nan_splits_series() {
        let nan = f64::NAN;
        let p = [
            (0.0, 0.0),
            (1.0, 1.0),
            (nan, 2.0),
            (3.0, 3.0),
            (4.0, f64::INFINITY),
            (5.0, 5.0),
            (6.0, 6.0),
        ];
        assert_eq!(
            finite_runs(&p),
            vec![
                vec![(0.0, 0.0), (1.0, 1.0)],
                vec![(3.0, 3.0)],
                vec![(5.0, 5.0), (6.0, 6.0)]
            ]
        );
        assert!(finite_runs(&[(nan, nan)]).is_empty());
    }

    #[test]
    fn clipping_cuts_at_the_edges() {
        // In, out through x = 1, back in through x = 1.
        let p = [(0.0, 0.0), (0.5, 0.0), (2.0, 0.0), (0.5, 0.5), (0.0, 0.5)];
        let c = clip_polyline(&p, (-1.0, 1.0), (-1.0, 1.0));
        assert_eq!(c.len(), 2);
        assert_eq!(c[0], vec![(0.0, 0.0), (0.5, 0.0), (1.0, 0.0)]);
        // (2, 0) -> (0.5, 0.5) crosses x = 1 at t = 2/3, y = 1/3.
        assert_eq!(c[1][0].0, 1.0);
        assert!((c[1][0].1 - 1.0 / 3.0).abs() < 1e-15);
        assert_eq!(c[1][1..], [(0.5, 0.5), (0.0, 0.5)]);
        // Entirely outside; a segment crossing the box with both ends outside.
        assert!(clip_polyline(&[(2.0, 2.0), (3.0, 3.0)], (0.0, 1.0), (0.0, 1.0)).is_empty());
        assert_eq!(
            clip_polyline(&[(-1.0, 0.5), (2.0, 0.5)], (0.0, 1.0), (0.0, 1.0)),
            vec![vec![(0.0, 0.5), (1.0, 0.5)]]
        );
    }

    #[test]
    fn ranges_fit_and_widen() {
        assert_eq!(fit_range(None), (0.0, 1.0));
        assert_eq!(fit_range(Some((0.0, 10.0))), (-0.5, 10.5));
        assert_eq!(fit_range(Some((0.0, 0.0))), (-1.0, 1.0));
        let (lo, hi) = fit_range(Some((5.0, 5.0)));
        assert!((lo - 4.5).abs() < 1e-12 && (hi - 5.5).abs() < 1e-12);
        assert!(check_range("x", (1.0, 1.0)).is_err());
        assert!(check_range("x", (f64::NAN, 1.0)).is_err());
        assert!(check_range("x", (1.0, 1.0 + 1e-15)).is_err());
        let (x, y) = equal_aspect((0.0, 2.0), (0.0, 1.0), 400, 400);
        assert_eq!(x, (0.0, 2.0));
        assert_eq!(y, (-0.5, 1.5));
    }

    #[test]
    fn tick_labels() {
        assert_eq!(TickFormat::for_ticks(&[0.0, 0.5, 1.0]), TickFormat::Fixed(1));
        assert_eq!(TickFormat::for_ticks(&[0.0, 2.0, 4.0]), TickFormat::Fixed(0));
        assert_eq!(TickFormat::for_ticks(&[0.1, 0.12, 0.14]), TickFormat::Fixed(2));
        assert_eq!(
            TickFormat::for_ticks(&[-4.0, -3.0000000000000004, -2.0]),
            TickFormat::Fixed(0)
        );
        assert_eq!(TickFormat::for_ticks(&[0.0, 0.25, 0.5]), TickFormat::Fixed(2));
        assert_eq!(TickFormat::Fixed(2).format(-0.0001), "0.00");
        assert_eq!(TickFormat::Fixed(1).format(-0.5), "-0.5");
        let f = TickFormat::for_ticks(&[1e6, 2e6, 3e6]);
        assert_eq!(f.format(2e6), "2e6");
        let f = TickFormat::for_ticks(&[1.0e-4, 1.5e-4]);
        assert_eq!(f.format(1.5e-4), "1.5e-4");
    }
}

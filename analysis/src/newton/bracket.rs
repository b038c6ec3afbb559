//! A scalar root in a sign-change bracket, by the Illinois variant of regula falsi.
//!
//! Given `phi(a)` and `phi(b)` of opposite signs, the secant through the bracket ends gives the
//! next point, which replaces the end of the same sign; when the same end is kept twice in a row
//! its stored value is halved (Illinois), which restores superlinear convergence (order about
//! 1.44) where plain regula falsi stalls on a convex function. A trial point falling outside the
//! open bracket (rounding) is replaced by the midpoint, so the bracket always shrinks.
//!
//! `phi` may fail (`Err`) at a trial point: the search then stops with the best bracket so far;
//! the caller decides what a failed evaluation means (in continuation: a corrector failure).

/// Where the search ended.
#[derive(Clone, Debug, PartialEq)]
pub struct BracketRoot<T> {
    /// The best abscissa found (smallest `|phi|` among the evaluated points).
    pub s: f64,
    /// `phi(s)`, the residual at the returned abscissa.
    pub value: f64,
    /// What `phi` returned with its value at `s` (the caller's payload, e.g. a corrected point).
    pub payload: Option<T>,
    /// The final bracket.
    pub bracket: (f64, f64),
    /// Calls of `phi` made (at most `max_evaluations`).
    pub evaluations: usize,
    /// True when the tolerance was met (or an exact zero hit); false when the iteration limit
    /// was reached or an evaluation failed.
    pub converged: bool,
    /// The message of a failed evaluation, if that ended the search.
    pub failure: Option<String>,
}

/// Find `s` in `(a, b)` with `phi(s) = 0`, given `fa = phi(a)`, `fb = phi(b)` of opposite signs
/// (or one of them zero). Stops when two successive trial points or the bracket ends are within
/// `tol`, or `phi` is exactly zero, or after `max_evaluations`.
pub fn illinois<T, E: std::fmt::Display>(
    mut phi: impl FnMut(f64) -> Result<(f64, T), E>,
    a: f64,
    fa: f64,
    b: f64,
    fb: f64,
    tol: f64,
    max_evaluations: usize,
) -> BracketRoot<T> {
    let (mut a, mut fa, mut b, mut fb) = (a, fa, b, fb);
    let mut best: BracketRoot<T> = BracketRoot {
        s: if fa.abs() <= fb.abs() { a } else { b },
        value: if fa.abs() <= fb.abs() { fa } else { fb },
        payload: None,
        bracket: (a, b),
        evaluations: 0,
        converged: false,
        failure: None,
    };
    if fa == 0.0 || fb == 0.0 || !(fa.is_finite() && fb.is_finite()) || fa.signum() == fb.signum() {
        best.converged = fa == 0.0 || fb == 0.0;
        return best;
    }
    // +1 when the last update replaced `a`, -1 when it replaced `b`.
    let mut side = 0;
    let mut last_s = f64::NAN;
    for k in 0..max_evaluations {
        let mut s = (a * fb - b * fa) / (fb - fa);
        if !(s > a.min(b) && s < a.max(b)) {
            s = 0.5 * (a + b);
        }
        let (fs, payload) = match phi(s) {
            Ok(v) => v,
            Err(e) => {
                best.failure = Some(e.to_string());
                best.evaluations = k + 1;
                best.bracket = (a, b);
                return best;
            }
        };
        best.evaluations = k + 1;
        if !fs.is_finite() {
            best.failure = Some(format!("test function not finite at s = {s:e}"));
            best.bracket = (a, b);
            return best;
        }
        if best.payload.is_none() || fs.abs() <= best.value.abs() {
            best.s = s;
            best.value = fs;
            best.payload = Some(payload);
        }
        if fs == 0.0 {
            best.converged = true;
            best.bracket = (s, s);
            return best;
        }
        if fs.signum() == fb.signum() {
            b = s;
            fb = fs;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = s;
            fa = fs;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
        if (b - a).abs() <= tol || (s - last_s).abs() <= tol {
            best.converged = true;
            best.bracket = (a, b);
            return best;
        }
        last_s = s;
    }
    best.bracket = (a, b);
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_cubic_root() {
        let r = illinois(
            |s| Ok::<_, String>((s * s * s - 2.0, ())),
            0.0,
            -2.0,
            2.0,
            6.0,
            1e-14,
            100,
        );
        assert!(r.converged);
        assert!((r.s - 2f64.cbrt()).abs() < 1e-13, "{}", r.s);
        assert!(r.evaluations < 20, "{}", r.evaluations);
    }
}

//! Progress of long work, on stderr: one line redrawn in place,
//!
//! ```text
//! basin: 120/400 points (30 %), 2 failed, 12.0 s elapsed, about 28.0 s left
//! ```
//!
//! drawn only when stderr is a terminal and the user did not ask for quiet, never on stdout (so
//! never into JSON or a shard), and cleared when the work ends. The time left assumes that the
//! points to come cost what the done ones did on average: `elapsed * (total - done) / done`.
//!
//! A [`Progress`] is shared by reference between the worker threads of a sweep (it is `Sync`):
//! the counts are atomics, and a redraw is claimed by one thread at a time with a
//! compare-and-swap on the time of the last one, at most every [`REDRAW`], so that a sweep of
//! many cheap points does not spend its time writing to the terminal. A continuation (points
//! along a branch, of unknown number) reports through the same handle: [`Progress::tick`] per
//! point, [`Progress::note_special`] per special point located, from the continuation driver's
//! [`Observer`] ([`observed`]).

use sleigh_analysis::continuation::{Observer, RunEvent};
use std::io::{IsTerminal, Write};
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// The shortest time between two redraws: a few per second, as the eye follows them.
pub const REDRAW: Duration = Duration::from_millis(250);

/// No draw yet, in [`Progress`]'s `last` field.
const NEVER: u64 = u64::MAX;

/// What a progress line shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Counts {
    /// Points done, failed ones included.
    pub done: usize,
    /// Points to do in all, when known.
    pub total: Option<usize>,
    /// Points that failed.
    pub failed: usize,
    /// Special points located (bifurcations on a branch).
    pub special: usize,
}

/// The progress of one piece of long work: counts, and a line drawn on a terminal.
pub struct Progress {
    label: String,
    total: Option<usize>,
    done: AtomicUsize,
    failed: AtomicUsize,
    special: AtomicUsize,
    started: Instant,
    interval: Duration,
    /// Nanoseconds after `started` of the last draw, or [`NEVER`].
    last: AtomicU64,
    /// Where the line is drawn; `None`: counted, not drawn.
    out: Option<Mutex<Box<dyn Write + Send>>>,
}

impl Progress {
    /// Progress drawn on stderr when it is a terminal and `quiet` is off; otherwise only
    /// counted.
    pub fn stderr(label: &str, total: Option<usize>, quiet: bool) -> Self {
        let out: Option<Box<dyn Write + Send>> = if !quiet && std::io::stderr().is_terminal() {
            Some(Box::new(std::io::stderr()))
        } else {
            None
        };
        Progress::new(label, total, out, REDRAW)
    }

    /// Progress drawn to `out`, redrawn at most every `interval` (for a log window of one's
    /// own, or a test).
    pub fn to_writer(label: &str, total: Option<usize>, out: impl Write + Send + 'static, interval: Duration) -> Self {
        Progress::new(label, total, Some(Box::new(out)), interval)
    }

    fn new(label: &str, total: Option<usize>, out: Option<Box<dyn Write + Send>>, interval: Duration) -> Self {
        Progress {
            label: label.to_string(),
            total,
            done: AtomicUsize::new(0),
            failed: AtomicUsize::new(0),
            special: AtomicUsize::new(0),
            started: Instant::now(),
            interval,
            last: AtomicU64::new(NEVER),
            out: out.map(Mutex::new),
        }
    }

    /// One point done.
    pub fn tick(&self) {
        self.done.fetch_add(1, Ordering::Relaxed);
        self.redraw();
    }

    /// One point done, and it failed.
    pub fn tick_failed(&self) {
        self.failed.fetch_add(1, Ordering::Relaxed);
        self.tick();
    }

    /// A special point located.
    pub fn note_special(&self) {
        self.special.fetch_add(1, Ordering::Relaxed);
        self.redraw();
    }

    /// The counts so far.
    pub fn counts(&self) -> Counts {
        Counts {
            done: self.done.load(Ordering::Relaxed),
            total: self.total,
            failed: self.failed.load(Ordering::Relaxed),
            special: self.special.load(Ordering::Relaxed),
        }
    }

    fn redraw(&self) {
        let Some(out) = &self.out else { return };
        let now = u64::try_from(self.started.elapsed().as_nanos()).unwrap_or(NEVER - 1);
        let last = self.last.load(Ordering::Relaxed);
        let interval = u64::try_from(self.interval.as_nanos()).unwrap_or(u64::MAX);
        if last != NEVER && now.saturating_sub(last) < interval {
            return;
        }
        // Another thread that claimed this redraw draws it.
        if self
            .last
            .compare_exchange(last, now, Ordering::Relaxed, Ordering::Relaxed)
            .is_err()
        {
            return;
        }
        let mut out = out.lock().unwrap_or_else(|e| e.into_inner());
        // Read under the lock, so that successive lines never count backwards.
        let text = line(&self.label, self.counts(), self.started.elapsed());
        // A closed or failing stderr costs the progress line, never the work.
        let _ = write!(out, "\r{text}\x1b[K").and_then(|()| out.flush());
    }
}

impl Drop for Progress {
    /// Clears the line, so that what follows on stderr starts on a clean one.
    fn drop(&mut self) {
        if let Some(out) = &self.out
            && self.last.load(Ordering::Relaxed) != NEVER
        {
            let mut out = out.lock().unwrap_or_else(|e| e.into_inner());
            let _ = write!(out, "\r\x1b[K").and_then(|()| out.flush());
        }
    }
}

/// `work` given a continuation [`Observer`] that draws the progress of its runs on stderr,
/// labelled `label` (points and special points so far; when stderr is a terminal and not
/// `quiet`), the line cleared once `work` has returned and dropped its options.
pub fn observed<T>(label: &str, quiet: bool, work: impl FnOnce(Observer) -> T) -> T {
    let progress = Arc::new(Progress::stderr(label, None, quiet));
    let drawn = Arc::clone(&progress);
    work(Observer::new(move |event| match event {
        RunEvent::Point => drawn.tick(),
        RunEvent::Special => drawn.note_special(),
    }))
}

/// The text of a progress line: the label, the points done (of the total, with the percentage),
/// the failures and special points when there are any, the time elapsed and, with a total and
/// at least one point done, the estimate of the time left.
pub fn line(label: &str, c: Counts, elapsed: Duration) -> String {
    let mut s = format!("{label}: ");
    match c.total {
        Some(total) if total > 0 => {
            let percent = c.done.saturating_mul(100) / total;
            s += &format!("{}/{total} points ({percent} %)", c.done);
        }
        Some(total) => s += &format!("{}/{total} points", c.done),
        None => s += &format!("{} points", c.done),
    }
    if c.failed > 0 {
        s += &format!(", {} failed", c.failed);
    }
    if c.special > 0 {
        let plural = if c.special == 1 { "" } else { "s" };
        s += &format!(", {} special point{plural}", c.special);
    }
    s += &format!(", {} elapsed", duration(elapsed));
    if let Some(total) = c.total
        && c.done > 0
        && c.done < total
    {
        let left = elapsed.mul_f64((total - c.done) as f64 / c.done as f64);
        s += &format!(", about {} left", duration(left));
    }
    s
}

/// A duration as a person reads it: `4.2 s`, `3 min 05 s`, `2 h 03 min`.
pub fn duration(d: Duration) -> String {
    let secs = d.as_secs_f64();
    if secs < 60.0 {
        return format!("{secs:.1} s");
    }
    let whole = d.as_secs();
    if whole < 3600 {
        format!("{} min {:02} s", whole / 60, whole % 60)
    } else {
        format!("{} h {:02} min", whole / 3600, whole % 3600 / 60)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    /// A writer whose bytes the test can read while the progress owns it.
    #[derive(Clone, Default)]
    struct Shared(Arc<Mutex<Vec<u8>>>);

    impl Write for Shared {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            self.0.lock().unwrap().extend_from_slice(buf);
            Ok(buf.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    impl Shared {
        fn text(&self) -> String {
            String::from_utf8(self.0.lock().unwrap().clone()).unwrap()
        }
    }

    fn counts(done: usize, total: Option<usize>, failed: usize, special: usize) -> Counts {
        Counts {
            done,
            total,
            failed,
            special,
        }
    }

    #[test]
    fn a_line_shows_the_share_done_and_the_time_left_at_the_mean_rate() {
        // 120 points in 12 s: 0.1 s each, so the 280 left take 28 s.
        let l = line("basin", counts(120, Some(400), 2, 0), Duration::from_secs(12));
        assert_eq!(
            l,
            "basin: 120/400 points (30 %), 2 failed, 12.0 s elapsed, about 28.0 s left"
        );
        // Nothing done yet: no rate, so no estimate; nothing failed: not mentioned.
        let l = line("basin", counts(0, Some(400), 0, 0), Duration::from_millis(300));
        assert_eq!(l, "basin: 0/400 points (0 %), 0.3 s elapsed");
        // All done: nothing left to estimate.
        let l = line("basin", counts(400, Some(400), 0, 0), Duration::from_secs(40));
        assert_eq!(l, "basin: 400/400 points (100 %), 40.0 s elapsed");
    }

    #[test]
    fn a_line_without_a_total_counts_points_and_special_points() {
        let l = line("continue-orbit", counts(57, None, 0, 2), Duration::from_secs(3));
        assert_eq!(l, "continue-orbit: 57 points, 2 special points, 3.0 s elapsed");
        let l = line("continue-orbit", counts(5, None, 0, 1), Duration::from_secs(3));
        assert!(l.contains(", 1 special point,"), "{l}");
        // An empty task of a sharded sweep has nothing to divide by.
        assert_eq!(
            line("basin", counts(0, Some(0), 0, 0), Duration::ZERO),
            "basin: 0/0 points, 0.0 s elapsed"
        );
    }

    #[test]
    fn durations_read_in_the_unit_that_suits_them() {
        assert_eq!(duration(Duration::from_millis(4249)), "4.2 s");
        assert_eq!(duration(Duration::from_secs(185)), "3 min 05 s");
        assert_eq!(duration(Duration::from_secs(2 * 3600 + 3 * 60 + 59)), "2 h 03 min");
    }

    /// Drawn lines between carriage returns, without the erase-to-end-of-line code.
    fn drawn(text: &str) -> Vec<&str> {
        text.split('\r')
            .map(|s| s.trim_end_matches("\x1b[K"))
            .filter(|s| !s.is_empty())
            .collect()
    }

    #[test]
    fn ticks_from_many_threads_are_all_counted_and_the_lines_never_count_backwards() {
        let sink = Shared::default();
        let (threads, per_thread) = (4, 250);
        let total = threads * per_thread;
        {
            let p = Progress::to_writer("sweep", Some(total), sink.clone(), Duration::ZERO);
            std::thread::scope(|s| {
                for _ in 0..threads {
                    s.spawn(|| {
                        for k in 0..per_thread {
                            if k % 10 == 0 { p.tick_failed() } else { p.tick() }
                        }
                    });
                }
            });
            assert_eq!(p.counts(), counts(total, Some(total), total / 10, 0));
        }
        let text = sink.text();
        assert!(text.ends_with("\r\x1b[K"), "the line is cleared at the end");
        let mut previous = 0;
        let lines = drawn(&text);
        assert!(!lines.is_empty());
        for l in lines {
            let done: usize = l["sweep: ".len()..].split('/').next().unwrap().parse().unwrap();
            assert!(done >= previous && done <= total, "{l} after {previous}");
            previous = done;
        }
    }

    #[test]
    fn redraws_are_at_most_one_per_interval() {
        let sink = Shared::default();
        {
            let p = Progress::to_writer("sweep", Some(1000), sink.clone(), Duration::from_secs(3600));
            for _ in 0..1000 {
                p.tick();
            }
        }
        // The first tick draws; the next redraw would be an hour later.
        let text = sink.text();
        let lines = drawn(&text);
        assert_eq!(lines.len(), 1, "{lines:?}");
        assert!(lines[0].starts_with("sweep: 1/1000 points (0 %), "), "{lines:?}");
    }

    #[test]
    fn quiet_progress_counts_without_drawing() {
        // Quiet: never drawn, whatever stderr is.
        let p = Progress::stderr("sweep", None, true);
        assert!(p.out.is_none());
        p.tick();
        p.tick_failed();
        p.note_special();
        assert_eq!(p.counts(), counts(2, None, 1, 1));
    }
}

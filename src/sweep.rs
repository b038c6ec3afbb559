//! Sharded sweeps: embarrassingly parallel grids (basin maps, parameter grids) computed on all
//! cores of one machine, or split across machines as a job array with no scheduler of our own.
//!
//! A [`Sweep`] is an identity (a one-line description of what is computed and with which
//! settings), a [`Grid`] of points and the names of the result columns. Task `I` of `N`
//! ([`Task`]) computes the contiguous share [`shard`]`(n_points, I, N)` of the points with
//! [`run_parallel`] (order preserved, so the result does not depend on the number of threads)
//! and writes one shard file. [`merge`] checks that the shards belong to the same sweep (same
//! identity, grid hash, point count, task count and columns), that no task is missing or
//! repeated and that each holds exactly its rows, and concatenates them in task order. Under a
//! Slurm array that is `--task-id $SLURM_ARRAY_TASK_ID --tasks $SLURM_ARRAY_TASK_COUNT` (with
//! `--array=0-(N-1)`); with GNU parallel, `parallel cmd --task-id {} --tasks N ::: $(seq 0 N-1)`;
//! then `sleigh merge shard-*.csv -o all.csv`.
//!
//! The shard format is CSV after a few `#` header lines:
//!
//! ```text
//! # sleigh sweep shard v1
//! # sweep: basin map of two_link_sleigh, rtol 1e-10
//! # grid: 5f0c2d7b9a41e3c8, 400 points
//! # task: 2 of 7
//! # rows: 115..172
//! index,x,y,attractor
//! 115,0.25,-1.0,2
//! ```
//!
//! Floats are written with `{:?}` (the shortest text that reads back to the same f64), so a
//! sweep's text is byte-stable. The merge of all shards is itself the shard "task 0 of 1" and
//! is byte-identical to the sweep run unsharded.

use std::fmt::{self, Write as _};
use std::num::NonZeroUsize;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

const MAGIC: &str = "# sleigh sweep shard v1";

/// Why a sweep, a shard or a merge failed. The messages name the file and what to do.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SweepError {
    /// A grid, task or column specification is wrong.
    Invalid(String),
    /// A shard file is not one, or is truncated.
    Format {
        /// The file, as the caller named it.
        file: String,
        /// What is wrong, and where in the file.
        message: String,
    },
    /// The shards given to a merge do not make up one sweep.
    Mismatch(String),
    /// A file could not be read or written.
    Io {
        /// The file that could not be read or written.
        path: PathBuf,
        /// The system's error.
        message: String,
    },
    /// The point function panicked in a worker thread.
    Worker(String),
}

impl fmt::Display for SweepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SweepError::Invalid(m) | SweepError::Mismatch(m) => f.write_str(m),
            SweepError::Format { file, message } => write!(f, "{file}: {message}"),
            SweepError::Io { path, message } => write!(f, "{}: {message}", path.display()),
            SweepError::Worker(m) => write!(f, "a sweep worker failed: {m}"),
        }
    }
}

impl std::error::Error for SweepError {}

/// One named axis of a product grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// The axis name, which becomes a CSV column.
    pub name: String,
    /// The axis values, in order (finite, checked by [`Grid::product`]).
    pub values: Vec<f64>,
}

impl Axis {
    /// An axis named `name` with the given values.
    pub fn new(name: impl Into<String>, values: Vec<f64>) -> Self {
        Axis {
            name: name.into(),
            values,
        }
    }

    /// `n` evenly spaced values from `lo` to `hi` inclusive (`lo` alone when `n` is 1). The
    /// values are computed as `lo + (hi - lo) * k / (n - 1)`, so they are the same on every
    /// machine.
    pub fn linspace(name: impl Into<String>, lo: f64, hi: f64, n: usize) -> Self {
        let values = match n {
            0 => Vec::new(),
            1 => vec![lo],
            _ => (0..n)
                .map(|k| {
                    if k + 1 == n {
                        hi
                    } else {
                        lo + (hi - lo) * k as f64 / (n - 1) as f64
                    }
                })
                .collect(),
        };
        Axis::new(name, values)
    }
}

/// The points of a sweep: a list of points in named coordinates, or the product of axes. A
/// product grid is never materialised: its points are computed from their index, so a task's
/// memory follows its share of the sweep, not the size of the whole grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    axes: Vec<String>,
    points: Points,
}

#[derive(Clone, Debug, PartialEq)]
enum Points {
    Listed(Vec<Vec<f64>>),
    /// The values of each axis, and the number of points (their product).
    Product(Vec<Vec<f64>>, usize),
}

impl Grid {
    /// A grid from explicit points, each with one coordinate per axis name. Coordinates must
    /// be finite (a NaN in a grid is always a mistake upstream).
    pub fn from_points(axes: Vec<String>, points: Vec<Vec<f64>>) -> Result<Self, SweepError> {
        check_names("axis", &axes)?;
        for (i, p) in points.iter().enumerate() {
            if p.len() != axes.len() {
                return Err(SweepError::Invalid(format!(
                    "grid point {i} has {} coordinates for {} axes",
                    p.len(),
                    axes.len()
                )));
            }
            if let Some((k, v)) = p.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(SweepError::Invalid(format!(
                    "grid point {i} has a non-finite coordinate {v:?} on axis {:?}",
                    axes[k]
                )));
            }
        }
        Ok(Grid {
            axes,
            points: Points::Listed(points),
        })
    }

    /// The product of the axes in row-major order: the last axis varies fastest.
    pub fn product(axes: Vec<Axis>) -> Result<Self, SweepError> {
        let names: Vec<String> = axes.iter().map(|a| a.name.clone()).collect();
        check_names("axis", &names)?;
        for a in &axes {
            if let Some((k, v)) = a.values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(SweepError::Invalid(format!(
                    "value {k} of axis {:?} is not finite ({v:?})",
                    a.name
                )));
            }
        }
        let len = if axes.is_empty() {
            0
        } else {
            axes.iter()
                .try_fold(1usize, |n, a| n.checked_mul(a.values.len()))
                .ok_or_else(|| {
                    SweepError::Invalid(format!(
                        "the grid of {} has more points than can be counted",
                        axes.iter()
                            .map(|a| a.values.len().to_string())
                            .collect::<Vec<_>>()
                            .join(" x ")
                    ))
                })?
        };
        Ok(Grid {
            axes: names,
            points: Points::Product(axes.into_iter().map(|a| a.values).collect(), len),
        })
    }

    /// The axis names, one coordinate per name in every point.
    pub fn axes(&self) -> &[String] {
        &self.axes
    }

    /// The coordinates of point `i` (`i < len()`).
    pub fn point(&self, i: usize) -> Vec<f64> {
        match &self.points {
            Points::Listed(points) => points[i].clone(),
            Points::Product(values, _) => {
                let mut p = vec![0.0; values.len()];
                let mut rest = i;
                for (slot, axis) in p.iter_mut().zip(values).rev() {
                    *slot = axis[rest % axis.len()];
                    rest /= axis.len();
                }
                p
            }
        }
    }

    /// Every point in order.
    pub fn iter(&self) -> impl Iterator<Item = Vec<f64>> + '_ {
        (0..self.len()).map(|i| self.point(i))
    }

    /// The number of points (the product of the axis lengths for a product grid).
    pub fn len(&self) -> usize {
        match &self.points {
            Points::Listed(points) => points.len(),
            Points::Product(_, len) => *len,
        }
    }

    /// Whether the grid has no points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// A 64-bit FNV-1a hash of the axis names and the exact bits of every coordinate, as 16 hex
    /// digits: equal on every machine for the same grid, different for a shifted one.
    pub fn hash(&self) -> String {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut eat = |bytes: &[u8]| {
            for &b in bytes {
                h ^= u64::from(b);
                h = h.wrapping_mul(0x0100_0000_01b3);
            }
        };
        eat(&(self.axes.len() as u64).to_le_bytes());
        for a in &self.axes {
            eat(a.as_bytes());
            eat(&[0]);
        }
        eat(&(self.len() as u64).to_le_bytes());
        for p in self.iter() {
            for v in p {
                eat(&v.to_bits().to_le_bytes());
            }
        }
        format!("{h:016x}")
    }
}

/// Task `id` of `count` (numbered from 0).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Task {
    /// This task's number, `0..count`.
    pub id: usize,
    /// The number of tasks the sweep is split into (at least 1).
    pub count: usize,
}

impl Task {
    /// Task `id` of `count`; an error unless `count >= 1` and `id < count`.
    pub fn new(id: usize, count: usize) -> Result<Self, SweepError> {
        if count == 0 {
            return Err(SweepError::Invalid("the number of tasks must be at least 1".into()));
        }
        if id >= count {
            return Err(SweepError::Invalid(format!(
                "task id {id} is out of range for {count} tasks (ids run from 0 to {})",
                count - 1
            )));
        }
        Ok(Task { id, count })
    }

    /// The whole sweep as one task.
    pub fn whole() -> Self {
        Task { id: 0, count: 1 }
    }
}

/// The points of task `task_id` of `tasks`: contiguous, balanced (sizes differ by at most one,
/// the larger shares first) and a function of its arguments alone.
pub fn shard(n_points: usize, task_id: usize, tasks: usize) -> Result<Range<usize>, SweepError> {
    let t = Task::new(task_id, tasks)?;
    let (q, r) = (n_points / t.count, n_points % t.count);
    let start = t.id * q + t.id.min(r);
    let len = q + usize::from(t.id < r);
    Ok(start..start + len)
}

/// The number of threads to use: all the machine offers (1 if it cannot tell).
pub fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, NonZeroUsize::get)
}

/// Applies `f` to every point on `threads` threads (0: [`default_threads`]) and returns the
/// results in the order of the points. Threads take small chunks of indices from a shared
/// counter, so uneven costs (a slow basin point) balance out; since each result lands at its
/// point's index, the output does not depend on the thread count. A panic in `f` is reported
/// as [`SweepError::Worker`] after all threads stop.
pub fn run_parallel<P, T, F>(points: &[P], threads: usize, f: F) -> Result<Vec<T>, SweepError>
where
    P: Sync,
    T: Send,
    F: Fn(&P) -> T + Sync,
{
    let n = points.len();
    let threads = if threads == 0 { default_threads() } else { threads }.min(n.max(1));
    if threads <= 1 {
        return Ok(points.iter().map(&f).collect());
    }
    let chunk = (n / (threads * 16)).max(1);
    let next = AtomicUsize::new(0);
    let slots: Mutex<Vec<Option<T>>> = Mutex::new((0..n).map(|_| None).collect());
    let panicked = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    loop {
                        let start = next.fetch_add(chunk, Ordering::Relaxed);
                        if start >= n {
                            break;
                        }
                        let end = (start + chunk).min(n);
                        let done: Vec<T> = points[start..end].iter().map(&f).collect();
                        // A poisoned lock only means another worker panicked; its slots stay
                        // empty and the panic is reported below, so keep filling ours.
                        let mut slots = slots.lock().unwrap_or_else(|e| e.into_inner());
                        for (slot, r) in slots[start..end].iter_mut().zip(done) {
                            *slot = Some(r);
                        }
                    }
                })
            })
            .collect();
        // Joining every handle here keeps a worker's panic from propagating out of the scope.
        handles
            .into_iter()
            .filter_map(|h| h.join().err())
            .map(|e| panic_message(&*e))
            .next()
    });
    if let Some(message) = panicked {
        return Err(SweepError::Worker(message));
    }
    let slots = slots.into_inner().unwrap_or_else(|e| e.into_inner());
    let out: Vec<T> = slots.into_iter().flatten().collect();
    if out.len() != n {
        return Err(SweepError::Worker(format!(
            "{} of {n} points have no result",
            n - out.len()
        )));
    }
    Ok(out)
}

fn panic_message(e: &(dyn std::any::Any + Send)) -> String {
    e.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| e.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a point panicked".to_string())
}

/// One value of a result row.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    /// Written with `{:?}`: shortest round-trip text ("0.1", "1e-7", "NaN", "inf").
    Float(f64),
    /// An integer, written in decimal.
    Int(i64),
    /// A plain word: no comma, quote or line break (checked when written).
    Text(String),
}

impl From<f64> for Cell {
    fn from(v: f64) -> Self {
        Cell::Float(v)
    }
}

impl From<i64> for Cell {
    fn from(v: i64) -> Self {
        Cell::Int(v)
    }
}

impl From<usize> for Cell {
    fn from(v: usize) -> Self {
        // Indices and counts of a sweep are far below i64::MAX; saturate rather than wrap.
        Cell::Int(i64::try_from(v).unwrap_or(i64::MAX))
    }
}

impl From<bool> for Cell {
    fn from(v: bool) -> Self {
        Cell::Int(i64::from(v))
    }
}

impl From<&str> for Cell {
    fn from(v: &str) -> Self {
        Cell::Text(v.to_string())
    }
}

impl From<String> for Cell {
    fn from(v: String) -> Self {
        Cell::Text(v)
    }
}

fn write_cell(out: &mut String, c: &Cell) -> Result<(), SweepError> {
    match c {
        Cell::Float(v) => write!(out, "{v:?}"),
        Cell::Int(v) => write!(out, "{v}"),
        Cell::Text(s) => {
            check_word("text value", s)?;
            out.write_str(s)
        }
    }
    .map_err(|e| SweepError::Invalid(e.to_string()))
}

fn check_word(what: &str, s: &str) -> Result<(), SweepError> {
    if s.contains([',', '"', '\n', '\r']) {
        return Err(SweepError::Invalid(format!(
            "{what} {s:?} must not contain a comma, a quote or a line break"
        )));
    }
    Ok(())
}

fn check_names(what: &str, names: &[String]) -> Result<(), SweepError> {
    for (i, n) in names.iter().enumerate() {
        if n.is_empty() {
            return Err(SweepError::Invalid(format!("{what} name {i} is empty")));
        }
        check_word(&format!("{what} name"), n)?;
        if names[..i].contains(n) || n == "index" {
            return Err(SweepError::Invalid(format!(
                "{what} name {n:?} is repeated or reserved"
            )));
        }
    }
    Ok(())
}

/// The header of a shard file: which sweep, which grid, which task, which rows, which columns.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Header {
    /// One line saying what is computed and with which settings.
    pub sweep: String,
    /// [`Grid::hash`].
    pub grid_hash: String,
    /// The number of points of the whole grid.
    pub n_points: usize,
    /// Which task of how many wrote the shard.
    pub task: Task,
    /// The rows of this task: [`shard`]`(n_points, task.id, task.count)`.
    pub rows: Range<usize>,
    /// The CSV columns: `index`, the grid's axes, the result columns.
    pub columns: Vec<String>,
}

impl Header {
    fn write(&self, out: &mut String) {
        // Writing to a String cannot fail.
        let _ = writeln!(out, "{MAGIC}");
        let _ = writeln!(out, "# sweep: {}", self.sweep);
        let _ = writeln!(out, "# grid: {}, {} points", self.grid_hash, self.n_points);
        let _ = writeln!(out, "# task: {} of {}", self.task.id, self.task.count);
        let _ = writeln!(out, "# rows: {}..{}", self.rows.start, self.rows.end);
        let _ = writeln!(out, "{}", self.columns.join(","));
    }
}

/// A sweep: what is computed (`identity`), on which points, and the names of the results.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// One line that differs between sweeps whose shards must not be merged (the analysis, the
    /// model, its parameters, tolerances).
    pub identity: String,
    /// The points computed.
    pub grid: Grid,
    /// The names of the result columns, after `index` and the axes.
    pub columns: Vec<String>,
}

impl Sweep {
    /// `identity` is one line that differs between sweeps whose shards must not be merged:
    /// the analysis, the model, its parameters, tolerances.
    pub fn new(identity: impl Into<String>, grid: Grid, columns: Vec<String>) -> Result<Self, SweepError> {
        let identity = identity.into();
        if identity.contains(['\n', '\r']) || identity.trim().is_empty() || identity.trim() != identity {
            return Err(SweepError::Invalid(format!(
                "sweep identity {identity:?} must be one non-empty line without surrounding spaces"
            )));
        }
        let mut all = grid.axes().to_vec();
        all.extend(columns.iter().cloned());
        check_names("column", &all)?;
        Ok(Sweep {
            identity,
            grid,
            columns,
        })
    }

    /// The header of `task`'s shard.
    pub fn header(&self, task: Task) -> Result<Header, SweepError> {
        let rows = shard(self.grid.len(), task.id, task.count)?;
        let mut columns = vec!["index".to_string()];
        columns.extend(self.grid.axes().iter().cloned());
        columns.extend(self.columns.iter().cloned());
        Ok(Header {
            sweep: self.identity.clone(),
            grid_hash: self.grid.hash(),
            n_points: self.grid.len(),
            task,
            rows,
            columns,
        })
    }

    /// Computes `task`'s share of the grid on `threads` threads (0: all cores) and returns the
    /// shard file's text. `f` gets a point's coordinates and returns one cell per result column.
    pub fn run<F>(&self, task: Task, threads: usize, f: F) -> Result<String, SweepError>
    where
        F: Fn(&[f64]) -> Vec<Cell> + Sync,
    {
        let header = self.header(task)?;
        let indices: Vec<usize> = header.rows.clone().collect();
        let results = run_parallel(&indices, threads, |&i| f(&self.grid.point(i)))?;
        format_shard(&header, &self.grid, &results)
    }

    /// [`Sweep::run`], written to `path`.
    pub fn run_to_file<F>(&self, path: &Path, task: Task, threads: usize, f: F) -> Result<(), SweepError>
    where
        F: Fn(&[f64]) -> Vec<Cell> + Sync,
    {
        write_file(path, &self.run(task, threads, f)?)
    }
}

/// The text of a shard: the header, then for each row of `header.rows` its index, the grid
/// point and its results.
pub fn format_shard(header: &Header, grid: &Grid, results: &[Vec<Cell>]) -> Result<String, SweepError> {
    if results.len() != header.rows.len() || header.rows.end > grid.len() {
        return Err(SweepError::Invalid(format!(
            "task {} of {} covers rows {}..{} but {} results were given",
            header.task.id,
            header.task.count,
            header.rows.start,
            header.rows.end,
            results.len()
        )));
    }
    let Some(n_results) = header.columns.len().checked_sub(1 + grid.axes().len()) else {
        return Err(SweepError::Invalid(format!(
            "the header's columns {} do not hold the index and the grid's {} axes",
            header.columns.join(","),
            grid.axes().len()
        )));
    };
    let mut out = String::new();
    header.write(&mut out);
    for (i, row) in header.rows.clone().zip(results) {
        if row.len() != n_results {
            return Err(SweepError::Invalid(format!(
                "point {i} gave {} values for {n_results} result columns",
                row.len()
            )));
        }
        let _ = write!(out, "{i}");
        for v in grid.point(i) {
            let _ = write!(out, ",{v:?}");
        }
        for c in row {
            out.push(',');
            write_cell(&mut out, c)?;
        }
        out.push('\n');
    }
    Ok(out)
}

/// Writes a shard (or any text) through a temporary file and a rename, so a killed job leaves
/// either nothing or a complete file.
pub fn write_shard(path: &Path, header: &Header, grid: &Grid, results: &[Vec<Cell>]) -> Result<(), SweepError> {
    write_file(path, &format_shard(header, grid, results)?)
}

fn write_file(path: &Path, text: &str) -> Result<(), SweepError> {
    crate::output_file::write(path, text.as_bytes()).map_err(|e| SweepError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// A shard read back: its header and its data lines (without the trailing newline).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParsedShard {
    /// The header, checked.
    pub header: Header,
    /// The data lines, one per row of the header's range, in order.
    pub lines: Vec<String>,
}

/// Reads a shard's text; `file` names it in errors. Checks the header and that the data lines
/// are exactly the rows the header claims, numbered in order.
pub fn parse_shard(file: &str, text: &str) -> Result<ParsedShard, SweepError> {
    let bad = |message: String| SweepError::Format {
        file: file.to_string(),
        message,
    };
    // The magic line is checked on its own so that a foreign file gets a clear message.
    if !text.starts_with(&format!("{MAGIC}\n")) {
        return Err(bad(format!("not a sweep shard (the first line is not {MAGIC:?})")));
    }
    let mut lines = text.split_terminator('\n').skip(1);
    let mut next_field = |key: &str| -> Result<String, SweepError> {
        let line = lines
            .next()
            .ok_or_else(|| bad(format!("ends before the \"# {key}:\" header line")))?;
        line.strip_prefix(&format!("# {key}: "))
            .map(str::to_string)
            .ok_or_else(|| bad(format!("expected the header line \"# {key}: ...\", found {line:?}")))
    };
    let sweep = next_field("sweep")?;
    let grid = next_field("grid")?;
    let task = next_field("task")?;
    let rows = next_field("rows")?;
    let columns_line = lines.next().ok_or_else(|| bad("ends before the column names".into()))?;

    let (grid_hash, n_points) = grid
        .strip_suffix(" points")
        .and_then(|g| g.split_once(", "))
        .and_then(|(h, n)| Some((h.to_string(), n.parse::<usize>().ok()?)))
        .ok_or_else(|| bad(format!("cannot read the grid line {grid:?}")))?;
    let (id, count) = task
        .split_once(" of ")
        .and_then(|(i, n)| Some((i.parse::<usize>().ok()?, n.parse::<usize>().ok()?)))
        .ok_or_else(|| bad(format!("cannot read the task line {task:?}")))?;
    let task = Task::new(id, count).map_err(|e| bad(e.to_string()))?;
    let (start, end) = rows
        .split_once("..")
        .and_then(|(a, b)| Some((a.parse::<usize>().ok()?, b.parse::<usize>().ok()?)))
        .ok_or_else(|| bad(format!("cannot read the rows line {rows:?}")))?;
    let expected = shard(n_points, task.id, task.count).map_err(|e| bad(e.to_string()))?;
    if expected != (start..end) {
        return Err(bad(format!(
            "task {id} of {count} of {n_points} points should hold rows {}..{}, the header says {start}..{end}",
            expected.start, expected.end
        )));
    }
    let columns: Vec<String> = columns_line.split(',').map(str::to_string).collect();
    if columns.first().map(String::as_str) != Some("index") {
        return Err(bad(format!(
            "the column line {columns_line:?} does not start with \"index\""
        )));
    }
    let data: Vec<String> = lines.map(str::to_string).collect();
    if !text.ends_with('\n') {
        return Err(bad("is truncated (the last line is incomplete)".into()));
    }
    if data.len() != expected.len() {
        return Err(bad(format!(
            "holds {} rows, task {id} of {count} should hold {} (rows {}..{}): truncated or edited",
            data.len(),
            expected.len(),
            expected.start,
            expected.end
        )));
    }
    for (k, line) in data.iter().enumerate() {
        let i = expected.start + k;
        let index_ok = line.split(',').next().and_then(|s| s.parse::<usize>().ok()) == Some(i);
        if !index_ok || line.split(',').count() != columns.len() {
            return Err(bad(format!(
                "data line {} should be row {i} with {} values: {line:?}",
                k + 1,
                columns.len()
            )));
        }
    }
    Ok(ParsedShard {
        header: Header {
            sweep,
            grid_hash,
            n_points,
            task,
            rows: expected,
            columns,
        },
        lines: data,
    })
}

/// Merges shards given as `(name, text)`: they must be all the tasks of one sweep, each once.
/// Returns the text of the whole sweep (the shard "task 0 of 1").
pub fn merge_texts(shards: &[(String, String)]) -> Result<String, SweepError> {
    if shards.is_empty() {
        return Err(SweepError::Invalid("no shard files to merge".into()));
    }
    let parsed: Vec<(&str, ParsedShard)> = shards
        .iter()
        .map(|(name, text)| Ok((name.as_str(), parse_shard(name, text)?)))
        .collect::<Result<_, _>>()?;
    let (first_name, first) = &parsed[0];
    let h0 = &first.header;
    for (name, p) in &parsed[1..] {
        let h = &p.header;
        let differs = if h.sweep != h0.sweep {
            Some(format!("sweep {:?} instead of {:?}", h.sweep, h0.sweep))
        } else if h.grid_hash != h0.grid_hash || h.n_points != h0.n_points {
            Some(format!(
                "grid {} of {} points instead of {} of {}",
                h.grid_hash, h.n_points, h0.grid_hash, h0.n_points
            ))
        } else if h.task.count != h0.task.count {
            Some(format!("{} tasks instead of {}", h.task.count, h0.task.count))
        } else if h.columns != h0.columns {
            Some(format!(
                "columns {} instead of {}",
                h.columns.join(","),
                h0.columns.join(",")
            ))
        } else {
            None
        };
        if let Some(d) = differs {
            return Err(SweepError::Mismatch(format!(
                "{name} is not a shard of the same sweep as {first_name}: it has {d}"
            )));
        }
    }
    let count = h0.task.count;
    let mut by_task: Vec<Option<usize>> = vec![None; count];
    for (k, (name, p)) in parsed.iter().enumerate() {
        let slot = &mut by_task[p.header.task.id];
        if let Some(other) = *slot {
            return Err(SweepError::Mismatch(format!(
                "task {} of {count} is given twice: {} and {name}",
                p.header.task.id, parsed[other].0
            )));
        }
        *slot = Some(k);
    }
    let missing: Vec<String> = by_task
        .iter()
        .enumerate()
        .filter(|(_, s)| s.is_none())
        .map(|(i, _)| i.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(SweepError::Mismatch(format!(
            "missing task{} {} of {count} (sweep {:?})",
            if missing.len() == 1 { "" } else { "s" },
            missing.join(", "),
            h0.sweep
        )));
    }
    let whole = Header {
        task: Task::whole(),
        rows: 0..h0.n_points,
        ..h0.clone()
    };
    let mut out = String::new();
    whole.write(&mut out);
    for k in by_task.into_iter().flatten() {
        for line in &parsed[k].1.lines {
            out.push_str(line);
            out.push('\n');
        }
    }
    Ok(out)
}

/// Reads the shard files and merges them ([`merge_texts`]).
pub fn merge(paths: &[PathBuf]) -> Result<String, SweepError> {
    let texts = paths
        .iter()
        .map(|p| {
            std::fs::read_to_string(p)
                .map(|t| (p.display().to_string(), t))
                .map_err(|e| SweepError::Io {
                    path: p.clone(),
                    message: e.to_string(),
                })
        })
        .collect::<Result<Vec<_>, _>>()?;
    merge_texts(&texts)
}

/// [`merge`], written to `out` (through a temporary file and a rename).
pub fn merge_to_file(paths: &[PathBuf], out: &Path) -> Result<(), SweepError> {
    write_file(out, &merge(paths)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_are_contiguous_and_balanced() {
        for n in [0, 1, 5, 7, 100, 101] {
            for tasks in 1..=9 {
                let ranges: Vec<_> = (0..tasks).map(|i| shard(n, i, tasks).unwrap()).collect();
                assert_eq!(ranges[0].start, 0);
                assert_eq!(ranges[tasks - 1].end, n);
                for w in ranges.windows(2) {
                    assert_eq!(w[0].end, w[1].start);
                    assert!(w[0].len() == w[1].len() || w[0].len() == w[1].len() + 1);
                }
            }
        }
        assert_eq!(shard(10, 0, 3).unwrap(), 0..4);
        assert_eq!(shard(10, 2, 3).unwrap(), 7..10);
        assert!(shard(10, 3, 3).is_err());
        assert!(shard(10, 0, 0).is_err());
    }

    #[test]
    fn parallel_results_keep_order_for_any_thread_count() {
        let pts: Vec<u64> = (0..1000).collect();
        let serial: Vec<u64> = pts.iter().map(|x| x * x + 1).collect();
        for threads in [0, 1, 2, 3, 8, 2000] {
            assert_eq!(run_parallel(&pts, threads, |x| x * x + 1).unwrap(), serial);
        }
        assert!(run_parallel(&[] as &[u64], 4, |x| *x).unwrap().is_empty());
    }

    #[test]
    fn a_panicking_point_is_an_error() {
        let pts: Vec<u32> = (0..64).collect();
        let prev = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {})); // keep the expected panic out of the test output
        let r = run_parallel(&pts, 4, |&x| if x == 33 { panic!("point 33 diverged") } else { x });
        std::panic::set_hook(prev);
        assert_eq!(r, Err(SweepError::Worker("point 33 diverged".into())));
    }

    #[test]
    fn product_grid_is_row_major() {
        let g = Grid::product(vec![Axis::new("a", vec![1.0, 2.0]), Axis::linspace("b", 0.0, 1.0, 3)]).unwrap();
        assert_eq!(g.len(), 6);
        assert_eq!(g.point(1), vec![1.0, 0.5]);
        assert_eq!(g.point(3), vec![2.0, 0.0]);
        assert_eq!(
            Axis::linspace("c", -1.0, 1.0, 5).values,
            vec![-1.0, -0.5, 0.0, 0.5, 1.0]
        );
        assert_eq!(Axis::linspace("c", 2.0, 3.0, 1).values, vec![2.0]);
        assert!(Grid::from_points(vec!["x".into()], vec![vec![f64::NAN]]).is_err());
        assert!(Grid::from_points(vec!["x".into(), "x".into()], vec![]).is_err());
        let h = g.hash();
        let shifted = Grid::product(vec![
            Axis::new("a", vec![1.0, 2.0]),
            Axis::linspace("b", 0.0, 1.0 + 1e-15, 3),
        ]);
        assert_ne!(shifted.unwrap().hash(), h);
        assert_eq!(h.len(), 16);
    }

    #[test]
    fn floats_are_written_round_trip() {
        let g = Grid::from_points(vec!["x".into()], vec![vec![0.1], vec![1e-7]]).unwrap();
        let s = Sweep::new("t", g, vec!["y".into(), "ok".into()]).unwrap();
        let text = s
            .run(Task::whole(), 1, |p| {
                vec![Cell::Float(p[0] * 3.0), Cell::from(p[0] > 0.01)]
            })
            .unwrap();
        assert!(
            text.ends_with("index,x,y,ok\n0,0.1,0.30000000000000004,1\n1,1e-7,3e-7,0\n"),
            "{text}"
        );
        let bad = s.run(Task::whole(), 1, |_| vec![Cell::Text("a,b".into()), Cell::Int(0)]);
        assert!(matches!(bad, Err(SweepError::Invalid(_))));
        let short = s.run(Task::whole(), 1, |_| vec![Cell::Int(0)]);
        assert!(matches!(short, Err(SweepError::Invalid(m)) if m.contains("1 values for 2 result columns")));
    }
}

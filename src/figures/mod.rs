//! Figures for the study: a small declarative description of a plot, rendered to PNG and SVG.
//!
//! A [`Figure`] is one panel: titled axes with labels (symbols and units, e.g. "Ω (rad/s)"),
//! line or point [`Series`], labelled special points ([`Marker`]: "LP", "PD", ...), reference
//! lines (|μ| = 1) and, for complex-plane plots of Floquet multipliers, the unit circle. A
//! [`Panels`] puts several figures in one image, as a grid of subplots. Both are plain data, so an
//! analysis builds them without touching the drawing library, and [`Figure::save`] writes
//! `stem.png` and `stem.svg`.
//!
//! The conventions of the field are built in:
//! - stable branches solid, unstable dashed: [`branch`] splits a branch into runs by a per-point
//!   stability flag ([`stability_runs`]), each boundary point drawn in both runs so the curve
//!   is continuous, and [`Figure::stability_key`] adds the "stable / unstable" legend entries;
//! - a non-finite point (NaN) splits a series: no line is drawn through a gap;
//! - lines are clipped at the axis ranges (the drawing library does not clip);
//! - equal aspect for paths in the plane ([`Figure::aspect_equal`]).
//!
//! Rendering needs no system library and no system font: the bundled DejaVu Sans
//! (assets/fonts/, Bitstream Vera licence) is compiled into the binary and registered with
//! plotters' `ab_glyph` text backend on first use. The output is deterministic: the same figure
//! gives a byte-identical SVG (and PNG).

mod branch;
mod font;
mod geometry;
mod render;

use std::fmt;
use std::path::{Path, PathBuf};

pub use branch::{Run, branch, stability_runs};
pub use geometry::{clip_polyline, finite_runs};

/// The colour-blind safe palette (Okabe and Ito, with grey in place of yellow, which is
/// unreadable on white); [`Style::color`] indexes it modulo its length.
pub const PALETTE: [(u8, u8, u8); 8] = [
    (0, 114, 178),   // blue
    (213, 94, 0),    // vermillion
    (0, 158, 115),   // bluish green
    (204, 121, 167), // reddish purple
    (230, 159, 0),   // orange
    (86, 180, 233),  // sky blue
    (0, 0, 0),       // black
    (128, 128, 128), // grey
];

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Style {
    /// Index into [`PALETTE`] (taken modulo its length).
    pub color: usize,
    /// Dashed line (the field's convention for unstable solutions).
    pub dashed: bool,
    /// Line width, or dot radius for point series, in pixels (at least 1).
    pub width: u32,
    /// Draw a dot at every point and no line (Poincaré sections, multipliers).
    pub points: bool,
    /// Fill a rectangle of [`Series::cell`] around every point (a raster of grid results).
    pub cells: bool,
}

impl Style {
    /// A solid line.
    pub fn solid(color: usize) -> Self {
        Style {
            color,
            dashed: false,
            width: 2,
            points: false,
            cells: false,
        }
    }

    /// A dashed line.
    pub fn dashed(color: usize) -> Self {
        Style {
            color,
            dashed: true,
            width: 2,
            points: false,
            cells: false,
        }
    }

    /// Dots, no line.
    pub fn dots(color: usize) -> Self {
        Style {
            color,
            dashed: false,
            width: 3,
            points: true,
            cells: false,
        }
    }

    /// The same style with another width.
    pub fn with_width(mut self, width: u32) -> Self {
        self.width = width;
        self
    }
}

/// One curve (or point set) of a figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// The legend entry; empty for none. Series that share a name share one legend entry.
    pub name: String,
    /// The points in data coordinates; a non-finite coordinate splits the curve there.
    pub points: Vec<(f64, f64)>,
    /// How the series is drawn: colour, line or dots or cells, dashing, width.
    pub style: Style,
    /// Width and height, in data coordinates, of the rectangles of a `cells` style.
    pub cell: (f64, f64),
    /// The legend names the series by its colour alone (a solid sample, whatever the dash): set
    /// by [`branch`], whose dashes mean stability, which [`Figure::stability_key`] explains in
    /// black, so that no legend entry mixes the two encodings.
    pub legend_by_colour: bool,
}

impl Series {
    /// A series with the given name, points and style (no cells).
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Self {
        Series {
            name: name.into(),
            points,
            style,
            cell: (0.0, 0.0),
            legend_by_colour: false,
        }
    }

    /// Filled `width x height` rectangles centred on the points: the cells of a grid, coloured
    /// by class (a basin map).
    pub fn cells(name: impl Into<String>, points: Vec<(f64, f64)>, (width, height): (f64, f64), color: usize) -> Self {
        let style = Style {
            color,
            dashed: false,
            width: 1,
            points: false,
            cells: true,
        };
        Series {
            cell: (width, height),
            ..Series::new(name, points, style)
        }
    }

    /// A solid line.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>, color: usize) -> Self {
        Series::new(name, points, Style::solid(color))
    }

    /// Dots.
    pub fn dots(name: impl Into<String>, points: Vec<(f64, f64)>, color: usize) -> Self {
        Series::new(name, points, Style::dots(color))
    }
}

/// A labelled special point: a dot and a short text ("LP", "PD", "NS", "BP", "EP", ...).
#[derive(Clone, Debug, PartialEq)]
pub struct Marker {
    /// The abscissa of the point, in data coordinates.
    pub x: f64,
    /// The ordinate of the point, in data coordinates.
    pub y: f64,
    /// The text written next to the dot.
    pub label: String,
}

impl Marker {
    /// A marker at `(x, y)` with the text `label`.
    pub fn new(x: f64, y: f64, label: impl Into<String>) -> Self {
        Marker {
            x,
            y,
            label: label.into(),
        }
    }
}

/// A thin grey reference line across the whole plot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RefLine {
    /// y = value.
    Horizontal(f64),
    /// x = value.
    Vertical(f64),
}

/// Where the legend goes (inside the plot area).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Legend {
    #[default]
    /// In the upper right corner (the default).
    UpperRight,
    /// In the upper left corner.
    UpperLeft,
    /// In the lower left corner.
    LowerLeft,
    /// In the lower right corner.
    LowerRight,
    /// No legend even if series have names.
    Hidden,
}

/// One plot: axes, series, markers. Plain data; see the module docs.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Drawn above the plot; may be empty.
    pub title: String,
    /// Axis labels with symbol and unit, e.g. "Ω (rad/s)", "|μ|".
    pub x_label: String,
    /// The vertical axis label, with symbol and unit.
    pub y_label: String,
    /// The curves and point sets, drawn in order (later ones on top).
    pub series: Vec<Series>,
    /// The labelled special points, drawn above the series.
    pub markers: Vec<Marker>,
    /// Grey reference lines across the plot (a zero level, a critical value).
    pub ref_lines: Vec<RefLine>,
    /// Axis ranges; `None` fits the data (series, markers, unit circle) with a small margin.
    pub x_range: Option<(f64, f64)>,
    /// The vertical axis range; `None` fits the data.
    pub y_range: Option<(f64, f64)>,
    /// One unit in x is as long as one unit in y (paths in the plane, the complex plane). The
    /// ranges are widened, never narrowed, to achieve it.
    pub aspect_equal: bool,
    /// Draw the unit circle (complex-plane plots of Floquet multipliers).
    pub unit_circle: bool,
    /// Where the legend goes, or [`Legend::Hidden`].
    pub legend: Legend,
    /// Image size in pixels, width by height (for a single figure; see [`Panels`]).
    pub size: (u32, u32),
}

impl Figure {
    /// An empty 900 x 600 figure.
    pub fn new(title: impl Into<String>, x_label: impl Into<String>, y_label: impl Into<String>) -> Self {
        Figure {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            markers: Vec::new(),
            ref_lines: Vec::new(),
            x_range: None,
            y_range: None,
            aspect_equal: false,
            unit_circle: false,
            legend: Legend::default(),
            size: (900, 600),
        }
    }

    /// A complex-plane figure for multipliers: axes "Re μ" and "Im μ", the unit circle, equal
    /// aspect, square.
    pub fn complex_plane(title: impl Into<String>) -> Self {
        let mut f = Figure::new(title, "Re μ", "Im μ");
        f.unit_circle = true;
        f.aspect_equal = true;
        f.size = (700, 700);
        f
    }

    /// Adds a series.
    pub fn with(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Adds several series (e.g. the runs of [`branch`]).
    pub fn with_all(mut self, series: impl IntoIterator<Item = Series>) -> Self {
        self.series.extend(series);
        self
    }

    /// Adds a labelled special point.
    pub fn with_marker(mut self, marker: Marker) -> Self {
        self.markers.push(marker);
        self
    }

    /// Adds the legend entries "stable" (solid) and "unstable" (dashed), in black, for figures
    /// that follow the convention.
    pub fn stability_key(mut self) -> Self {
        self.series.push(Series::new("stable", Vec::new(), Style::solid(6)));
        self.series.push(Series::new("unstable", Vec::new(), Style::dashed(6)));
        self
    }

    /// Writes `dir/stem.png` and `dir/stem.svg` (creating `dir`), returning both paths.
    pub fn save(&self, dir: &Path, stem: &str) -> Result<Saved, FigureError> {
        save_both(dir, stem, &self.render_png()?, &self.render_svg()?)
    }

    /// The SVG document.
    pub fn render_svg(&self) -> Result<String, FigureError> {
        render::svg(&Layout::single(self))
    }

    /// The PNG file contents.
    pub fn render_png(&self) -> Result<Vec<u8>, FigureError> {
        render::png(&Layout::single(self))
    }

    /// The raw RGB pixels (row-major, 3 bytes a pixel) with width and height.
    pub fn render_rgb(&self) -> Result<(u32, u32, Vec<u8>), FigureError> {
        render::rgb(&Layout::single(self))
    }
}

/// Several figures in one image: a grid of `columns` columns, filled row by row, under a common
/// title. Each panel keeps its own title, labels, ranges and legend; its `size` is ignored in
/// favour of `panel_size`.
#[derive(Clone, Debug, PartialEq)]
pub struct Panels {
    /// Drawn above the grid of panels; may be empty.
    pub title: String,
    /// The number of panels in a row (at least 1).
    pub columns: usize,
    /// The figures, filled row by row.
    pub panels: Vec<Figure>,
    /// Size of one panel in pixels.
    pub panel_size: (u32, u32),
}

impl Panels {
    /// Panels of 600 x 450 pixels each, in `columns` columns.
    pub fn new(title: impl Into<String>, columns: usize, panels: Vec<Figure>) -> Self {
        Panels {
            title: title.into(),
            columns,
            panels,
            panel_size: (600, 450),
        }
    }

    /// Writes `dir/stem.png` and `dir/stem.svg` (creating `dir`), returning both paths.
    pub fn save(&self, dir: &Path, stem: &str) -> Result<Saved, FigureError> {
        save_both(dir, stem, &self.render_png()?, &self.render_svg()?)
    }

    /// The SVG document of the whole grid.
    pub fn render_svg(&self) -> Result<String, FigureError> {
        render::svg(&Layout::grid(self)?)
    }

    /// The PNG file contents of the whole grid.
    pub fn render_png(&self) -> Result<Vec<u8>, FigureError> {
        render::png(&Layout::grid(self)?)
    }

    /// The raw RGB pixels of the whole grid (row-major, 3 bytes a pixel) with width and height.
    pub fn render_rgb(&self) -> Result<(u32, u32, Vec<u8>), FigureError> {
        render::rgb(&Layout::grid(self)?)
    }
}

/// What was written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Saved {
    /// The path of the PNG file.
    pub png: PathBuf,
    /// The path of the SVG file.
    pub svg: PathBuf,
}

/// Why a figure could not be made.
#[derive(Debug)]
pub enum FigureError {
    /// The figure itself is wrong: a range, a size, a file stem.
    Invalid(String),
    /// The drawing library failed (text layout, a backend error).
    Draw(String),
    /// A file could not be written.
    Io {
        /// The file that could not be written.
        path: PathBuf,
        /// The system's error.
        error: std::io::Error,
    },
}

impl fmt::Display for FigureError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FigureError::Invalid(m) => write!(f, "invalid figure: {m}"),
            FigureError::Draw(m) => write!(f, "drawing failed: {m}"),
            FigureError::Io { path, error } => write!(f, "cannot write {}: {error}", path.display()),
        }
    }
}

impl std::error::Error for FigureError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            FigureError::Io { error, .. } => Some(error),
            _ => None,
        }
    }
}

/// The panels of an image and where they go: the common shape of [`Figure`] and [`Panels`].
pub(crate) struct Layout<'a> {
    pub title: &'a str,
    pub columns: usize,
    pub rows: usize,
    pub panels: Vec<&'a Figure>,
    pub panel_size: (u32, u32),
}

impl<'a> Layout<'a> {
    fn single(f: &'a Figure) -> Self {
        // The figure's title is the panel's caption; no extra image title.
        Layout {
            title: "",
            columns: 1,
            rows: 1,
            panels: vec![f],
            panel_size: f.size,
        }
    }

    fn grid(p: &'a Panels) -> Result<Self, FigureError> {
        if p.columns == 0 {
            return Err(FigureError::Invalid(
                "a grid of panels needs at least one column".into(),
            ));
        }
        if p.panels.is_empty() {
            return Err(FigureError::Invalid("a grid of panels needs at least one panel".into()));
        }
        let columns = p.columns.min(p.panels.len());
        let rows = p.panels.len().div_ceil(columns);
        Ok(Layout {
            title: &p.title,
            columns,
            rows,
            panels: p.panels.iter().collect(),
            panel_size: p.panel_size,
        })
    }
}

fn save_both(dir: &Path, stem: &str, png: &[u8], svg: &str) -> Result<Saved, FigureError> {
    if stem.is_empty() || stem.contains(['/', '\\']) || stem == "." || stem == ".." {
        return Err(FigureError::Invalid(format!(
            "file stem {stem:?} must be a plain file name without a directory"
        )));
    }
    std::fs::create_dir_all(dir).map_err(|error| FigureError::Io {
        path: dir.to_path_buf(),
        error,
    })?;
    let saved = Saved {
        png: dir.join(format!("{stem}.png")),
        svg: dir.join(format!("{stem}.svg")),
    };
    crate::output_file::write(&saved.png, png).map_err(|error| FigureError::Io {
        path: saved.png.clone(),
        error,
    })?;
    crate::output_file::write(&saved.svg, svg.as_bytes()).map_err(|error| FigureError::Io {
        path: saved.svg.clone(),
        error,
    })?;
    Ok(saved)
}

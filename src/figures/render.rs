//! Drawing a [`Layout`] with plotters onto its bitmap backend (PNG) and its SVG backend.
//!
//! Everything that decides where things go (ranges, clipping, gaps, tick formats, the size of
//! the label areas) is computed here or in `geometry` from the figure alone, so the two backends
//! draw the same picture and a figure always gives the same bytes.

use super::font::{FAMILY, ensure_registered};
use super::geometry::{Bounds, TickFormat, check_range, clip_polyline, equal_aspect, extent, finite_runs, fit_range};
use super::{Figure, FigureError, Layout, Legend, PALETTE, RefLine, Style};
use plotters::coord::Shift;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// Largest image drawn, in pixels (the bitmap is w * h * 3 bytes).
const MAX_PIXELS: u64 = 40_000_000;
/// Smallest panel side that leaves room for the axes.
const MIN_SIDE: u32 = 200;

/// Converts any drawing-library error into ours.
fn draw_err(e: impl std::fmt::Display) -> FigureError {
    FigureError::Draw(e.to_string())
}

fn font(px: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::Name(FAMILY), px, FontStyle::Normal)
}

fn palette_color(color: usize) -> RGBColor {
    let (r, g, b) = PALETTE[color % PALETTE.len()];
    RGBColor(r, g, b)
}

/// Font and spacing scale for a panel of `w x h` pixels (1 at 900 x 600).
fn scale(w: u32, h: u32) -> f64 {
    (f64::from(w) / 900.0).min(f64::from(h) / 600.0).clamp(0.75, 3.0)
}

/// The image size and the height of its common title.
fn image_size(layout: &Layout) -> Result<(u32, u32, u32), FigureError> {
    let (pw, ph) = layout.panel_size;
    if pw < MIN_SIDE || ph < MIN_SIDE {
        return Err(FigureError::Invalid(format!(
            "panel size {pw} x {ph} is below the minimum {MIN_SIDE} x {MIN_SIDE}"
        )));
    }
    let title_h = if layout.title.is_empty() {
        0
    } else {
        // What DrawingArea::titled takes: the text height plus twice min(height / 2, 5).
        let (_, th) = title_font(layout).box_size(layout.title).map_err(draw_err)?;
        th + 2 * (th / 2).min(5)
    };
    let w = u64::from(pw).saturating_mul(layout.columns as u64);
    let h = u64::from(ph)
        .saturating_mul(layout.rows as u64)
        .saturating_add(u64::from(title_h));
    if w.saturating_mul(h) > MAX_PIXELS || w > u64::from(u32::MAX) || h > u64::from(u32::MAX) {
        return Err(FigureError::Invalid(format!("image of {w} x {h} pixels is too large")));
    }
    // Both fit in u32: checked just above.
    Ok((w as u32, h as u32, title_h))
}

fn title_font(layout: &Layout) -> FontDesc<'static> {
    font(26.0 * scale(layout.panel_size.0, layout.panel_size.1))
}

/// Draws the whole layout on a backend's root area.
fn draw_layout<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, layout: &Layout) -> Result<(), FigureError> {
    root.fill(&WHITE).map_err(draw_err)?;
    let body = if layout.title.is_empty() {
        root.clone()
    } else {
        root.titled(layout.title, title_font(layout)).map_err(draw_err)?
    };
    let cells = body.split_evenly((layout.rows, layout.columns));
    for (cell, fig) in cells.iter().zip(&layout.panels) {
        draw_panel(cell, fig)?;
    }
    root.present().map_err(draw_err)
}

pub(crate) fn svg(layout: &Layout) -> Result<String, FigureError> {
    ensure_registered().map_err(FigureError::Draw)?;
    let (w, h, _) = image_size(layout)?;
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (w, h)).into_drawing_area();
        draw_layout(&root, layout)?;
    }
    Ok(out)
}

pub(crate) fn rgb(layout: &Layout) -> Result<(u32, u32, Vec<u8>), FigureError> {
    ensure_registered().map_err(FigureError::Draw)?;
    let (w, h, _) = image_size(layout)?;
    // Within MAX_PIXELS, so the size fits in memory and usize.
    let mut buf = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        draw_layout(&root, layout)?;
    }
    Ok((w, h, buf))
}

pub(crate) fn png(layout: &Layout) -> Result<Vec<u8>, FigureError> {
    let (w, h, buf) = rgb(layout)?;
    let mut out = Vec::new();
    let png_err = |e: png::EncodingError| FigureError::Draw(format!("PNG encoding: {e}"));
    let mut enc = png::Encoder::new(&mut out, w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let mut writer = enc.write_header().map_err(png_err)?;
    writer.write_image_data(&buf).map_err(png_err)?;
    writer.finish().map_err(png_err)?;
    Ok(out)
}

/// The axis ranges before equal aspect: given, or fitted to everything that is drawn.
fn data_ranges(fig: &Figure) -> Result<Bounds, FigureError> {
    let circle = if fig.unit_circle { [-1.0, 1.0].as_slice() } else { &[] };
    let xs = fig.series.iter().flat_map(|s| s.points.iter().map(|p| p.0));
    let ys = fig.series.iter().flat_map(|s| s.points.iter().map(|p| p.1));
    let refs_x = fig
        .ref_lines
        .iter()
        .filter_map(|r| if let RefLine::Vertical(x) = r { Some(*x) } else { None });
    let refs_y = fig
        .ref_lines
        .iter()
        .filter_map(|r| if let RefLine::Horizontal(y) = r { Some(*y) } else { None });
    let x = match fig.x_range {
        Some(r) => check_range("x", r).map_err(FigureError::Invalid)?,
        None => fit_range(extent(
            xs.chain(fig.markers.iter().map(|m| m.x))
                .chain(circle.iter().copied())
                .chain(refs_x),
        )),
    };
    let y = match fig.y_range {
        Some(r) => check_range("y", r).map_err(FigureError::Invalid)?,
        None => fit_range(extent(
            ys.chain(fig.markers.iter().map(|m| m.y))
                .chain(circle.iter().copied())
                .chain(refs_y),
        )),
    };
    Ok(Bounds { x, y })
}

/// Tick values as plotters places them for `n` labels on `r`.
fn ticks(r: (f64, f64), n: usize) -> Vec<f64> {
    RangedCoordf64::from(r.0..r.1).key_points(n)
}

/// The widest tick label on the y axis, in pixels.
fn y_tick_width(r: (f64, f64), n: usize, f: &FontDesc) -> Result<u32, FigureError> {
    let t = ticks(r, n);
    let fmt = TickFormat::for_ticks(&t);
    let mut w = 0;
    for v in t {
        w = w.max(f.box_size(&fmt.format(v)).map_err(draw_err)?.0);
    }
    Ok(w)
}

/// One panel: axes, mesh, reference lines, unit circle, series, markers, legend.
fn draw_panel<DB: DrawingBackend>(cell: &DrawingArea<DB, Shift>, fig: &Figure) -> Result<(), FigureError> {
    let (cw, ch) = cell.dim_in_pixel();
    let s = scale(cw, ch);
    let px = |v: f64| (v * s).round() as u32;
    let area = if fig.title.is_empty() {
        cell.clone()
    } else {
        cell.titled(&fig.title, font(22.0 * s)).map_err(draw_err)?
    };
    let (aw, ah) = area.dim_in_pixel();

    let tick_font = font(16.0 * s);
    let desc_font = font(19.0 * s);
    let (margin_top, margin_right, margin_left, margin_bottom) = (px(12.0), px(28.0), px(8.0), px(6.0));
    let desc_h = desc_font.box_size("Ag").map_err(draw_err)?.1;
    let tick_h = tick_font.box_size("0").map_err(draw_err)?.1;
    let x_area = tick_h + desc_h + px(22.0);

    let Bounds { x: mut xr, y: mut yr } = data_ranges(fig)?;
    let ph0 = ah.saturating_sub(margin_top + margin_bottom + x_area).max(1);
    let n_y = (ph0 as usize / px(55.0).max(1) as usize).clamp(3, 12);
    // The y label area holds the widest tick label and the rotated axis label; with equal
    // aspect the y range depends on the plot width, so measure before and after and keep the
    // wider (a little spare room is harmless, overlapping text is not).
    let y_area_for =
        |yr: (f64, f64)| -> Result<u32, FigureError> { Ok(y_tick_width(yr, n_y, &tick_font)? + desc_h + px(24.0)) };
    let mut y_area = y_area_for(yr)?;
    let pw_of = |y_area: u32| aw.saturating_sub(margin_left + margin_right + y_area).max(1);
    if fig.aspect_equal {
        let (_, y1) = equal_aspect(xr, yr, pw_of(y_area), ph0);
        y_area = y_area.max(y_area_for(y1)?);
        (xr, yr) = equal_aspect(xr, yr, pw_of(y_area), ph0);
    }
    let pw = pw_of(y_area);
    let n_x = (pw as usize / px(95.0).max(1) as usize).clamp(3, 12);
    let fmt_x = TickFormat::for_ticks(&ticks(xr, n_x));
    let fmt_y = TickFormat::for_ticks(&ticks(yr, n_y));
    let x_fmt = move |v: &f64| fmt_x.format(*v);
    let y_fmt = move |v: &f64| fmt_y.format(*v);

    let mut chart = ChartBuilder::on(&area)
        .margin_top(margin_top)
        .margin_right(margin_right)
        .margin_left(margin_left)
        .margin_bottom(margin_bottom)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc(fig.x_label.as_str())
        .y_desc(fig.y_label.as_str())
        .x_labels(n_x)
        .y_labels(n_y)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style(tick_font.clone())
        .axis_desc_style(desc_font.clone())
        .bold_line_style(RGBColor(225, 225, 225))
        .light_line_style(TRANSPARENT)
        .axis_style(BLACK)
        .draw()
        .map_err(draw_err)?;

    let bounds = Bounds { x: xr, y: yr };
    let grey = RGBColor(150, 150, 150);
    for r in &fig.ref_lines {
        let line = match *r {
            RefLine::Horizontal(y) => vec![(xr.0, y), (xr.1, y)],
            RefLine::Vertical(x) => vec![(x, yr.0), (x, yr.1)],
        };
        draw_line(&mut chart, &line, &bounds, grey.stroke_width(px(1.5).max(1)), None)?;
    }
    if fig.unit_circle {
        let circle: Vec<(f64, f64)> = (0..=720)
            .map(|k| {
                let a = std::f64::consts::TAU * f64::from(k) / 720.0;
                (a.cos(), a.sin())
            })
            .collect();
        draw_line(&mut chart, &circle, &bounds, grey.stroke_width(px(1.5).max(1)), None)?;
    }

    let dash = (px(9.0).max(2), px(6.0).max(2));
    for series in &fig.series {
        let st = series.style;
        let color = palette_color(st.color);
        let width = line_width(st.width, s);
        if st.cells {
            let (hw, hh) = (0.5 * series.cell.0, 0.5 * series.cell.1);
            let clip = |v: f64, r: (f64, f64)| v.clamp(r.0.min(r.1), r.0.max(r.1));
            let rects = series
                .points
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite() && bounds.contains(*p))
                .map(|(x, y)| {
                    let a = (clip(x - hw, xr), clip(y - hh, yr));
                    let b = (clip(x + hw, xr), clip(y + hh, yr));
                    Rectangle::new([a, b], color.filled())
                });
            chart.draw_series(rects).map_err(draw_err)?;
        } else if st.points {
            let dots = series
                .points
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite() && bounds.contains(*p));
            chart
                .draw_series(dots.map(|p| Circle::new(p, width, color.filled())))
                .map_err(draw_err)?;
        } else {
            draw_line(
                &mut chart,
                &series.points,
                &bounds,
                color.stroke_width(width),
                st.dashed.then_some(dash),
            )?;
        }
    }

    let label_font = font(15.0 * s);
    // Where the labels drawn so far are, in pixels: the label of a point near an earlier one
    // goes one line higher, and again, until it overlaps none (two close folds read "LP" twice
    // instead of "LPLP").
    let mut placed: Vec<(i32, i32, i32)> = Vec::new();
    let line = px(16.0) as i32;
    for m in &fig.markers {
        if !(m.x.is_finite() && m.y.is_finite() && bounds.contains((m.x, m.y))) {
            continue;
        }
        let r = px(4.5).max(2);
        let (x, y) = chart.backend_coord(&(m.x, m.y));
        let (left, width) = (x + r as i32 + 2, m.label.chars().count() as i32 * px(10.0) as i32);
        let mut dy = -(r as i32) - line;
        while placed
            .iter()
            .any(|&(l, top, w)| left < l + w && l < left + width && (y + dy - top).abs() < line)
        {
            dy -= line;
        }
        placed.push((left, y + dy, width));
        let dot = EmptyElement::at((m.x, m.y))
            + Circle::new((0, 0), r, BLACK.filled())
            + Text::new(m.label.clone(), (r as i32 + 2, dy), label_font.clone());
        chart.draw_series(std::iter::once(dot)).map_err(draw_err)?;
    }

    draw_legend(&mut chart, fig, s, dash)?;
    Ok(())
}

/// Pixel width of a line of nominal width `w`: grown with large images, never thinned in
/// small panels (a 1 px curve is hard to read).
fn line_width(w: u32, s: f64) -> u32 {
    (f64::from(w.max(1)) * s.max(1.0)).round() as u32
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws a polyline, split at non-finite points and clipped to the plot box, solid or dashed
/// (dash and gap lengths in pixels).
fn draw_line<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    points: &[(f64, f64)],
    bounds: &Bounds,
    style: ShapeStyle,
    dash: Option<(u32, u32)>,
) -> Result<(), FigureError> {
    for run in finite_runs(points) {
        for piece in clip_polyline(&run, bounds.x, bounds.y) {
            match dash {
                None => chart
                    .draw_series(std::iter::once(PathElement::new(piece, style)))
                    .map(|_| ()),
                Some((on, off)) => chart
                    .draw_series(std::iter::once(DashedPathElement::new(piece, on, off, style)))
                    .map(|_| ()),
            }
            .map_err(draw_err)?;
        }
    }
    Ok(())
}

/// The legend's entries: one per distinct series name, in order of first appearance, in the
/// style of the first series of that name, dashed only if all of them are and never for a
/// series named by its colour.
fn legend_entries(fig: &Figure) -> Vec<(&str, Style)> {
    let mut names: Vec<(&str, Style)> = Vec::new();
    for series in fig.series.iter().filter(|x| !x.name.is_empty()) {
        let dashed = series.style.dashed && !series.legend_by_colour;
        match names.iter_mut().find(|(n, _)| *n == series.name) {
            Some((_, st)) => st.dashed &= dashed,
            None => names.push((&series.name, Style { dashed, ..series.style })),
        }
    }
    names
}

/// Draws the legend of [`legend_entries`].
fn draw_legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    fig: &Figure,
    s: f64,
    dash: (u32, u32),
) -> Result<(), FigureError> {
    let position = match fig.legend {
        Legend::Hidden => return Ok(()),
        Legend::UpperRight => SeriesLabelPosition::UpperRight,
        Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
        Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
        Legend::LowerRight => SeriesLabelPosition::LowerRight,
    };
    let names = legend_entries(fig);
    if names.is_empty() {
        return Ok(());
    }
    let sample = (28.0 * s).round() as i32;
    for (name, st) in names {
        let color = palette_color(st.color);
        let width = line_width(st.width, s);
        let anno = chart
            .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
            .map_err(draw_err)?;
        anno.label(name);
        if st.cells {
            let half = sample / 4;
            anno.legend(move |(x, y)| {
                Rectangle::new(
                    [(x + sample / 2 - half, y - half), (x + sample / 2 + half, y + half)],
                    color.filled(),
                )
            });
        } else if st.points {
            anno.legend(move |(x, y)| Circle::new((x + sample / 2, y), width, color.filled()));
        } else if st.dashed {
            let style = color.stroke_width(width);
            anno.legend(move |(x, y)| DashedPathElement::new(vec![(x, y), (x + sample, y)], dash.0, dash.1, style));
        } else {
            let style = color.stroke_width(width);
            anno.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + sample, y)], style));
        }
    }
    chart
        .configure_series_labels()
        .position(position)
        .legend_area_size((36.0 * s).round() as u32)
        .label_font(font(16.0 * s))
        .background_style(WHITE.mix(0.9))
        .border_style(RGBColor(160, 160, 160))
        .margin((10.0 * s).round() as u32)
        .draw()
        .map_err(draw_err)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::{Series, branch};

    /// A branch that is unstable throughout is named in the legend by its colour, solid, like
    /// a partly stable one: its dashes are explained by the black stability key alone. A dashed
    /// series that is not a branch (a locus) keeps its dash.
    #[test]
    fn branches_are_named_by_colour_and_only_the_key_by_dash() {
        let unstable = branch("unstable branch", 1, [(0.0, 0.0, false), (1.0, 1.0, false)]);
        let mixed = branch("mixed branch", 2, [(0.0, 1.0, true), (1.0, 0.0, false)]);
        let fig = Figure::new("t", "x", "y")
            .with_all(unstable)
            .with_all(mixed)
            .with(Series::new("locus", vec![(0.0, 0.5), (1.0, 0.5)], Style::dashed(3)))
            .stability_key();
        let entries: Vec<(&str, bool, usize)> = legend_entries(&fig)
            .into_iter()
            .map(|(n, st)| (n, st.dashed, st.color))
            .collect();
        assert_eq!(
            entries,
            vec![
                ("unstable branch", false, 1),
                ("mixed branch", false, 2),
                ("locus", true, 3),
                ("stable", false, 6),
                ("unstable", true, 6)
            ]
        );
    }
}

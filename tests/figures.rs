//! Figures: PNG and SVG are written for sample figures with the bundled font (no system font
//! is consulted: plotters' ab_glyph backend only knows what the library registers), decode to
//! the expected size, carry their labels and one polyline per solid series, and are
//! byte-identical run to run. The images stay in CARGO_TARGET_TMPDIR/figures for a look.

use sleigh::figures::{Figure, Legend, Marker, Panels, RefLine, Series, Style, branch};
use std::path::PathBuf;

fn out_dir(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("figures").join(name)
}

/// A fold of a branch of periodic orbits: stable lower part, unstable upper part, labelled
/// fold, a gap (NaN) in a second curve and a reference line.
fn sample() -> Figure {
    let pts: Vec<(f64, f64, bool)> = (0..=200)
        .map(|k| {
            // s runs along the branch; Ω = 1 - (s - 1)^2 has its fold at s = 1.
            let s = 2.0 * f64::from(k) / 200.0;
            (1.0 - (s - 1.0).powi(2), 0.2 + 0.8 * s, s < 1.0)
        })
        .collect();
    let mut gap: Vec<(f64, f64)> = (0..=100)
        .map(|k| (f64::from(k) / 100.0, 1.6 + 0.3 * (6.0 * f64::from(k) / 100.0).sin()))
        .collect();
    gap[50] = (f64::NAN, f64::NAN);
    let dots: Vec<(f64, f64)> = (0..12)
        .map(|k| (0.05 + 0.08 * f64::from(k), 0.4 + 0.03 * f64::from(k)))
        .collect();
    let mut f = Figure::new("Periodic orbits of the forced sleigh", "Ω (rad/s)", "|μ|")
        .with_all(branch("main branch", 0, pts))
        .with(Series::line("with gap", gap, 1))
        .with(Series::dots("Poincaré section", dots, 2))
        .with_marker(Marker::new(1.0, 1.0, "LP"))
        .with_marker(Marker::new(0.36, 0.36, "PD"))
        .stability_key();
    f.ref_lines.push(RefLine::Horizontal(1.0));
    f
}

fn multipliers() -> Figure {
    let pair: Vec<(f64, f64)> = (0..=60)
        .map(|k| {
            let a = 0.5 + 2.0 * f64::from(k) / 60.0;
            let r = 0.6 + 0.5 * f64::from(k) / 60.0;
            (r * a.cos(), r * a.sin())
        })
        .collect();
    let conj: Vec<(f64, f64)> = pair.iter().map(|&(x, y)| (x, -y)).collect();
    let mut f = Figure::complex_plane("Floquet multipliers along the branch")
        .with(Series::new("μ", pair, Style::dots(0)))
        .with(Series::new("μ̄", conj, Style::dots(1)))
        .with_marker(Marker::new(-1.0, 0.0, "PD"));
    f.legend = Legend::UpperLeft;
    f
}

fn polylines_with_stroke(svg: &str, rgb: (u8, u8, u8)) -> usize {
    let stroke = format!("stroke=\"#{:02X}{:02X}{:02X}\"", rgb.0, rgb.1, rgb.2);
    svg.lines()
        .filter(|l| l.contains("<polyline") && l.contains(&stroke))
        .count()
}

#[test]
fn png_and_svg_are_written_and_readable() {
    let dir = out_dir("sample");
    let saved = sample().save(&dir, "branch").expect("the sample figure renders");
    assert_eq!(saved.png, dir.join("branch.png"));
    assert!(saved.png.is_file() && saved.svg.is_file());

    // The PNG decodes to the figure's size.
    let file = std::fs::File::open(&saved.png).unwrap();
    let reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .expect("a valid PNG");
    assert_eq!((reader.info().width, reader.info().height), (900, 600));

    let svg = std::fs::read_to_string(&saved.svg).unwrap();
    assert!(svg.starts_with("<svg"));
    for text in [
        "Ω (rad/s)",
        "|μ|",
        "Periodic orbits of the forced sleigh",
        "LP",
        "PD",
        "main branch",
        "unstable",
    ] {
        assert!(svg.contains(text), "the SVG shows {text:?}");
    }
    assert!(svg.contains("font-family=\"DejaVu Sans, sans-serif\""));
}

#[test]
fn one_polyline_per_solid_series_and_gaps_split() {
    let only = |series: Series| {
        let mut f = Figure::new("", "x", "y").with(series);
        f.legend = Legend::Hidden;
        f.render_svg().unwrap()
    };
    let orange = sleigh::figures::PALETTE[1];
    let pts: Vec<(f64, f64)> = (0..50).map(|k| (f64::from(k), f64::from(k * k))).collect();
    assert_eq!(
        polylines_with_stroke(&only(Series::line("", pts.clone(), 1)), orange),
        1
    );
    let mut gapped = pts.clone();
    gapped[20].1 = f64::NAN;
    assert_eq!(polylines_with_stroke(&only(Series::line("", gapped, 1)), orange), 2);
    // Two series, two colours, one polyline each (the legend samples are in the same colours).
    let svg = sample().render_svg().unwrap();
    assert_eq!(
        polylines_with_stroke(&svg, sleigh::figures::PALETTE[1]),
        2 + 1,
        "two gap runs and a legend sample"
    );
    // The stable run of the branch and its legend sample; the dashed run is many short pieces.
    assert!(polylines_with_stroke(&svg, sleigh::figures::PALETTE[0]) > 10);
}

#[test]
fn explicit_ranges_clip_lines() {
    let pts: Vec<(f64, f64)> = (0..=100)
        .map(|k| (f64::from(k) / 10.0, (f64::from(k) / 10.0).powi(2)))
        .collect();
    let mut f = Figure::new("clipped", "x", "y").with(Series::line("", pts, 0));
    f.y_range = Some((0.0, 10.0));
    f.x_range = Some((0.0, 5.0));
    let svg = f.render_svg().unwrap();
    assert_eq!(polylines_with_stroke(&svg, sleigh::figures::PALETTE[0]), 1);
    f.y_range = Some((1.0, 1.0));
    assert!(f.render_svg().is_err(), "an empty range is an error, not a panic");
    f.y_range = Some((0.0, f64::NAN));
    assert!(f.render_png().is_err());
}

#[test]
fn output_is_deterministic() {
    let a = sample().render_svg().unwrap();
    let b = sample().render_svg().unwrap();
    assert!(a == b, "same figure, same SVG bytes");
    assert_eq!(multipliers().render_png().unwrap(), multipliers().render_png().unwrap());
}

#[test]
fn complex_plane_and_panels() {
    let dir = out_dir("panels");
    let saved = multipliers().save(&dir, "multipliers").unwrap();
    assert!(saved.png.is_file());
    let (w, h, rgb) = multipliers().render_rgb().unwrap();
    assert_eq!((w, h, rgb.len()), (700, 700, 700 * 700 * 3));

    let mut path = Figure::new("Path in the plane", "x (m)", "y (m)").with(Series::line(
        "hitch",
        (0..=400)
            .map(|k| f64::from(k) / 40.0)
            .map(|t| (t, 0.3 * t.sin()))
            .collect(),
        3,
    ));
    path.aspect_equal = true;
    let grid = Panels::new("The study at a glance", 2, vec![sample(), multipliers(), path]);
    let saved = grid.save(&dir, "grid").unwrap();
    let (w, h, _) = grid.render_rgb().unwrap();
    assert_eq!(w, 1200);
    assert!(h > 900 && h < 1000, "two rows of 450 px and a title, got {h}");
    assert!(
        std::fs::read_to_string(saved.svg)
            .unwrap()
            .contains("The study at a glance")
    );
}

#[test]
fn empty_and_degenerate_figures_render() {
    // No data at all, a single point, all-NaN data: a plot with default ranges, never a panic.
    for series in [
        vec![],
        vec![Series::line("a", vec![(1.0, 1.0)], 0)],
        vec![Series::line("b", vec![(f64::NAN, 0.0)], 0)],
    ] {
        let f = Figure {
            series,
            ..Figure::new("t", "x", "y")
        };
        assert!(f.render_svg().is_ok());
    }
    // Cramped: a minimal panel with long tick labels, a long title and a wide legend.
    let mut f = Figure::new("a title far longer than the panel is wide, on and on", "x", "y").with(Series::line(
        "a legend entry far longer than the panel",
        vec![(0.0, 1e10), (1.0, 1e10 + 100.0)],
        0,
    ));
    f.size = (200, 200);
    f.y_range = Some((1e10, 1e10 + 100.0));
    assert!(f.render_png().is_ok() && f.render_svg().is_ok());
    f.aspect_equal = true;
    f.save(&out_dir("cramped"), "cramped").unwrap();
    let f = Figure {
        size: (10, 10),
        ..Figure::new("t", "x", "y")
    };
    assert!(f.render_png().is_err(), "too small is an error");
    assert!(sample().save(&out_dir("bad"), "../escape").is_err());
}

#[test]
fn cells_tile_the_grid_with_their_class_colours() {
    // A 2 x 2 checkerboard of classes over [0, 1] x [0, 1]: the cells, half a cell wide on
    // each side of their points, fill the plot area, each quadrant in its class colour.
    let cell = (1.0, 1.0);
    let mut f = Figure::new("Checkerboard", "x", "y")
        .with(Series::cells("a", vec![(0.0, 0.0), (1.0, 1.0)], cell, 0))
        .with(Series::cells("b", vec![(1.0, 0.0), (0.0, 1.0)], cell, 1));
    f.x_range = Some((-0.5, 1.5));
    f.y_range = Some((-0.5, 1.5));
    f.legend = Legend::Hidden;
    let (w, h, rgb) = f.render_rgb().unwrap();
    let at = |x: u32, y: u32| {
        let i = 3 * (y * w + x) as usize;
        (rgb[i], rgb[i + 1], rgb[i + 2])
    };
    let (a, b) = (sleigh::figures::PALETTE[0], sleigh::figures::PALETTE[1]);
    // Scan a horizontal line through the lower half: the colours seen are those of the lower
    // cells, a then b, with nothing else in the plot area between them.
    let row = h * 2 / 3;
    let seen: Vec<(u8, u8, u8)> = (0..w).map(|x| at(x, row)).filter(|c| *c == a || *c == b).collect();
    assert!(seen.len() > (w / 2) as usize, "the cells cover most of the row");
    let first_b = seen.iter().position(|c| *c == b).unwrap();
    assert!(seen[..first_b].iter().all(|c| *c == a) && seen[first_b..].iter().all(|c| *c == b));
    let upper: Vec<(u8, u8, u8)> = (0..w).map(|x| at(x, h / 3)).filter(|c| *c == a || *c == b).collect();
    assert_eq!(upper.first(), Some(&b), "the upper row starts with the other class");
    let svg = f.render_svg().unwrap();
    assert!(svg.matches("<rect").count() >= 4, "four filled cells in the SVG");
}

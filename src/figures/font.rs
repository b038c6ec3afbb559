//! The one font every figure uses: DejaVu Sans, shipped in assets/fonts/ (Bitstream Vera
//! licence, DejaVuSans-LICENSE.txt beside it) and compiled into the binary, so rendering needs
//! no system font and no fontconfig/freetype.
//!
//! plotters' `ab_glyph` text backend only knows fonts registered by name; the name chosen here
//! is also what the SVG writes as `font-family`, so it is a CSS font list: viewers use DejaVu
//! Sans when they have it and their sans-serif otherwise.

use std::sync::OnceLock;

/// The family name text styles use (and SVG files carry).
pub(crate) const FAMILY: &str = "DejaVu Sans, sans-serif";

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// Registers the bundled font once per process; later calls return the first outcome.
pub(crate) fn ensure_registered() -> Result<(), String> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        plotters::style::register_font(FAMILY, plotters::style::FontStyle::Normal, FONT)
            .map_err(|_| "the bundled font assets/fonts/DejaVuSans.ttf could not be parsed".to_string())
    })
    .clone()
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::style::{FontDesc, FontFamily, FontStyle};

    /// Text is measured with the bundled font, and a family that was not registered fails
    /// instead of falling back to a system font: rendering never depends on the machine's fonts.
    #[test]
    fn only_the_bundled_font_is_used() {
        ensure_registered().unwrap();
        ensure_registered().unwrap();
        let ours = FontDesc::new(FontFamily::Name(FAMILY), 20.0, FontStyle::Normal);
        let (w, h) = ours.box_size("Ω (rad/s)").unwrap();
        assert!(w > 40 && h > 5, "measured {w} x {h}");
        let system = FontDesc::new(FontFamily::Name("DejaVu Sans"), 20.0, FontStyle::Normal);
        assert!(system.box_size("x").is_err());
        let generic = FontDesc::new(FontFamily::SansSerif, 20.0, FontStyle::Normal);
        assert!(generic.box_size("x").is_err());
    }
}

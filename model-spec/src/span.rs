//! Byte ranges into a spec's source text, and their translation into 1-based lines and
//! character columns.

/// Byte offsets into `Spec::source`: `start` inclusive, `end` exclusive.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct Span {
    /// The first byte.
    pub start: usize,
    /// One past the last byte; equal to `start` for an empty span (a position).
    pub end: usize,
}

impl Span {
    /// The bytes `start..end`.
    pub fn new(start: usize, end: usize) -> Span {
        Span { start, end }
    }

    /// The smallest span covering both.
    pub fn to(self, other: Span) -> Span {
        Span {
            start: self.start.min(other.start),
            end: self.end.max(other.end),
        }
    }

    pub(crate) fn shifted(self, by: usize) -> Span {
        Span {
            start: self.start.saturating_add(by),
            end: self.end.saturating_add(by),
        }
    }
}

/// 1-based line and column of a byte offset; the column counts characters, not bytes.
///
/// Offsets past the end, or inside a multi-byte character, are moved back to the nearest
/// character boundary, so any offset gives an answer.
pub(crate) fn line_column(source: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(source.len());
    // Offset 0 is always a boundary, so this stops.
    while offset > 0 && !source.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = source.get(..offset).unwrap_or("");
    let line = before.bytes().filter(|&b| b == b'\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before.get(line_start..).unwrap_or("").chars().count() + 1;
    (line, column)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_and_columns() {
        let s = "ab\ncé\nx";
        assert_eq!(line_column(s, 0), (1, 1));
        assert_eq!(line_column(s, 2), (1, 3));
        assert_eq!(line_column(s, 3), (2, 1));
        // 'é' is two bytes: the character after it is column 3, not 4.
        assert_eq!(line_column(s, 6), (2, 3));
        // Inside 'é': moved back to its start.
        assert_eq!(line_column(s, 5), (2, 2));
        assert_eq!(line_column(s, 1000), (3, 2));
    }
}

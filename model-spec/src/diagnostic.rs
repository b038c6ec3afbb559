//! The error type every check reports through: a position in a file and a sentence for a user,
//! optionally followed by what to do about it.

use std::fmt;

use crate::span::{Span, line_column};

/// One error, located at a 1-based line and character column of a file.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    /// The file as the caller named it ([`Spec::file`](crate::Spec::file)).
    pub file: String,
    /// 1-based line of the error's position.
    pub line: usize,
    /// 1-based column of the error's position, in characters (not bytes).
    pub column: usize,
    /// What is wrong and where in the spec, for a user: "unknown name `thetaa` in `[energy]
    /// potential`".
    pub message: String,
    /// What to do about it, "did you mean `theta`?", when there is something to suggest.
    pub help: Option<String>,
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}: {}", self.file, self.line, self.column, self.message)?;
        if let Some(help) = &self.help {
            write!(f, "; {help}")?;
        }
        Ok(())
    }
}

impl std::error::Error for Diagnostic {}

/// The file being read, so that the phases can turn spans into diagnostics before a `Spec`
/// exists.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Source<'a> {
    pub file: &'a str,
    pub text: &'a str,
}

impl Source<'_> {
    pub fn error(&self, span: Span, message: impl Into<String>, help: Option<String>) -> Diagnostic {
        let (line, column) = line_column(self.text, span.start);
        Diagnostic {
            file: self.file.to_string(),
            line,
            column,
            message: message.into(),
            help,
        }
    }

    pub fn position(&self, span: Span) -> String {
        let (line, column) = line_column(self.text, span.start);
        format!("line {line}, column {column}")
    }
}

/// Keeps the error that comes first in the file among those a phase finds, so that the phase
/// can check everything and still report deterministically.
#[derive(Debug, Default)]
pub(crate) struct FirstError {
    first: Option<(usize, Diagnostic)>,
}

impl FirstError {
    pub fn push(&mut self, span: Span, diagnostic: Diagnostic) {
        // Strictly earlier only: among errors at one place the first found wins.
        let earlier = self.first.as_ref().is_none_or(|(start, _)| span.start < *start);
        if earlier {
            self.first = Some((span.start, diagnostic));
        }
    }

    pub fn finish(self) -> Result<(), Diagnostic> {
        match self.first {
            Some((_, diagnostic)) => Err(diagnostic),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_with_and_without_help() {
        let mut d = Diagnostic {
            file: "m.toml".into(),
            line: 3,
            column: 7,
            message: "unknown name `thetaa` in [energy] potential".into(),
            help: None,
        };
        assert_eq!(d.to_string(), "m.toml:3:7: unknown name `thetaa` in [energy] potential");
        d.help = Some("did you mean `theta`?".into());
        assert_eq!(
            d.to_string(),
            "m.toml:3:7: unknown name `thetaa` in [energy] potential; did you mean `theta`?"
        );
    }

    #[test]
    fn first_error_is_the_earliest() {
        let src = Source {
            file: "f",
            text: "abc\ndef",
        };
        let mut errors = FirstError::default();
        errors.push(Span::new(5, 6), src.error(Span::new(5, 6), "late", None));
        errors.push(Span::new(1, 2), src.error(Span::new(1, 2), "early", None));
        errors.push(Span::new(1, 2), src.error(Span::new(1, 2), "tie", None));
        let d = errors.finish().unwrap_err();
        assert_eq!((d.message.as_str(), d.line, d.column), ("early", 1, 2));
    }
}

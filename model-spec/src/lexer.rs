//! Splits an expression string into tokens, with byte spans relative to the string.
//!
//! Numbers are converted here, exactly; everything the grammar has no use for (`**`, type
//! suffixes such as `2.0_f64`, characters outside the language) is rejected at its position.

use num_rational::BigRational;

use crate::number::{MAX_DIGITS, MAX_EXPONENT, decimal};
use crate::parser::ExprError;
use crate::span::Span;

#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Tok {
    Number(BigRational),
    Ident(String),
    Plus,
    Minus,
    Star,
    Slash,
    Caret,
    LParen,
    RParen,
    Comma,
    Dot,
    End,
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Token {
    pub tok: Tok,
    pub span: Span,
}

const LANGUAGE: &str = "expressions use numbers, names, + - * / ^, parentheses and the \
                        functions sin cos tan exp ln sqrt abs, and the constant pi";

/// Whether `s` is a name the expression language can refer to: `[A-Za-z_][A-Za-z0-9_]*`.
pub(crate) fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn is_ident_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

/// The tokens of `text`, always ending with `Tok::End` at `text.len()`.
pub(crate) fn lex(text: &str) -> Result<Vec<Token>, ExprError> {
    let bytes = text.as_bytes();
    let mut tokens = Vec::new();
    let mut i = 0;
    // `i` only ever advances over ASCII bytes or whole tokens, and a non-ASCII byte ends the
    // loop with an error, so `i` is always a character boundary.
    while let Some(&b) = bytes.get(i) {
        let single = |tok| Token {
            tok,
            span: Span::new(i, i + 1),
        };
        match b {
            b' ' | b'\t' | b'\n' | b'\r' => {
                i += 1;
                continue;
            }
            b'0'..=b'9' => {
                let (token, end) = number(text, i)?;
                tokens.push(token);
                i = end;
                continue;
            }
            b'A'..=b'Z' | b'a'..=b'z' | b'_' => {
                let end = scan(bytes, i, is_ident_byte);
                let name = text.get(i..end).unwrap_or("").to_string();
                tokens.push(Token {
                    tok: Tok::Ident(name),
                    span: Span::new(i, end),
                });
                i = end;
                continue;
            }
            b'*' if bytes.get(i + 1) == Some(&b'*') => {
                return Err(ExprError::new(
                    Span::new(i, i + 2),
                    "`**` is not an operator",
                    "write powers with `^`, e.g. `x^2`",
                ));
            }
            b'+' => tokens.push(single(Tok::Plus)),
            b'-' => tokens.push(single(Tok::Minus)),
            b'*' => tokens.push(single(Tok::Star)),
            b'/' => tokens.push(single(Tok::Slash)),
            b'^' => tokens.push(single(Tok::Caret)),
            b'(' => tokens.push(single(Tok::LParen)),
            b')' => tokens.push(single(Tok::RParen)),
            b',' => tokens.push(single(Tok::Comma)),
            b'.' => tokens.push(single(Tok::Dot)),
            _ => return Err(unexpected_character(text, i)),
        }
        i += 1;
    }
    tokens.push(Token {
        tok: Tok::End,
        span: Span::new(text.len(), text.len()),
    });
    Ok(tokens)
}

fn scan(bytes: &[u8], mut i: usize, keep: impl Fn(u8) -> bool) -> usize {
    while bytes.get(i).is_some_and(|&b| keep(b)) {
        i += 1;
    }
    i
}

fn unexpected_character(text: &str, i: usize) -> ExprError {
    let c = text.get(i..).and_then(|s| s.chars().next()).unwrap_or('?');
    let span = Span::new(i, i + c.len_utf8());
    let help = match c {
        '=' => "an expression has no `=`: write only its right-hand side".to_string(),
        '[' | ']' | '{' | '}' => "group with parentheses `(` and `)`".to_string(),
        _ => LANGUAGE.to_string(),
    };
    ExprError::new(span, format!("unexpected character `{c}`"), help)
}

/// A number starting at `start`: digits, an optional fraction, an optional exponent.
fn number(text: &str, start: usize) -> Result<(Token, usize), ExprError> {
    let bytes = text.as_bytes();
    let int_end = scan(bytes, start, |b| b.is_ascii_digit());
    let mut end = int_end;
    let mut frac = "";
    if bytes.get(end) == Some(&b'.') {
        match bytes.get(end + 1) {
            Some(d) if d.is_ascii_digit() => {
                let frac_start = end + 1;
                end = scan(bytes, frac_start, |b| b.is_ascii_digit());
                frac = text.get(frac_start..end).unwrap_or("");
            }
            // `2.sin()`: the dot starts a method call, not a fraction.
            Some(&c) if c.is_ascii_alphabetic() || c == b'_' => {}
            // `2.` as in Rust: a number with an empty fraction.
            _ => end += 1,
        }
    }
    let mut exponent: i64 = 0;
    if matches!(bytes.get(end), Some(b'e' | b'E')) {
        let mut j = end + 1;
        let negative = bytes.get(j) == Some(&b'-');
        if matches!(bytes.get(j), Some(b'+' | b'-')) {
            j += 1;
        }
        if bytes.get(j).is_some_and(u8::is_ascii_digit) {
            let digits_end = scan(bytes, j, |b| b.is_ascii_digit());
            let digits = text.get(j..digits_end).unwrap_or("");
            let value = digits
                .parse::<u32>()
                .ok()
                .filter(|&v| v <= MAX_EXPONENT)
                .ok_or_else(|| {
                    ExprError::new(
                        Span::new(end, digits_end),
                        format!("exponent `{}` is too large", text.get(end..digits_end).unwrap_or("")),
                        format!("exponents of number literals are limited to {MAX_EXPONENT} in size"),
                    )
                })?;
            exponent = if negative { -i64::from(value) } else { i64::from(value) };
            end = digits_end;
        }
    }
    let literal = text.get(start..end).unwrap_or("");
    if bytes.get(end).is_some_and(|&b| is_ident_byte(b)) {
        let suffix_end = scan(bytes, end, is_ident_byte);
        let suffix = text.get(end..suffix_end).unwrap_or("");
        let help = if suffix.starts_with(['e', 'E']) {
            "an exponent needs digits, e.g. `1e-3`; to multiply, write `2*x`"
        } else {
            "numbers take no type suffix (`2.0`, not `2.0_f64`); to multiply, write `2*x`"
        };
        return Err(ExprError::new(
            Span::new(end, suffix_end),
            format!("unexpected `{suffix}` right after the number `{literal}`"),
            help,
        ));
    }
    let int = text.get(start..int_end).unwrap_or("");
    let digits = int.len() + frac.len();
    if digits > MAX_DIGITS {
        // The digits are ASCII, so any byte is a boundary; show only the start of the number.
        let shown = literal.get(..12).unwrap_or(literal);
        return Err(ExprError::new(
            Span::new(start, end),
            format!("the number `{shown}...` has {digits} digits"),
            format!(
                "number literals are limited to {MAX_DIGITS} digits; write it with fewer, using an exponent if needed (`1.5e300`)"
            ),
        ));
    }
    let value = decimal(int, frac, exponent).ok_or_else(|| {
        ExprError::new(
            Span::new(start, end),
            format!("the number `{literal}` is too long"),
            "write it with fewer digits",
        )
    })?;
    Ok((
        Token {
            tok: Tok::Number(value),
            span: Span::new(start, end),
        },
        end,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<Tok> {
        lex(text).unwrap().into_iter().map(|t| t.tok).collect()
    }

    fn q(n: i64, d: i64) -> Tok {
        Tok::Number(BigRational::new(n.into(), d.into()))
    }

    #[test]
    fn numbers() {
        assert_eq!(kinds("0.15"), vec![q(3, 20), Tok::End]);
        assert_eq!(kinds("1e-3"), vec![q(1, 1000), Tok::End]);
        assert_eq!(kinds("2.5E+2"), vec![q(250, 1), Tok::End]);
        assert_eq!(kinds("2."), vec![q(2, 1), Tok::End]);
        assert_eq!(
            kinds("2.sin()"),
            vec![
                q(2, 1),
                Tok::Dot,
                Tok::Ident("sin".into()),
                Tok::LParen,
                Tok::RParen,
                Tok::End
            ]
        );
    }

    #[test]
    fn rejects() {
        let e = lex("2.0_f64").unwrap_err();
        assert_eq!(e.span, Span::new(3, 7));
        assert!(lex("x ** 2").unwrap_err().message.contains("`**`"));
        assert!(lex("1e").unwrap_err().help.contains("exponent"));
        assert!(lex("1e99999").unwrap_err().message.contains("too large"));
        let long = format!("0.{}", "3".repeat(1000));
        let e = lex(&long).unwrap_err();
        assert_eq!(
            (e.span, e.message.as_str()),
            (Span::new(0, 1002), "the number `0.3333333333...` has 1001 digits")
        );
        assert!(lex(&"7".repeat(1000)).is_ok());
        assert_eq!(lex("a # b").unwrap_err().span, Span::new(2, 3));
        assert_eq!(lex("é").unwrap_err().span, Span::new(0, 2));
    }

    #[test]
    fn identifiers() {
        assert!(is_identifier("theta_dot"));
        assert!(is_identifier("_x1"));
        assert!(!is_identifier("1x"));
        assert!(!is_identifier("a b"));
        assert!(!is_identifier(""));
    }
}

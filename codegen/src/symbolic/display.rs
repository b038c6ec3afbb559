//! Readable infix printing.
//!
//! Terms are printed in canonical order, joined by ` + ` and ` - `; a term is its coefficient
//! (omitted when it is ±1 and there are other factors) followed by its factors joined by `*`:
//! `2*x*y^-1*cos(th1 - th2)`. Powers that are atoms print as `sqrt(b)` for exponent 1/2 and as
//! `(b)^(r)` otherwise. Symbol names come from a callback, so the same expression can be shown
//! with the names of a spec. `Display` and `Debug` on [`Expr`] use the names `s0`, `s1`, ...

use std::fmt::{self, Write};

use num_traits::{One, Signed};

use super::expr::Term;
use super::{Atom, Expr, Rational, Symbol, Trig};

/// An [`Expr`] together with a naming callback, printable with `{}`.
pub struct ExprDisplay<'a> {
    expr: &'a Expr,
    names: &'a dyn Fn(Symbol) -> String,
}

impl Expr {
    /// A printable view with symbol names from `names`.
    pub fn display<'a>(&'a self, names: &'a dyn Fn(Symbol) -> String) -> ExprDisplay<'a> {
        ExprDisplay { expr: self, names }
    }
}

fn default_name(s: Symbol) -> String {
    format!("s{}", s.0)
}

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_expr(self, &default_name, f)
    }
}

impl fmt::Debug for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_expr(self, &default_name, f)
    }
}

impl fmt::Display for ExprDisplay<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_expr(self.expr, self.names, f)
    }
}

fn write_expr(e: &Expr, names: &dyn Fn(Symbol) -> String, f: &mut dyn Write) -> fmt::Result {
    let terms = e.terms_slice();
    if terms.is_empty() {
        return f.write_str("0");
    }
    for (i, t) in terms.iter().enumerate() {
        let negative = t.coeff.is_negative();
        match (i, negative) {
            (0, false) => {}
            (0, true) => f.write_str("-")?,
            (_, false) => f.write_str(" + ")?,
            (_, true) => f.write_str(" - ")?,
        }
        write_term(t, names, f)?;
    }
    Ok(())
}

/// The magnitude of the term (its sign is printed by the caller).
fn write_term(t: &Term, names: &dyn Fn(Symbol) -> String, f: &mut dyn Write) -> fmt::Result {
    let c = t.coeff.abs();
    let bare = t.mono.is_one() && t.trig == Trig::One;
    let mut first = true;
    if bare || !c.is_one() {
        write_rational(&c, f)?;
        first = false;
    }
    for (a, e) in t.mono.factors() {
        if !first {
            f.write_str("*")?;
        }
        first = false;
        write_atom(a, names, f)?;
        if *e != 1 {
            write!(f, "^{e}")?;
        }
    }
    if t.trig == Trig::One {
        return Ok(());
    }
    if !first {
        f.write_str("*")?;
    }
    write_kernel(&t.trig, names, f)
}

/// `sin(a)` or `cos(a)`; nothing for the kernel `One`.
pub(crate) fn write_kernel(k: &Trig, names: &dyn Fn(Symbol) -> String, f: &mut dyn Write) -> fmt::Result {
    let (name, arg) = match k {
        Trig::One => return Ok(()),
        Trig::Sin(a) => ("sin", a),
        Trig::Cos(a) => ("cos", a),
    };
    write!(f, "{name}(")?;
    write_expr(arg, names, f)?;
    f.write_str(")")
}

pub(crate) fn write_rational(c: &Rational, f: &mut dyn Write) -> fmt::Result {
    if c.is_integer() {
        write!(f, "{}", c.numer())
    } else {
        write!(f, "{}/{}", c.numer(), c.denom())
    }
}

pub(crate) fn write_atom(a: &Atom, names: &dyn Fn(Symbol) -> String, f: &mut dyn Write) -> fmt::Result {
    match a {
        Atom::Symbol(s) => f.write_str(&names(*s)),
        Atom::Pi => f.write_str("pi"),
        Atom::Pow(b, r) => {
            if *r.numer() == 1.into() && *r.denom() == 2.into() {
                f.write_str("sqrt(")?;
                write_expr(b, names, f)?;
                return f.write_str(")");
            }
            f.write_str("(")?;
            write_expr(b, names, f)?;
            f.write_str(")^(")?;
            write_rational(r, f)?;
            f.write_str(")")
        }
        Atom::Func(func, arg) => {
            write!(f, "{}(", func.name())?;
            write_expr(arg, names, f)?;
            f.write_str(")")
        }
    }
}

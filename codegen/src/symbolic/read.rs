//! Reading printed expressions back: text in the spec expression language (as [`super::display`]
//! and [`super::collect`] print it) to the canonical form, names resolved by a callback.
//!
//! Both printers claim that their text denotes the expression it was printed from; this is how
//! that claim is checked. The operations are those of the spec converter
//! (`mechanics::convert`), without definitions or source locations: a name is a symbol or `pi`.

use model_spec::{BinOp, Func, RawExpr, RawKind, parse_expression};

use super::{Expr, Symbol};

impl Expr {
    /// The canonical form of `text`, each name other than `pi` resolved by `symbol`; `Err` with
    /// a message on a syntax error, an unknown name or an operation without exact result.
    pub fn parse(text: &str, symbol: &dyn Fn(&str) -> Option<Symbol>) -> Result<Expr, String> {
        let raw = parse_expression(text).map_err(|e| e.to_string())?;
        read(&raw, symbol)
    }
}

fn read(e: &RawExpr, symbol: &dyn Fn(&str) -> Option<Symbol>) -> Result<Expr, String> {
    let go = |a: &RawExpr| read(a, symbol);
    let exact = |r: Result<Expr, super::SymbolicError>| r.map_err(|x| x.to_string());
    Ok(match &e.kind {
        RawKind::Number(r) => Expr::constant(r.clone()),
        RawKind::Name(n) if n == "pi" => Expr::pi(),
        RawKind::Name(n) => Expr::symbol(symbol(n).ok_or_else(|| format!("unknown name `{n}`"))?),
        RawKind::Neg(a) => go(a)?.neg(),
        RawKind::Binary(op, a, b) => {
            let (a, b) = (go(a)?, go(b)?);
            match op {
                BinOp::Add => a.add(&b),
                BinOp::Sub => a.sub(&b),
                BinOp::Mul => a.mul(&b),
                BinOp::Div => exact(a.div(&b))?,
                BinOp::Pow => exact(a.pow(&b))?,
            }
        }
        RawKind::Call(f, a) => {
            let a = go(a)?;
            match f {
                Func::Sin => a.sin(),
                Func::Cos => a.cos(),
                Func::Tan => a.tan(),
                Func::Exp => a.exp(),
                Func::Ln => exact(a.ln())?,
                Func::Sqrt => exact(a.sqrt())?,
                Func::Abs => a.abs(),
            }
        }
    })
}

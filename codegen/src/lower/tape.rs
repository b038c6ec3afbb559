//! A straight-line SSA tape with common-subexpression elimination.
//!
//! Values are numbered in creation order; an operation that already exists (same operator, same
//! operands, same literal bits) returns the existing value, so shared subexpressions are computed
//! once. Creation order follows the canonical term order of the expressions lowered, which makes
//! the tape, and the code emitted from it, deterministic.

use std::collections::HashMap;

/// A value of a tape: the index of the operation that computes it in [`Tape::ops`], and of its
/// register in an evaluation. An operation's operands always come before it.
pub type Val = u32;

/// Where a kernel reads its inputs from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Input {
    /// Reduced state component, in state order.
    State(u16),
    /// The time `t` (read by kernels of models with time-dependent forces or moving
    /// constraints).
    Time,
    /// Group coordinate, in group order.
    Group(u16),
    /// Raw parameter value (only the constants kernel reads these).
    Param(u16),
    /// Precomputed parameter-only subexpression.
    Constant(u32),
}

/// One operation of a tape, in IEEE double precision, each evaluated exactly as the Rust
/// expression the emitter writes for it (`a + b`, `a.powf(e)`, `a.sin()`, ...), so that the
/// interpreter and the compiled code round alike.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Op {
    /// The value of an input.
    Input(Input),
    /// An f64 literal, stored by bits so that operations hash exactly.
    Literal(u64),
    /// `a + b`.
    Add(Val, Val),
    /// `a - b`.
    Sub(Val, Val),
    /// `a * b`.
    Mul(Val, Val),
    /// `a / b`.
    Div(Val, Val),
    /// `-a`.
    Neg(Val),
    /// `a.powf(e)` for the f64 exponent `e`, stored by bits: a power with a non-integer
    /// rational exponent (integer powers are products and quotients, a half power is `Sqrt`),
    /// NaN for a negative base.
    Powf(Val, u64),
    /// `a.sqrt()`.
    Sqrt(Val),
    /// `a.abs()`.
    Abs(Val),
    /// `a.sin()`.
    Sin(Val),
    /// `a.cos()`.
    Cos(Val),
    /// `a.tan()`.
    Tan(Val),
    /// `a.exp()`.
    Exp(Val),
    /// `a.ln()`, the natural logarithm.
    Ln(Val),
}

/// A straight-line program: operations in evaluation order, each one's operands earlier, no
/// operation twice.
#[derive(Clone, Debug, Default)]
pub struct Tape {
    /// The operations; the value of `ops[i]` is [`Val`] `i`.
    pub ops: Vec<Op>,
    index: HashMap<Op, Val>,
}

impl Tape {
    /// Appends `op` unless the tape holds it already; the value of `op` either way.
    pub(crate) fn push(&mut self, op: Op) -> Val {
        if let Some(&v) = self.index.get(&op) {
            return v;
        }
        let v = self.ops.len() as Val;
        self.ops.push(op);
        self.index.insert(op, v);
        v
    }

    /// The value of the literal `x` (pushed when new).
    pub(crate) fn literal(&mut self, x: f64) -> Val {
        self.push(Op::Literal(x.to_bits()))
    }

    /// The value of the input `i` (pushed when new).
    pub(crate) fn input(&mut self, i: Input) -> Val {
        self.push(Op::Input(i))
    }

    /// Literal value of `v`, if it is one.
    pub fn as_literal(&self, v: Val) -> Option<f64> {
        match self.ops[v as usize] {
            Op::Literal(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }
}

/// One named output array of a kernel: only the entries that are not identically zero.
#[derive(Clone, Debug)]
pub struct OutputArray {
    /// The array's name, which the emitter uses as the output parameter's name
    /// (`g_conservative`, `dn`; the list is in the module docs of [`crate::lower`]).
    pub name: &'static str,
    /// The array's full length, zero entries included.
    pub len: usize,
    /// `(index, value)` of each entry that is not identically zero, by increasing index; the
    /// others are 0.
    pub entries: Vec<(usize, Val)>,
}

/// A straight-line function from inputs to output arrays.
#[derive(Clone, Debug, Default)]
pub struct Kernel {
    /// The operations computing every output entry.
    pub tape: Tape,
    /// The output arrays, in the order of the emitted function's parameters.
    pub outputs: Vec<OutputArray>,
}

impl Kernel {
    /// The output array called `name`, `None` when the kernel has none (`drift` exists only
    /// for affine kinematics).
    pub fn output(&self, name: &str) -> Option<&OutputArray> {
        self.outputs.iter().find(|o| o.name == name)
    }

    /// Which kinds of input the kernel reads (so emitted functions take only what they use).
    pub fn reads(&self, pred: impl Fn(Input) -> bool) -> bool {
        self.tape.ops.iter().any(|op| matches!(op, Op::Input(i) if pred(*i)))
    }
}

//! A straight-line SSA tape with common-subexpression elimination.
//!
//! Values are numbered in creation order; an operation that already exists (same operator, same
//! operands, same literal bits) returns the existing value, so shared subexpressions are computed
//! once. Creation order follows the canonical term order of the expressions lowered, which makes
//! the tape, and the code emitted from it, deterministic.

use std::collections::HashMap;

pub type Val = u32;

/// Where a kernel reads its inputs from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Input {
    /// Reduced state component, in state order.
    State(u16),
    Time,
    /// Group coordinate, in group order.
    Group(u16),
    /// Raw parameter value (only the constants kernel reads these).
    Param(u16),
    /// Precomputed parameter-only subexpression.
    Constant(u32),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Op {
    Input(Input),
    /// An f64 literal, stored by bits so that operations hash exactly.
    Literal(u64),
    Add(Val, Val),
    Sub(Val, Val),
    Mul(Val, Val),
    Div(Val, Val),
    Neg(Val),
    Powf(Val, u64),
    Sqrt(Val),
    Abs(Val),
    Sin(Val),
    Cos(Val),
    Tan(Val),
    Exp(Val),
    Ln(Val),
}

#[derive(Clone, Debug, Default)]
pub struct Tape {
    pub ops: Vec<Op>,
    index: HashMap<Op, Val>,
}

impl Tape {
    pub fn push(&mut self, op: Op) -> Val {
        if let Some(&v) = self.index.get(&op) {
            return v;
        }
        let v = self.ops.len() as Val;
        self.ops.push(op);
        self.index.insert(op, v);
        v
    }

    pub fn literal(&mut self, x: f64) -> Val {
        self.push(Op::Literal(x.to_bits()))
    }

    pub fn input(&mut self, i: Input) -> Val {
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
    pub name: &'static str,
    pub len: usize,
    pub entries: Vec<(usize, Val)>,
}

/// A straight-line function from inputs to output arrays.
#[derive(Clone, Debug, Default)]
pub struct Kernel {
    pub tape: Tape,
    pub outputs: Vec<OutputArray>,
}

impl Kernel {
    pub fn output(&self, name: &str) -> Option<&OutputArray> {
        self.outputs.iter().find(|o| o.name == name)
    }

    /// Which kinds of input the kernel reads (so emitted functions take only what they use).
    pub fn reads(&self, pred: impl Fn(Input) -> bool) -> bool {
        self.tape.ops.iter().any(|op| matches!(op, Op::Input(i) if pred(*i)))
    }
}

//! One kernel as a Rust function body: `let` bindings for the live operations of the tape (in
//! tape order), inputs and literals inlined, then one assignment per nonzero output entry.

use crate::lower::{Input, Kernel, Op, Val};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

pub fn float(x: f64) -> TokenStream {
    if x.is_nan() {
        quote!(f64::NAN)
    } else if x.is_infinite() {
        if x > 0.0 {
            quote!(f64::INFINITY)
        } else {
            quote!((-f64::INFINITY))
        }
    } else if x.is_sign_negative() {
        let lit = Literal::f64_suffixed(-x);
        quote!((-#lit))
    } else {
        let lit = Literal::f64_suffixed(x);
        quote!(#lit)
    }
}

fn index(i: usize) -> Literal {
    Literal::usize_unsuffixed(i)
}

/// Names of the kernel's input arrays.
pub struct Inputs {
    pub state: Ident,
    pub time: Ident,
    pub group: Ident,
    pub params: Ident,
    pub constants: Ident,
    /// Literals as `S::from_f64(..)`, for a kernel generic over the scalar `S`.
    pub generic: bool,
}

impl Default for Inputs {
    fn default() -> Self {
        Inputs {
            state: format_ident!("x"),
            time: format_ident!("t"),
            group: format_ident!("grp"),
            params: format_ident!("p"),
            constants: format_ident!("k"),
            generic: false,
        }
    }
}

fn live(kernel: &Kernel) -> Vec<bool> {
    let ops = &kernel.tape.ops;
    let mut live = vec![false; ops.len()];
    for out in &kernel.outputs {
        for &(_, v) in &out.entries {
            live[v as usize] = true;
        }
    }
    for i in (0..ops.len()).rev() {
        if !live[i] {
            continue;
        }
        let mut mark = |v: Val| live[v as usize] = true;
        match ops[i] {
            Op::Input(_) | Op::Literal(_) => {}
            Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) => {
                mark(a);
                mark(b);
            }
            Op::Neg(a)
            | Op::Powf(a, _)
            | Op::Sqrt(a)
            | Op::Abs(a)
            | Op::Sin(a)
            | Op::Cos(a)
            | Op::Tan(a)
            | Op::Exp(a)
            | Op::Ln(a) => mark(a),
        }
    }
    live
}

pub fn body(kernel: &Kernel, inputs: &Inputs) -> TokenStream {
    let ops = &kernel.tape.ops;
    let live = live(kernel);
    let operand = |v: Val| -> TokenStream {
        match ops[v as usize] {
            Op::Literal(bits) => scalar(float(f64::from_bits(bits)), inputs),
            Op::Input(input) => input_tokens(input, inputs),
            _ => {
                let id = Ident::new(&format!("v{v}"), Span::call_site());
                quote!(#id)
            }
        }
    };
    let mut statements = Vec::new();
    for (i, op) in ops.iter().enumerate() {
        if !live[i] {
            continue;
        }
        let value = match *op {
            Op::Input(_) | Op::Literal(_) => continue,
            Op::Add(a, b) => {
                let (a, b) = (operand(a), operand(b));
                quote!(#a + #b)
            }
            Op::Sub(a, b) => {
                let (a, b) = (operand(a), operand(b));
                quote!(#a - #b)
            }
            Op::Mul(a, b) => {
                let (a, b) = (operand(a), operand(b));
                quote!(#a * #b)
            }
            Op::Div(a, b) => {
                let (a, b) = (operand(a), operand(b));
                quote!(#a / #b)
            }
            Op::Neg(a) => {
                let a = operand(a);
                quote!(-#a)
            }
            Op::Powf(a, bits) => {
                let (a, e) = (operand(a), float(f64::from_bits(bits)));
                quote!(#a.powf(#e))
            }
            Op::Sqrt(a) => unary(operand(a), "sqrt"),
            Op::Abs(a) => unary(operand(a), "abs"),
            Op::Sin(a) => unary(operand(a), "sin"),
            Op::Cos(a) => unary(operand(a), "cos"),
            Op::Tan(a) => unary(operand(a), "tan"),
            Op::Exp(a) => unary(operand(a), "exp"),
            Op::Ln(a) => unary(operand(a), "ln"),
        };
        let id = Ident::new(&format!("v{i}"), Span::call_site());
        statements.push(quote!(let #id = #value;));
    }
    for out in &kernel.outputs {
        let name = format_ident!("{}", out.name);
        for &(i, v) in &out.entries {
            let (i, v) = (index(i), operand(v));
            statements.push(quote!(#name[#i] = #v;));
        }
    }
    quote!(#(#statements)*)
}

/// An `f64` constant as an operand: itself, or lifted into the scalar of a generic kernel.
fn scalar(value: TokenStream, names: &Inputs) -> TokenStream {
    if names.generic {
        quote!(S::from_f64(#value))
    } else {
        value
    }
}

fn unary(a: TokenStream, method: &str) -> TokenStream {
    let m = Ident::new(method, Span::call_site());
    quote!(#a.#m())
}

fn input_tokens(input: Input, names: &Inputs) -> TokenStream {
    match input {
        Input::State(i) => {
            let (x, i) = (&names.state, index(i as usize));
            quote!(#x[#i])
        }
        Input::Time => {
            let t = &names.time;
            quote!(#t)
        }
        Input::Group(i) => {
            let (g, i) = (&names.group, index(i as usize));
            quote!(#g[#i])
        }
        Input::Param(i) => {
            let (p, i) = (&names.params, index(i as usize));
            quote!(#p[#i])
        }
        Input::Constant(u32::MAX) => scalar(quote!(f64::NAN), names),
        Input::Constant(i) => {
            let (k, i) = (&names.constants, index(i as usize));
            quote!(#k[#i])
        }
    }
}

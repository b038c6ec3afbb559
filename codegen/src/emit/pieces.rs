//! The generated module of a structured model: its pieces as functions generic over the scalar
//! (`sleigh_generated::scalar::Scalar`), their `Pieces` implementation, and the model as
//! `sleigh_generated::structured::Structured` of them.

use super::idents::type_name;
use super::kernel::{Inputs, body, float};
use super::model::{header, info_literal};
use crate::lower::{PIECES, StructuredProgram};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};
use sleigh_generated::structured::Piece;

/// Rust source of the module for the structured `program`, formatted.
pub fn emit_structured(program: &StructuredProgram, file: &str) -> Result<String, String> {
    let parsed: syn::File =
        syn::parse2(tokens(program)).map_err(|e| format!("internal error: generated code does not parse: {e}"))?;
    Ok(header(&program.info, file) + &prettyplease::unparse(&parsed))
}

fn piece_name(piece: Piece) -> &'static str {
    match piece {
        Piece::Coordinates => "Coordinates",
        Piece::Rates => "Rates",
        Piece::Poses => "Poses",
        Piece::Inertias => "Inertias",
        Piece::Potential => "Potential",
        Piece::Rayleigh => "Rayleigh",
        Piece::Forces => "Forces",
        Piece::Outputs => "Outputs",
        Piece::Constraints => "Constraints",
    }
}

fn usizes(v: &[usize]) -> TokenStream {
    let v = v.iter().map(|i| Literal::usize_unsuffixed(*i));
    quote!(vec![#(#v),*])
}

fn tokens(program: &StructuredProgram) -> TokenStream {
    let info = &program.info;
    let model = type_name(&info.name);
    let pieces_ty = format_ident!("{}Pieces", model);
    let generic = Inputs {
        state: format_ident!("z"),
        generic: true,
        ..Inputs::default()
    };
    let constants_body = body(&program.constants, &generic);
    let mut fns = Vec::new();
    let mut arms = Vec::new();
    for (piece, kernel) in PIECES.iter().zip(&program.pieces) {
        let name = piece_name(*piece);
        let fname = format_ident!("piece_{}", name.to_lowercase());
        let variant = format_ident!("{}", name);
        let b = body(kernel, &generic);
        fns.push(quote! {
            #[allow(unused_variables, clippy::all)]
            fn #fname<S: Scalar>(k: &[S], t: S, z: &[S], out: &mut [S]) { #b }
        });
        arms.push(quote!(Piece::#variant => #fname(k, t, z, out),));
    }
    let l = &program.layout;
    let lit = Literal::usize_unsuffixed;
    let (n, kv, s, b, o, c) = (
        lit(l.coordinates),
        lit(l.velocities),
        lit(l.shapes),
        lit(l.bodies),
        lit(l.outputs),
        lit(l.constants),
    );
    let m = lit(l.constraints);
    let (velocity_state, shape_state, group) = (
        usizes(&l.velocity_state),
        usizes(&l.shape_state),
        usizes(&l.group_coordinates),
    );
    let shape_rates: Vec<TokenStream> = l.shape_rates.iter().map(|x| float(*x)).collect();
    let info_literal = info_literal(info);
    let model_doc = format!(
        " The `{}` model (structured: its pieces, assembled at run time): {}",
        info.name, info.description
    );
    let pieces_doc = format!(" The generated pieces of [`{model}`].");
    quote! {
        use sleigh_generated::ModelInfo;
        use sleigh_generated::scalar::Scalar;
        use sleigh_generated::structured::{Described, Layout, Piece, Pieces, Structured};

        #[doc = #pieces_doc]
        #[derive(Clone, Copy, Debug, Default)]
        pub struct #pieces_ty;

        #[doc = #model_doc]
        pub type #model = Structured<#pieces_ty>;

        #(#fns)*

        impl Pieces for #pieces_ty {
            #[allow(unused_variables, clippy::all)]
            fn constants<S: Scalar>(&self, p: &[S], k: &mut [S]) { #constants_body }

            fn piece<S: Scalar>(&self, piece: Piece, k: &[S], t: S, z: &[S], out: &mut [S]) {
                match piece {
                    #(#arms)*
                }
            }
        }

        impl Described for #pieces_ty {
            fn describe() -> (ModelInfo, Layout) {
                let info = #info_literal;
                let layout = Layout {
                    coordinates: #n,
                    velocities: #kv,
                    shapes: #s,
                    bodies: #b,
                    outputs: #o,
                    constraints: #m,
                    constants: #c,
                    velocity_state: #velocity_state,
                    shape_state: #shape_state,
                    group_coordinates: #group,
                    shape_rates: vec![#(#shape_rates),*],
                };
                (info, layout)
            }
        }
    }
}

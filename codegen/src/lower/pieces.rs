//! Lowering of a structured model's pieces: one kernel per `sleigh_generated::structured::Piece`,
//! each reading the piece inputs `z = [q, q_dot, nu, shapes]` as [`Input::State`], the time and
//! the shared parameter-only constants. Each kernel has one output array, `out`.

use super::array;
use super::factor::{self, Constants, Lowerer, to_f64};
use super::tape::{Input, Kernel, OutputArray};
use crate::mechanics::DerivedPieces;
use crate::symbolic::{Expr, Symbol};
use sleigh_generated::ModelInfo;
use sleigh_generated::structured::{Layout, Piece};

/// Every piece, in the order of [`StructuredProgram::pieces`].
pub const PIECES: [Piece; 9] = [
    Piece::Coordinates,
    Piece::Rates,
    Piece::Poses,
    Piece::Inertias,
    Piece::Potential,
    Piece::Rayleigh,
    Piece::Forces,
    Piece::Outputs,
    Piece::Constraints,
];

/// Everything needed to emit or interpret one structured model.
#[derive(Debug)]
pub struct StructuredProgram {
    /// The model's names, parameter defaults and spec hash.
    pub info: ModelInfo,
    /// Sizes and index maps.
    pub layout: Layout,
    /// From the raw parameters to the hoisted constants `k`.
    pub constants: Kernel,
    /// One kernel per piece, in the order of [`PIECES`].
    pub pieces: Vec<Kernel>,
}

impl StructuredProgram {
    /// The kernel of `piece`.
    pub fn kernel(&self, piece: Piece) -> &Kernel {
        let i = PIECES.iter().position(|p| *p == piece).unwrap_or(0);
        &self.pieces[i]
    }
}

/// The kernels of `d`, with `info` describing the model.
pub(crate) fn lower_pieces(d: &DerivedPieces, info: ModelInfo) -> StructuredProgram {
    let sym = &d.symbols;
    let n = d.coordinates.len();
    let k = d.velocity_state.len();
    let shapes = d.shape_state.len();
    // Where each symbol sits in z; parameters are hoisted (None).
    let classify = |s: Symbol| -> Option<Input> {
        if sym.is_param(s) {
            return None;
        }
        if s == sym.time() {
            return Some(Input::Time);
        }
        let slot = (0..n)
            .find(|&i| sym.coord(i) == s)
            .or_else(|| (0..n).find(|&i| sym.coord_rate(i) == s).map(|i| n + i))
            .or_else(|| (0..k).find(|&a| sym.velocity(a) == s).map(|a| 2 * n + a))
            .or_else(|| (0..shapes).find(|&j| sym.shape(j) == s).map(|j| 2 * n + k + j));
        // The pieces read nothing else (checked when they were derived); NaN shows up in any test.
        Some(slot.map_or(Input::Constant(u32::MAX), |i| Input::State(i as u16)))
    };
    let mut constants = Constants::default();
    let mut kernel = |exprs: &[Expr]| {
        let mut lowerer = Lowerer::new(&mut constants, &classify);
        let outputs = vec![array("out", exprs, &mut lowerer)];
        Kernel {
            tape: lowerer.tape,
            outputs,
        }
    };
    let pieces = PIECES
        .iter()
        .map(|piece| match piece {
            Piece::Coordinates => kernel(&d.coordinates),
            Piece::Rates => kernel(&d.rates),
            Piece::Poses => kernel(&d.poses),
            Piece::Inertias => kernel(&d.inertias),
            Piece::Potential => kernel(std::slice::from_ref(&d.potential)),
            Piece::Rayleigh => kernel(std::slice::from_ref(&d.rayleigh)),
            Piece::Forces => kernel(&d.forces),
            Piece::Outputs => kernel(&d.outputs),
            Piece::Constraints => kernel(&d.constraints),
        })
        .collect();
    let (tape, entries) = factor::lower_constants(&constants, sym.param_count());
    let constant_count = constants.exprs.len();
    let layout = Layout {
        coordinates: n,
        velocities: k,
        shapes,
        bodies: d.poses.len() / 3,
        outputs: d.outputs.len(),
        constraints: d.constraints.len() / n.max(1),
        constants: constant_count,
        velocity_state: d.velocity_state.clone(),
        shape_state: d.shape_state.clone(),
        group_coordinates: d.group_coordinates.clone(),
        shape_rates: d.shape_rates.iter().flatten().map(to_f64).collect(),
    };
    StructuredProgram {
        info,
        layout,
        constants: Kernel {
            tape,
            outputs: vec![OutputArray {
                name: "k",
                len: constant_count,
                entries,
            }],
        },
        pieces,
    }
}

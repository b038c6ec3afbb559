//! Structured models in the generator: a spec's pieces lowered to kernels and checked on the
//! assembled model ([`program`]), and their interpreter ([`TapePieces`]). The mathematics of
//! the assembly is in `sleigh_generated::structured`; what is symbolic and what numeric, in
//! [`crate::mechanics::derive_pieces`].

use crate::interpret::execute;
use crate::lower::{Input, Kernel, StructuredProgram, lower_pieces};
use crate::mechanics::{Refusal, check_assembled, derive_pieces};
use model_spec::Spec;
use sleigh_generated::scalar::Scalar;
use sleigh_generated::structured::{Piece, Pieces, Structured};
use std::sync::Arc;

/// The structured program of `spec`, checked: `Err` with the reason when the spec is outside
/// what the structured form assembles, or with the diagnostic when it breaks the contract.
pub fn program(spec: &Spec) -> Result<Arc<StructuredProgram>, Refusal> {
    if spec.symmetry.is_some() {
        // The symmetry is proved on the expanded N, g and f, which this form never builds.
        return Err(Refusal::Unsupported(
            "a declared [[symmetry]] is proved on the expanded equations".into(),
        ));
    }
    let derived = derive_pieces(spec)?;
    let mut velocity_indices = derived.velocity_state.clone();
    velocity_indices.sort_unstable();
    let info = crate::model_info(spec, velocity_indices, None);
    let program = Arc::new(lower_pieces(&derived, info));
    let model = Structured::new(
        TapePieces::new(program.clone()),
        program.info.clone(),
        program.layout.clone(),
    );
    check_assembled(spec, &derived, &model)?;
    Ok(program)
}

/// The pieces of a structured program, evaluated from their tapes over any scalar, operation
/// by operation as the compiled pieces compute them.
#[derive(Clone, Debug)]
pub struct TapePieces {
    program: Arc<StructuredProgram>,
}

impl TapePieces {
    /// The pieces of `program`.
    pub fn new(program: Arc<StructuredProgram>) -> Self {
        TapePieces { program }
    }
}

/// Writes the entries of `kernel`'s single output array from the registers into `out`.
fn write<S: Copy>(kernel: &Kernel, regs: &[S], out: &mut [S]) {
    for &(i, v) in &kernel.outputs[0].entries {
        out[i] = regs[v as usize];
    }
}

impl Pieces for TapePieces {
    fn constants<S: Scalar>(&self, p: &[S], k: &mut [S]) {
        let kernel = &self.program.constants;
        let mut regs = Vec::new();
        let input = |i: Input| match i {
            Input::Param(i) => p[i as usize],
            _ => S::from_f64(f64::NAN),
        };
        execute(&kernel.tape, input, &mut regs);
        write(kernel, &regs, k);
    }

    fn piece<S: Scalar>(&self, piece: Piece, k: &[S], t: S, z: &[S], out: &mut [S]) {
        let kernel = self.program.kernel(piece);
        let mut regs = Vec::new();
        let input = |i: Input| match i {
            Input::State(i) => z[i as usize],
            Input::Time => t,
            Input::Constant(i) => k.get(i as usize).copied().unwrap_or(S::from_f64(f64::NAN)),
            Input::Group(_) | Input::Param(_) => S::from_f64(f64::NAN),
        };
        execute(&kernel.tape, input, &mut regs);
        write(kernel, &regs, out);
    }
}

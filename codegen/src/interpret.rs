//! The interpreter: a spec read at run time, evaluated from the same kernels the emitter turns
//! into Rust.
//!
//! Each kernel's tape is executed operation by operation into a register file, then assembled
//! by the same `sleigh_generated::assemble` functions the generated code calls, so an
//! interpreted model performs exactly the floating-point operations of its compiled twin, in the
//! same order: the two agree to the last bit, and any difference is a bug in one of them.

use crate::lower::{Input, Kernel, Op, Program, StructuredProgram, Tape};
use crate::structured::TapePieces;
use sleigh_generated::assemble::{self, ForceParts};
use sleigh_generated::scalar::Scalar;
use sleigh_generated::structured::Structured;
use sleigh_generated::{Model, ModelInfo, Parts};
use std::cell::RefCell;
use std::sync::Arc;

/// A model evaluated from its [`Program`] (expanded) or [`StructuredProgram`] at run time, with
/// the numbers of the compiled model of the same spec and strategy; clones share the program.
#[derive(Clone)]
pub struct Interpreted(Inner);

#[derive(Clone)]
enum Inner {
    Expanded(Expanded),
    Structured(Box<Structured<TapePieces>>),
}

impl Interpreted {
    /// The model of an expanded `program` at its parameter defaults, every force part included.
    pub fn new(program: Arc<Program>) -> Self {
        Interpreted(Inner::Expanded(Expanded::new(program)))
    }

    /// The model of a structured `program` at its parameter defaults.
    pub fn structured(program: Arc<StructuredProgram>) -> Self {
        let (info, layout) = (program.info.clone(), program.layout.clone());
        let model = Structured::new(TapePieces::new(program), info, layout);
        Interpreted(Inner::Structured(Box::new(model)))
    }

    fn model(&self) -> &dyn Model {
        match &self.0 {
            Inner::Expanded(m) => m,
            Inner::Structured(m) => &**m,
        }
    }

    fn model_mut(&mut self) -> &mut dyn Model {
        match &mut self.0 {
            Inner::Expanded(m) => m,
            Inner::Structured(m) => &mut **m,
        }
    }
}

impl Model for Interpreted {
    fn info(&self) -> &ModelInfo {
        self.model().info()
    }
    fn dim(&self) -> usize {
        self.model().dim()
    }
    fn params(&self) -> &[f64] {
        self.model().params()
    }
    fn set_params(&mut self, values: &[f64]) {
        self.model_mut().set_params(values)
    }
    fn set_param(&mut self, index: usize, value: f64) {
        self.model_mut().set_param(index, value)
    }
    fn parts(&self) -> Parts {
        self.model().parts()
    }
    fn set_parts(&mut self, parts: Parts) {
        self.model_mut().set_parts(parts)
    }
    fn mass_matrix(&self, state: &[f64], out: &mut [f64]) {
        self.model().mass_matrix(state, out)
    }
    fn autonomous_force(&self, state: &[f64], out: &mut [f64]) {
        self.model().autonomous_force(state, out)
    }
    fn forcing(&self, t: f64, state: &[f64], out: &mut [f64]) {
        self.model().forcing(t, state, out)
    }
    fn rhs(&self, t: f64, state: &[f64], out: &mut [f64]) {
        self.model().rhs(t, state, out)
    }
    fn jacobian(&self, t: f64, state: &[f64], out: &mut [f64]) {
        self.model().jacobian(t, state, out)
    }
    fn rhs_and_jacobian(&self, t: f64, state: &[f64], rhs: &mut [f64], jac: &mut [f64]) {
        self.model().rhs_and_jacobian(t, state, rhs, jac)
    }
    fn param_jacobian(&self, t: f64, state: &[f64], out: &mut [f64]) {
        self.model().param_jacobian(t, state, out)
    }
    fn param_derivative(&self, t: f64, state: &[f64], rhs: &[f64], index: usize, out: &mut [f64]) {
        self.model().param_derivative(t, state, rhs, index, out)
    }
    fn rhs_jacobian_param(
        &self,
        t: f64,
        state: &[f64],
        index: usize,
        rhs: &mut [f64],
        jac: &mut [f64],
        dfdp: &mut [f64],
    ) {
        self.model().rhs_jacobian_param(t, state, index, rhs, jac, dfdp)
    }
    fn energy(&self, state: &[f64]) -> f64 {
        self.model().energy(state)
    }
    fn energy_at(&self, t: f64, state: &[f64]) -> f64 {
        self.model().energy_at(t, state)
    }
    fn energy_gradient(&self, state: &[f64], out: &mut [f64]) {
        self.model().energy_gradient(state, out)
    }
    fn energy_hessian(&self, state: &[f64], out: &mut [f64]) {
        self.model().energy_hessian(state, out)
    }
    fn power(&self, t: f64, state: &[f64]) -> f64 {
        self.model().power(t, state)
    }
    fn group_rates(&self, state: &[f64], group: &[f64], out: &mut [f64]) {
        self.model().group_rates(state, group, out)
    }
    fn group_rates_at(&self, t: f64, state: &[f64], group: &[f64], out: &mut [f64]) {
        self.model().group_rates_at(t, state, group, out)
    }
    fn outputs(&self, state: &[f64], group: &[f64], out: &mut [f64]) {
        self.model().outputs(state, group, out)
    }
    fn constraint_forces(&self, t: f64, state: &[f64], group: &[f64], out: &mut [f64]) {
        self.model().constraint_forces(t, state, group, out)
    }
}

/// The interpreter of an expanded [`Program`].
#[derive(Clone)]
struct Expanded {
    program: Arc<Program>,
    params: Vec<f64>,
    k: Vec<f64>,
    parts: Parts,
}

thread_local! {
    static REGISTERS: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
}

struct Inputs<'a> {
    params: &'a [f64],
    k: &'a [f64],
    t: f64,
    x: &'a [f64],
    group: &'a [f64],
}

/// Executes `tape` into `regs` over any scalar, reading its inputs through `input`: one value
/// per operation, each computed as the emitter writes it.
pub(crate) fn execute<S: Scalar>(tape: &Tape, input: impl Fn(Input) -> S, regs: &mut Vec<S>) {
    regs.clear();
    regs.reserve(tape.ops.len());
    for op in &tape.ops {
        let r = |v: u32| regs[v as usize];
        let value = match *op {
            Op::Input(i) => input(i),
            Op::Literal(bits) => S::from_f64(f64::from_bits(bits)),
            Op::Add(a, b) => r(a) + r(b),
            Op::Sub(a, b) => r(a) - r(b),
            Op::Mul(a, b) => r(a) * r(b),
            Op::Div(a, b) => r(a) / r(b),
            Op::Neg(a) => -r(a),
            Op::Powf(a, bits) => r(a).powf(f64::from_bits(bits)),
            Op::Sqrt(a) => r(a).sqrt(),
            Op::Abs(a) => r(a).abs(),
            Op::Sin(a) => r(a).sin(),
            Op::Cos(a) => r(a).cos(),
            Op::Tan(a) => r(a).tan(),
            Op::Exp(a) => r(a).exp(),
            Op::Ln(a) => r(a).ln(),
        };
        regs.push(value);
    }
}

/// Runs `kernel`, writing each output array (zero-filled first) into `outs`, in kernel order.
fn run(kernel: &Kernel, inputs: &Inputs, outs: &mut [&mut [f64]]) {
    REGISTERS.with(|cell| {
        let mut regs = cell.borrow_mut();
        let input = |i: Input| match i {
            Input::State(i) => inputs.x[i as usize],
            Input::Time => inputs.t,
            Input::Group(i) => inputs.group[i as usize],
            Input::Param(i) => inputs.params[i as usize],
            Input::Constant(i) => inputs.k.get(i as usize).copied().unwrap_or(f64::NAN),
        };
        execute(&kernel.tape, input, &mut regs);
        for (out, array) in outs.iter_mut().zip(&kernel.outputs) {
            out[..array.len].fill(0.0);
            for &(i, v) in &array.entries {
                out[i] = regs[v as usize];
            }
        }
    })
}

impl Expanded {
    fn new(program: Arc<Program>) -> Self {
        let params = program.info.parameter_defaults.clone();
        let mut m = Expanded {
            k: vec![0.0; program.constant_count],
            program,
            params,
            parts: Parts::ALL,
        };
        m.refresh_constants();
        m
    }

    fn refresh_constants(&mut self) {
        let mut k = vec![0.0; self.program.constant_count];
        let inputs = Inputs {
            params: &self.params,
            k: &[],
            t: 0.0,
            x: &[],
            group: &[],
        };
        run(&self.program.constants, &inputs, &mut [&mut k]);
        self.k = k;
    }

    fn inputs<'a>(&'a self, t: f64, x: &'a [f64], group: &'a [f64]) -> Inputs<'a> {
        Inputs {
            params: &self.params,
            k: &self.k,
            t,
            x,
            group,
        }
    }

    /// Runs the forces kernel: `N_vv` and the four force parts.
    fn forces(&self, t: f64, x: &[f64]) -> [Vec<f64>; 5] {
        let dim = self.program.dim;
        let k = self.program.velocity_indices.len();
        let mut a = [
            vec![0.0; k * k],
            vec![0.0; dim],
            vec![0.0; dim],
            vec![0.0; dim],
            vec![0.0; dim],
        ];
        let [n, gc, gd, ga, ft] = &mut a;
        run(&self.program.forces, &self.inputs(t, x, &[]), &mut [n, gc, gd, ga, ft]);
        a
    }

    /// Runs the Jacobian kernel and assembles `rhs` into `r` and the Jacobian into `out`.
    fn rhs_jacobian(&self, t: f64, x: &[f64], r: &mut [f64], out: &mut [f64]) {
        let (kernel, index) = (&self.program.jacobian, &self.program.dn_index);
        let dim = self.program.dim;
        let vel = &self.program.velocity_indices;
        let k = vel.len();
        let [mut n, mut gc, mut gd, mut ga, mut ft] = [
            vec![0.0; k * k],
            vec![0.0; dim],
            vec![0.0; dim],
            vec![0.0; dim],
            vec![0.0; dim],
        ];
        let [mut dgc, mut dgd, mut dga, mut dft] = [
            vec![0.0; dim * dim],
            vec![0.0; dim * dim],
            vec![0.0; dim * dim],
            vec![0.0; dim * dim],
        ];
        let mut dn = vec![0.0; index.len()];
        run(
            kernel,
            &self.inputs(t, x, &[]),
            &mut [
                &mut n, &mut gc, &mut gd, &mut ga, &mut ft, &mut dgc, &mut dgd, &mut dga, &mut dft, &mut dn,
            ],
        );
        let mut piv = vec![0usize; k];
        let parts = ForceParts {
            conservative: &gc,
            dissipative: &gd,
            applied: &ga,
            time: &ft,
        };
        assemble::rhs(vel, self.parts, &mut n, &mut piv, parts, &mut r[..dim]);
        let dparts = ForceParts {
            conservative: &dgc,
            dissipative: &dgd,
            applied: &dga,
            time: &dft,
        };
        assemble::derivative(
            vel,
            dim,
            self.parts,
            &n,
            &piv,
            dparts,
            index,
            &dn,
            r,
            &mut out[..dim * dim],
        );
    }

    /// Column `index` of `d rhs / d p` at `(t, x)` given `rhs` there and the factored `N_vv`
    /// (`n`, `piv`); NaN for an index out of range.
    #[allow(clippy::too_many_arguments)]
    fn param_column(&self, t: f64, x: &[f64], n: &[f64], piv: &[usize], rhs: &[f64], index: usize, out: &mut [f64]) {
        let dim = self.program.dim;
        let Some(column) = self.program.param_columns.get(index) else {
            out[..dim].fill(f64::NAN);
            return;
        };
        let [mut dgc, mut dgd, mut dga, mut dft] = [vec![0.0; dim], vec![0.0; dim], vec![0.0; dim], vec![0.0; dim]];
        let mut dn = vec![0.0; column.dn_index.len()];
        run(
            &column.kernel,
            &self.inputs(t, x, &[]),
            &mut [&mut dgc, &mut dgd, &mut dga, &mut dft, &mut dn],
        );
        let dparts = ForceParts {
            conservative: &dgc,
            dissipative: &dgd,
            applied: &dga,
            time: &dft,
        };
        assemble::derivative(
            &self.program.velocity_indices,
            1,
            self.parts,
            n,
            piv,
            dparts,
            &column.dn_index,
            &dn,
            &rhs[..dim],
            &mut out[..dim],
        );
    }
}

impl Model for Expanded {
    fn info(&self) -> &ModelInfo {
        &self.program.info
    }

    fn params(&self) -> &[f64] {
        &self.params
    }

    fn set_params(&mut self, values: &[f64]) {
        let count = self.params.len();
        self.params.copy_from_slice(&values[..count]);
        self.refresh_constants();
    }

    fn parts(&self) -> Parts {
        self.parts
    }

    fn set_parts(&mut self, parts: Parts) {
        self.parts = parts;
    }

    fn mass_matrix(&self, state: &[f64], out: &mut [f64]) {
        let [n, ..] = self.forces(0.0, state);
        let dim = self.program.dim;
        let vel = &self.program.velocity_indices;
        out[..dim * dim].fill(0.0);
        for i in 0..dim {
            out[i * dim + i] = 1.0;
        }
        for (a, &i) in vel.iter().enumerate() {
            for (b, &j) in vel.iter().enumerate() {
                out[i * dim + j] = n[a * vel.len() + b];
            }
        }
    }

    fn autonomous_force(&self, state: &[f64], out: &mut [f64]) {
        let [_, gc, gd, ga, ft] = self.forces(0.0, state);
        let parts = ForceParts {
            conservative: &gc,
            dissipative: &gd,
            applied: &ga,
            time: &ft,
        };
        assemble::autonomous(self.parts, parts, &mut out[..self.program.dim]);
    }

    fn forcing(&self, t: f64, state: &[f64], out: &mut [f64]) {
        let [_, gc, gd, ga, ft] = self.forces(t, state);
        let parts = ForceParts {
            conservative: &gc,
            dissipative: &gd,
            applied: &ga,
            time: &ft,
        };
        assemble::forcing(self.parts, parts, &mut out[..self.program.dim]);
    }

    fn rhs(&self, t: f64, state: &[f64], out: &mut [f64]) {
        let dim = self.program.dim;
        let vel = &self.program.velocity_indices;
        let [mut n, gc, gd, ga, ft] = self.forces(t, state);
        let mut piv = vec![0usize; vel.len()];
        let parts = ForceParts {
            conservative: &gc,
            dissipative: &gd,
            applied: &ga,
            time: &ft,
        };
        assemble::rhs(vel, self.parts, &mut n, &mut piv, parts, &mut out[..dim]);
    }

    fn jacobian(&self, t: f64, state: &[f64], out: &mut [f64]) {
        let mut r = vec![0.0; self.program.dim];
        self.rhs_jacobian(t, state, &mut r, out);
    }

    fn rhs_and_jacobian(&self, t: f64, state: &[f64], rhs: &mut [f64], jac: &mut [f64]) {
        self.rhs_jacobian(t, state, rhs, jac);
    }

    fn param_jacobian(&self, t: f64, state: &[f64], out: &mut [f64]) {
        // The columns side by side, as the generated code assembles them, from one
        // factorization of N and one right-hand side.
        let (dim, count) = (self.program.dim, self.program.param_count);
        let [mut n, gc, gd, ga, ft] = self.forces(t, state);
        let mut piv = vec![0usize; self.program.velocity_indices.len()];
        let parts = ForceParts {
            conservative: &gc,
            dissipative: &gd,
            applied: &ga,
            time: &ft,
        };
        let mut r = vec![0.0; dim];
        assemble::rhs(
            &self.program.velocity_indices,
            self.parts,
            &mut n,
            &mut piv,
            parts,
            &mut r,
        );
        let mut column = vec![0.0; dim];
        for j in 0..count {
            self.param_column(t, state, &n, &piv, &r, j, &mut column);
            for (i, c) in column.iter().enumerate() {
                out[i * count + j] = *c;
            }
        }
    }

    fn param_derivative(&self, t: f64, state: &[f64], rhs: &[f64], index: usize, out: &mut [f64]) {
        let k = self.program.velocity_indices.len();
        let mut n = vec![0.0; k * k];
        run(&self.program.mass, &self.inputs(t, state, &[]), &mut [&mut n]);
        let mut piv = vec![0usize; k];
        assemble::factor(&mut n, &mut piv);
        self.param_column(t, state, &n, &piv, rhs, index, out);
    }

    fn energy(&self, state: &[f64]) -> f64 {
        self.energy_at(0.0, state)
    }

    fn energy_at(&self, t: f64, state: &[f64]) -> f64 {
        let mut e = [0.0];
        run(&self.program.energy, &self.inputs(t, state, &[]), &mut [&mut e]);
        e[0]
    }

    fn energy_gradient(&self, state: &[f64], out: &mut [f64]) {
        run(&self.program.energy_gradient, &self.inputs(0.0, state, &[]), &mut [out]);
    }

    fn energy_hessian(&self, state: &[f64], out: &mut [f64]) {
        run(&self.program.energy_hessian, &self.inputs(0.0, state, &[]), &mut [out]);
    }

    fn power(&self, t: f64, state: &[f64]) -> f64 {
        let (mut pd, mut pa, mut pt) = ([0.0], [0.0], [0.0]);
        let inputs = self.inputs(t, state, &[]);
        if self.program.power.output("drift").is_none() {
            run(&self.program.power, &inputs, &mut [&mut pd, &mut pa, &mut pt]);
            return assemble::power(self.parts, pd[0], pa[0], pt[0]);
        }
        let dim = self.program.dim;
        let (mut pc, mut pr, mut rhs) = ([0.0], vec![0.0; dim], vec![0.0; dim]);
        run(
            &self.program.power,
            &inputs,
            &mut [&mut pd, &mut pa, &mut pt, &mut pc, &mut pr],
        );
        self.rhs(t, state, &mut rhs);
        assemble::power(self.parts, pd[0], pa[0], pt[0]) + assemble::drift_power(pc[0], &pr, &rhs)
    }

    fn group_rates(&self, state: &[f64], group: &[f64], out: &mut [f64]) {
        self.group_rates_at(0.0, state, group, out);
    }

    fn group_rates_at(&self, t: f64, state: &[f64], group: &[f64], out: &mut [f64]) {
        run(&self.program.group_rates, &self.inputs(t, state, group), &mut [out]);
    }

    fn outputs(&self, state: &[f64], group: &[f64], out: &mut [f64]) {
        run(&self.program.outputs, &self.inputs(0.0, state, group), &mut [out]);
    }

    fn constraint_forces(&self, t: f64, state: &[f64], group: &[f64], out: &mut [f64]) {
        let (m, k, dim) = (
            self.program.constraint_count,
            self.program.velocity_indices.len(),
            self.program.dim,
        );
        if m == 0 {
            return;
        }
        let (mut metric, mut rates) = (vec![0.0; m * m], vec![0.0; m * k]);
        let [mut cc, mut cd, mut ca, mut ct] = [0, 1, 2, 3].map(|_| vec![0.0; m]);
        run(
            &self.program.constraints,
            &self.inputs(t, state, group),
            &mut [&mut metric, &mut rates, &mut cc, &mut cd, &mut ca, &mut ct],
        );
        let mut rhs = vec![0.0; dim];
        self.rhs(t, state, &mut rhs);
        let mut piv = vec![0; m];
        let parts = ForceParts {
            conservative: &cc,
            dissipative: &cd,
            applied: &ca,
            time: &ct,
        };
        let velocity = &self.program.velocity_indices;
        assemble::constraint_forces(
            velocity,
            self.parts,
            &mut metric,
            &mut piv,
            &rates,
            parts,
            &rhs,
            &mut out[..m],
        );
    }
}

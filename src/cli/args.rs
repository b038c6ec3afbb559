//! Arguments of every command.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(
    name = "sleigh",
    version,
    about = "Constrained mechanical systems from a declarative spec: generated equations and their dynamics",
    long_about = "MODEL is the name of a compiled model (see `sleigh models`) or the path of a spec \
                  file, which is then interpreted at run time and gives the same numbers.\n\
                  Parameters are overridden with --set name=value,name=value; states are \
                  comma-separated in the model's state order. --json prints one JSON object on \
                  stdout; messages go to stderr."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// List the compiled models with their states and parameter defaults.
    Models(ModelsArgs),
    /// Validate a spec and show what it derives: coordinates, reduced state, symmetry verdict.
    Check(CheckArgs),
    /// Print the generated Rust for a spec (formatted, byte-identical run to run).
    Codegen(CodegenArgs),
    /// Evaluate N, g, f, the right-hand side, its Jacobian, energy and power at a state.
    Eval(EvalArgs),
    /// Integrate one trajectory (with the path in the plane), report its end and energy drift.
    Simulate(SimulateArgs),
}

#[derive(Args, Debug)]
pub struct ModelsArgs {
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct CheckArgs {
    /// Path of the spec file.
    pub spec: PathBuf,
}

#[derive(Args, Debug)]
pub struct CodegenArgs {
    /// Path of the spec file.
    pub spec: PathBuf,
    /// Write to this file instead of stdout.
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
}

#[derive(Args, Debug)]
pub struct ModelArgs {
    /// Compiled model name or spec path.
    pub model: String,
    /// Parameter overrides: name=value,name=value.
    #[arg(long, default_value = "")]
    pub set: String,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct EvalArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// State, comma-separated in state order.
    #[arg(long, allow_hyphen_values = true)]
    pub state: String,
    /// Time (for the explicitly time-dependent forces).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub t: f64,
}

#[derive(Args, Debug)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Initial state, comma-separated in state order.
    #[arg(long, allow_hyphen_values = true)]
    pub state: String,
    /// End time (the run starts at t = 0).
    #[arg(long = "t-end", allow_hyphen_values = true)]
    pub t_end: f64,
    /// Initial group coordinates (default: all zero).
    #[arg(long, allow_hyphen_values = true)]
    pub group: Option<String>,
    /// Drop the Rayleigh function and all forces (energy is then conserved).
    #[arg(long)]
    pub conservative: bool,
    /// Write t, state, group coordinates, outputs and energy at evenly spaced times to FILE.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Number of intervals between CSV rows.
    #[arg(long, default_value_t = 1000)]
    pub samples: usize,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value_t = 1e-10)]
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    #[arg(long, default_value_t = 1e-12)]
    pub atol: f64,
    /// Largest number of integration steps.
    #[arg(long = "max-steps", default_value_t = 10_000_000)]
    pub max_steps: usize,
}

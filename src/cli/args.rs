//! Arguments of every command.

use clap::{Args, Parser, Subcommand, ValueEnum};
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
    /// Write a new spec from a template (`sleigh new chain --links N`), to edit and run.
    New(NewArgs),
    /// Integrate one trajectory (with the path in the plane), report its end and energy drift.
    Simulate(SimulateArgs),
    /// The periodic orbit of the forced system by Newton shooting on the stroboscopic map.
    Orbit(OrbitArgs),
    /// Continue a periodic orbit in a parameter; locate folds (LP), flips (PD), Neimark-Sacker (NS).
    #[command(name = "continue-orbit")]
    ContinueOrbit(ContinueOrbitArgs),
    /// Follow a fold or flip of an orbit branch as a curve in two parameters.
    #[command(name = "continue-bifurcation")]
    ContinueBifurcation(ContinueBifurcationArgs),
    /// Follow a user zero of an orbit branch (an observable at a value, e.g. the slip boundary
    /// friction_utilisation=1) as a curve in two parameters.
    #[command(name = "continue-zero")]
    ContinueZero(ContinueZeroArgs),
    /// Which gait each initial condition of a grid reaches (a sharded, parallel sweep).
    Basin(BasinArgs),
    /// Redo the two-link sleigh study end to end: data, figures and report.md in DIR.
    Reproduce(ReproduceArgs),
    /// Every equilibrium of the conservative part (no dissipation, no forcing) on an energy level.
    Equilibria(EquilibriaArgs),
    /// One equilibrium of the full system by Newton from a guess, with its spectrum and class.
    Equilibrium(EquilibriumArgs),
    /// Continue equilibria in a parameter: of the full system from --start (LP, BP, H with its
    /// first Lyapunov coefficient), or the families of an energy level with --energy.
    #[command(name = "continue-equilibria")]
    ContinueEquilibria(ContinueEquilibriaArgs),
    /// The limit cycle of an autonomous model by shooting with the period free, its Floquet
    /// multipliers (the trivial one identified) and stability.
    Cycle(CycleArgs),
    /// Continue a limit cycle in a parameter (LP, BP, PD, NS), from a guess or from a Hopf point
    /// of an equilibrium branch.
    #[command(name = "continue-cycle")]
    ContinueCycle(ContinueCycleArgs),
    /// Follow a fold (LP) or Hopf point (H) of an equilibrium branch as a curve in two
    /// parameters, with its CP, BT, GH, ZH and HH points.
    #[command(name = "continue-equilibrium-curve")]
    ContinueEquilibriumCurve(ContinueEquilibriumCurveArgs),
    /// Merge the shard files of a sweep (one per task of a job array) into the whole sweep.
    Merge(MergeArgs),
    /// The Lyapunov spectrum of a trajectory (QR on the variational equations), with its running
    /// estimate and the Liouville check of its sum.
    Lyapunov(LyapunovArgs),
    /// A map in two parameters of what a forced model settles to: largest Lyapunov exponent,
    /// period of the stroboscopic map or chaos (a sharded, parallel sweep).
    Regime(RegimeArgs),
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
    /// expanded (every entry written out), structured (the spec's pieces, assembled at run
    /// time: for many bodies) or automatic (structured from 8 bodies on, where it applies).
    #[arg(long, default_value = "automatic", value_parser = strategy)]
    pub strategy: codegen::Strategy,
}

fn strategy(s: &str) -> Result<codegen::Strategy, String> {
    s.parse()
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
    /// Group coordinates, comma-separated (default: all zero): where the constraint forces of
    /// rows written in the world's frame are evaluated.
    #[arg(long, allow_hyphen_values = true)]
    pub group: Option<String>,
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
    #[arg(long, default_value_t = 1000, value_parser = at_least_one, allow_negative_numbers = true)]
    pub samples: usize,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value_t = 1e-10, allow_hyphen_values = true)]
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    #[arg(long, default_value_t = 1e-12, allow_hyphen_values = true)]
    pub atol: f64,
    /// Largest number of integration steps.
    #[arg(long = "max-steps", default_value_t = 10_000_000, value_parser = at_least_one, allow_negative_numbers = true)]
    pub max_steps: usize,
}

#[derive(Args, Debug)]
pub struct NewArgs {
    #[command(subcommand)]
    pub template: NewTemplate,
}

#[derive(Subcommand, Debug)]
pub enum NewTemplate {
    /// An N-link sleigh chain: a knife edge at the tail's rear end, torsional springs, a torque at
    /// every joint; state u, w1..wN, delta1..delta(N-1).
    Chain(NewChainArgs),
}

#[derive(Args, Debug)]
pub struct NewChainArgs {
    /// Number of links, 1 to 64 (from 8 links on the spec is generated in the structured form).
    #[arg(long, allow_hyphen_values = true)]
    pub links: usize,
    /// Write the spec to this file instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Overwrite FILE if it exists.
    #[arg(long)]
    pub force: bool,
    /// Drive the joints by a travelling wave A sin(Omega t - j lag) (a serpentine gait).
    #[arg(long)]
    pub wave: bool,
}

#[derive(Args, Debug)]
pub struct EquilibriaArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// The energy level E.
    #[arg(long, allow_hyphen_values = true)]
    pub energy: f64,
    /// Search interval LO:HI of every shape variable (default -pi:pi).
    #[arg(long = "shape-box", allow_hyphen_values = true)]
    pub shape_box: Option<String>,
}

#[derive(Args, Debug)]
pub struct LyapunovArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Initial state at t = 0, comma-separated in state order.
    #[arg(long, allow_hyphen_values = true)]
    pub state: String,
    /// End time: the exponents are averages over [TRANSIENT, T_END].
    #[arg(long = "t-end", allow_hyphen_values = true)]
    pub t_end: f64,
    /// Time integrated first and discarded.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub transient: f64,
    /// Re-orthonormalisation interval.
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    pub interval: f64,
    /// Points of the running estimate in the JSON (evenly spread over the intervals, the last
    /// one included).
    #[arg(long, default_value_t = 100, value_parser = at_least_one, allow_negative_numbers = true)]
    pub running: usize,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value_t = 1e-10, allow_hyphen_values = true)]
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    #[arg(long, default_value_t = 1e-12, allow_hyphen_values = true)]
    pub atol: f64,
    /// Largest number of integration steps per interval.
    #[arg(long = "max-steps", default_value_t = 1_000_000, value_parser = at_least_one, allow_negative_numbers = true)]
    pub max_steps: usize,
}

#[derive(Args, Debug)]
pub struct EquilibriumArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Initial guess of the equilibrium, comma-separated in state order.
    #[arg(long, allow_hyphen_values = true)]
    pub guess: String,
}

#[derive(Args, Debug)]
pub struct ContinueEquilibriaArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// The energy level E (fixed, unless the parameter is `energy`); without it, the equilibria
    /// of the full system through --start are continued.
    #[arg(long, allow_hyphen_values = true)]
    pub energy: Option<f64>,
    /// The parameter to continue in: a model parameter, or `energy`.
    #[arg(long)]
    pub param: String,
    /// The parameter interval LO:HI; it must contain the current value.
    #[arg(long, allow_hyphen_values = true)]
    pub range: String,
    /// Continue only the branch through this state (polished first: onto the level with
    /// --energy, by Newton on the full system without).
    #[arg(long, allow_hyphen_values = true)]
    pub start: Option<String>,
    /// Search interval LO:HI of every shape variable (default -pi:pi).
    #[arg(long = "shape-box", allow_hyphen_values = true)]
    pub shape_box: Option<String>,
    /// No progress line on stderr (drawn only when stderr is a terminal).
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

#[derive(Args, Debug)]
pub struct CycleArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// A state on (or near) the cycle, comma-separated in state order (not an equilibrium).
    #[arg(long, allow_hyphen_values = true)]
    pub guess: String,
    /// Guess of the period (default: the first return of the trajectory from --guess to the
    /// section through it).
    #[arg(long)]
    pub period: Option<f64>,
    /// Shooting segments (1: single shooting; more for strongly unstable cycles).
    #[arg(long, default_value_t = 1, value_parser = at_least_one, allow_negative_numbers = true)]
    pub segments: usize,
    /// The cycle of the conservative part (no dissipation, no forcing) on this energy level,
    /// with its multipliers restricted to the level.
    #[arg(long, allow_hyphen_values = true)]
    pub energy: Option<f64>,
}

#[derive(Args, Debug)]
pub struct ContinueCycleArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// The parameter to continue in.
    #[arg(long)]
    pub param: String,
    /// The parameter interval LO:HI; it must contain the current value.
    #[arg(long, allow_hyphen_values = true)]
    pub range: String,
    /// A state on the start cycle (with --period), comma-separated in state order.
    #[arg(long, allow_hyphen_values = true)]
    pub guess: Option<String>,
    /// Guess of the start cycle's period (default: the first return to the section).
    #[arg(long)]
    pub period: Option<f64>,
    /// Start at the K-th H point (1, 2, ... by arclength) of the equilibrium branch through
    /// --start in --param over --range, as `continue-equilibria --start` finds it.
    #[arg(long = "from-hopf", value_parser = at_least_one, allow_negative_numbers = true)]
    pub from_hopf: Option<usize>,
    /// The equilibrium (or a guess of it) whose branch has the H point, for --from-hopf.
    #[arg(long, allow_hyphen_values = true)]
    pub start: Option<String>,
    /// The first cycle's amplitude 2|z| in the normal form at the H point (default
    /// 0.01 (1 + |x*|)).
    #[arg(long)]
    pub amplitude: Option<f64>,
    /// Shooting segments.
    #[arg(long, default_value_t = 1, value_parser = at_least_one, allow_negative_numbers = true)]
    pub segments: usize,
    /// Cycles of the conservative part on this energy level (fixed, unless --param is
    /// `energy`); --from-hopf then starts at an H point of the level's equilibria.
    #[arg(long, allow_hyphen_values = true)]
    pub energy: Option<f64>,
}

#[derive(Args, Debug)]
pub struct ContinueEquilibriumCurveArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// An equilibrium guess (polished by Newton) on the branch that has the point to follow.
    #[arg(long, allow_hyphen_values = true)]
    pub start: String,
    /// First parameter: the branch through --start is continued in it to find the point.
    #[arg(long)]
    pub param: String,
    /// Second parameter of the curve.
    #[arg(long)]
    pub param2: String,
    /// LP (fold) or H (Hopf).
    #[arg(long = "type")]
    pub kind: String,
    /// The interval LO:HI of the first parameter; it must contain the current value.
    #[arg(long, allow_hyphen_values = true)]
    pub range: String,
    /// The interval LO:HI of the second parameter; it must contain the current value.
    #[arg(long, allow_hyphen_values = true)]
    pub range2: String,
    /// The equilibria of the conservative part on this energy level (fixed, unless a parameter
    /// is `energy`): their LP or H points of the spectrum restricted to the level.
    #[arg(long, allow_hyphen_values = true)]
    pub energy: Option<f64>,
}

#[derive(Args, Debug)]
pub struct ReproduceArgs {
    /// Which study: `sleigh` (the two-link sleigh) or `serpentine` (gaits of many-link chains).
    #[arg(long, value_enum, default_value_t = ReproduceTarget::Sleigh)]
    pub target: ReproduceTarget,
    /// Output directory (created if missing; default `reproduction`, `reproduction-serpentine`
    /// for the serpentine target).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// No progress, and no final line naming the report.
    #[arg(long, short = 'q')]
    pub quiet: bool,
    /// The line per step of the study even when stderr is not a terminal.
    #[arg(long)]
    pub progress: bool,
    /// Threads for the parallel sweeps (default: all cores).
    #[arg(long, value_parser = at_least_one, allow_negative_numbers = true)]
    pub threads: Option<usize>,
}

/// The studies of `sleigh reproduce`.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReproduceTarget {
    /// The two-link sleigh study.
    Sleigh,
    /// Serpentine gaits of N-link chains driven by a travelling wave.
    Serpentine,
}

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// The shard files, one per task, in any order.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Write the merged CSV to this file instead of stdout.
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
}

/// The share of a sweep one process computes, for commands that run sweeps: task I of N
/// computes rows sleigh::sweep::shard(n, I, N) and writes one shard file; `sleigh merge`
/// joins them. Runs as is under Slurm arrays (--task-id $SLURM_ARRAY_TASK_ID) or GNU parallel.
#[derive(Args, Debug, Clone, Copy)]
pub struct ShardArgs {
    /// This process's task, from 0 to TASKS - 1.
    #[arg(long = "task-id", default_value_t = 0, value_parser = whole_number, allow_negative_numbers = true)]
    pub task_id: usize,
    /// The number of tasks the sweep is split into.
    #[arg(long, default_value_t = 1, value_parser = at_least_one, allow_negative_numbers = true)]
    pub tasks: usize,
    /// Worker threads (0: all cores).
    #[arg(long, default_value_t = 0, value_parser = whole_number, allow_negative_numbers = true)]
    pub threads: usize,
}

#[derive(Args, Debug)]
pub struct OrbitArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Initial guess of the orbit's state at t = 0, comma-separated in state order.
    #[arg(long, allow_hyphen_values = true)]
    pub guess: String,
    /// Period in forcing periods K (period K 2 pi / Omega).
    #[arg(long, default_value_t = 1, value_parser = at_least_one, allow_negative_numbers = true)]
    pub periods: usize,
    /// The forcing-frequency parameter (default: the one the spec declares, `[model]
    /// forcing_frequency`).
    #[arg(long = "forcing-param")]
    pub forcing_param: Option<String>,
    /// The weight in the cost of transport: a positive number or the name of a parameter.
    #[arg(long, default_value = "1")]
    pub weight: String,
    /// Multiple shooting over M segments of the period (1: single shooting), for strongly
    /// unstable or contracting orbits.
    #[arg(long, default_value_t = 1, value_parser = at_least_one, allow_negative_numbers = true)]
    pub segments: usize,
    #[command(flatten)]
    pub friction: FrictionArgs,
}

/// The friction check: a contact of friction coefficient mu under the normal load N.
#[derive(Args, Debug)]
pub struct FrictionArgs {
    /// The friction coefficient mu of the friction check (with --normal-load): a positive
    /// number or the name of a parameter.
    #[arg(long, requires = "normal_load", allow_hyphen_values = true)]
    pub friction: Option<String>,
    /// The normal load N of the friction check (with --friction): a positive number or the name
    /// of a parameter.
    #[arg(long = "normal-load", requires = "friction", allow_hyphen_values = true)]
    pub normal_load: Option<String>,
}

#[derive(Args, Debug)]
pub struct ContinueOrbitArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[arg(long, allow_hyphen_values = true)]
    pub guess: String,
    /// The parameter to continue in.
    #[arg(long)]
    pub param: String,
    /// The parameter interval LO:HI; it must contain the current value.
    #[arg(long, allow_hyphen_values = true)]
    pub range: String,
    #[arg(long, default_value_t = 1, value_parser = at_least_one, allow_negative_numbers = true)]
    pub periods: usize,
    #[arg(long = "forcing-param")]
    pub forcing_param: Option<String>,
    /// The weight in the cost of transport: a positive number or the name of a parameter.
    #[arg(long, default_value = "1")]
    pub weight: String,
    /// Largest number of points per direction of the branch.
    #[arg(long = "max-points", default_value_t = 400, value_parser = at_least_one, allow_negative_numbers = true)]
    pub max_points: usize,
    /// No progress line on stderr (drawn only when stderr is a terminal).
    #[arg(long, short = 'q')]
    pub quiet: bool,
    /// Threads: 1 computes on one; 2 or more (0: all cores) traces the two directions, locates
    /// the special points and computes the summaries on two. The results are the same.
    #[arg(long, default_value_t = 0, value_parser = whole_number, allow_negative_numbers = true)]
    pub threads: usize,
    /// A user zero NAME=VALUE (repeatable): where the observable NAME (param, a state
    /// component, mean_speed, heading_change, ..., output_means.X, constraint_force_max.C,
    /// friction_utilisation) equals VALUE, located as a special point UZ.
    #[arg(long = "zero", allow_hyphen_values = true)]
    pub zero: Vec<String>,
    #[command(flatten)]
    pub friction: FrictionArgs,
    /// Continue on the symmetric subspace of a model with a half-period symmetry: solve
    /// G(x) = x (G the half-period map composed with the reflection) instead of P(x) = x.
    #[arg(long)]
    pub symmetric: bool,
    /// Switch at the K-th symmetry-breaking BP of the branch (1: the first) onto the
    /// asymmetric pair, and continue that branch instead.
    #[arg(long = "switch-at", value_parser = at_least_one, allow_negative_numbers = true)]
    pub switch_at: Option<usize>,
    /// The offset along the antisymmetric direction (a unit vector) where --switch-at meets
    /// the asymmetric branch.
    #[arg(long = "switch-offset", default_value_t = 0.05, allow_negative_numbers = true)]
    pub switch_offset: f64,
}

/// What `continue-bifurcation` and `continue-zero` share: the branch in P that the curve's
/// start is found on, and the curve's ranges and sizes.
#[derive(Args, Debug)]
pub struct CurveArgs {
    #[arg(long, allow_hyphen_values = true)]
    pub guess: String,
    /// First parameter: the branch is continued in it to find the curve's start.
    #[arg(long)]
    pub param: String,
    /// Second parameter of the curve.
    #[arg(long)]
    pub param2: String,
    /// The interval of P the branch is continued over to find the curve's start.
    #[arg(long, allow_hyphen_values = true)]
    pub range: String,
    #[arg(long, allow_hyphen_values = true)]
    pub range2: String,
    /// The interval of P that bounds the curve (default: --range).
    #[arg(long = "curve-range", allow_hyphen_values = true)]
    pub curve_range: Option<String>,
    /// Start from the K-th candidate on the branch (a point of --type, or a zero), in the
    /// branch's order (1: the first).
    #[arg(long, default_value_t = 1, value_parser = at_least_one, allow_negative_numbers = true)]
    pub special: usize,
    #[arg(long, default_value_t = 1, value_parser = at_least_one, allow_negative_numbers = true)]
    pub periods: usize,
    #[arg(long = "forcing-param")]
    pub forcing_param: Option<String>,
    /// Largest number of points per direction of the curve.
    #[arg(long = "max-points", default_value_t = 300, value_parser = at_least_one, allow_negative_numbers = true)]
    pub max_points: usize,
    /// Largest number of points per direction of the branch the start is found on.
    #[arg(long = "branch-max-points", default_value_t = 400, value_parser = at_least_one, allow_negative_numbers = true)]
    pub branch_max_points: usize,
    /// No progress line on stderr (drawn only when stderr is a terminal).
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

#[derive(Args, Debug)]
pub struct ContinueBifurcationArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub curve: CurveArgs,
    /// LP (fold), PD (flip), NS (Neimark-Sacker) or BP (symmetry-breaking pitchfork of a
    /// symmetric orbit, for a model with a half-period symmetry).
    #[arg(long = "type")]
    pub kind: String,
    /// Threads: 1 computes on one; 2 or more (0: all cores) traces the two directions of the
    /// branch and of the curve and locates the special points on two. The results are the same.
    #[arg(long, default_value_t = 0, value_parser = whole_number, allow_negative_numbers = true)]
    pub threads: usize,
}

#[derive(Args, Debug)]
pub struct ContinueZeroArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub curve: CurveArgs,
    /// The user zero NAME=VALUE to follow (the names of continue-orbit --zero).
    #[arg(long = "zero", allow_hyphen_values = true)]
    pub zero: String,
    /// The weight in the cost of transport: a positive number or the name of a parameter.
    #[arg(long, default_value = "1")]
    pub weight: String,
    #[command(flatten)]
    pub friction: FrictionArgs,
}

#[derive(Args, Debug)]
pub struct BasinArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// The state the grid starts from; --x and --y replace two of its components.
    #[arg(long, allow_hyphen_values = true)]
    pub base: String,
    /// First grid axis: STATE=LO:HI:N.
    #[arg(long, allow_hyphen_values = true)]
    pub x: String,
    /// Second grid axis: STATE=LO:HI:N.
    #[arg(long, allow_hyphen_values = true)]
    pub y: String,
    /// Forcing periods to integrate before classifying.
    #[arg(long, default_value_t = 200, value_parser = at_least_one, allow_negative_numbers = true)]
    pub periods: usize,
    /// The state component whose mean over one period classifies the gait (default: the heading
    /// rate the spec declares, `[locomotion] heading_rate`).
    #[arg(long)]
    pub observe: Option<String>,
    /// |mean| above this is "turning".
    #[arg(long, default_value_t = 1.0)]
    pub threshold: f64,
    #[arg(long = "forcing-param")]
    pub forcing_param: Option<String>,
    /// Largest number of integration steps per cell; a cell that needs more is `failed` with
    /// the reason `step_limit`.
    #[arg(long = "max-steps", default_value_t = 100_000, value_parser = at_least_one, allow_negative_numbers = true)]
    pub max_steps: usize,
    #[command(flatten)]
    pub shard: ShardArgs,
    /// Write the shard file here instead of stdout.
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// No progress line on stderr (drawn only when stderr is a terminal).
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

#[derive(Args, Debug)]
pub struct RegimeArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// The state every cell starts from at t = 0.
    #[arg(long, allow_hyphen_values = true)]
    pub state: String,
    /// First grid axis: PARAMETER=LO:HI:N.
    #[arg(long, allow_hyphen_values = true)]
    pub x: String,
    /// Second grid axis: PARAMETER=LO:HI:N.
    #[arg(long, allow_hyphen_values = true)]
    pub y: String,
    /// Forcing periods integrated and discarded.
    #[arg(long, default_value_t = 200, value_parser = whole_number, allow_negative_numbers = true)]
    pub transient: usize,
    /// Forcing periods averaged over and sampled.
    #[arg(long, default_value_t = 200, value_parser = at_least_one, allow_negative_numbers = true)]
    pub periods: usize,
    /// The longest period of the stroboscopic map looked for.
    #[arg(long = "max-period", default_value_t = 8, value_parser = at_least_one, allow_negative_numbers = true)]
    pub max_period: usize,
    /// Re-orthonormalisations per forcing period.
    #[arg(long, default_value_t = 1, value_parser = at_least_one, allow_negative_numbers = true)]
    pub subdivisions: usize,
    /// With no period found: a largest exponent above this is chaos, within +-this of zero
    /// quasi-periodic.
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    pub threshold: f64,
    #[arg(long = "forcing-param")]
    pub forcing_param: Option<String>,
    /// Largest number of integration steps per interval; a cell that needs more is `failed`
    /// with the reason `step_limit`.
    #[arg(long = "max-steps", default_value_t = 100_000, value_parser = at_least_one, allow_negative_numbers = true)]
    pub max_steps: usize,
    #[command(flatten)]
    pub shard: ShardArgs,
    /// Write the shard file here instead of stdout.
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// No progress line on stderr (drawn only when stderr is a terminal).
    #[arg(long, short = 'q')]
    pub quiet: bool,
}

/// A count of at least 1. Given to clap as the parser (with negative numbers allowed as values)
/// so that `--tasks -1` says what is expected rather than "unexpected argument '-1'".
fn at_least_one(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err("expected a whole number of at least 1".into()),
    }
}

/// A count that may be 0 (`--threads 0`: all cores; `--task-id 0`: the first task).
fn whole_number(text: &str) -> Result<usize, String> {
    text.trim()
        .parse::<usize>()
        .map_err(|_| "expected a whole number: 0, 1, 2, ...".into())
}

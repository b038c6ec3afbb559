//! Command dispatch, error reporting and exit codes: 0 success, 1 numerical failure,
//! 2 bad input (including usage errors, which clap reports with code 2).

pub(crate) mod args;
mod basin;
mod check;
mod codegen_cmd;
mod cycle;
mod equilibria;
mod eval;
mod json;
mod level_cycle;
mod lyapunov;
mod merge;
mod models;
mod new;
mod orbit;
pub(crate) mod out;
mod regime;
mod reproduce;
mod simulate;
mod steady;
mod zero;

use clap::Parser;
use out::note;

/// What went wrong, and how the process should end.
#[derive(Debug)]
pub enum Failure {
    /// Bad input: a spec, an argument, a file. Exit code 2.
    Input(String),
    /// The numbers failed: no convergence, a blow-up. Exit code 1.
    Numerical(String),
    /// Writing the output failed: stdout or a file. A closed pipe ends the program quietly
    /// with exit code 0 (the reader has all it wanted); anything else is exit code 2.
    Output {
        /// Where the output went: `stdout` or the file's path.
        target: String,
        /// The error of the write.
        error: std::io::Error,
    },
}

impl From<sleigh::source::LoadError> for Failure {
    fn from(e: sleigh::source::LoadError) -> Self {
        Failure::Input(e.0)
    }
}

/// What a command returns: nothing on success (it has printed its result), else the
/// [`Failure`] that sets the exit code.
pub type Outcome = Result<(), Failure>;

/// Runs the command line on the process's arguments and returns the exit code.
pub fn main() -> i32 {
    run(std::env::args_os())
}

/// Runs the command line on `args` (the program name first) and returns the exit code: 0
/// success, 1 numerical failure, 2 bad input; output goes to stdout and stderr as from the binary.
pub fn run<I, T>(args: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match args::Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let code = e.exit_code();
            if code == 0 {
                // --help and --version.
                return match e.print() {
                    Ok(()) => exit_code(out::flush_stdout()),
                    Err(error) => exit_code(Err(Failure::Output {
                        target: "stdout".into(),
                        error,
                    })),
                };
            }
            note!("{}", usage_error_line(&e));
            return code;
        }
    };
    let result = match cli.command {
        args::Command::Models(a) => models::run(a),
        args::Command::Check(a) => check::run(a),
        args::Command::Codegen(a) => codegen_cmd::run(a),
        args::Command::Eval(a) => eval::run(a),
        args::Command::New(a) => new::run(a),
        args::Command::Simulate(a) => simulate::run(a),
        args::Command::Orbit(a) => orbit::run(a),
        args::Command::ContinueOrbit(a) => orbit::run_continue(a),
        args::Command::ContinueBifurcation(a) => orbit::run_bifurcation(a),
        args::Command::ContinueZero(a) => zero::run(a),
        args::Command::Basin(a) => basin::run(a),
        args::Command::Reproduce(a) => reproduce::run(a),
        args::Command::Equilibria(a) => equilibria::run(a),
        args::Command::Equilibrium(a) => steady::run(a),
        args::Command::ContinueEquilibria(a) => equilibria::run_continue(a),
        args::Command::Cycle(a) => cycle::run(a),
        args::Command::ContinueCycle(a) => cycle::run_continue(a),
        args::Command::ContinueEquilibriumCurve(a) => steady::run_curve(a),
        args::Command::Merge(a) => merge::run(a),
        args::Command::Lyapunov(a) => lyapunov::run(a),
        args::Command::Regime(a) => regime::run(a),
    };
    exit_code(result.and_then(|()| out::flush_stdout()))
}

/// clap's usage block is several lines; the contract is one line that says what is wrong and
/// what to do: the first paragraph of clap's message (the error and, for missing arguments,
/// their names), made printable.
pub(crate) fn usage_error_line(e: &clap::Error) -> String {
    let text = e.to_string();
    let paragraph: Vec<&str> = text
        .lines()
        .skip_while(|l| l.trim().is_empty())
        .take_while(|l| !l.trim().is_empty())
        .map(str::trim)
        .collect();
    let message = if paragraph.is_empty() {
        "error: invalid arguments".to_string()
    } else {
        paragraph.join(" ")
    };
    format!(
        "{}; run `sleigh --help` or `sleigh <command> --help` for the usage",
        out::printable(&message)
    )
}

/// Reports a failure on stderr (one line) and returns the exit code.
fn exit_code(result: Outcome) -> i32 {
    match result {
        Ok(()) => 0,
        Err(Failure::Output { error, .. }) if error.kind() == std::io::ErrorKind::BrokenPipe => 0,
        Err(Failure::Input(m)) => {
            note!("error: {}", out::printable(&m));
            2
        }
        Err(Failure::Numerical(m)) => {
            note!("error: {}", out::printable(&m));
            1
        }
        Err(Failure::Output { target, error }) => {
            note!("error: cannot write {}: {error}", out::printable(&target));
            2
        }
    }
}

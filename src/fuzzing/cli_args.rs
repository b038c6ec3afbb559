//! The robustness property of the command line's argument parsing.
//!
//! The input is a command line, its arguments separated by newlines (`sleigh` itself is
//! implied). clap either parses it into a command, or fails; a failure is reported as one
//! printable line of bounded length (the line the binary prints). A parsed command's values are
//! then parsed exactly as the command does before any work starts: parameter overrides and
//! states against the compiled model they name (specs given by path are not read: the spec
//! pipeline has its own target), ranges and grid axes. Each value either parses into finite
//! numbers (ranges with `LO < HI`, axes with at least two points and a finite width) or is
//! refused with one printable line that names its flag. No computation runs, so every input
//! takes microseconds.

use crate::basin::MAX_AXIS_POINTS;
use crate::cli::args::{Cli, Command, ModelArgs};
use crate::cli::{out::printable, usage_error_line};
use crate::overrides;
use clap::Parser;

/// Arguments beyond this many are dropped: no command takes more than a few dozen, and clap's
/// cost grows with the count.
const MAX_ARGS: usize = 64;

/// An error line longer than this is not a line a user reads. `printable` already cuts long
/// words; what is left is clap's wording plus a few names.
const MAX_LINE: usize = 2048;

/// Runs the whole check on raw bytes (read as UTF-8, invalid sequences replaced). Panics, with
/// the reason, when the property fails.
pub fn check_cli_bytes(bytes: &[u8]) {
    let text = String::from_utf8_lossy(bytes);
    let args = std::iter::once("sleigh").chain(text.split('\n').take(MAX_ARGS));
    match Cli::try_parse_from(args) {
        // --help and --version are successes (exit code 0) that clap reports as errors.
        Err(e) if e.exit_code() == 0 => {}
        Err(e) => check_line("usage", &usage_error_line(&e)),
        Ok(cli) => check_values(&cli.command),
    }
}

fn check_line(what: &str, line: &str) {
    assert!(
        !line.chars().any(char::is_control),
        "{what} error is not one printable line: {line:?}"
    );
    assert!(
        line.chars().count() <= MAX_LINE,
        "{what} error is {} characters long",
        line.chars().count()
    );
}

/// A refused value: its line must be printable and name the flag it is about.
fn check_refusal(flag: &str, message: &str) {
    let line = printable(message);
    check_line(flag, &line);
    assert!(
        line.starts_with(flag),
        "the error for {flag} does not name it: {line:?}"
    );
}

fn check_values(command: &Command) {
    match command {
        Command::Eval(a) => model_values(&a.model, &[("--state", &a.state)]),
        Command::Simulate(a) => {
            model_values(&a.model, &[("--state", &a.state)]);
            if let Some(group) = &a.group {
                for item in group.split(',') {
                    number("--group", item);
                }
            }
        }
        Command::Orbit(a) => model_values(&a.model, &[("--guess", &a.guess)]),
        Command::ContinueOrbit(a) => {
            model_values(&a.model, &[("--guess", &a.guess)]);
            range("--range", &a.range);
            zero_values(&a.model, &a.zero);
        }
        Command::ContinueZero(a) => {
            model_values(&a.model, &[("--guess", &a.curve.guess)]);
            range("--range", &a.curve.range);
            range("--range2", &a.curve.range2);
            zero_values(&a.model, std::slice::from_ref(&a.zero));
        }
        Command::ContinueEquilibriumCurve(a) => {
            model_values(&a.model, &[("--start", &a.start)]);
            range("--range", &a.range);
            range("--range2", &a.range2);
        }
        Command::ContinueBifurcation(a) => {
            model_values(&a.model, &[("--guess", &a.curve.guess)]);
            range("--range", &a.curve.range);
            range("--range2", &a.curve.range2);
        }
        Command::Basin(a) => {
            model_values(&a.model, &[("--base", &a.base)]);
            axis("--x", &a.x);
            axis("--y", &a.y);
        }
        Command::Equilibrium(a) => model_values(&a.model, &[("--guess", &a.guess)]),
        Command::Lyapunov(a) => model_values(&a.model, &[("--state", &a.state)]),
        Command::Regime(a) => {
            model_values(&a.model, &[("--state", &a.state)]);
            axis("--x", &a.x);
            axis("--y", &a.y);
        }
        Command::Equilibria(a) => {
            model_values(&a.model, &[]);
            if let Some(b) = &a.shape_box {
                range("--shape-box", b);
            }
        }
        Command::ContinueEquilibria(a) => {
            let start = a.start.as_deref().map(|s| ("--start", s));
            model_values(&a.model, start.as_slice());
            range("--range", &a.range);
            if let Some(b) = &a.shape_box {
                range("--shape-box", b);
            }
        }
        Command::Cycle(a) => model_values(&a.model, &[("--guess", &a.guess)]),
        Command::ContinueCycle(a) => {
            let states: Vec<(&str, &str)> = [("--guess", &a.guess), ("--start", &a.start)]
                .into_iter()
                .filter_map(|(flag, s)| s.as_deref().map(|s| (flag, s)))
                .collect();
            model_values(&a.model, &states);
            range("--range", &a.range);
        }
        Command::Models(_)
        | Command::Check(_)
        | Command::Codegen(_)
        | Command::New(_)
        | Command::Reproduce(_)
        | Command::Merge(_) => {}
    }
}

/// `--zero NAME=VALUE` against a compiled model (a spec path is left to the command).
fn zero_values(model: &ModelArgs, zeros: &[String]) {
    let Some(compiled) = crate::models::by_name(&model.model) else {
        return;
    };
    for text in zeros {
        if let Err(e) = sleigh_analysis::periodic::parse_zero(compiled.info(), text, 1.0, Some(1.0), "--zero") {
            check_refusal("--zero", &e);
        }
    }
}

/// `--set` and the states of a compiled model; a spec path or an unknown name is left to the
/// command (it reads files).
fn model_values(model: &ModelArgs, states: &[(&str, &str)]) {
    let Some(compiled) = crate::models::by_name(&model.model) else {
        return;
    };
    let info = compiled.info();
    match overrides::apply_set(info, compiled.params(), &model.set) {
        Ok(values) => assert!(
            values.len() == info.parameter_names.len() && values.iter().all(|v| v.is_finite()),
            "--set {:?} gave {values:?}",
            model.set
        ),
        Err(e) => check_refusal("--set", &e),
    }
    for (flag, text) in states {
        match overrides::parse_state(info, text, flag) {
            Ok(x) => assert!(
                x.len() == info.dim() && x.iter().all(|v| v.is_finite()),
                "{flag} {text:?} gave {x:?}"
            ),
            Err(e) => check_refusal(flag, &e),
        }
    }
}

fn number(flag: &str, text: &str) {
    match overrides::parse_number(text, flag) {
        Ok(v) => assert!(v.is_finite(), "{flag} {text:?} gave {v}"),
        Err(e) => check_refusal(flag, &e),
    }
}

fn range(flag: &str, text: &str) {
    match overrides::parse_range(text, flag) {
        Ok((lo, hi)) => assert!(
            lo.is_finite() && hi.is_finite() && lo < hi,
            "{flag} {text:?} gave {lo}:{hi}"
        ),
        Err(e) => check_refusal(flag, &e),
    }
}

fn axis(flag: &str, text: &str) {
    match overrides::parse_axis(text, flag) {
        Ok(a) => assert!(
            a.lo < a.hi && (a.hi - a.lo).is_finite() && (2..=MAX_AXIS_POINTS).contains(&a.n),
            "{flag} {text:?} gave {a:?}"
        ),
        Err(e) => check_refusal(flag, &e),
    }
}

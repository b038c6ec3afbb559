//! The parameter a branch is continued in and the interval it is continued over, checked once
//! for the command line and the Python front: the parameter must be one of the model's, the
//! interval `[lo, hi]` must have finite bounds with `lo < hi`, and it must contain the value the
//! branch starts from (pseudo-arclength continuation starts at a solution and stops at the
//! interval's ends, so a start outside it ends the branch before its first step).
//!
//! A message names the setting as the user wrote it: `spelled` is `--range` on the command line
//! and `range` in Python, and the interval is shown as the front reads it (`LO:HI` or
//! `(lo, hi)`). `hint` ends a message with what to do that only the caller knows (how the
//! starting value is set, what other names are accepted).

use sleigh_analysis::equilibria::FamilyParameter;
use sleigh_generated::{Model, ModelInfo};

/// Which front a message is for: it decides how an interval is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Front {
    /// `--range LO:HI`.
    Cli,
    /// `range=(lo, hi)`.
    Python,
}

impl Front {
    fn interval(self, (lo, hi): (f64, f64)) -> String {
        match self {
            Front::Cli => format!("{lo}:{hi}"),
            Front::Python => format!("({lo}, {hi})"),
        }
    }
}

/// The index of the model parameter `name`, given as the setting `spelled`.
pub fn parameter(info: &ModelInfo, name: &str, spelled: &str, hint: &str) -> Result<usize, String> {
    info.parameter_index(name).ok_or_else(|| {
        format!(
            "{spelled}: `{name}` is not a parameter of `{}` ({}){hint}",
            info.name,
            info.parameter_names.join(", ")
        )
    })
}

/// `range` as an interval: finite bounds, `lo < hi`.
pub fn interval(range: (f64, f64), front: Front, spelled: &str) -> Result<(f64, f64), String> {
    let shown = front.interval(range);
    if !(range.0.is_finite() && range.1.is_finite()) {
        return Err(format!(
            "{spelled}: the range {shown} has a bound that is not a finite number"
        ));
    }
    if !(range.0 < range.1) {
        let give = match front {
            Front::Cli => "LO < HI",
            Front::Python => "lo < hi",
        };
        return Err(format!(
            "{spelled}: the range {shown} is empty or inverted; give {give}"
        ));
    }
    Ok(range)
}

/// An interval (as [`interval`] checks it) that contains `name = value`, the starting value.
pub fn start_in_range(
    name: &str,
    value: f64,
    range: (f64, f64),
    front: Front,
    spelled: &str,
    hint: &str,
) -> Result<(f64, f64), String> {
    let range = interval(range, front, spelled)?;
    if !(range.0 <= value && value <= range.1) {
        let shown = match front {
            Front::Cli => format!("{spelled} {}", front.interval(range)),
            Front::Python => format!("{spelled}={}", front.interval(range)),
        };
        return Err(format!(
            "{shown} does not contain the starting value {name} = {value}{hint}"
        ));
    }
    Ok(range)
}

/// The index of the model parameter `name` (the setting `spelled.0`) after checking that
/// `range` (the setting `spelled.1`) contains its current value; `hints` end the two messages.
pub fn parameter_in_range(
    info: &ModelInfo,
    params: &[f64],
    name: &str,
    range: (f64, f64),
    front: Front,
    spelled: (&str, &str),
    hints: (&str, &str),
) -> Result<usize, String> {
    let k = parameter(info, name, spelled.0, hints.0)?;
    start_in_range(name, params[k], range, front, spelled.1, hints.1)?;
    Ok(k)
}

/// The parameter of a family of equilibria on the level `E = energy`: a model parameter, or
/// the energy itself (`name` is `energy`), after checking that `range` contains its starting
/// value (the parameter's current value, or `energy`).
pub fn family_parameter(
    model: &dyn Model,
    energy: f64,
    name: &str,
    range: (f64, f64),
    front: Front,
    spelled: (&str, &str),
) -> Result<FamilyParameter, String> {
    let parameter = FamilyParameter::named(model, name).map_err(|e| format!("{}: {e}", spelled.0))?;
    let p0 = match parameter {
        FamilyParameter::Model(k) => model.params()[k],
        FamilyParameter::Energy => energy,
    };
    start_in_range(
        name,
        p0,
        range,
        front,
        spelled.1,
        "; the families are found there first",
    )?;
    Ok(parameter)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intervals_are_checked_and_shown_as_each_front_reads_them() {
        assert_eq!(interval((1.0, 2.0), Front::Cli, "--range"), Ok((1.0, 2.0)));
        let e = interval((2.0, 1.0), Front::Cli, "--range").unwrap_err();
        assert_eq!(e, "--range: the range 2:1 is empty or inverted; give LO < HI");
        let e = interval((1.0, 1.0), Front::Python, "range").unwrap_err();
        assert_eq!(e, "range: the range (1, 1) is empty or inverted; give lo < hi");
        let e = interval((f64::NAN, 1.0), Front::Python, "range").unwrap_err();
        assert!(e.contains("not a finite number"), "{e}");
        let e = interval((0.0, f64::INFINITY), Front::Python, "range").unwrap_err();
        assert!(e.contains("not a finite number"), "{e}");
    }

    #[test]
    fn an_unknown_parameter_is_named_with_the_models_parameters() {
        let model = crate::models::by_name("duffing").unwrap();
        let info = model.info();
        let k = parameter(info, &info.parameter_names[1], "--param", "").unwrap();
        assert_eq!(info.parameter_names[k], info.parameter_names[1]);
        let e = parameter(info, "stiffness", "--param", "; or `energy`").unwrap_err();
        let names = info.parameter_names.join(", ");
        assert_eq!(
            e,
            format!("--param: `stiffness` is not a parameter of `duffing` ({names}); or `energy`")
        );
    }

    #[test]
    fn the_start_must_lie_in_the_closed_interval() {
        for v in [1.0, 1.5, 2.0] {
            assert!(start_in_range("p", v, (1.0, 2.0), Front::Cli, "--range", "").is_ok());
        }
        let e = start_in_range("p", 2.5, (1.0, 2.0), Front::Cli, "--range", "; move it").unwrap_err();
        assert_eq!(e, "--range 1:2 does not contain the starting value p = 2.5; move it");
        let e = start_in_range("p", 0.5, (1.0, 2.0), Front::Python, "range", "").unwrap_err();
        assert_eq!(e, "range=(1, 2) does not contain the starting value p = 0.5");
    }
}

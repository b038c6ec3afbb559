//! Command-line values: `--set name=value,...` parameter overrides, comma-separated states,
//! ranges `LO:HI` and grid axes `NAME=LO:HI:N`. Every malformed value is an error that says
//! which flag and item are wrong and what is expected; every accepted number is finite.

use crate::basin::{BasinAxis, check_axis};
use crate::continued::{Front, interval};
use sleigh_generated::ModelInfo;

fn number(text: &str, what: &str) -> Result<f64, String> {
    let t = text.trim();
    let v: f64 = t.parse().map_err(|_| format!("{what}: `{t}` is not a number"))?;
    if !v.is_finite() {
        return Err(format!("{what}: `{t}` is not a finite number"));
    }
    Ok(v)
}

/// Applies `name=value,...` to a copy of `params`. An empty text sets nothing; an empty item
/// (`k=1,,c=2`) or a parameter given twice is refused, since either is a typo whose intent
/// cannot be guessed.
pub fn apply_set(info: &ModelInfo, params: &[f64], set: &str) -> Result<Vec<f64>, String> {
    let mut values = params.to_vec();
    if set.trim().is_empty() {
        return Ok(values);
    }
    let mut seen: Vec<&str> = Vec::new();
    for item in set.split(',') {
        if item.trim().is_empty() {
            return Err(format!(
                "--set: `{set}` has an empty item; give name=value pairs separated by single commas"
            ));
        }
        let Some((name, value)) = item.split_once('=') else {
            return Err(format!("--set: `{item}` is not of the form name=value"));
        };
        let name = name.trim();
        let Some(i) = info.parameter_index(name) else {
            return Err(format!(
                "--set: unknown parameter `{name}` of model `{}`; its parameters are {}",
                info.name,
                info.parameter_names.join(", ")
            ));
        };
        if seen.contains(&name) {
            return Err(format!("--set: `{name}` is given twice; give each parameter once"));
        }
        seen.push(name);
        values[i] = number(value, &format!("--set {name}"))?;
    }
    Ok(values)
}

/// A state of the model's dimension, in state order.
pub fn parse_state(info: &ModelInfo, text: &str, flag: &str) -> Result<Vec<f64>, String> {
    components(info, text, &info.state_names, "state components", flag)
}

/// One number per name of `names` (`what` of the model), comma-separated.
fn components(info: &ModelInfo, text: &str, names: &[String], what: &str, flag: &str) -> Result<Vec<f64>, String> {
    let items: Vec<&str> = text.split(',').collect();
    if items.len() != names.len() {
        return Err(format!(
            "{flag}: {} values given, but model `{}` has {} {what} ({})",
            items.len(),
            info.name,
            names.len(),
            names.join(", ")
        ));
    }
    items
        .iter()
        .zip(names)
        .map(|(v, name)| number(v, &format!("{flag} component `{name}`")))
        .collect()
}

/// Group coordinates, comma-separated in the model's group order; all zero when not given.
pub fn parse_group(info: &ModelInfo, text: Option<&str>, flag: &str) -> Result<Vec<f64>, String> {
    match text {
        None => Ok(vec![0.0; info.group_names.len()]),
        Some(text) => components(info, text, &info.group_names, "group coordinates", flag),
    }
}

/// A finite number.
pub fn parse_number(text: &str, flag: &str) -> Result<f64, String> {
    number(text, flag)
}

/// `LO:HI` with `LO < HI`, both finite ([`crate::continued::interval`]).
pub fn parse_range(text: &str, flag: &str) -> Result<(f64, f64), String> {
    let Some((lo, hi)) = text.split_once(':') else {
        return Err(format!("{flag}: `{text}` is not of the form LO:HI"));
    };
    interval((number(lo, flag)?, number(hi, flag)?), Front::Cli, flag)
}

/// One axis of a grid, `NAME=LO:HI:N`, checked as [`crate::basin::check_axis`] checks the axes
/// of a basin map: `LO < HI`, a finite width (so that no grid value is NaN) and
/// `2 <= N <= MAX_AXIS_POINTS`.
pub fn parse_axis(text: &str, flag: &str) -> Result<BasinAxis, String> {
    let bad = || format!("{flag}: `{text}` is not of the form NAME=LO:HI:N");
    let (name, rest) = text.split_once('=').ok_or_else(bad)?;
    let parts: Vec<&str> = rest.split(':').collect();
    if parts.len() != 3 {
        return Err(bad());
    }
    let axis = BasinAxis {
        state: name.trim().to_string(),
        lo: number(parts[0], flag)?,
        hi: number(parts[1], flag)?,
        n: parts[2].trim().parse().map_err(|_| bad())?,
    };
    check_axis(&axis, flag).map_err(|e| e.to_string())?;
    Ok(axis)
}

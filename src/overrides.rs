//! Command-line values: `--set name=value,...` parameter overrides and comma-separated states.
//! Every malformed value is an error that says which item is wrong and what is expected.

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
    let items: Vec<&str> = text.split(',').collect();
    if items.len() != info.dim() {
        return Err(format!(
            "{flag}: {} values given, but model `{}` has {} state components ({})",
            items.len(),
            info.name,
            info.dim(),
            info.state_names.join(", ")
        ));
    }
    items
        .iter()
        .zip(&info.state_names)
        .map(|(v, name)| number(v, &format!("{flag} component `{name}`")))
        .collect()
}

/// A finite number.
pub fn parse_number(text: &str, flag: &str) -> Result<f64, String> {
    number(text, flag)
}

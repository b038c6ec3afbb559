//! `sleigh models`: the compiled models.

use super::args::ModelsArgs;
use super::out::outln;
use super::{Outcome, json};
use serde_json::{Value, json};
use sleigh::models;

pub fn run(a: ModelsArgs) -> Outcome {
    let mut list = Vec::new();
    for name in models::NAMES {
        let Some(m) = models::by_name(name) else { continue };
        let info = m.info();
        if !a.json {
            outln!("{name}: {}", info.description)?;
            outln!("  state: {}", info.state_names.join(", "))?;
            let params: Vec<String> = info
                .parameter_names
                .iter()
                .zip(&info.parameter_defaults)
                .map(|(n, v)| format!("{n} = {v}"))
                .collect();
            outln!("  parameters: {}", params.join(", "))?;
        }
        list.push(json!({
            "name": info.name,
            "description": info.description,
            "state": info.state_names,
            "parameters": json::params(info, &info.parameter_defaults),
        }));
    }
    if a.json {
        json::print(&json!({ "models": Value::Array(list) }))?;
    }
    Ok(())
}

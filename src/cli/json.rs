//! JSON output helpers: objects keep insertion order only through serde_json's sorted maps, so
//! output is deterministic; non-finite numbers become null.

use serde_json::{Map, Value};
use sleigh_generated::ModelInfo;

pub fn matrix(m: &[f64], cols: usize) -> Value {
    Value::Array(m.chunks(cols.max(1)).map(|row| Value::from(row.to_vec())).collect())
}

pub fn params(info: &ModelInfo, values: &[f64]) -> Value {
    let mut map = Map::new();
    for (n, v) in info.parameter_names.iter().zip(values) {
        map.insert(n.clone(), Value::from(*v));
    }
    Value::Object(map)
}

pub fn print(v: &Value) -> Result<(), super::Failure> {
    super::out::outln!("{}", serde_json::to_string_pretty(v).unwrap_or_else(|_| "null".into()))
}

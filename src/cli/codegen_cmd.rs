//! `sleigh codegen SPEC [-o FILE] [--strategy S]`: the generated Rust for a spec.

use super::args::CodegenArgs;
use super::out::{self, out};
use super::{Failure, Outcome};

pub fn run(a: CodegenArgs) -> Outcome {
    if let Some(path) = &a.output {
        out::refuse_overwrite(path, "-o", &[&a.spec])?;
    }
    let spec = model_spec::Spec::from_path(&a.spec).map_err(|d| Failure::Input(d.to_string()))?;
    let code = codegen::generate_with(&spec, &spec.file, a.strategy).map_err(|e| Failure::Input(e.to_string()))?;
    match a.output {
        Some(path) => out::write_file(&path, code.as_bytes()),
        None => out!("{code}"),
    }
}

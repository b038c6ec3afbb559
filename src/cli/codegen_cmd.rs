//! `sleigh codegen SPEC [-o FILE]`: the generated Rust for a spec.

use super::args::CodegenArgs;
use super::{Failure, Outcome};

pub fn run(a: CodegenArgs) -> Outcome {
    let spec = model_spec::Spec::from_path(&a.spec).map_err(|d| Failure::Input(d.to_string()))?;
    let code = codegen::generate(&spec).map_err(|e| Failure::Input(e.to_string()))?;
    match a.output {
        Some(path) => {
            std::fs::write(&path, code).map_err(|e| Failure::Input(format!("cannot write {}: {e}", path.display())))
        }
        None => {
            print!("{code}");
            Ok(())
        }
    }
}

//! Generates a Rust model for every spec in models/ into OUT_DIR (see codegen::Config).
//! Only the spec files (and the folder, for added or removed specs) trigger a rerun.

use std::path::PathBuf;

fn main() {
    let root = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    let models = root.join("models");
    println!("cargo:rerun-if-changed={}", models.display());
    let mut specs: Vec<PathBuf> = match std::fs::read_dir(&models) {
        Ok(entries) => entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            .collect(),
        Err(e) => {
            eprintln!("error: cannot read {}: {e}", models.display());
            std::process::exit(1);
        }
    };
    specs.sort();
    if let Err(e) = codegen::Config::new().display_root(&root).compile_specs(&specs) {
        // A located one-line diagnostic, as cargo shows build-script failures.
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

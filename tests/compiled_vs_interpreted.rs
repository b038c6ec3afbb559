//! Every compiled model against its own spec file interpreted at run time: all trait outputs,
//! at random points and parameter values. The two evaluate the same kernels with the same
//! operations, so they agree far below the contract's 1e-12.

mod common;

use common::{all_outputs, assert_close};
use sleigh::models;
use sleigh_generated::{Model, Parts};

fn spec_path(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("models")
        .join(format!("{name}.toml"))
}

#[test]
fn compiled_and_interpreted_models_agree_on_every_output() {
    let mut seed = 3u64;
    let mut next = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
    };
    for name in models::NAMES {
        let mut compiled = models::by_name(name).unwrap();
        let spec = model_spec::Spec::from_path(&spec_path(name)).unwrap();
        let mut interpreted = codegen::interpret(&spec).unwrap();
        assert_eq!(compiled.info(), interpreted.info(), "{name}: model info differs");
        for case in 0..100 {
            let params: Vec<f64> = compiled.params().iter().map(|p| p * (1.0 + 0.1 * next())).collect();
            compiled.set_params(&params);
            interpreted.set_params(&params);
            let parts = [
                Parts::ALL,
                Parts::CONSERVATIVE,
                Parts {
                    dissipation: true,
                    forcing: false,
                },
            ][case % 3];
            compiled.set_parts(parts);
            interpreted.set_parts(parts);
            let x: Vec<f64> = (0..compiled.dim()).map(|_| next()).collect();
            let group: Vec<f64> = compiled.info().group_names.iter().map(|_| next()).collect();
            let t = 3.0 * next();
            let a = all_outputs(&*compiled, t, &x, &group);
            let b = all_outputs(&interpreted, t, &x, &group);
            for ((what, va), (_, vb)) in a.iter().zip(&b) {
                assert_close(&format!("{name} {what}"), va, vb, 1e-12);
            }
        }
    }
}

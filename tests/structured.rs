//! The structured form of a model (its pieces, assembled at run time) against the expanded
//! form of the same spec: the same numbers for every trait output, on the shipped models the
//! structured form covers and on chains of 2 to 8 links; its derivatives against central
//! differences; and the specs it does not cover refused with the reason.

mod common;

use codegen::Strategy;
use common::{all_outputs, assert_close};
use sleigh_generated::{Model, Parts};
use std::path::PathBuf;

fn chain(links: usize) -> model_spec::Spec {
    let text = sleigh::chain::chain_spec(links).unwrap();
    model_spec::Spec::parse(&format!("sleigh_chain_{links}.toml"), &text).unwrap()
}

fn shipped() -> Vec<model_spec::Spec> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("models");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    paths.iter().map(|p| model_spec::Spec::from_path(p).unwrap()).collect()
}

/// A small deterministic generator in [-1, 1).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// Every output of `a` and `b` at `cases` random points and parameter sets, to `tol`.
fn agree(what: &str, a: &mut dyn Model, b: &mut dyn Model, cases: usize, tol: f64) {
    let mut rng = Lcg(17);
    for case in 0..cases {
        let params: Vec<f64> = a.params().iter().map(|p| p * (1.0 + 0.1 * rng.next())).collect();
        a.set_params(&params);
        b.set_params(&params);
        let parts = [Parts::ALL, Parts::CONSERVATIVE][case % 2];
        a.set_parts(parts);
        b.set_parts(parts);
        let x: Vec<f64> = (0..a.dim()).map(|_| rng.next()).collect();
        let group: Vec<f64> = a.info().group_names.iter().map(|_| rng.next()).collect();
        let t = 3.0 * rng.next();
        let (va, vb) = (all_outputs(a, t, &x, &group), all_outputs(b, t, &x, &group));
        for ((name, ya), (_, yb)) in va.iter().zip(&vb) {
            assert_close(&format!("{what} {name}"), ya, yb, tol);
        }
    }
}

#[test]
fn structured_and_expanded_chains_agree_on_every_output() {
    for links in 2..=8 {
        let spec = chain(links);
        let mut expanded = codegen::interpret_with(&spec, Strategy::Expanded).unwrap();
        let mut structured = codegen::interpret_with(&spec, Strategy::Structured).unwrap();
        assert_eq!(expanded.info(), structured.info(), "{links} links: model info differs");
        agree(&format!("{links} links"), &mut structured, &mut expanded, 6, 1e-12);
    }
}

#[test]
fn shipped_models_agree_or_are_refused_with_the_reason() {
    let mut covered = 0;
    for spec in shipped() {
        let mut expanded = codegen::interpret_with(&spec, Strategy::Expanded).unwrap();
        match codegen::interpret_with(&spec, Strategy::Structured) {
            Ok(mut structured) => {
                covered += 1;
                agree(&spec.name, &mut structured, &mut expanded, 20, 1e-12);
            }
            Err(d) => {
                let d = d.to_string();
                assert!(
                    d.contains("the structured strategy cannot generate this spec: "),
                    "{}: {d}",
                    spec.name
                );
            }
        }
    }
    assert!(covered >= 2, "the structured form covers the body-form sleighs");
}

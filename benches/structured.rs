//! Speed of structured models (issue 13: snake-robot scale).
//!
//!     cargo bench --bench structured [-- FILTER]
//!
//! Criterion groups (medians in target/criterion/GROUP/BENCH/new/estimates.json):
//! - `structured_rhs` and `structured_rhs_jacobian`: one call of the compiled structured models
//!   of tests/structured (the chains of 8 and 32 links, the two-link sleigh) and, for the
//!   two-link sleigh, of its compiled expanded form;
//! - `codegen_structured`: `generate` of the structured form of `sleigh new chain --links N`
//!   for N = 8, 16, 32, 64.

#[path = "support/config.rs"]
mod config;
#[path = "../tests/structured/models.rs"]
#[allow(clippy::all, dead_code)]
#[rustfmt::skip]
mod compiled;

use criterion::{BenchmarkId, Criterion, SamplingMode, criterion_group, criterion_main};
use sleigh_generated::Model;
use std::hint::black_box;

/// A state of `m`: small velocities, joint angles of a gentle curve.
fn state(m: &dyn Model) -> Vec<f64> {
    (0..m.dim()).map(|i| 0.3 * (0.7 * i as f64).sin()).collect()
}

fn evaluation(c: &mut Criterion) {
    let models: Vec<(&str, Box<dyn Model>)> = vec![
        ("two_link_expanded", sleigh::models::by_name("two_link_sleigh").unwrap()),
        ("two_link_structured", compiled::by_name("two_link_sleigh").unwrap()),
        ("chain_8", compiled::by_name("sleigh_chain_8").unwrap()),
        ("chain_32", compiled::by_name("sleigh_chain_32").unwrap()),
    ];
    let mut group = c.benchmark_group("structured_rhs");
    for (name, m) in &models {
        let x = state(&**m);
        let mut out = vec![0.0; m.dim()];
        group.bench_function(*name, |b| {
            b.iter(|| {
                m.rhs(0.3, black_box(&x), &mut out);
                black_box(&out);
            })
        });
    }
    group.finish();
    let mut group = c.benchmark_group("structured_rhs_jacobian");
    for (name, m) in &models {
        let x = state(&**m);
        let (mut out, mut jac) = (vec![0.0; m.dim()], vec![0.0; m.dim() * m.dim()]);
        group.bench_function(*name, |b| {
            b.iter(|| {
                m.rhs_and_jacobian(0.3, black_box(&x), &mut out, &mut jac);
                black_box(&jac);
            })
        });
    }
    group.finish();
}

fn codegen(c: &mut Criterion) {
    let mut group = c.benchmark_group("codegen_structured");
    group.sample_size(10);
    group.sampling_mode(SamplingMode::Flat);
    for links in [8usize, 16, 32, 64] {
        let text = sleigh::chain::chain_spec(links).expect("chain spec");
        let spec = model_spec::Spec::parse("chain.toml", &text).expect("parses");
        group.bench_with_input(BenchmarkId::new("generate", links), &spec, |b, spec| {
            b.iter(|| codegen::generate_with(spec, "chain.toml", codegen::Strategy::Structured).expect("generates"))
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = config::criterion();
    targets = evaluation, codegen
}
criterion_main!(benches);

//! Speed of the generated equations and of the generator (issue: model specs to generated Rust).
//!
//!     cargo bench --bench equations [-- FILTER]
//!
//! Criterion groups (medians in target/criterion/GROUP/BENCH/new/estimates.json):
//! - `codegen_two_link`: `generate` (derive + lower + emit + format) and `program` (derive +
//!   lower, what the interpreter needs) of models/two_link_sleigh.toml;
//! - `rhs` and `rhs_jacobian`: the generated model, the hand-written equations of model.md
//!   (tests/common/reference.rs; rhs only, it has no Jacobian) and the interpreter, each
//!   iteration over the same 8 states (time per call = time per iteration / 8);
//! - `codegen_chain`: `generate`, `program` and `derive` of the spec of `sleigh new chain
//!   --links N` for N = 2..10 (lowering = program - derive, emission and formatting =
//!   generate - program).

// Only the two-link rhs of the hand-written equations is measured; the rest of the file serves
// the tests.
#[path = "support/config.rs"]
mod config;
#[allow(dead_code)]
#[path = "../tests/common/reference.rs"]
mod reference;

use criterion::{BenchmarkId, Criterion, SamplingMode, Throughput, criterion_group, criterion_main};
use sleigh::models::two_link_sleigh::TwoLinkSleigh;
use sleigh_generated::Model;
use std::hint::black_box;
use std::time::Duration;

/// States per iteration of the evaluation benchmarks: several, so that the branch predictor
/// cannot learn one point, and few, so that they stay in L1.
const STATES: usize = 8;

fn codegen_two_link(c: &mut Criterion) {
    let two_link = config::spec("models/two_link_sleigh.toml");
    let mut group = c.benchmark_group("codegen_two_link");
    group.bench_function("generate", |b| {
        b.iter(|| codegen::generate(black_box(&two_link)).expect("generates"))
    });
    group.bench_function("program", |b| {
        b.iter(|| codegen::program(black_box(&two_link)).expect("derives"))
    });
    group.finish();
}

fn evaluation(c: &mut Criterion) {
    let two_link = config::spec("models/two_link_sleigh.toml");
    let m = TwoLinkSleigh::default();
    let interp = codegen::interpret(&two_link).expect("interprets");
    let p = m.params().to_vec();
    let states: Vec<[f64; 4]> = (0..STATES)
        .map(|i| {
            let s = i as f64 * 0.1;
            [0.5 + s.sin(), 0.3 * s.cos(), -0.2 + 0.1 * s, (0.7 * s).sin()]
        })
        .collect();
    let t = 0.3;

    let mut group = c.benchmark_group("rhs");
    group.throughput(Throughput::Elements(STATES as u64));
    group.bench_function("generated", |b| {
        let mut out = [0.0; 4];
        b.iter(|| {
            for x in &states {
                m.rhs(t, black_box(x), &mut out);
                black_box(&out);
            }
        })
    });
    group.bench_function("hand_written", |b| {
        b.iter(|| {
            for x in &states {
                black_box(reference::two_link::rhs(black_box(&p), t, black_box(x)));
            }
        })
    });
    group.bench_function("interpreted", |b| {
        let mut out = [0.0; 4];
        b.iter(|| {
            for x in &states {
                interp.rhs(t, black_box(x), &mut out);
                black_box(&out);
            }
        })
    });
    group.finish();

    let mut group = c.benchmark_group("rhs_jacobian");
    group.throughput(Throughput::Elements(STATES as u64));
    group.bench_function("generated", |b| {
        let (mut out, mut jac) = ([0.0; 4], [0.0; 16]);
        b.iter(|| {
            for x in &states {
                m.rhs_and_jacobian(t, black_box(x), &mut out, &mut jac);
                black_box(&jac);
            }
        })
    });
    group.bench_function("interpreted", |b| {
        let (mut out, mut jac) = ([0.0; 4], [0.0; 16]);
        b.iter(|| {
            for x in &states {
                interp.rhs_and_jacobian(t, black_box(x), &mut out, &mut jac);
                black_box(&jac);
            }
        })
    });
    group.finish();
}

fn codegen_chains(c: &mut Criterion) {
    let mut group = c.benchmark_group("codegen_chain");
    // From N = 6 on one `generate` takes 0.15 s to well over a second: criterion's minimum of
    // 10 samples, one call each (flat sampling), bounds the series at a few minutes; the
    // measurement time is only a target that the flat mode exceeds when it must.
    group.sample_size(10);
    group.sampling_mode(SamplingMode::Flat);
    group.warm_up_time(Duration::from_millis(500));
    group.measurement_time(Duration::from_secs(2));
    for links in 2..=10usize {
        let text = sleigh::chain::chain_spec(links).expect("chain spec");
        let s = model_spec::Spec::parse("chain.toml", &text).expect("chain spec parses");
        group.bench_with_input(BenchmarkId::new("generate", links), &s, |b, s| {
            b.iter(|| codegen::generate(black_box(s)).expect("generates"))
        });
        group.bench_with_input(BenchmarkId::new("program", links), &s, |b, s| {
            b.iter(|| codegen::program(black_box(s)).expect("lowers"))
        });
        group.bench_with_input(BenchmarkId::new("derive", links), &s, |b, s| {
            b.iter(|| codegen::mechanics::derive(black_box(s)).expect("derives"))
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = config::criterion();
    targets = codegen_two_link, evaluation, codegen_chains
}
criterion_main!(benches);

//! Speed of the generated equations and of the generator (issue: model specs to generated Rust).
//!
//!     cargo bench --bench equations
//!
//! Prints medians: codegen of the two-link spec, generated rhs and Jacobian against the
//! hand-written equations of model.md (measured side by side, interleaved, in one run), the
//! interpreter on the same points, and codegen time of sleigh chains of 2 to 8 links.

#[path = "../tests/common/reference.rs"]
mod reference;
#[path = "support/timing.rs"]
mod timing;

use sleigh::models::two_link_sleigh::TwoLinkSleigh;
use sleigh_generated::Model;
use std::hint::black_box;
use timing::median_ns;

fn spec(path: &str) -> model_spec::Spec {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join(path)).expect("shipped spec");
    model_spec::Spec::parse(path, &text).expect("shipped spec parses")
}

fn main() {
    let two_link = spec("models/two_link_sleigh.toml");
    let codegen_ns = median_ns(31, 5, || {
        black_box(codegen::generate(black_box(&two_link)).expect("generates"));
    });
    let derive_ns = median_ns(31, 5, || {
        black_box(codegen::program(black_box(&two_link)).expect("derives"));
    });
    println!(
        "codegen two_link_sleigh: generate (derive + lower + emit + format) {:.2} ms, derive + lower {:.2} ms",
        codegen_ns / 1e6,
        derive_ns / 1e6
    );

    let m = TwoLinkSleigh::default();
    let interp = codegen::interpret(&two_link).expect("interprets");
    let p = m.params().to_vec();
    let states: Vec<[f64; 4]> = (0..64)
        .map(|i| {
            let s = i as f64 * 0.1;
            [0.5 + s.sin(), 0.3 * s.cos(), -0.2 + 0.1 * s, (0.7 * s).sin()]
        })
        .collect();
    let mut out = [0.0; 4];
    let mut jac = [0.0; 16];
    // Interleave the contenders round by round so that machine noise hits all alike.
    let mut gen_rhs = Vec::new();
    let mut hand_rhs = Vec::new();
    let mut gen_jac = Vec::new();
    let mut int_rhs = Vec::new();
    let mut int_jac = Vec::new();
    for _ in 0..15 {
        gen_rhs.push(
            median_ns(5, 20_000, || {
                for x in &states[..8] {
                    m.rhs(0.3, black_box(x), &mut out);
                    black_box(&out);
                }
            }) / 8.0,
        );
        hand_rhs.push(
            median_ns(5, 20_000, || {
                for x in &states[..8] {
                    black_box(reference::two_link::rhs(black_box(&p), 0.3, black_box(x)));
                }
            }) / 8.0,
        );
        gen_jac.push(
            median_ns(5, 10_000, || {
                for x in &states[..8] {
                    m.rhs_and_jacobian(0.3, black_box(x), &mut out, &mut jac);
                    black_box(&jac);
                }
            }) / 8.0,
        );
        int_rhs.push(
            median_ns(5, 2_000, || {
                for x in &states[..8] {
                    interp.rhs(0.3, black_box(x), &mut out);
                    black_box(&out);
                }
            }) / 8.0,
        );
        int_jac.push(
            median_ns(5, 1_000, || {
                for x in &states[..8] {
                    interp.rhs_and_jacobian(0.3, black_box(x), &mut out, &mut jac);
                    black_box(&jac);
                }
            }) / 8.0,
        );
    }
    let med = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (gr, hr, gj, ir, ij) = (
        med(&mut gen_rhs),
        med(&mut hand_rhs),
        med(&mut gen_jac),
        med(&mut int_rhs),
        med(&mut int_jac),
    );
    println!(
        "rhs: generated {gr:.1} ns, hand-written {hr:.1} ns, ratio {:.2}",
        gr / hr
    );
    println!("rhs + jacobian: generated {gj:.1} ns");
    println!(
        "interpreted: rhs {ir:.1} ns ({:.1}x generated), rhs + jacobian {ij:.1} ns ({:.1}x generated)",
        ir / gr,
        ij / gj
    );

    println!("codegen of sleigh chains (derive + lower + emit + format):");
    let mut previous: Option<(usize, f64)> = None;
    for links in 2..=8 {
        let text = sleigh::chain::chain_spec(links).expect("chain spec");
        let s = model_spec::Spec::parse("chain.toml", &text).expect("chain spec parses");
        let reps = if links <= 4 { 5 } else { 1 };
        let batches = if links <= 5 { 7 } else { 3 };
        let t = median_ns(batches, reps, || {
            black_box(codegen::generate(black_box(&s)).expect("generates"));
        });
        // Where the time goes: derivation alone, derivation + lowering; emission and formatting
        // are the rest of `generate`.
        let derive = median_ns(batches, reps, || {
            black_box(codegen::mechanics::derive(black_box(&s)).expect("derives"));
        });
        let program = median_ns(batches, reps, || {
            black_box(codegen::program(black_box(&s)).expect("lowers"));
        });
        let growth = previous
            .map(|(n0, t0)| {
                format!(
                    ", exponent vs N={n0}: {:.2}",
                    (t / t0).ln() / (links as f64 / n0 as f64).ln()
                )
            })
            .unwrap_or_default();
        println!(
            "  N = {links}: {:.1} ms{growth} (derive {:.1} ms, lower {:.1} ms, emit + format {:.1} ms)",
            t / 1e6,
            derive / 1e6,
            (program - derive) / 1e6,
            (t - program) / 1e6
        );
        previous = Some((links, t));
    }
}

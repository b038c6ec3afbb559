//! The size budget of the derivation (codegen::symbolic::budget): what it admits and how it
//! reports what it does not. The specs it rejects are in tests/bad (see mechanics_errors.rs).

use codegen::mechanics::derive_within;
use codegen::symbolic::budget::Budget;
use std::path::Path;
use std::time::{Duration, Instant};

const SHIPPED: [&str; 4] = [
    "two_link_sleigh.toml",
    "two_link_sleigh_study.toml",
    "chaplygin_sleigh.toml",
    "duffing.toml",
];

fn shipped(name: &str) -> model_spec::Spec {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models").join(name);
    let text = std::fs::read_to_string(path).unwrap();
    model_spec::Spec::parse(name, &text).unwrap()
}

/// A one-coordinate spec with the given potential (the shape of tests/bad's budget cases).
fn with_potential(potential: &str) -> model_spec::Spec {
    let text = format!(
        "[model]\nname = \"m\"\n[coordinates]\nnames = [\"x\"]\n[energy]\nkinetic = \"x_dot^2/2\"\n\
         potential = \"{potential}\"\n[reduction]\nvelocities = [\"v\"]\nkinematics = {{ x_dot = \"v\" }}\n\
         group = []\nshape = {{ x = \"x\" }}\nstate = [\"v\", \"x\"]\n"
    );
    model_spec::Spec::parse("m.toml", &text).unwrap_or_else(|d| panic!("{potential}: {d}"))
}

fn nest(f: &str, depth: usize) -> String {
    (0..depth).fold("x".to_string(), |inner, _| format!("{f}({inner})"))
}

/// Generates the spec's code, failing the test if that takes longer than `seconds` (release).
fn generates_quickly(spec: &model_spec::Spec, seconds: u64) -> String {
    let limit = Duration::from_secs(if cfg!(debug_assertions) { 20 * seconds } else { seconds });
    let start = Instant::now();
    let code = codegen::generate(spec).unwrap_or_else(|e| panic!("{e}"));
    assert!(start.elapsed() < limit, "took {:?}", start.elapsed());
    code
}

/// The shipped models need a hundredth of the default budget (their largest expression has size
/// about 330, their largest operation work about 730).
#[test]
fn shipped_models_fit_a_hundredth_of_the_budget() {
    let small = Budget {
        max_size: Budget::DEFAULT.max_size / 100,
        max_work: Budget::DEFAULT.max_work / 100,
        ..Budget::DEFAULT
    };
    for name in SHIPPED {
        if let Err(d) = derive_within(&shipped(name), small) {
            panic!("{name}: {d}");
        }
    }
}

/// Whatever the budget, a derivation either succeeds or fails with a located one-line "expression
/// too large": never with another diagnostic drawn from the placeholders of a poisoned scope, and
/// never at a place other than the spec's own file.
#[test]
fn every_budget_ends_in_a_result_or_a_located_excess() {
    let d = Budget::DEFAULT;
    let mut budgets = Vec::new();
    for shift in 0..20 {
        budgets.push(Budget {
            max_size: (d.max_size >> shift).max(1),
            max_work: (d.max_work >> shift).max(1),
            ..d
        });
    }
    for depth in 0..3 {
        budgets.push(Budget { max_depth: depth, ..d });
    }
    for bits in [2, 4, 8, 16] {
        budgets.push(Budget {
            max_number_bits: bits,
            ..d
        });
    }
    for name in SHIPPED {
        let spec = shipped(name);
        let mut failed = 0;
        for budget in &budgets {
            match derive_within(&spec, *budget) {
                Ok(_) => {}
                Err(e) => {
                    let e = e.to_string();
                    assert!(e.starts_with(&format!("{name}:")), "{budget:?}: unlocated: {e}");
                    assert!(e.contains("expression too large"), "{budget:?}: {e}");
                    assert!(!e.contains('\n') && e.contains("; "), "{budget:?}: {e}");
                    failed += 1;
                }
            }
        }
        assert!(failed > 0, "{name}: no budget was small enough to fail");
    }
}

/// Huge integer exponents of a monomial are a single `i32` symbolically, and the generated code
/// raises to them by squaring: no blow-up to bound (before, `x^100000000` overflowed the
/// stack in lowering).
#[test]
fn huge_monomial_exponents_are_cheap() {
    let spec = with_potential("x^2/2 + x^100000000 + x^-2147483648 + x^2147483647");
    let code = generates_quickly(&spec, 2);
    assert!(code.len() < 200_000, "{} bytes of code", code.len());
    assert!(codegen::interpret(&spec).is_ok());
}

/// exp, ln and sqrt are atoms: nesting them grows the expression and its derivatives only
/// polynomially, well within the budget at depth 30.
#[test]
fn nested_exp_ln_and_sqrt_stay_small() {
    for f in ["exp", "ln", "sqrt"] {
        let spec = with_potential(&format!("x^2/2 + {}", nest(f, 30)));
        generates_quickly(&spec, 2);
    }
}

/// Moderate nesting of sin, below the budget, still generates.
#[test]
fn moderately_nested_sin_generates() {
    generates_quickly(&with_potential(&nest("sin", 5)), 2);
}

//! The equations `sleigh check` prints (grouped by state part, coefficients factored in the
//! parameters; codegen/src/symbolic/collect.rs) are an exact rewriting of the derived ones: every
//! printed entry of every shipped model, of the library and of a 6-link chain is parsed back with
//! the spec expression language and converted to the canonical form, which must be the canonical
//! expression it was printed from. And the rewriting is what makes a chain's mass matrix readable.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use codegen::mechanics::Derived;
use codegen::symbolic::{Expr, Symbol};
use common::sleigh;
use model_spec::Spec;

/// The entries `sleigh check` prints, by their left-hand side (`N[u,w1]`, `g[u]`, `f[w2]`, `E`),
/// from the derivation: the same sums the command prints.
fn entries(d: &Derived) -> BTreeMap<String, Expr> {
    let eq = &d.equations;
    let name = |s: Symbol| d.symbols.name(s).to_string();
    let state: Vec<String> = eq.state.iter().map(|s| name(*s)).collect();
    let mut out = BTreeMap::new();
    for i in 0..state.len() {
        for j in i..state.len() {
            if !eq.n[i][j].is_zero() {
                out.insert(format!("N[{},{}]", state[i], state[j]), eq.n[i][j].clone());
            }
        }
        let g = eq.g_conservative[i].add(&eq.g_dissipative[i]).add(&eq.g_applied[i]);
        out.insert(format!("g[{}]", state[i]), g);
        if !eq.f_time[i].is_zero() {
            out.insert(format!("f[{}]", state[i]), eq.f_time[i].clone());
        }
    }
    out.insert("E".to_string(), eq.energy.clone());
    out
}

/// Runs `sleigh check` on `path` and checks every printed equation against the derivation;
/// returns the number of entries checked.
fn check_round_trip(path: &Path) -> usize {
    let spec = Spec::from_path(path).unwrap_or_else(|d| panic!("{d}"));
    let derived = codegen::mechanics::derive(&spec).unwrap_or_else(|d| panic!("{d}"));
    let expected = entries(&derived);
    let mut symbols = BTreeMap::new();
    for e in expected.values() {
        for s in e.free_symbols() {
            symbols.insert(derived.symbols.name(s).to_string(), s);
        }
    }
    let (code, out, err) = sleigh(&["check", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{}: {err}", path.display());
    let equations = out
        .split_once("reduced equations N(xi) xi' = g(xi) + f(t, xi):\n")
        .unwrap_or_else(|| panic!("{}: no equations in\n{out}", path.display()))
        .1;
    let mut seen = Vec::new();
    for line in equations.lines() {
        let (lhs, text) = line
            .trim_start()
            .split_once(" = ")
            .unwrap_or_else(|| panic!("{}: not an equation: {line}", path.display()));
        let want = expected
            .get(lhs)
            .unwrap_or_else(|| panic!("{}: unexpected entry {lhs}", path.display()));
        let got = Expr::parse(text, &|n| symbols.get(n).copied())
            .unwrap_or_else(|e| panic!("{}: {lhs} = {text}: {e}", path.display()));
        assert!(
            got == *want,
            "{}: {lhs} printed as\n  {text}\nis\n  {}\nnot\n  {}",
            path.display(),
            got.display(&|s| derived.symbols.name(s).to_string()),
            want.display(&|s| derived.symbols.name(s).to_string()),
        );
        seen.push(lhs.to_string());
    }
    let printed: Vec<&String> = expected.keys().collect();
    seen.sort();
    assert_eq!(
        seen.iter().collect::<Vec<_>>(),
        printed,
        "{}: entries printed",
        path.display()
    );
    seen.len()
}

fn specs_in(dir: &str) -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut paths: Vec<PathBuf> = std::fs::read_dir(&root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    paths
}

#[test]
fn every_printed_entry_of_the_shipped_models_parses_back_to_its_expression() {
    let paths = specs_in("models");
    assert!(paths.len() >= 5, "{paths:?}");
    for path in paths {
        assert!(check_round_trip(&path) > 2, "{}", path.display());
    }
}

#[test]
fn every_printed_entry_of_the_library_parses_back_to_its_expression() {
    let mut checked = 0;
    for path in specs_in("library") {
        check_round_trip(&path);
        checked += 1;
    }
    assert!(checked >= 20, "{checked} library specs checked");
}

#[test]
fn every_printed_entry_of_a_six_link_chain_parses_back_to_its_expression() {
    let path = std::env::temp_dir().join(format!("sleigh_readable_chain6_{}.toml", std::process::id()));
    std::fs::write(&path, sleigh::chain::chain_spec(6).unwrap()).unwrap();
    // N (28 nonzero entries of 12 x 12 with the shape block diagonal), 12 g, E.
    assert!(check_round_trip(&path) > 40);
    let _ = std::fs::remove_file(&path);
}

/// The example of docs/cli.md is what the command prints.
#[test]
fn the_documented_example_is_the_output() {
    let doc = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/cli.md")).unwrap();
    let section = doc.split("## `sleigh check`").nth(1).unwrap();
    let section = section.split("\n## ").next().unwrap();
    let example: Vec<&str> = section
        .lines()
        .skip_while(|l| !l.contains("from `sleigh check models/two_link_sleigh.toml`"))
        .skip(2)
        .take_while(|l| l.starts_with("    "))
        .collect();
    assert!(example.len() >= 2, "{section}");
    let (code, out, err) = sleigh(&["check", "models/two_link_sleigh.toml"]);
    assert_eq!(code, 0, "{err}");
    for line in example {
        let line = line.trim_start();
        assert!(
            out.lines().any(|l| l.trim_start() == line),
            "`{line}` is not printed:\n{out}"
        );
    }
}

/// Equations quoted in a page (`N[w,w] = m*a^2 + I` in backticks, or a line of an indented
/// output block) are what `sleigh check` prints for the page's first spec.
fn check_quoted_equations(page: &str) {
    let doc = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(page)).unwrap();
    let spec = doc
        .split("```toml\n")
        .skip(1)
        .filter_map(|b| b.split_once("```").map(|(b, _)| b))
        .find(|b| b.contains("[model]"))
        .unwrap_or_else(|| panic!("{page}: no spec"));
    let is_equation = |t: &str| ["N[", "g[", "f[", "E = "].iter().any(|p| t.starts_with(p)) && t.contains(" = ");
    let mut quoted: Vec<&str> = doc.split('`').skip(1).step_by(2).filter(|t| is_equation(t)).collect();
    quoted.extend(
        doc.lines()
            .filter(|l| l.starts_with("    "))
            .map(str::trim)
            .filter(|t| is_equation(t)),
    );
    assert!(quoted.len() >= 3, "{page}: {quoted:?}");
    let path = std::env::temp_dir().join(format!("sleigh_readable_{}_{}.toml", std::process::id(), quoted.len()));
    std::fs::write(&path, spec).unwrap();
    let (code, out, err) = sleigh(&["check", path.to_str().unwrap()]);
    let _ = std::fs::remove_file(&path);
    assert_eq!(code, 0, "{page}: {err}");
    for q in quoted {
        assert!(
            out.lines().any(|l| l.trim() == q),
            "{page}: `{q}` is not printed:\n{out}"
        );
    }
}

#[test]
fn the_equations_quoted_in_the_guides_are_the_output() {
    check_quoted_equations("docs/spec-format.md");
    check_quoted_equations("docs/adding-a-geometry.md");
}

fn chain(links: usize) -> Derived {
    let text = sleigh::chain::chain_spec(links).unwrap();
    let spec = Spec::parse("chain.toml", &text).unwrap_or_else(|d| panic!("{d}"));
    codegen::mechanics::derive(&spec).unwrap_or_else(|d| panic!("{d}"))
}

/// (raw canonical sum, collected) characters of the printed N.
fn printed_lengths(d: &Derived) -> (usize, usize) {
    let names = |s: Symbol| d.symbols.name(s).to_string();
    let is_param = |s: Symbol| d.symbols.is_param(s);
    let (mut raw, mut collected) = (0, 0);
    for row in &d.equations.n {
        for e in row {
            raw += e.display(&names).to_string().len();
            collected += e.collect(&is_param).display(&names).len();
        }
    }
    (raw, collected)
}

/// Measured when the collected form was introduced: N printed in 80318 characters raw and 48380
/// collected (1.66x); N[w1,w1] in 3607 and 1885 (1.91x), with 84 cosines raw and 28 collected.
/// What remains is the kernels' arguments (`cos(delta1 + ... + delta7)`) and the mass sums, which
/// differ from kernel to kernel.
#[test]
fn the_printed_mass_matrix_of_an_eight_link_chain_is_much_shorter() {
    let d = chain(8);
    let (raw, collected) = printed_lengths(&d);
    assert!(
        100 * raw >= 160 * collected,
        "N: {raw} characters raw, {collected} collected"
    );
    let names = |s: Symbol| d.symbols.name(s).to_string();
    let w1 = d.symbols.velocity(1);
    let i = d.equations.state.iter().position(|s| *s == w1).unwrap();
    let entry = &d.equations.n[i][i];
    let before = entry.display(&names).to_string();
    let after = entry.collect(&|s| d.symbols.is_param(s)).display(&names);
    assert!(
        100 * before.len() >= 185 * after.len(),
        "N[w1,w1]: {} characters raw, {} collected",
        before.len(),
        after.len()
    );
    // Each kernel once: the 28 = 8 * 7 / 2 relative angles between the links, and the parameter
    // products in front of it gathered into one factored coefficient.
    let kernels = entry.terms().filter(|(_, _, k)| **k != codegen::symbolic::Trig::One);
    let distinct: std::collections::BTreeSet<_> = kernels.map(|(_, _, k)| k.clone()).collect();
    assert_eq!(distinct.len(), 28);
    assert_eq!(after.matches("cos(").count(), 28, "{after}");
    assert!(before.matches("cos(").count() >= 3 * 28, "{before}");
}

//! The user documentation against the code it documents. docs/cli.md, docs/spec-format.md and
//! the README are read by people who never open the source, so every statement these tests can
//! check mechanically is checked here, in both directions:
//!
//! - the commands and long options of docs/cli.md are those of `--help` (nothing missing, nothing
//!   that does not exist);
//! - the JSON fields documented for a command are exactly those it writes, nested objects
//!   included (each command is run on a shipped model with cheap inputs);
//! - the sections and keys of docs/spec-format.md are exactly those the parser knows, every
//!   `toml` example in docs/ derives its equations, every shipped spec parses;
//! - README.md and docs/ point only inside the repository.
//!
//! The conventions these tests read (headings per command, tables whose first cell is a code
//! span) are stated at the end of docs/cli.md.

use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_sleigh");

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(relative: &str) -> String {
    let path = root().join(relative);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
}

/// Runs the binary from the repository root, so that `models/...` paths resolve.
fn sleigh(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(BIN)
        .args(args)
        .current_dir(root())
        .output()
        .expect("run sleigh");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

// ---------------------------------------------------------------------------------------------
// Reading the help and the markdown.

/// What `sleigh PATH --help` lists: subcommands and long options.
struct Help {
    commands: Vec<String>,
    long_options: BTreeSet<String>,
}

/// Every `--name` in `text`, as written (`--range=-1:1` gives `--range`).
fn long_options_in(text: &str) -> Vec<String> {
    let mut found = Vec::new();
    let bytes = text.as_bytes();
    let mut i = 0;
    while let Some(at) = text[i..].find("--") {
        let start = i + at;
        // `---` (a markdown rule) and `x--y` are no options.
        let before_ok = start == 0 || !(bytes[start - 1].is_ascii_alphanumeric() || bytes[start - 1] == b'-');
        let mut end = start + 2;
        while end < bytes.len()
            && (bytes[end].is_ascii_lowercase() || bytes[end].is_ascii_digit() || bytes[end] == b'-')
        {
            end += 1;
        }
        let name = &text[start..end];
        if before_ok && name.len() > 2 && bytes[start + 2].is_ascii_lowercase() {
            found.push(name.trim_end_matches('-').to_string());
        }
        i = end.max(start + 2);
    }
    found
}

fn help(path: &[&str]) -> Help {
    let mut args = path.to_vec();
    args.push("--help");
    let (code, out, err) = sleigh(&args);
    assert_eq!(code, 0, "sleigh {} --help failed: {err}", path.join(" "));
    let mut commands = Vec::new();
    let mut long_options = BTreeSet::new();
    let mut section = "";
    for line in out.lines() {
        if !line.starts_with(' ') && line.ends_with(':') {
            section = line;
            continue;
        }
        let item = line.trim_start();
        // Only the first column: descriptions of other items may name options in prose.
        let indent = line.len() - item.len();
        match section {
            "Commands:" if indent == 2 && !item.is_empty() => {
                let name = item.split_whitespace().next().unwrap_or("");
                if name != "help" {
                    commands.push(name.to_string());
                }
            }
            "Options:" if item.starts_with('-') => {
                let head = item.split("  ").next().unwrap_or("");
                long_options.extend(long_options_in(head));
            }
            _ => {}
        }
    }
    Help { commands, long_options }
}

/// The leaf commands (`["eval"]`, `["new", "chain"]`) with their help.
fn command_tree() -> Vec<(Vec<String>, Help)> {
    let mut leaves = Vec::new();
    let mut todo: Vec<Vec<String>> = help(&[]).commands.into_iter().map(|c| vec![c]).collect();
    while let Some(path) = todo.pop() {
        let args: Vec<&str> = path.iter().map(String::as_str).collect();
        let h = help(&args);
        if h.commands.is_empty() {
            leaves.push((path, h));
        } else {
            for c in &h.commands {
                let mut child = path.clone();
                child.push(c.clone());
                todo.push(child);
            }
        }
    }
    leaves.sort_by(|a, b| a.0.cmp(&b.0));
    leaves
}

/// The level-`level` sections of a markdown text: (heading text, body).
fn sections(text: &str, level: usize) -> Vec<(String, String)> {
    let marker = format!("{} ", "#".repeat(level));
    let mut out: Vec<(String, String)> = Vec::new();
    let mut in_fence = false;
    for line in text.lines() {
        if line.starts_with("```") {
            in_fence = !in_fence;
        }
        if !in_fence && let Some(title) = line.strip_prefix(&marker) {
            out.push((title.trim().to_string(), String::new()));
            continue;
        }
        // A heading of a higher level ends the section.
        let higher = (1..level).any(|l| line.starts_with(&format!("{} ", "#".repeat(l))));
        if !in_fence && higher {
            out.push((String::new(), String::new()));
            continue;
        }
        if let Some((_, body)) = out.last_mut() {
            body.push_str(line);
            body.push('\n');
        }
    }
    out.retain(|(title, _)| !title.is_empty());
    out
}

/// The first code span of `text`, if it starts with one.
fn code_span(text: &str) -> Option<&str> {
    let rest = text.trim().strip_prefix('`')?;
    rest.split('`').next()
}

/// The cells of a markdown table row (`\|` is a literal bar).
fn cells(line: &str) -> Vec<String> {
    let inner = line.trim().trim_start_matches('|').trim_end_matches('|');
    let mut cells = vec![String::new()];
    let mut chars = inner.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if chars.peek() == Some(&'|') => {
                chars.next();
                cells.last_mut().unwrap().push('|');
            }
            '|' => cells.push(String::new()),
            _ => cells.last_mut().unwrap().push(c),
        }
    }
    cells.into_iter().map(|c| c.trim().to_string()).collect()
}

/// The rows of the tables in `text` whose first cell is a code span.
fn code_rows(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .filter(|l| l.trim_start().starts_with('|'))
        .map(cells)
        .filter(|c| c.first().is_some_and(|c| c.starts_with('`')))
        .collect()
}

/// The body of the `### title` subsection of a section, if any.
fn subsection(body: &str, title: &str) -> Option<String> {
    sections(body, 3).into_iter().find(|(t, _)| t == title).map(|(_, b)| b)
}

/// The sections of docs/cli.md that document a command, by command path (`"new chain"`).
fn command_sections(cli: &str) -> BTreeMap<String, String> {
    sections(cli, 2)
        .into_iter()
        .filter_map(|(title, body)| {
            let command = code_span(&title)?.strip_prefix("sleigh ")?.to_string();
            Some((command, body))
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// (a) Commands and options.

#[test]
fn every_command_and_long_option_is_documented_and_nothing_else() {
    let cli = read("docs/cli.md");
    let documented = command_sections(&cli);
    let tree = command_tree();
    assert!(
        tree.len() >= 10,
        "the command tree was not read: {:?}",
        tree.iter().map(|t| &t.0).collect::<Vec<_>>()
    );
    let mut all_options: BTreeSet<String> = ["--help", "--version"].map(String::from).into();
    let mut leaves = BTreeSet::new();
    for (path, h) in &tree {
        let name = path.join(" ");
        leaves.insert(name.clone());
        all_options.extend(h.long_options.iter().cloned());
        let Some(body) = documented.get(&name) else {
            panic!("docs/cli.md has no section ## `sleigh {name}`");
        };
        let table =
            subsection(body, "Options").unwrap_or_else(|| panic!("## `sleigh {name}` has no ### Options table"));
        let in_table: BTreeSet<String> = code_rows(&table)
            .iter()
            .flat_map(|row| long_options_in(&row[0]))
            .collect();
        let in_help: BTreeSet<String> = h.long_options.iter().filter(|o| *o != "--help").cloned().collect();
        assert_eq!(
            in_table, in_help,
            "the options table of `sleigh {name}` differs from `sleigh {name} --help`"
        );
        // Prose and examples of the section may only name options the command has.
        for option in long_options_in(body) {
            assert!(
                h.long_options.contains(&option),
                "## `sleigh {name}` mentions {option}, which `sleigh {name} --help` does not list"
            );
        }
    }
    for name in documented.keys() {
        assert!(
            leaves.contains(name),
            "docs/cli.md documents `sleigh {name}`, which does not exist"
        );
    }
    // Outside the command sections (common rules, examples), every option must exist somewhere;
    // lines about cargo name cargo's options, not ours.
    for line in cli.lines().filter(|l| !l.contains("cargo ")) {
        for option in long_options_in(line) {
            assert!(
                all_options.contains(&option),
                "docs/cli.md mentions {option}, an option of no command: {line}"
            );
        }
    }
}

/// Every `sleigh WORD ...` in code (spans, indented blocks, untagged fences) of a page must be a
/// command. Fences tagged `toml` or `rust` hold specs and programs, where "sleigh" is a word.
fn check_command_mentions(page: &str, text: &str, tree: &[(Vec<String>, Help)]) {
    let mut code = String::new();
    let mut fence: Option<String> = None;
    for line in text.lines() {
        if let Some(tag) = line.strip_prefix("```") {
            fence = match fence {
                None => Some(tag.trim().to_string()),
                Some(_) => None,
            };
            continue;
        }
        let in_shell_fence = fence
            .as_deref()
            .is_some_and(|t| matches!(t, "" | "sh" | "text" | "console"));
        if fence.is_some() && !in_shell_fence {
            continue;
        }
        if in_shell_fence || line.starts_with("    ") {
            // A shell comment (`# the two-link sleigh study`) and the description column of a
            // usage list (after a run of spaces) are prose.
            let command = line.trim_start().split(" # ").next().unwrap_or("");
            code.push_str(command.split("  ").next().unwrap_or(""));
            code.push('\n');
        } else {
            for (i, part) in line.split('`').enumerate() {
                if i % 2 == 1 {
                    code.push_str(part);
                    code.push('\n');
                }
            }
        }
    }
    let bytes = code.as_bytes();
    let mut from = 0;
    while let Some(at) = code[from..].find("sleigh ") {
        let start = from + at;
        from = start + 7;
        if start > 0
            && (bytes[start - 1].is_ascii_alphanumeric() || bytes[start - 1] == b'_' || bytes[start - 1] == b'-')
        {
            continue;
        }
        let words: Vec<&str> = code[start + 7..]
            .lines()
            .next()
            .unwrap_or("")
            .split_whitespace()
            .collect();
        let Some(first) = words.first() else { continue };
        // Placeholders (COMMAND) and options (--help) are not command names.
        if !first.starts_with(|c: char| c.is_ascii_lowercase()) {
            continue;
        }
        let known = tree.iter().any(|(path, _)| path[0] == *first);
        assert!(known, "{page} mentions `sleigh {first}`, which is not a command");
        // A command with subcommands: the next word, when one is written, must be one of them.
        let children: Vec<&String> = tree
            .iter()
            .filter(|(p, _)| p[0] == *first && p.len() > 1)
            .map(|(p, _)| &p[1])
            .collect();
        if let (false, Some(second)) = (children.is_empty(), words.get(1))
            && second.starts_with(|c: char| c.is_ascii_lowercase())
        {
            assert!(
                children.iter().any(|c| c == second),
                "{page} mentions `sleigh {first} {second}`, which is not a command"
            );
        }
    }
}

#[test]
fn the_docs_and_the_readme_name_only_existing_commands() {
    let tree = command_tree();
    for page in [
        "docs/cli.md",
        "docs/spec-format.md",
        "docs/model.md",
        "docs/adding-a-geometry.md",
        "docs/README.md",
        "README.md",
    ] {
        check_command_mentions(page, &read(page), &tree);
    }
}

// ---------------------------------------------------------------------------------------------
// (b) JSON fields.

/// Every field path of a JSON object: `a`, `a.b` for objects, `a[].b` for arrays of objects.
/// Objects whose path is in `maps` (keyed by model names) are not descended into.
fn json_paths(v: &Value, prefix: &str, maps: &BTreeSet<String>, out: &mut BTreeSet<String>) {
    let Value::Object(fields) = v else { return };
    for (key, value) in fields {
        let path = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        out.insert(path.clone());
        if maps.contains(&path) {
            continue;
        }
        match value {
            Value::Object(_) => json_paths(value, &path, maps, out),
            Value::Array(items) => {
                for item in items.iter().filter(|i| i.is_object()) {
                    json_paths(item, &format!("{path}[]"), maps, out);
                }
            }
            _ => {}
        }
    }
}

/// Cheap runs that between them write every field of each JSON-producing command (special
/// points of every shape included: located points and appended ends, LP and NS curves).
fn json_runs() -> BTreeMap<&'static str, Vec<Vec<&'static str>>> {
    BTreeMap::from([
        ("models", vec![vec!["models", "--json"]]),
        (
            "eval",
            vec![vec![
                "eval",
                "two_link_sleigh",
                "--state",
                "1.3,0.7,-0.4,0.5",
                "--t",
                "0.1",
                "--json",
            ]],
        ),
        (
            "simulate",
            vec![vec![
                "simulate",
                "two_link_sleigh",
                "--state",
                "3,0.5,0.3,0.2",
                "--t-end",
                "0.5",
                "--json",
            ]],
        ),
        (
            "equilibria",
            vec![vec!["equilibria", "two_link_sleigh", "--energy", "300", "--json"]],
        ),
        (
            "equilibrium",
            vec![vec![
                "equilibrium",
                "duffing",
                "--set",
                "A=0",
                "--guess",
                "0.1,0.1",
                "--json",
            ]],
        ),
        (
            "continue-equilibria",
            vec![
                vec![
                    "continue-equilibria",
                    "two_link_sleigh",
                    "--energy",
                    "300",
                    "--param",
                    "eps",
                    "--range",
                    "0.01:0.28",
                    "--json",
                ],
                // Negative damping through zero: an H point (degenerate: the undamped oscillator
                // is a centre) and its fields.
                vec![
                    "continue-equilibria",
                    "duffing",
                    "--set",
                    "A=0,c=-0.2",
                    "--start",
                    "0,0",
                    "--param",
                    "c",
                    "--range=-0.5:0.5",
                    "--json",
                ],
            ],
        ),
        (
            "lyapunov",
            vec![
                vec!["lyapunov", "duffing", "--state", "0.1,0", "--t-end", "20", "--json"],
                // Unforced and undamped: autonomous, a zero exponent.
                vec![
                    "lyapunov", "duffing", "--set", "A=0,c=0", "--state", "0.5,0", "--t-end", "20", "--json",
                ],
            ],
        ),
        (
            "continue-equilibrium-curve",
            vec![
                vec![
                    "continue-equilibrium-curve",
                    "duffing",
                    "--set",
                    "A=0,c=-0.2",
                    "--start",
                    "0,0",
                    "--param",
                    "c",
                    "--range=-0.5:0.5",
                    "--param2",
                    "k",
                    "--range2=-0.5:1.5",
                    "--type",
                    "H",
                    "--json",
                ],
                // On energy levels: the sleigh's buckled Hopf curve in (eps, E).
                vec![
                    "continue-equilibrium-curve",
                    "two_link_sleigh",
                    "--energy",
                    "300",
                    "--start",
                    "19.9,23.4,0,1.965",
                    "--param",
                    "eps",
                    "--range",
                    "0.005:0.3",
                    "--param2",
                    "energy",
                    "--range2",
                    "250:350",
                    "--type",
                    "H",
                    "--json",
                ],
            ],
        ),
        (
            "orbit",
            vec![
                vec!["orbit", "duffing", "--set", "A=0.05", "--guess", "0,0", "--json"],
                // A constraint force and the friction check.
                vec![
                    "orbit",
                    "two_link_sleigh",
                    "--guess",
                    "15.15,0.133,-0.34,-0.022",
                    "--friction",
                    "0.5",
                    "--normal-load",
                    "1",
                    "--json",
                ],
            ],
        ),
        (
            "continue-orbit",
            vec![
                vec![
                    "continue-orbit",
                    "duffing",
                    "--set",
                    "c=0,A=0.05",
                    "--guess",
                    "0,-0.116",
                    "--param",
                    "Omega",
                    "--range",
                    "1.05:1.3",
                    "--zero",
                    "x=-0.2",
                    "--json",
                ],
                // The asymmetric branch born at a symmetry-breaking pitchfork, with its partner.
                vec![
                    "continue-orbit",
                    "tests/specs/duffing_symmetric.toml",
                    "--set",
                    "Omega=1.3",
                    "--guess",
                    "0.56,2.17",
                    "--param",
                    "Omega",
                    "--range",
                    "1.2:1.35",
                    "--switch-at",
                    "1",
                    "--json",
                ],
            ],
        ),
        (
            "continue-zero",
            vec![vec![
                "continue-zero",
                "duffing",
                "--set",
                "c=0.02,A=0.05",
                "--guess",
                "0,-0.116",
                "--param",
                "Omega",
                "--param2",
                "A",
                "--range",
                "0.9:1.3",
                "--range2",
                "0.01:0.1",
                "--zero",
                "mean_input_power=0.001",
                "--json",
            ]],
        ),
        (
            "cycle",
            vec![
                vec!["cycle", "tests/specs/van_der_pol.toml", "--guess", "0,2", "--json"],
                vec![
                    "cycle",
                    "tests/specs/pendulum.toml",
                    "--energy",
                    "0",
                    "--guess",
                    "0,1.5",
                    "--json",
                ],
            ],
        ),
        (
            "continue-cycle",
            vec![
                vec![
                    "continue-cycle",
                    "tests/specs/van_der_pol_scaled.toml",
                    "--from-hopf",
                    "1",
                    "--start",
                    "0,0",
                    "--param",
                    "mu",
                    "--range=-0.5:0.3",
                    "--json",
                ],
                vec![
                    "continue-cycle",
                    "tests/specs/pendulum.toml",
                    "--energy",
                    "0",
                    "--guess",
                    "0,1.5",
                    "--param",
                    "energy",
                    "--range=-0.2:0.2",
                    "--json",
                ],
            ],
        ),
        (
            "continue-bifurcation",
            vec![
                vec![
                    "continue-bifurcation",
                    "duffing",
                    "--set",
                    "c=0.02,A=0.05",
                    "--guess",
                    "0,-0.116",
                    "--param",
                    "Omega",
                    "--param2",
                    "c",
                    "--type",
                    "LP",
                    "--range",
                    "0.9:1.3",
                    "--range2=-0.05:0.05",
                    "--json",
                ],
                vec![
                    "continue-bifurcation",
                    "duffing",
                    "--set",
                    "c=0.02,A=0.05",
                    "--guess",
                    "0,0",
                    "--param",
                    "c",
                    "--param2",
                    "Omega",
                    "--type",
                    "NS",
                    "--range=-0.05:0.05",
                    "--range2",
                    "1.1:1.3",
                    "--json",
                ],
            ],
        ),
    ])
}

#[test]
fn every_json_field_is_documented_and_every_documented_field_is_written() {
    let cli = read("docs/cli.md");
    let documented = command_sections(&cli);
    let runs = json_runs();
    let with_json: BTreeSet<&str> = documented
        .iter()
        .filter(|(_, body)| subsection(body, "JSON").is_some())
        .map(|(name, _)| name.as_str())
        .collect();
    // A command documented with JSON but not run here would go unchecked, and the reverse.
    assert_eq!(with_json, runs.keys().copied().collect::<BTreeSet<_>>());
    for (command, cases) in &runs {
        let table = subsection(&documented[*command], "JSON").unwrap_or_default();
        let rows = code_rows(&table);
        let fields: BTreeSet<String> = rows
            .iter()
            .map(|r| code_span(&r[0]).unwrap_or("").to_string())
            .collect();
        let maps: BTreeSet<String> = rows
            .iter()
            .filter(|r| r.get(1).is_some_and(|t| t.starts_with("map")))
            .map(|r| code_span(&r[0]).unwrap_or("").to_string())
            .collect();
        let mut written = BTreeSet::new();
        for args in cases {
            let (code, out, err) = sleigh(args);
            assert_eq!(code, 0, "sleigh {}: {err}", args.join(" "));
            let v: Value =
                serde_json::from_str(&out).unwrap_or_else(|e| panic!("sleigh {}: not JSON: {e}", args.join(" ")));
            assert!(v.is_object(), "sleigh {} prints one JSON object", args.join(" "));
            json_paths(&v, "", &maps, &mut written);
        }
        let undocumented: Vec<&String> = written.difference(&fields).collect();
        let unwritten: Vec<&String> = fields.difference(&written).collect();
        assert!(
            undocumented.is_empty() && unwritten.is_empty(),
            "`sleigh {command} --json`: written but not in docs/cli.md: {undocumented:?}; \
             documented but not written: {unwritten:?}"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// (c) The spec format.

/// `a`, `b` and `c` (each in backticks, or bare `[a]` headers) from a parser message's list.
fn listed(list: &str) -> BTreeSet<String> {
    list.replace(" and ", ", ")
        .split(", ")
        .map(|s| s.trim().trim_matches('`').to_string())
        .filter(|s| !s.is_empty())
        .collect()
}

/// A placeholder key of the docs (`NAME`, `COORD`): a user's name, not a key of the parser.
fn is_placeholder(key: &str) -> bool {
    key.len() > 1 && key.chars().all(|c| c.is_ascii_uppercase() || c == '_')
}

#[test]
fn the_documented_spec_sections_and_keys_are_the_parsers() {
    let doc = read("docs/spec-format.md");
    let keys_section = sections(&doc, 2)
        .into_iter()
        .find(|(t, _)| t == "Sections and keys")
        .expect("docs/spec-format.md has a section `Sections and keys`")
        .1;
    // `### `[model]` (required)` -> "[model]".
    let documented: BTreeMap<String, Vec<Vec<String>>> = sections(&keys_section, 3)
        .into_iter()
        .filter_map(|(title, body)| Some((code_span(&title)?.to_string(), code_rows(&body))))
        .collect();

    // The parser names its sections when it meets an unknown one far from all of them.
    let err = model_spec::Spec::parse("t.toml", "[zzqx]\na = 1\n").unwrap_err();
    let help = err.help.unwrap_or_default();
    let sections_list = help
        .strip_prefix("the sections are ")
        .unwrap_or_else(|| panic!("unexpected help: {help}"));
    assert_eq!(
        documented.keys().cloned().collect::<BTreeSet<_>>(),
        listed(sections_list)
    );

    for (header, rows) in &documented {
        let keys: Vec<String> = rows
            .iter()
            .map(|r| code_span(&r[0]).unwrap_or("").to_string())
            .collect();
        // A table of tables needs its name first, or the parser stops at the missing name.
        let text = if header.starts_with("[[") {
            format!("{header}\nname = \"b\"\nzzqx = 1\n")
        } else {
            format!("{header}\nzzqx = 1\n")
        };
        let err = model_spec::Spec::parse("t.toml", &text).unwrap_err();
        let fixed: BTreeSet<String> = keys
            .iter()
            .map(|k| k.split('.').next().unwrap_or("").to_string())
            .filter(|k| !is_placeholder(k))
            .collect();
        if err.message.starts_with("unknown key `zzqx`") {
            let help = err.help.unwrap_or_default();
            let (_, list) = help
                .split_once(" are ")
                .unwrap_or_else(|| panic!("{header}: unexpected help: {help}"));
            assert_eq!(fixed, listed(list), "the keys of {header} in docs/spec-format.md");
        } else {
            // The keys of this section are the user's names: the docs show placeholders only.
            assert!(
                fixed.is_empty(),
                "{header} takes any name as a key, but the docs list {fixed:?}"
            );
        }
        // `NAME.value`: the fields of a parameter's table form.
        let fields: BTreeSet<String> = keys
            .iter()
            .filter_map(|k| k.split_once('.'))
            .filter(|(first, _)| is_placeholder(first))
            .map(|(_, field)| field.to_string())
            .collect();
        if !fields.is_empty() {
            let text = format!("{header}\np = {{ value = 1, zzqx = 2 }}\n");
            let err = model_spec::Spec::parse("t.toml", &text).unwrap_err();
            let help = err.help.unwrap_or_default();
            let (_, list) = help
                .split_once(" are ")
                .unwrap_or_else(|| panic!("{header}: unexpected help: {help}"));
            assert_eq!(fields, listed(list), "the fields of a table in {header}");
        }
    }
}

/// The ```toml blocks of a markdown text.
fn toml_blocks(text: &str) -> Vec<String> {
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in text.lines() {
        match (&mut current, line.trim_end()) {
            (None, "```toml") => current = Some(String::new()),
            (Some(_), "```") => blocks.extend(current.take()),
            (Some(block), _) => {
                block.push_str(line);
                block.push('\n');
            }
            _ => {}
        }
    }
    blocks
}

#[test]
fn every_toml_example_in_the_docs_derives_its_equations() {
    let mut count = 0;
    for page in ["docs/spec-format.md", "docs/adding-a-geometry.md"] {
        for (i, block) in toml_blocks(&read(page)).iter().enumerate() {
            let name = format!("{page}, toml example {}", i + 1);
            let spec = model_spec::Spec::parse(&name, block).unwrap_or_else(|d| panic!("{d}"));
            // Derived and lowered: the mechanics checks too, not only the syntax.
            codegen::interpret(&spec).unwrap_or_else(|d| panic!("{d}"));
            count += 1;
        }
    }
    assert!(count >= 3, "the docs lost their examples ({count} found)");
}

#[test]
fn every_shipped_spec_parses() {
    let mut specs: Vec<PathBuf> = std::fs::read_dir(root().join("models"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    specs.sort();
    assert!(!specs.is_empty());
    for path in &specs {
        model_spec::Spec::from_path(path).unwrap_or_else(|d| panic!("{d}"));
    }
}

// ---------------------------------------------------------------------------------------------
// (d) Links.

fn doc_pages() -> Vec<PathBuf> {
    let mut pages = vec![root().join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    docs.sort();
    pages.extend(docs);
    pages
}

#[test]
fn the_readme_and_the_docs_point_only_inside_the_repository() {
    for page in doc_pages() {
        let text = std::fs::read_to_string(&page).unwrap();
        // shared/ is outside the repository: a clone does not have it.
        assert!(!text.contains("shared/"), "{} refers to shared/", page.display());
        // Every relative link resolves to a file of the repository.
        let dir = page.parent().unwrap_or(Path::new("."));
        for (i, _) in text.match_indices("](") {
            let target = text[i + 2..].split(')').next().unwrap_or("");
            let file = target.split('#').next().unwrap_or("");
            if file.is_empty() || file.contains("://") {
                continue;
            }
            assert!(
                dir.join(file).exists(),
                "{} links to {target}, which does not exist",
                page.display()
            );
        }
    }
}

/// A place of a name: the example it is tried in and the replacements `(from, to)` there.
type Place = (&'static str, Vec<(&'static str, &'static str)>);

/// How to put a name into each place of the table "Where each kind of name may appear": which
/// example of docs/spec-format.md (by model name) and which text to replace there, `NAME`
/// standing for the name. Every row of the table must be here and the reverse, so a place
/// added to the docs gets tested.
fn places() -> BTreeMap<&'static str, Place> {
    let one = |example, from, to| (example, vec![(from, to)]);
    BTreeMap::from([
        (
            "[definitions]",
            // An unused definition: a definition is checked only where it is used.
            one(
                "sleigh_matrix_example",
                "J = \"I + m*a^2\"",
                "J = \"I + m*a^2\"\nextra = \"NAME\"",
            ),
        ),
        (
            "[energy] mass_matrix",
            one(
                "sleigh_matrix_example",
                "\"-m*a*sin(theta)\"",
                "\"-m*a*sin(theta) + 0*NAME\"",
            ),
        ),
        (
            "[energy] kinetic",
            one("duffing_example", "\"x_dot^2/2\"", "\"x_dot^2/2 + 0*NAME\""),
        ),
        (
            "[energy] potential",
            one("duffing_example", "\"k*x^2/2", "\"0*NAME + k*x^2/2"),
        ),
        (
            "[[bodies]] mass",
            one("sleigh_example", "mass = \"m\"", "mass = \"m + 0*NAME\""),
        ),
        (
            "[[bodies]] inertia",
            one("sleigh_example", "inertia = \"I\"", "inertia = \"I + 0*NAME\""),
        ),
        (
            "[[bodies]] position",
            one(
                "sleigh_example",
                "[\"x + a*cos(theta)\"",
                "[\"x + a*cos(theta) + 0*NAME\"",
            ),
        ),
        (
            "[[bodies]] angle",
            one("sleigh_example", "angle = \"theta\"", "angle = \"theta + 0*NAME\""),
        ),
        (
            "[[constraints]] W",
            one(
                "sleigh_matrix_example",
                "W = [\"-sin(theta)\"",
                "W = [\"-sin(theta) + 0*NAME\"",
            ),
        ),
        (
            "[[constraints]] expr",
            one("sleigh_example", "expr = \"-sin(theta)", "expr = \"0*NAME - sin(theta)"),
        ),
        (
            "[dissipation] rayleigh",
            one("sleigh_example", "rayleigh = \"c/2", "rayleigh = \"0*NAME + c/2"),
        ),
        (
            "[forces]",
            one(
                "sleigh_matrix_example",
                "theta = \"A*sin(Omega*t)\"",
                "theta = \"A*sin(Omega*t) + 0*NAME\"",
            ),
        ),
        (
            "[reduction] kinematics",
            one("sleigh_example", "theta_dot = \"w\"", "theta_dot = \"w + 0*NAME\""),
        ),
        (
            "[reduction] shape",
            // A shape variable named like its coordinate must equal it: use another name.
            (
                "duffing_example",
                vec![
                    ("shape = { x = \"x\" }", "shape = { q = \"x + 0*NAME\" }"),
                    ("state = [\"v\", \"x\"]", "state = [\"v\", \"q\"]"),
                ],
            ),
        ),
        ("[outputs]", one("sleigh_example", "px = \"x\"", "px = \"x + 0*NAME\"")),
    ])
}

#[test]
fn the_documented_places_of_each_kind_of_name_are_the_parsers() {
    let doc = read("docs/spec-format.md");
    let examples = toml_blocks(&doc);
    let example = |name: &str| {
        examples
            .iter()
            .find(|b| b.contains(&format!("name = \"{name}\"")))
            .unwrap_or_else(|| panic!("docs/spec-format.md has no example `{name}`"))
            .clone()
    };
    let table = sections(&doc, 3)
        .into_iter()
        .find(|(t, _)| t == "Where each kind of name may appear")
        .expect("docs/spec-format.md has the table of places")
        .1;
    let rows: BTreeMap<String, String> = code_rows(&table)
        .into_iter()
        .map(|r| {
            (
                code_span(&r[0]).unwrap_or("").to_string(),
                r.get(1).cloned().unwrap_or_default(),
            )
        })
        .collect();
    let places = places();
    assert_eq!(
        rows.keys().map(String::as_str).collect::<BTreeSet<_>>(),
        places.keys().copied().collect::<BTreeSet<_>>(),
        "the places of the table and those this test knows how to reach"
    );
    for (place, allowed) in &rows {
        // "coordinates, coordinate velocities, `t` (a note)" -> the kinds, the note dropped.
        let kinds: BTreeSet<String> = allowed
            .split(" (")
            .next()
            .unwrap_or("")
            .split(", ")
            .map(|k| k.trim().trim_matches('`').to_string())
            .collect();
        let (name, replacements) = &places[place.as_str()];
        let base = example(name);
        // The duffing example's velocity is `v`; the sleighs' first is `u`.
        let velocity = if base.contains("velocities = [\"v\"]") {
            "v"
        } else {
            "u"
        };
        for (kind, symbol) in [
            ("coordinates", "x"),
            ("coordinate velocities", "x_dot"),
            ("quasi-velocities", velocity),
            ("t", "t"),
        ] {
            let mut text = base.clone();
            for (from, to) in replacements {
                assert!(text.contains(from), "{place}: `{from}` is not in example `{name}`");
                text = text.replacen(from, &to.replace("NAME", symbol), 1);
            }
            let result = model_spec::Spec::parse("t.toml", &text);
            if kinds.contains(kind) {
                assert!(
                    result.is_ok(),
                    "{place} may use {kind} by the docs, but: {}",
                    result.unwrap_err()
                );
            } else {
                let err = result
                    .err()
                    .unwrap_or_else(|| panic!("{place} accepts {kind} ({symbol}), the docs say not"));
                assert!(err.message.contains("cannot appear in"), "{place} with {symbol}: {err}");
            }
        }
    }
}

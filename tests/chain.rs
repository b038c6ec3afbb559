//! The N-link sleigh chain template (`sleigh new chain`): every chain derives, and the 2-link
//! chain with the study's lengths and masses *is* the shipped two-link sleigh, numerically at
//! random points and symbolically term for term.
//!
//! The identification, with the two-link parameters (eps, gamma, r, alpha, c, A, Omega):
//!
//! ```text
//!     L1 = 2 eps,  L2 = 2 (1 - eps),  m1 = eps,  m2 = 1 - eps,  I_i = gamma m_i (4 L_i^2 + r^2),
//!     k1 = alpha^2,  c1 = cu = cw = c,  A1 = A,  Omega = Omega
//! ```
//!
//! and the states (u, w1, w2, delta1) = (u, w1, w2, delta). The chain's link-1 centre of mass
//! sits at P + L1/2 e(theta) = P + eps e(theta) and its joint at P + 2 eps e(theta), as in the
//! body form of model.md (b = eps, a = 2 eps, d = 1 - eps).

mod common;

use codegen::mechanics::{Derived, derive};
use codegen::symbolic::{Expr, Symbol};
use common::{assert_close, sleigh};
use sleigh_generated::{Model, Parts};
use std::collections::BTreeMap;
use std::path::PathBuf;

fn chain(links: usize) -> model_spec::Spec {
    let text = sleigh::chain::chain_spec(links).unwrap();
    model_spec::Spec::parse(&format!("sleigh_chain_{links}.toml"), &text)
        .unwrap_or_else(|d| panic!("the {links}-link chain does not parse: {d}"))
}

fn two_link() -> model_spec::Spec {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("models/two_link_sleigh.toml");
    model_spec::Spec::from_path(&path).unwrap()
}

/// A fresh path in the test scratch directory (removed first, so reruns start clean).
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("chain-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    let _ = std::fs::remove_file(&path);
    path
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

#[test]
fn chains_of_one_to_six_links_parse_derive_and_pass_check() {
    for links in 1..=6 {
        let spec = chain(links);
        let program = codegen::program(&spec).unwrap_or_else(|d| panic!("{links} links: {d}"));
        let expected: Vec<String> = std::iter::once("u".to_string())
            .chain((1..=links).map(|i| format!("w{i}")))
            .chain((1..links).map(|j| format!("delta{j}")))
            .collect();
        assert_eq!(program.info.state_names, expected, "{links} links: state");

        let path = scratch(&format!("sleigh_chain_{links}.toml"));
        std::fs::write(&path, sleigh::chain::chain_spec(links).unwrap()).unwrap();
        let (code, out, err) = sleigh(&["check", path.to_str().unwrap()]);
        assert_eq!(code, 0, "{links} links: sleigh check failed: {err}");
        assert!(out.contains("is valid"), "{links} links: {out}");
        assert!(out.contains("x, y, theta drop out"), "{links} links: {out}");
    }
}

/// The size budget of the derivation admits the ten-link chain with a margin: it derives (Jacobians
/// included) under a fifth of the default limits (it needs a twentieth of the size limit and a
/// ninth of the work limit).
#[test]
fn a_ten_link_chain_fits_a_fifth_of_the_size_budget() {
    use codegen::symbolic::budget::Budget;
    let fifth = Budget {
        max_size: Budget::DEFAULT.max_size / 5,
        max_work: Budget::DEFAULT.max_work / 5,
        ..Budget::DEFAULT
    };
    if let Err(d) = codegen::mechanics::derive_within(&chain(10), fifth) {
        panic!("{d}");
    }
}

#[test]
fn chain_template_rejects_impossible_sizes() {
    assert!(sleigh::chain::chain_spec(0).is_err());
    assert!(sleigh::chain::chain_spec(65).is_err());
}

/// The chain's parameter vector that makes it the two-link sleigh with parameters `p`
/// (in two_link_sleigh.toml order: eps, gamma, r, alpha, c, A, Omega).
fn chain_params(chain: &dyn Model, p: &[f64]) -> Vec<f64> {
    let [eps, gamma, r, alpha, c, a, omega] = p.try_into().unwrap();
    let (l1, l2, m1, m2) = (2.0 * eps, 2.0 * (1.0 - eps), eps, 1.0 - eps);
    let inertia = |m: f64, l: f64| gamma * m * (4.0 * l * l + r * r);
    let values = [
        ("L1", l1),
        ("L2", l2),
        ("m1", m1),
        ("m2", m2),
        ("I1", inertia(m1, l1)),
        ("I2", inertia(m2, l2)),
        ("k1", alpha * alpha),
        ("c1", c),
        ("cu", c),
        ("cw", c),
        ("A1", a),
        ("Omega", omega),
    ];
    let info = chain.info();
    assert_eq!(info.parameter_names.len(), values.len(), "chain parameters changed");
    let mut out = vec![f64::NAN; values.len()];
    for (name, v) in values {
        out[info
            .parameter_index(name)
            .unwrap_or_else(|| panic!("no parameter {name}"))] = v;
    }
    out
}

#[test]
fn two_link_chain_equals_the_two_link_sleigh_numerically() {
    let mut two = codegen::interpret(&two_link()).unwrap();
    let mut ch = codegen::interpret(&chain(2)).unwrap();
    assert_eq!(ch.info().state_names, ["u", "w1", "w2", "delta1"]);
    assert_eq!(two.info().state_names, ["u", "w1", "w2", "delta"]);
    let mut rng = Lcg(7);
    for set in 0..6 {
        // The defaults first, then random parameters around the study's ranges.
        let p: Vec<f64> = if set == 0 {
            two.params().to_vec()
        } else {
            vec![
                0.02 + 0.27 * (rng.next() + 1.0) / 2.0,
                (1.0 + 0.5 * rng.next()) / 12.0,
                1.0 + 0.5 * rng.next(),
                3.0 + rng.next(),
                0.01 * (rng.next() + 1.0),
                1.0 + 0.4 * rng.next(),
                22.0 + 5.0 * rng.next(),
            ]
        };
        two.set_params(&p);
        let q = chain_params(&ch, &p);
        ch.set_params(&q);
        for k in 0..200 {
            let parts = [
                Parts::ALL,
                Parts::CONSERVATIVE,
                Parts {
                    dissipation: true,
                    forcing: false,
                },
            ][k % 3];
            two.set_parts(parts);
            ch.set_parts(parts);
            let x: Vec<f64> = (0..4).map(|_| 2.0 * rng.next()).collect();
            let group: Vec<f64> = (0..3).map(|_| 2.0 * rng.next()).collect();
            let t = 5.0 * rng.next();
            for ((what, a), (_, b)) in outputs(&ch, t, &x, &group).iter().zip(&outputs(&two, t, &x, &group)) {
                assert_close(&format!("set {set}, point {k}: {what}"), a, b, 1e-12);
            }
        }
    }
}

/// Every trait output that does not depend on how the parameters are named.
fn outputs(m: &dyn Model, t: f64, x: &[f64], group: &[f64]) -> Vec<(&'static str, Vec<f64>)> {
    let n = m.dim();
    let mut nm = vec![0.0; n * n];
    m.mass_matrix(x, &mut nm);
    let (mut g, mut f, mut rhs) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    m.autonomous_force(x, &mut g);
    m.forcing(t, x, &mut f);
    m.rhs(t, x, &mut rhs);
    let mut jac = vec![0.0; n * n];
    m.jacobian(t, x, &mut jac);
    let mut rates = vec![0.0; group.len()];
    m.group_rates(x, group, &mut rates);
    let mut outs = vec![0.0; m.info().output_names.len()];
    m.outputs(x, group, &mut outs);
    vec![
        ("N", nm),
        ("g", g),
        ("f", f),
        ("rhs", rhs),
        ("jacobian", jac),
        ("energy", vec![m.energy(x)]),
        ("power", vec![m.power(t, x)]),
        ("group_rates", rates),
        ("outputs", outs),
    ]
}

/// Every derived expression of a model that is compared, named.
fn expressions(d: &Derived) -> Vec<(String, Expr)> {
    let eq = &d.equations;
    let mut out = Vec::new();
    for (i, row) in eq.n.iter().enumerate() {
        for (j, e) in row.iter().enumerate() {
            out.push((format!("N[{i}][{j}]"), e.clone()));
        }
    }
    for (what, v) in [
        ("g_conservative", &eq.g_conservative),
        ("g_dissipative", &eq.g_dissipative),
        ("g_applied", &eq.g_applied),
        ("f_time", &eq.f_time),
        ("group_rates", &eq.group_rates),
        ("outputs", &eq.outputs),
    ] {
        for (i, e) in v.iter().enumerate() {
            out.push((format!("{what}[{i}]"), e.clone()));
        }
    }
    out.push(("energy".into(), eq.energy.clone()));
    out.push(("power_dissipative".into(), d.power_dissipative.clone()));
    out.push(("power_applied".into(), d.power_applied.clone()));
    out.push(("power_time".into(), d.power_time.clone()));
    out
}

#[test]
fn two_link_chain_equals_the_two_link_sleigh_symbolically() {
    let (two_spec, chain_spec) = (two_link(), chain(2));
    let two = derive(&two_spec).unwrap();
    let ch = derive(&chain_spec).unwrap();
    let (ts, cs) = (&two.symbols, &ch.symbols);
    let param = |spec: &model_spec::Spec, name: &str| {
        spec.parameters
            .iter()
            .position(|p| p.name == name)
            .unwrap_or_else(|| panic!("no parameter {name}"))
    };
    let tp = |name: &str| Expr::symbol(ts.param(param(&two_spec, name)));
    let (eps, gamma, r, alpha, c) = (tp("eps"), tp("gamma"), tp("r"), tp("alpha"), tp("c"));
    let int = Expr::integer;
    let inertia = |m: &Expr, l: &Expr| gamma.mul(m).mul(&int(4).mul(l).mul(l).add(&r.mul(&r)));
    let (l1, l2) = (int(2).mul(&eps), int(2).mul(&int(1).sub(&eps)));
    let (m1, m2) = (eps.clone(), int(1).sub(&eps));

    // Every chain symbol to its two-link counterpart, all at once: parameters by the
    // identification above, coordinates, rates, velocities, shapes and time by position (both
    // specs list x, y, theta, delta; u, w1, w2; one shape variable), so that the substituted
    // chain expressions live in the two-link symbol table and compare structurally.
    let mut map: BTreeMap<Symbol, Expr> = BTreeMap::new();
    for (name, value) in [
        ("L1", l1.clone()),
        ("L2", l2.clone()),
        ("m1", m1.clone()),
        ("m2", m2.clone()),
        ("I1", inertia(&m1, &l1)),
        ("I2", inertia(&m2, &l2)),
        ("k1", alpha.mul(&alpha)),
        ("c1", c.clone()),
        ("cu", c.clone()),
        ("cw", c.clone()),
        ("A1", tp("A")),
        ("Omega", tp("Omega")),
    ] {
        map.insert(cs.param(param(&chain_spec, name)), value);
    }
    assert_eq!(
        map.len(),
        chain_spec.parameters.len(),
        "every chain parameter is identified"
    );
    assert_eq!(chain_spec.coordinates.len(), two_spec.coordinates.len());
    for i in 0..chain_spec.coordinates.len() {
        map.insert(cs.coord(i), Expr::symbol(ts.coord(i)));
        map.insert(cs.coord_rate(i), Expr::symbol(ts.coord_rate(i)));
    }
    for i in 0..chain_spec.reduction.velocities.len() {
        map.insert(cs.velocity(i), Expr::symbol(ts.velocity(i)));
    }
    map.insert(cs.shape(0), Expr::symbol(ts.shape(0)));
    map.insert(cs.time(), Expr::symbol(ts.time()));

    let names = |s: Symbol| ts.name(s).to_string();
    let (a, b) = (expressions(&ch), expressions(&two));
    assert_eq!(a.len(), b.len());
    let mut nonzero = 0;
    for ((what, e), (_, expected)) in a.iter().zip(&b) {
        let got = e.subs(&map);
        assert!(
            got == *expected,
            "{what}: the chain gives\n  {}\nthe two-link sleigh\n  {}",
            got.display(&names),
            expected.display(&names)
        );
        nonzero += usize::from(!expected.is_zero());
    }
    // Guard against a vacuous pass (both sides empty).
    assert!(nonzero >= 15, "only {nonzero} nonzero expressions compared");
}

#[test]
fn new_chain_writes_a_spec_that_eval_runs() {
    let path = scratch("new_chain_3.toml");
    let file = path.to_str().unwrap();
    let (code, out, err) = sleigh(&["new", "chain", "--links", "3", "--out", file]);
    assert_eq!(code, 0, "sleigh new failed: {err}");
    assert!(out.is_empty(), "with --out nothing goes to stdout: {out}");
    let state = "0.5,0.1,-0.2,0.3,0.2,-0.1";
    let (code, out, err) = sleigh(&["eval", file, "--state", state, "--t", "0.3", "--json"]);
    assert_eq!(code, 0, "sleigh eval failed: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(
        v["state_names"],
        serde_json::json!(["u", "w1", "w2", "w3", "delta1", "delta2"])
    );
    let rhs = v["rhs"].as_array().unwrap();
    assert_eq!(rhs.len(), 6);
    assert!(rhs.iter().all(|x| x.as_f64().is_some_and(f64::is_finite)));
    // The shape rows of N are unit rows: delta_j' = w_(j+1).
    assert_eq!(rhs[4].as_f64(), Some(-0.2));
    assert_eq!(rhs[5].as_f64(), Some(0.3));

    // Stdout without --out is the same spec.
    let (code, out, _) = sleigh(&["new", "chain", "--links", "3"]);
    assert_eq!(code, 0);
    assert_eq!(out, std::fs::read_to_string(&path).unwrap());

    // An existing file is kept unless --force.
    std::fs::write(&path, "# edited by hand\n").unwrap();
    let (code, _, err) = sleigh(&["new", "chain", "--links", "3", "--out", file]);
    assert_eq!(code, 2);
    assert!(err.contains("already exists") && err.contains("--force"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "one-line error: {err}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "# edited by hand\n");
    let (code, _, err) = sleigh(&["new", "chain", "--links", "3", "--out", file, "--force"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), out);

    // Bad sizes are input errors, one line, exit code 2.
    for bad in ["0", "65", "-1", "three"] {
        let (code, _, err) = sleigh(&["new", "chain", "--links", bad]);
        assert_eq!(code, 2, "--links {bad}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    let (code, _, err) = sleigh(&["new", "chain", "--links", "3", "--out", "/nonexistent-dir/x.toml"]);
    assert_eq!(code, 2);
    assert!(err.starts_with("error: cannot write"), "{err}");
}

#[test]
fn wave_chain_drives_joint_j_with_the_lagged_torque() {
    // `sleigh new chain --wave`: the torque on delta_j is A sin(Omega t - j lag), and delta_j's
    // rate is the quasi-velocity w(j+1) alone, so f on that row is the torque itself.
    use sleigh::chain::{Drive, chain_spec_driven};
    let links = 4;
    let text = chain_spec_driven(links, Drive::Wave).unwrap();
    let spec = model_spec::Spec::parse("sleigh_wave_4.toml", &text).unwrap_or_else(|d| panic!("{d}"));
    let mut m = codegen::interpret(&spec).unwrap();
    let info = m.info().clone();
    assert_eq!(info.name, "sleigh_wave_4");
    assert!(info.parameter_index("A1").is_none(), "one amplitude for every joint");
    let (a, lag, omega) = (0.7, 0.45, 3.0);
    for (name, v) in [("A", a), ("lag", lag), ("Omega", omega)] {
        let i = info.parameter_index(name).unwrap();
        m.set_param(i, v);
    }
    let x: Vec<f64> = (0..m.dim()).map(|i| 0.1 * i as f64).collect();
    let mut f = vec![0.0; m.dim()];
    for t in [0.0, 0.3, 1.7] {
        m.forcing(t, &x, &mut f);
        for j in 1..links {
            let row = info.state_index(&format!("w{}", j + 1)).unwrap();
            let want = a * (omega * t - j as f64 * lag).sin();
            assert!(
                (f[row] - want).abs() < 1e-14,
                "t = {t}, joint {j}: {} vs {want}",
                f[row]
            );
        }
    }
    // The CLI writes the same spec.
    let (code, out, err) = sleigh(&["new", "chain", "--links", "4", "--wave"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out, text);
}

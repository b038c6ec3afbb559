//! Declared discrete symmetries proved on N, g and f: true ones are accepted and carried into
//! the model's description, a false one is refused at the map entry of the row that breaks.

use std::path::Path;

fn spec_text(relative: &str) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    std::fs::read_to_string(root.join(relative)).unwrap()
}

fn derive(text: &str) -> Result<sleigh_generated::ModelInfo, String> {
    let spec = model_spec::Spec::parse("sleigh.toml", text).map_err(|d| d.to_string())?;
    codegen::program(&spec).map(|p| p.info).map_err(|d| d.to_string())
}

/// The sleigh's reflection: u even, the rates and the joint angle odd, with half a period.
fn sleigh_with(map: &str) -> String {
    // The shipped spec declares the reflection itself: the one under test replaces it.
    let shipped = spec_text("models/two_link_sleigh.toml");
    let own = shipped.find("\n[[symmetry]]").unwrap_or(shipped.len());
    format!(
        "{}\n[[symmetry]]\nname = \"reflection\"\nmap = {map}\ntime_shift = \"half_period\"\n",
        &shipped[..own]
    )
}

#[test]
fn the_symmetric_duffing_oscillator_carries_its_reflection() {
    let info = derive(&spec_text("tests/specs/duffing_symmetric.toml")).unwrap();
    let s = info.symmetry.expect("declared");
    assert_eq!(s.name, "reflection");
    assert_eq!(s.matrix, vec![-1.0, 0.0, 0.0, -1.0]);
    assert_eq!(s.time_shift, 0.5);
}

#[test]
fn the_sleigh_reflection_holds_and_a_wrong_sign_is_refused() {
    let info = derive(&sleigh_with("{ w1 = \"-w1\", w2 = \"-w2\", delta = \"-delta\" }")).unwrap();
    let s = info.symmetry.expect("declared");
    let expected: Vec<f64> = (0..16)
        .map(|k| match k {
            0 => 1.0,
            5 | 10 | 15 => -1.0,
            _ => 0.0,
        })
        .collect();
    assert_eq!(s.matrix, expected);
    // Without the joint angle flipped, the spring and the coupling of N break it.
    let err = derive(&sleigh_with("{ w1 = \"-w1\", w2 = \"-w2\" }")).unwrap_err();
    assert!(
        err.contains("[[symmetry]] `reflection` does not hold: N(R xi) R != R N(xi)"),
        "{err}"
    );
    assert!(err.contains("(the defect is "), "{err}");
    // Without the half-period shift the torque A sin(Omega t) is not odd.
    let text =
        sleigh_with("{ w1 = \"-w1\", w2 = \"-w2\", delta = \"-delta\" }").replace("time_shift = \"half_period\"\n", "");
    let err = derive(&text).unwrap_err();
    assert!(
        err.contains("the forcing f(t, R xi) != R f(t, xi) in row `w2`"),
        "{err}"
    );
}

#[test]
fn a_map_that_is_not_an_involution_is_refused() {
    let err = derive(&sleigh_with("{ w1 = \"-w1\", w2 = \"w1 - w2\", delta = \"-delta\" }")).unwrap_err();
    assert!(err.contains("is not an involution"), "{err}");
    let err = derive(&sleigh_with("{ w1 = \"-w1\", w2 = \"-w2\", delta = \"-delta^3\" }")).unwrap_err();
    assert!(
        err.contains("the image of `delta` under [[symmetry]] `reflection` is not linear"),
        "{err}"
    );
}

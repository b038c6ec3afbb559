//! What the criterion bench binaries share: the settings for a busy 2-core machine, and the
//! shipped specs.
#![allow(dead_code)]

use criterion::Criterion;
use std::time::Duration;

/// Criterion's defaults (3 s warm-up and 5 s of measurement per benchmark) over the ~45
/// benchmarks of the three binaries would make a full `cargo bench` take well over 10 minutes;
/// 1 s + 3 s keeps it under that, and 100 samples per benchmark still give tight medians for
/// everything that runs under ~30 ms. The slow benchmarks set their own sample sizes.
/// Plots are off: the figures we keep are the medians in target/criterion/*/new/estimates.json.
/// Command-line options (`-- --measurement-time 10` etc.) override these defaults, because
/// `criterion_group!` applies them afterwards, but not what a group sets for itself.
pub fn criterion() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3))
        .without_plots()
}

/// A spec shipped in models/, parsed.
pub fn spec(path: &str) -> model_spec::Spec {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join(path)).expect("shipped spec");
    model_spec::Spec::parse(path, &text).expect("shipped spec parses")
}

//! Robustness properties shared by the cargo-fuzz targets (fuzz/fuzz_targets/) and by the corpus
//! replay that CI runs on stable (tests/fuzz_corpus.rs), so that both check exactly the same
//! thing:
//!
//! - [`check_spec_bytes`]: any bytes read as a spec end in generated code and an interpreted
//!   model, or in a located one-line error (target `spec_to_code`);
//! - [`check_cli_bytes`]: any command line (arguments separated by newlines) parses, or fails
//!   with one printable line naming what is wrong, and every value it carries (numbers, states,
//!   parameter overrides, ranges, grid axes) is parsed into finite, ordered values or refused
//!   the same way (target `cli_args`).

mod cli_args;
mod spec;

pub use cli_args::check_cli_bytes;
pub use spec::{FILE, check_spec_bytes, check_spec_text};

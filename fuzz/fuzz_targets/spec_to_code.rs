//! Any bytes, read as a spec, must end in generated code and an interpreted model, or in a
//! located one-line error: never a panic (the check is `sleigh::fuzzing::check_spec_bytes`,
//! which tests/fuzz_corpus.rs replays on the saved corpus).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    sleigh::fuzzing::check_spec_bytes(data);
});

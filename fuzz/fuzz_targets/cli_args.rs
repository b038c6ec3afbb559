//! Any command line (arguments separated by newlines) parses or fails with one printable line,
//! and every value it carries is parsed as its command parses it, into finite, ordered numbers
//! or a one-line refusal naming its flag: never a panic (the check is
//! `sleigh::fuzzing::check_cli_bytes`, which tests/fuzz_corpus.rs replays on the saved corpus).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    sleigh::fuzzing::check_cli_bytes(data);
});

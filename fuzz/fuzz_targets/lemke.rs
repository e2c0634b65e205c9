//! Lemke on small LCPs decoded from the fuzzer's bytes (see `src/decode.rs`).
#![no_main]

use lcp_fuzz::decode::{check, Target};
use lcp_fuzz::Input;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|input: Input| {
    check(Target::Lemke, &input.0);
});

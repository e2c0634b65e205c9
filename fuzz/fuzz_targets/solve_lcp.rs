//! `solve_lcp` (auto, equilibration, block pivoting first) on small LCPs
//! decoded from the fuzzer's bytes, badly scaled on purpose (see
//! `src/solve.rs`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    lcp_fuzz::solve::check_bytes(data);
});

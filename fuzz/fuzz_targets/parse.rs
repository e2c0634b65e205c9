//! `lcpsolve::parse_siconos` on arbitrary text: never panics, and what it
//! accepts survives a dense round trip.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    lcp_fuzz::decode::check_parse(data);
});

//! A scene file (`lcrpim::scene::parse_scene`) from arbitrary bytes: parsed
//! or refused, never a panic; small scenes are also simulated.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    lcp_fuzz::scene_check::check_scene(data);
});

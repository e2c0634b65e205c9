//! Support for the fuzz targets: the byte decoder and the invariants, in
//! `decode.rs` (shared with `lcp/tests/fuzz_corpus_replay.rs`), plus an
//! `arbitrary` wrapper so that `cargo fuzz fmt` prints a pasteable case.

pub mod decode;
pub mod scene_check;
pub mod solve;

use arbitrary::{Arbitrary, Result, Unstructured};

/// A fuzz input: all the bytes, decoded by [`decode::decode`].
pub struct Input(pub decode::FuzzCase);

impl std::fmt::Debug for Input {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

impl<'a> Arbitrary<'a> for Input {
    fn arbitrary(u: &mut Unstructured<'a>) -> Result<Self> {
        let bytes = u.bytes(u.len())?;
        Ok(Input(decode::decode(bytes)))
    }

    fn arbitrary_take_rest(u: Unstructured<'a>) -> Result<Self> {
        Ok(Input(decode::decode(u.take_rest())))
    }
}

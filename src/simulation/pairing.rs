//! The pairs of a run: where each goes (into the LCP model, or
//! supported), the pairing in use with what it condenses to, and the
//! global unknowns split per body.

use nalgebra::DVector;

use crate::contact::pairs::ContactPair;
use crate::contact::ContactDriver;
use crate::scene::BuiltBody;

/// Where each pair of the run goes: into the LCP model, or supported.
pub(crate) struct PairMap {
    /// Per global pair (interfaces in order), its index in the model;
    /// `None` for a supported pair (no LCP row).
    pub(crate) model_of: Vec<Option<usize>>,
    /// Per global pair, where it is, for messages.
    pub(crate) where_is: Vec<String>,
    /// Per global pair: the global unknown of its slave node's `u_x`
    /// (`None` for a rigid slave) and the global range of its master's
    /// unknowns (`None` for a rigid master).
    pub(crate) sides: Vec<(Option<usize>, Option<std::ops::Range<usize>>)>,
}

impl PairMap {
    /// Whether global pair `g` is supported.
    pub(crate) fn is_supported(&self, g: usize) -> bool {
        self.model_of[g].is_none()
    }
}

/// The pairs in use and what they condense to.
pub(crate) struct Pairing {
    pub(crate) interfaces: Vec<Vec<ContactPair>>,
    pub(crate) pair_map: PairMap,
    pub(crate) driver: ContactDriver,
    /// The most LCP rows of any pairing so far.
    pub(crate) lcp_rows: usize,
}

/// The global unknowns split per body.
pub(crate) fn split_by_body(
    built: &[BuiltBody],
    offsets: &[usize],
    u: &DVector<f64>,
) -> Vec<Vec<f64>> {
    built
        .iter()
        .zip(offsets)
        .map(|(b, &o)| (0..b.model.ndof()).map(|d| u[o + d]).collect())
        .collect()
}

//! A pair's result as the outputs and tests see it: where it is, what it
//! carries and its state.

use serde::Serialize;

use crate::contact::law::PairState;

/// One interface's pair after a step.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairRecord {
    /// Index within its interface.
    pub pair: usize,
    /// Reference point.
    pub x: [f64; 2],
    /// Unit normal `n` (from body 1 into body 2; the master's, sign
    /// included).
    pub normal: [f64; 2],
    /// Pressure (positive in compression).
    pub pressure: f64,
    /// Shear on body 2 along `s = (-n_y, n_x)`.
    pub shear: f64,
    /// Normal gap.
    pub gap: f64,
    /// Accumulated tangential slip of body 2 relative to body 1 along `s`.
    pub slip: f64,
    /// The state.
    pub state: PairState,
    /// Tributary length.
    pub length: f64,
}

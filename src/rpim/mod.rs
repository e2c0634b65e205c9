//! RPIM shape functions: MQ radial basis plus a linear polynomial.
pub(crate) mod basis;
pub(crate) mod shape;
pub(crate) mod support;

pub use shape::{RpimParams, ShapeFunctions, ShapeGradients, ShapeValues};
pub use support::{spans_plane, NodeIndex};

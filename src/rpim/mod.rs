//! RPIM shape functions: MQ radial basis plus a linear polynomial.
pub mod basis;
pub mod shape;
pub mod support;

pub use shape::{RpimParams, ShapeFunctions, ShapeGradients, ShapeValues};
pub use support::{spans_plane, NodeIndex};

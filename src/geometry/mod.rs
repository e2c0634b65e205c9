//! Geometry: domains, nodes and clipped Voronoi cells (no mechanics here).
pub(crate) mod domain;
pub(crate) mod edge;
pub mod grading;
pub mod nodes;
pub mod voronoi;

pub use domain::{
    dist, dist2, Domain, Loop, Point, PointKind, Segment, HOLE_EDGE, RECTANGLE_EDGES,
};
pub use nodes::{BoundaryMap, NodeSet};
pub use voronoi::{Cell, CellEdge, Cells};

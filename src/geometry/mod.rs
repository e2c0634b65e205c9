//! Geometry: domains, nodes and clipped Voronoi cells (no mechanics here).
pub mod body;
pub mod nodes;
pub mod voronoi;

pub use body::{Domain, Loop, Point, Segment};
pub use nodes::{BoundaryMap, NodeSet};
pub use voronoi::{Cell, CellEdge, Cells, PointKind};

//! Mechanics: material law, the edge rule and smoothed strains, sparse
//! assembly, rigid-mode analysis and solve.
pub(crate) mod assembly;
pub mod condensed_factor;
pub(crate) mod edge_rule;
pub mod iterative;
pub mod linear_triangles;
pub(crate) mod material;
pub mod node_blocks;
pub mod ordering;
pub mod preconditioner;
pub(crate) mod rigid_modes;
pub mod smoothing;
pub(crate) mod solve;

pub use assembly::{LoadVector, Stiffness};
pub use iterative::{IterativeReport, IterativeStiffness};
pub use material::{Material, PlaneMode};
pub use preconditioner::Preconditioner;
pub use rigid_modes::{check_rigid_modes, describe_modes, free_rigid_modes, RIGID_MODE_RTOL};
pub use smoothing::{CellStrain, SmoothedStrains};
pub use solve::{FactorSize, FactorizedStiffness, SymbolicStiffness, MAX_RELATIVE_RESIDUAL};

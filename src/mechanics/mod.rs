//! Mechanics: material law, smoothed strains, sparse assembly and solve.
pub mod assembly;
pub mod material;
pub mod ordering;
pub mod rigid_modes;
pub mod smoothing;
pub mod solve;

pub use assembly::{LoadVector, Stiffness};
pub use material::{Material, PlaneMode};
pub use smoothing::{CellStrain, SmoothedStrains};
pub use solve::{check_rigid_modes, FactorizedStiffness, MAX_RELATIVE_RESIDUAL};

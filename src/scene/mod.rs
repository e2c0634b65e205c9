//! Scene files (TOML), in three stages:
//!
//! 1. [`parse_scene`] / [`load_scene`] turn TOML text into the
//!    [`schema`] types and run [`validate()`], which checks every field once
//!    and names it in the error (`body[0].material.nu`,
//!    `interface[1].edge2`, `contact.solver`);
//! 2. [`build_body`] discretises a deformable body with its supports and
//!    loads;
//! 3. [`interface_law`], [`rigid_domain`] and [`load_steps`] turn the
//!    contact tables into the physics' own values, so the simulation driver
//!    never reads the schema's optional fields itself.
//!
//! The files form a pipeline without circles: `parse -> validate ->
//! shapes`, `build -> shapes`, both reading through `files`
//! (`tests/layers.rs`).
pub(crate) mod amplitude;
mod build;
mod files;
mod numbers;
mod parse;
pub mod schema;
mod shapes;
mod validate;
mod validate_free;
mod validate_geometry;

pub use build::{build_body, interface_law, load_steps, BuiltBody};
pub use files::{open_regular_file, read_regular_file, MAX_NODE_FILE_BYTES};
pub use parse::{load_scene, parse_scene};
pub use schema::contact;
pub use schema::Scene;
pub use shapes::{rectangle_base, refinement, rigid_domain};
pub use validate::validate;
pub use validate_free::{free_direction, MOTION_NAMES};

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
pub(crate) mod amplitude;
mod build;
mod numbers;
mod parse;
pub mod schema;
mod validate;
mod validate_free;
mod validate_geometry;

pub use build::{
    build_body, interface_law, load_steps, rectangle_base, refinement, rigid_domain, BuiltBody,
};
pub use parse::{
    load_scene, open_regular_file, parse_scene, read_regular_file, MAX_NODE_FILE_BYTES,
};
pub use schema::contact;
pub use schema::Scene;
pub use validate::validate;
pub use validate_free::{free_direction, MOTION_NAMES};

//! Scene files (TOML), in three stages:
//!
//! 1. [`parse_scene`] / [`load_scene`] turn TOML text into the
//!    [`schema`] types and run [`validate()`], which checks every field once
//!    and names it in the error (`body[0].material.nu`,
//!    `interface[1].edge2`, `contact.solver`);
//! 2. [`Problem::from_scene`] resolves a validated scene into the run's
//!    [`Problem`]: bodies, rigid bodies, interfaces with their laws and
//!    schemes, steps, the LCP method and the outputs, in the physics' own
//!    types. The simulation driver and the writer see only the problem,
//!    never the schema (`tests/layers.rs`);
//! 3. [`Problem::build_body`] discretises a deformable body with its
//!    supports and loads ([`BuiltBody`]).
//!
//! Each geometry kind of `[body.geometry]` has one owner (`kinds`) that
//! validates its table, generates its nodes and estimates their number.
//! The files form a pipeline without circles: `parse -> validate ->
//! kinds -> shapes`, `problem -> build -> kinds`, reading through `files`.
mod amplitude;
mod build;
mod files;
mod kinds;
mod numbers;
mod parse;
mod problem;
pub mod schema;
mod shapes;
mod validate;
mod validate_free;

pub use build::{build_body, BodySettings, BuiltBody};
pub use files::{open_regular_file, read_regular_file, MAX_NODE_FILE_BYTES};
pub use parse::{load_scene, parse_scene};
pub use problem::{
    interface_law, Body, ContactOptions, Hertz, Interface, LinearSolverChoice, Outputs, Problem,
    Rigid, RigidForce, RigidLoad, RigidMove, Step, Units,
};
pub use schema::contact;
pub use schema::Scene;
pub use shapes::{rectangle_base, refinement, rigid_domain};
pub use validate::validate;
pub use validate_free::{free_direction, MOTION_NAMES};

//! Scene files (TOML): schema and loading.
pub mod contact;
mod convert;
pub mod load;
pub mod schema;

pub use convert::{interface_law, load_steps, rigid_domain};
pub use load::{build_body, load_scene, parse_scene, BuiltBody};
pub use schema::Scene;

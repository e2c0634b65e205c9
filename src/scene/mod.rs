//! Scene files (TOML): schema and loading.
pub mod contact;
pub mod load;
pub mod schema;

pub use load::{build_body, load_scene, parse_scene, BuiltBody};
pub use schema::Scene;

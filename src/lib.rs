//! LC-RPIM meshfree frictional contact (Liu et al. 2006): elasticity and
//! frictional contact.
//!
//! A body is a polygonal domain with named edges and a node set
//! ([`geometry`]). Each node's Voronoi cell, clipped to the domain, is its
//! smoothing domain. RPIM shape functions ([`rpim`]) with the MQ basis
//! `(r^2 + (alpha_c d_c)^2)^q` and a linear polynomial interpolate the
//! displacement; the smoothed strain of cell `j` (Eq. 2.11) is
//! `Btilde_j = 1/(4 A_j) sum_edges L n (N(x_s) + 2 N(x_m) + N(x_e))`, and the
//! stiffness is `K = sum_j Btilde_j^T D Btilde_j A_j` (Eq. 4.18,
//! [`mechanics`]). Scenes ([`scene`]) are TOML files; [`simulation::run_scene`] runs
//! one and writes CSV, ParaView (`.vtu`, `.pvd`) and SVG output ([`output`]).
#![forbid(unsafe_code)]
#![warn(missing_docs)]
// Index loops mirror the equations in the numerical kernels.
#![allow(clippy::needless_range_loop)]

pub mod contact;
pub mod error;
pub mod geometry;
pub mod mechanics;
pub mod model;
pub mod output;
pub mod rpim;
pub mod scene;
pub mod simulation;

pub use error::Error;
pub use model::BodyModel;

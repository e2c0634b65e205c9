//! Scene-to-physics conversions done once (placeholder until the scene
//! split lands).

use crate::contact::law::InterfaceLaw;
use crate::error::Error;
use crate::geometry::{Domain, Loop};
use crate::scene::contact::{InterfaceSpec, RigidMove, RigidSpec};
use crate::scene::Scene;

/// The law of an interface.
pub fn interface_law(it: &InterfaceSpec) -> InterfaceLaw {
    InterfaceLaw {
        mu: it.mu,
        a_n: it.a_n,
        a_s: it.a_s,
    }
}

/// The load steps: `(factor, rigid moves)`; one step of factor 1 without
/// `[[step]]` tables.
pub fn load_steps(scene: &Scene) -> Vec<(f64, Vec<RigidMove>)> {
    if scene.steps.is_empty() {
        vec![(1.0, vec![])]
    } else {
        scene
            .steps
            .iter()
            .map(|s| (s.factor, s.moves.clone()))
            .collect()
    }
}

/// The domain of a rigid body.
pub fn rigid_domain(r: &RigidSpec) -> Result<Domain, Error> {
    if let (Some(o), Some(w), Some(h)) = (r.origin, r.width, r.height) {
        let pts = vec![o, [o[0] + w, o[1]], [o[0] + w, o[1] + h], [o[0], o[1] + h]];
        let names = ["bottom", "right", "top", "left"]
            .map(String::from)
            .to_vec();
        return Domain::new(
            vec![Loop {
                points: pts,
                edge_of_segment: vec![0, 1, 2, 3],
            }],
            names,
        );
    }
    let (outer, edges) = (r.outer.clone().unwrap(), r.outer_edges.clone().unwrap());
    let mut names: Vec<String> = Vec::new();
    let ids = edges
        .iter()
        .map(|e| match names.iter().position(|n| n == e) {
            Some(i) => i,
            None => {
                names.push(e.clone());
                names.len() - 1
            }
        })
        .collect();
    Domain::new(
        vec![Loop {
            points: outer,
            edge_of_segment: ids,
        }],
        names,
    )
}

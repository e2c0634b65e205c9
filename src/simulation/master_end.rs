//! How far the closed pairs of a small-sliding interface between two
//! deformable bodies have slid past the end of their master edge
//! (`verify::StepChecks::small_sliding`).
//!
//! With `sliding = "small"` a pair keeps the master point and shape
//! functions of the reference geometry, and its row extends the master
//! past its end as if the surface went on. Inside the master a slide
//! moves the pair's load by as much (the slide's own bar); past a free end
//! there is no master to press, and the pair's load is carried by nothing.
//! Two elastic strips ending together, one pushed back along the other
//! (`benches/two-blocks-friction-481.toml`), put the slave's end node
//! 2.7e-3 (0.27 of a spacing) past the master's end while its pair still
//! carried compression; only the geometric check saw it.

use crate::contact::pairs::ContactPair;
use crate::geometry::edge::{project, ArcMap};
use crate::geometry::{dist, Point};
use crate::model::BodyModel;
use crate::scene::{BuiltBody, Interface, Problem};

/// A slave point may slide past its master's free end by this fraction of
/// its pair's length `L_c` (the geometric check's `SPACING_RTOL` of a
/// spacing): further, its load stands on no master.
pub const PAST_END_RTOL: f64 = 0.05;

/// Per pair of `interface`, how far its slave point, where the
/// displacements `u_bodies` (per deformable body) put it relative to the
/// master point under it in the reference geometry, lies past the end of
/// the master edge, along the master's tangent there (0 within the edge,
/// on a closed loop, or where a side is rigid). It uses the displacements
/// and the reference geometry, not the pair's rows.
pub fn past_master_end(
    problem: &Problem,
    built: &[BuiltBody],
    (interface, pairs): (&Interface, &[ContactPair]),
    u_bodies: &[Vec<f64>],
) -> Vec<f64> {
    let side = |body: &str, edge: &str| {
        let b = problem.body_index(body)?;
        let model = &built.get(b)?.model;
        Some((
            model,
            model.domain.edge_id(edge)?,
            u_bodies.get(b)?.as_slice(),
        ))
    };
    let sides = (
        side(&interface.body1, &interface.edge1),
        side(&interface.body2, &interface.edge2),
    );
    let (Some(one), Some(two)) = sides else {
        return vec![0.0; pairs.len()];
    };
    let arcs = (
        ArcMap::new(&one.0.domain, one.1),
        ArcMap::new(&two.0.domain, two.1),
    );
    pairs
        .iter()
        .map(|p| {
            let (slave, (master, arc)) = if p.slave_is_body2 {
                (two, (one, &arcs.0))
            } else {
                (one, (two, &arcs.1))
            };
            overshoot(p.x, slave, (master, arc)).unwrap_or(0.0)
        })
        .collect()
}

/// One body's side of an interface: its model, contact edge and
/// displacements.
type Side<'a> = (&'a BodyModel, usize, &'a [f64]);

/// The displacement of body `b` at the point `x` of its edge `edge`.
fn displacement_at((b, edge, u): Side<'_>, x: Point) -> Option<(Point, Point, u32, f64)> {
    let (seg, t, foot, _) = project(&b.domain, edge, x)?;
    let values = b.shapes.eval_on_segment(seg, t, foot).ok()?;
    Some((values.interpolate(u), foot, seg, t))
}

/// How far the slave point `x` (reference), displaced relative to the
/// master point under it, lies past the master edge's ends.
fn overshoot(x: Point, slave: Side<'_>, (master, arc): (Side<'_>, &ArcMap)) -> Option<f64> {
    let (us, _, _, _) = displacement_at(slave, x)?;
    let (um, foot, seg, t) = displacement_at(master, x)?;
    let (lo, hi) = arc.chain_ends(seg)?;
    let sg = master.0.domain.segments()[seg as usize];
    let length = dist(sg.a, sg.b);
    if length == 0.0 {
        return None;
    }
    let along = [(sg.b[0] - sg.a[0]) / length, (sg.b[1] - sg.a[1]) / length];
    let r = [
        x[0] + us[0] - um[0] - foot[0],
        x[1] + us[1] - um[1] - foot[1],
    ];
    let s = arc.at(seg, t) + r[0] * along[0] + r[1] * along[1];
    Some((s - hi).max(lo - s).max(0.0))
}

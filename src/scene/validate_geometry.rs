//! The checks of a body's geometry table (`[body.geometry]`): each
//! generator's sizes, counts and grading, and the cell aspect of graded
//! grids; each error names the field.

use super::numbers::{at_least, finite, positive};
use super::schema::*;
use super::shapes::{rectangle_base, refinement};
use crate::error::Error;

/// A refinement zone at path `f` of a generator whose base spacing
/// (`base_name`) is `base`.
pub(super) fn check_refine(
    f: &str,
    z: &RefineSpec,
    (base, base_name): (f64, &str),
    (lo, hi): ([f64; 2], [f64; 2]),
) -> Result<(), Error> {
    finite(&format!("{f}.point[0]"), z.point[0])?;
    finite(&format!("{f}.point[1]"), z.point[1])?;
    // The focus must be in the body or within a base spacing of its box.
    let outside = [
        (lo[0] - z.point[0]).max(z.point[0] - hi[0]).max(0.0),
        (lo[1] - z.point[1]).max(z.point[1] - hi[1]).max(0.0),
    ];
    let d = outside[0].hypot(outside[1]);
    if d > base {
        return Err(Error::scene(
            format!("{f}.point"),
            format!(
                "({}, {}) lies {d:.3e} outside the body's extent [{}, {}] x [{}, {}], more \
                 than its base spacing {base:.3e}: the grading would refine nothing",
                z.point[0], z.point[1], lo[0], hi[0], lo[1], hi[1]
            ),
        ));
    }
    if !(z.spacing > 0.0 && z.spacing <= base) {
        return Err(Error::scene(
            format!("{f}.spacing"),
            format!(
                "must be > 0 and at most the base spacing {base_name} = {base:e}, got {}",
                z.spacing
            ),
        ));
    }
    if !(z.growth > 0.0 && z.growth <= 1.0) {
        return Err(Error::scene(
            format!("{f}.growth"),
            format!("must be in (0, 1], got {}", z.growth),
        ));
    }
    Ok(())
}

/// The fields shared by the rectangle and the plate with a hole.
pub(super) fn check_rectangle(
    g: &str,
    origin: &[f64; 2],
    width: f64,
    height: f64,
    nx: usize,
    ny: usize,
) -> Result<(), Error> {
    finite(&format!("{g}.origin[0]"), origin[0])?;
    finite(&format!("{g}.origin[1]"), origin[1])?;
    positive(&format!("{g}.width"), width)?;
    positive(&format!("{g}.height"), height)?;
    // The far corner too: origin + size overflows to infinity near f64::MAX.
    for (name, o, size) in [("width", origin[0], width), ("height", origin[1], height)] {
        if !(o + size).is_finite() {
            return Err(Error::scene(
                format!("{g}.{name}"),
                format!("origin + {name} = {o:e} + {size:e} is not a finite number"),
            ));
        }
    }
    at_least(&format!("{g}.nx"), nx, 2)?;
    at_least(&format!("{g}.ny"), ny, 2)?;
    let (dx, dy) = (width / (nx - 1) as f64, height / (ny - 1) as f64);
    let aspect = (dx / dy).max(dy / dx);
    if aspect > MAX_CELL_ASPECT {
        let (long, short) = if dx > dy { ("x", "nx") } else { ("y", "ny") };
        return Err(Error::scene(
            format!("{g}.{short}"),
            format!(
                "the grid's cells are {aspect:.1e} times longer in {long} than across (spacing \
                 {dx:.3e} x {dy:.3e}); RPIM supports sized by the short spacing do not couple \
                 the nodes along the long one and K has a mechanism: at most \
                 {MAX_CELL_ASPECT} (choose nx / ny close to width / height)"
            ),
        ));
    }
    Ok(())
}

/// Largest ratio of a generated grid's spacings.
pub const MAX_CELL_ASPECT: f64 = 100.0;

/// `[body.geometry]` at path `g`.
pub(super) fn validate_geometry(g: &str, geometry: &GeometrySpec) -> Result<(), Error> {
    match geometry {
        GeometrySpec::Rectangle {
            origin,
            width,
            height,
            nx,
            ny,
            refine,
        } => {
            check_rectangle(g, origin, *width, *height, *nx, *ny)?;
            if let Some(z) = refine {
                let f = format!("{g}.refine");
                let base = rectangle_base(*width, *height, *nx, *ny);
                check_refine(
                    &f,
                    z,
                    (
                        base[0].min(base[1]),
                        "min(width / (nx - 1), height / (ny - 1))",
                    ),
                    (*origin, [origin[0] + width, origin[1] + height]),
                )?;
                let aspect = refinement(z).rectangle_aspect(base);
                if aspect > MAX_CELL_ASPECT {
                    return Err(Error::scene(
                        format!("{f}.spacing"),
                        format!(
                            "the graded grid's cells in the focus's row and column are up to \
                             {aspect:.1e} times longer than across (base spacing {:.3e} x {:.3e} \
                             against {:e}): at most {MAX_CELL_ASPECT}",
                            base[0], base[1], z.spacing
                        ),
                    ));
                }
            }
        }
        GeometrySpec::PlateWithHole {
            origin,
            width,
            height,
            nx,
            ny,
            hole_centre,
            hole_radius,
            hole_nodes,
        } => {
            check_rectangle(g, origin, *width, *height, *nx, *ny)?;
            finite(&format!("{g}.hole_centre[0]"), hole_centre[0])?;
            finite(&format!("{g}.hole_centre[1]"), hole_centre[1])?;
            positive(&format!("{g}.hole_radius"), *hole_radius)?;
            at_least(&format!("{g}.hole_nodes"), *hole_nodes, 8)?;
        }
        GeometrySpec::Sector {
            centre,
            radius,
            theta0,
            theta1,
            rings,
            arc_nodes,
            refine,
        } => {
            finite(&format!("{g}.centre[0]"), centre[0])?;
            finite(&format!("{g}.centre[1]"), centre[1])?;
            positive(&format!("{g}.radius"), *radius)?;
            finite(&format!("{g}.theta0"), *theta0)?;
            finite(&format!("{g}.theta1"), *theta1)?;
            let span = theta1 - theta0;
            if !(span > 0.0 && span <= 360.0) {
                return Err(Error::scene(
                    format!("{g}.theta1"),
                    "theta1 - theta0 must be in (0, 360] degrees",
                ));
            }
            at_least(&format!("{g}.rings"), *rings, 1)?;
            at_least(&format!("{g}.arc_nodes"), *arc_nodes, 3)?;
            if let Some(z) = refine {
                check_refine(
                    &format!("{g}.refine"),
                    z,
                    (radius / *rings as f64, "radius / rings"),
                    (
                        [centre[0] - radius, centre[1] - radius],
                        [centre[0] + radius, centre[1] + radius],
                    ),
                )?;
            }
        }
        GeometrySpec::QuarterPlateWithHole {
            side,
            hole_radius,
            arc_nodes,
            radial_nodes,
            grading,
        } => {
            positive(&format!("{g}.side"), *side)?;
            positive(&format!("{g}.hole_radius"), *hole_radius)?;
            if hole_radius >= side {
                return Err(Error::scene(
                    format!("{g}.hole_radius"),
                    "must be smaller than side",
                ));
            }
            at_least(&format!("{g}.arc_nodes"), *arc_nodes, 3)?;
            if arc_nodes.is_multiple_of(2) {
                return Err(Error::scene(
                    format!("{g}.arc_nodes"),
                    format!("must be odd, got {arc_nodes}"),
                ));
            }
            at_least(&format!("{g}.radial_nodes"), *radial_nodes, 2)?;
            positive(&format!("{g}.grading"), *grading)?;
        }
        GeometrySpec::Polygon {
            outer,
            outer_edges,
            holes,
            nodes_file,
        } => {
            at_least(&format!("{g}.outer"), outer.len(), 3)?;
            if outer_edges.len() != outer.len() {
                return Err(Error::scene(
                    format!("{g}.outer_edges"),
                    "needs one edge name per outer segment",
                ));
            }
            for (k, v) in outer.iter().enumerate() {
                finite(&format!("{g}.outer[{k}]"), v[0])?;
                finite(&format!("{g}.outer[{k}]"), v[1])?;
            }
            for (h, hole) in holes.iter().enumerate() {
                at_least(&format!("{g}.holes[{h}].points"), hole.points.len(), 3)?;
            }
            if nodes_file.is_empty() {
                return Err(Error::scene(format!("{g}.nodes_file"), "must name a file"));
            }
        }
    }
    Ok(())
}

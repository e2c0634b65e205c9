//! Checks shared by several kinds: a rectangle's sizes and grid, a
//! refinement zone.

use crate::error::Error;
use crate::scene::numbers::{at_least, finite, positive};
use crate::scene::schema::RefineSpec;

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

/// The edges of a rectangle with a hole (the plate and the quarter plate):
/// the rectangle's four, then the hole.
pub(super) fn edges_with_hole() -> Vec<String> {
    crate::geometry::RECTANGLE_EDGES
        .into_iter()
        .chain([crate::geometry::HOLE_EDGE])
        .map(String::from)
        .collect()
}

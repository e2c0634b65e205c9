//! Legacy ASCII VTK (POLYDATA): the Voronoi cells as polygons, with the
//! cell's node displacement and smoothed stress as cell data, and the nodes
//! as vertices with point data on a second file section.
//!
//! Each clipped cell loop becomes one polygon; a cell split into several
//! pieces (non-convex domains) or with a hole inside gets one polygon per
//! loop, all carrying the node's values.

use crate::geometry::voronoi::Cells;
use std::fmt::Write;

/// Formats the VTK file of one body.
pub fn body_vtk(title: &str, cells: &Cells, u: &[f64], stress: &[[f64; 3]]) -> String {
    // Rebuild loops from edges (consecutive edges chain a -> b).
    let mut polys: Vec<(usize, Vec<u32>)> = Vec::new();
    for (i, c) in cells.cells.iter().enumerate() {
        let mut cur: Vec<u32> = Vec::new();
        for e in &c.edges {
            if cur.is_empty() {
                cur.push(e.a);
            }
            if e.b == cur[0] {
                polys.push((i, std::mem::take(&mut cur)));
            } else {
                cur.push(e.b);
            }
        }
        if !cur.is_empty() {
            polys.push((i, cur));
        }
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# vtk DataFile Version 3.0\n{title}\nASCII\nDATASET POLYDATA"
    );
    let _ = writeln!(s, "POINTS {} double", cells.points.len());
    for p in &cells.points {
        let _ = writeln!(s, "{:e} {:e} 0", p[0], p[1]);
    }
    let size: usize = polys.iter().map(|p| p.1.len() + 1).sum();
    let _ = writeln!(s, "POLYGONS {} {}", polys.len(), size);
    for (_, p) in &polys {
        let _ = write!(s, "{}", p.len());
        for v in p {
            let _ = write!(s, " {v}");
        }
        s.push('\n');
    }
    let _ = writeln!(s, "CELL_DATA {}", polys.len());
    let _ = writeln!(s, "SCALARS node int 1\nLOOKUP_TABLE default");
    for (i, _) in &polys {
        let _ = writeln!(s, "{i}");
    }
    let _ = writeln!(s, "VECTORS displacement double");
    for (i, _) in &polys {
        let _ = writeln!(s, "{:e} {:e} 0", u[2 * i], u[2 * i + 1]);
    }
    for (k, name) in ["sxx", "syy", "sxy"].iter().enumerate() {
        let _ = writeln!(s, "SCALARS {name} double 1\nLOOKUP_TABLE default");
        for (i, _) in &polys {
            let _ = writeln!(s, "{:e}", stress[*i][k]);
        }
    }
    s
}

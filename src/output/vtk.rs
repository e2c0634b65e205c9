//! Legacy ASCII VTK (UNSTRUCTURED_GRID) per body, readable by ParaView:
//! each clipped Voronoi cell is a VTK_POLYGON and each node a VTK_VERTEX,
//! both carrying the node's index, displacement and smoothed stress as cell
//! data (`kind` = 0 for cells, 1 for nodes, to filter with a threshold).
//!
//! A cell split into several pieces (non-convex domains) or with a hole
//! inside gets one polygon per loop.

use crate::geometry::voronoi::Cells;
use crate::geometry::Point;
use std::fmt::Write;

const VTK_VERTEX: u8 = 1;
const VTK_POLYGON: u8 = 7;

/// Formats the VTK file of one body.
pub fn body_vtk(
    title: &str,
    cells: &Cells,
    nodes: &[Point],
    u: &[f64],
    stress: &[[f64; 3]],
) -> String {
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
    let np = cells.points.len();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# vtk DataFile Version 3.0\n{title}\nASCII\nDATASET UNSTRUCTURED_GRID"
    );
    let _ = writeln!(s, "POINTS {} double", np + nodes.len());
    for p in cells.points.iter().chain(nodes) {
        let _ = writeln!(s, "{:e} {:e} 0", p[0], p[1]);
    }
    let ncells = polys.len() + nodes.len();
    let size: usize = polys.iter().map(|p| p.1.len() + 1).sum::<usize>() + 2 * nodes.len();
    let _ = writeln!(s, "CELLS {ncells} {size}");
    for (_, p) in &polys {
        let _ = write!(s, "{}", p.len());
        for v in p {
            let _ = write!(s, " {v}");
        }
        s.push('\n');
    }
    for k in 0..nodes.len() {
        let _ = writeln!(s, "1 {}", np + k);
    }
    let _ = writeln!(s, "CELL_TYPES {ncells}");
    for _ in &polys {
        let _ = writeln!(s, "{VTK_POLYGON}");
    }
    for _ in nodes {
        let _ = writeln!(s, "{VTK_VERTEX}");
    }
    let owner: Vec<usize> = polys.iter().map(|p| p.0).chain(0..nodes.len()).collect();
    let _ = writeln!(s, "CELL_DATA {ncells}");
    let _ = writeln!(s, "SCALARS kind int 1\nLOOKUP_TABLE default");
    for k in 0..ncells {
        let _ = writeln!(s, "{}", usize::from(k >= polys.len()));
    }
    let _ = writeln!(s, "SCALARS node int 1\nLOOKUP_TABLE default");
    for i in &owner {
        let _ = writeln!(s, "{i}");
    }
    let _ = writeln!(s, "VECTORS displacement double");
    for i in &owner {
        let _ = writeln!(s, "{:e} {:e} 0", u[2 * i], u[2 * i + 1]);
    }
    for (k, name) in ["sxx", "syy", "sxy"].iter().enumerate() {
        let _ = writeln!(s, "SCALARS {name} double 1\nLOOKUP_TABLE default");
        for i in &owner {
            let _ = writeln!(s, "{:e}", stress[*i][k]);
        }
    }
    s
}

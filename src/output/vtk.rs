//! Legacy ASCII VTK (UNSTRUCTURED_GRID) per body, readable by ParaView and
//! meshio: each clipped Voronoi cell is a VTK_POLYGON and each node a
//! VTK_VERTEX, both carrying the node's index, displacement and smoothed
//! stress as cell data (`kind` = 0 for cells, 1 for nodes, to filter with a
//! threshold).
//!
//! The points are the cell points (vertices and edge midpoints) followed by
//! the nodes, and the same fields are also point data, so that Warp By
//! Vector moves the nodes and the cells: at a node its own displacement and
//! stress; at a cell point the displacement interpolated with the RPIM shape
//! functions ([`model_vtk`]; [`body_vtk`], which has no shape functions,
//! averages the nodal displacements of the cells sharing the point) and the
//! mean stress of those cells (the smoothed stress is constant per cell).
//!
//! A cell split into several pieces (non-convex domains) or with a hole
//! inside gets one polygon per loop.

use crate::geometry::voronoi::Cells;
use crate::geometry::Point;
use crate::model::BodyModel;
use crate::rpim::ShapeValues;
use std::fmt::Write;

const VTK_VERTEX: u8 = 1;
const VTK_POLYGON: u8 = 7;

/// Formats the VTK file of one body, with the displacement at cell points
/// interpolated by its shape functions.
pub fn model_vtk(model: &BodyModel, u: &[f64], stress: &[[f64; 3]]) -> String {
    write_vtk(
        &model.name,
        &model.cells,
        &model.nodes,
        u,
        stress,
        Some(&model.strains.point_values),
    )
}

/// Formats the VTK file of one body; the point displacement at cell points
/// is the mean of the nodal displacements of the cells sharing the point.
pub fn body_vtk(
    title: &str,
    cells: &Cells,
    nodes: &[Point],
    u: &[f64],
    stress: &[[f64; 3]],
) -> String {
    write_vtk(title, cells, nodes, u, stress, None)
}

fn write_vtk(
    title: &str,
    cells: &Cells,
    nodes: &[Point],
    u: &[f64],
    stress: &[[f64; 3]],
    point_values: Option<&[ShapeValues]>,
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
    // Point data: cell points, then the nodes.
    let mut count = vec![0usize; np];
    let mut ubar = vec![[0.0; 2]; np];
    let mut sbar = vec![[0.0; 3]; np];
    for (i, c) in cells.cells.iter().enumerate() {
        let mut seen: Vec<u32> = c.edges.iter().flat_map(|e| [e.a, e.m, e.b]).collect();
        seen.sort_unstable();
        seen.dedup();
        for p in seen {
            let p = p as usize;
            count[p] += 1;
            for d in 0..2 {
                ubar[p][d] += u[2 * i + d];
            }
            for k in 0..3 {
                sbar[p][k] += stress[i][k];
            }
        }
    }
    for p in 0..np {
        let w = 1.0 / count[p].max(1) as f64;
        for d in 0..2 {
            ubar[p][d] *= w;
        }
        for k in 0..3 {
            sbar[p][k] *= w;
        }
        if let Some(v) = point_values {
            let mut up = [0.0; 2];
            for (&k, &n) in v[p].nodes.iter().zip(&v[p].n) {
                up[0] += n * u[2 * k as usize];
                up[1] += n * u[2 * k as usize + 1];
            }
            ubar[p] = up;
        }
    }
    let _ = writeln!(s, "POINT_DATA {}", np + nodes.len());
    let _ = writeln!(s, "VECTORS displacement double");
    for p in &ubar {
        let _ = writeln!(s, "{:e} {:e} 0", p[0], p[1]);
    }
    for k in 0..nodes.len() {
        let _ = writeln!(s, "{:e} {:e} 0", u[2 * k], u[2 * k + 1]);
    }
    for (k, name) in ["sxx", "syy", "sxy"].iter().enumerate() {
        let _ = writeln!(s, "SCALARS {name} double 1\nLOOKUP_TABLE default");
        for p in &sbar {
            let _ = writeln!(s, "{:e}", p[k]);
        }
        for st in stress {
            let _ = writeln!(s, "{:e}", st[k]);
        }
    }
    s
}

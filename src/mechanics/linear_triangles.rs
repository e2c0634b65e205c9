//! The linear-triangle (P1) finite-element stiffness of a body's nodes on
//! their Delaunay triangulation: the preconditioner of the iterative solve
//! ([`super::iterative`]).
//!
//! The LC-RPIM shape functions interpolate (Kronecker delta), so the nodal
//! values are the unknowns of both discretisations, and both are
//! discretisations of the same elastic energy: `K_P1` is spectrally
//! equivalent to Eq. 4.18's `K` on quasi-uniform nodes, with about 7
//! neighbours per node instead of about 113, so its Cholesky factor is an
//! order of magnitude smaller.

use super::assembly::Stiffness;
use super::material::{Material, PlaneMode};
use crate::error::Error;
use crate::geometry::{Domain, Point};
use spade::{DelaunayTriangulation, Point2, Triangulation};

/// A triangle whose doubled area is at most this fraction of its longest
/// edge squared is a sliver of round-off (three nodes on a line up to it,
/// e.g. a polar grid's nodes on a straight edge from `sin(pi)`): its
/// gradients, and so its stiffness, would be about `1 / area`.
pub const SLIVER_RTOL: f64 = 1e-8;

/// The triangles of the Delaunay triangulation of `nodes` whose centroid
/// lies in `domain` (a concave outline or a hole leaves no triangle across
/// it) and that are not slivers ([`SLIVER_RTOL`]), counter-clockwise.
pub fn triangles(nodes: &[Point], domain: &Domain) -> Result<Vec<[u32; 3]>, Error> {
    let pts: Vec<Point2<f64>> = nodes.iter().map(|p| Point2::new(p[0], p[1])).collect();
    let tri = DelaunayTriangulation::<Point2<f64>>::bulk_load_stable(pts)
        .map_err(|e| Error::geometry(format!("Delaunay triangulation failed: {e:?}")))?;
    if tri.num_vertices() != nodes.len() {
        return Err(Error::geometry(
            "two nodes coincide: the Delaunay triangulation merged them",
        ));
    }
    Ok(tri
        .inner_faces()
        .map(|f| f.vertices().map(|v| v.fix().index() as u32))
        .filter(|t| {
            let p = t.map(|i| nodes[i as usize]);
            let area2 = ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1])
                - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]))
                .abs();
            let longest = (0..3)
                .map(|i| {
                    let (a, b) = (p[i], p[(i + 1) % 3]);
                    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
                })
                .fold(0.0, f64::max);
            let c = [
                (p[0][0] + p[1][0] + p[2][0]) / 3.0,
                (p[0][1] + p[1][1] + p[2][1]) / 3.0,
            ];
            area2 > SLIVER_RTOL * longest && domain.contains(c)
        })
        .collect())
}

/// The P1 stiffness of `triangles` over `nodes` (upper triangle, compressed
/// columns, interleaved dofs as [`Stiffness`]). A node in no triangle gets
/// `fallback`'s diagonal, so that the matrix stays definite.
#[allow(non_snake_case)]
pub fn stiffness(
    nodes: &[Point],
    triangles: &[[u32; 3]],
    material: &Material,
    mode: PlaneMode,
    fallback: &Stiffness,
) -> Stiffness {
    let n = nodes.len();
    // Node-level pattern: each node's neighbours up to itself.
    let mut lower: Vec<Vec<u32>> = (0..n as u32).map(|k| vec![k]).collect();
    for t in triangles {
        for a in 0..3 {
            for b in 0..3 {
                if t[a] < t[b] {
                    lower[t[b] as usize].push(t[a]);
                }
            }
        }
    }
    for l in &mut lower {
        l.sort_unstable();
        l.dedup();
    }
    let ndof = 2 * n;
    let mut col_ptr = Vec::with_capacity(ndof + 1);
    let mut row_idx = Vec::new();
    col_ptr.push(0);
    for (k, l) in lower.iter().enumerate() {
        for comp in 0..2 {
            for &m in l {
                let m = m as usize;
                row_idx.push(2 * m);
                if m < k || comp == 1 {
                    row_idx.push(2 * m + 1);
                }
            }
            col_ptr.push(row_idx.len());
        }
    }
    let mut values = vec![0.0; row_idx.len()];
    let D = material.d_matrix(mode);
    for t in triangles {
        let p = t.map(|i| nodes[i as usize]);
        let area2 =
            (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
        if area2.abs() <= 0.0 {
            continue;
        }
        // Shape function gradients b_i = dN_i/dx, c_i = dN_i/dy.
        let mut grad = [[0.0; 2]; 3];
        for i in 0..3 {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            grad[i] = [(p[j][1] - p[k][1]) / area2, (p[k][0] - p[j][0]) / area2];
        }
        let area = 0.5 * area2.abs();
        for i in 0..3 {
            for j in 0..3 {
                let (ci, cj) = (t[i] as usize, t[j] as usize);
                if ci > cj {
                    continue;
                }
                let [bi, gi] = grad[i];
                let [bj, gj] = grad[j];
                // B_i = [[bi, 0], [0, gi], [gi, bi]]; block B_i^T D B_j.
                let bti = [[bi, 0.0, gi], [0.0, gi, bi]];
                let bjm = [[bj, 0.0], [0.0, gj], [gj, bj]];
                for a in 0..2 {
                    for b in 0..2 {
                        let (r, c) = (2 * ci + a, 2 * cj + b);
                        if r > c {
                            continue;
                        }
                        let mut v = 0.0;
                        for x in 0..3 {
                            for y in 0..3 {
                                v += bti[a][x] * D[x][y] * bjm[y][b];
                            }
                        }
                        let col = &row_idx[col_ptr[c]..col_ptr[c + 1]];
                        let at = col.binary_search(&r).expect("pattern holds the entry");
                        values[col_ptr[c] + at] += area * v;
                    }
                }
            }
        }
    }
    let fallback_diag = |d: usize| {
        let (s, e) = (fallback.col_ptr[d], fallback.col_ptr[d + 1]);
        (e > s && fallback.row_idx[e - 1] == d).then(|| fallback.values[e - 1])
    };
    for d in 0..ndof {
        let last = col_ptr[d + 1] - 1;
        if values[last] <= 0.0 {
            values[last] = fallback_diag(d).unwrap_or(1.0);
        }
    }
    Stiffness {
        ndof,
        col_ptr,
        row_idx,
        values,
        suspension: fallback.suspension,
    }
}

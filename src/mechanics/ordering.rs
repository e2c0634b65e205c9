//! Geometric nested dissection ordering for the sparse Cholesky.
//!
//! faer's default fill-reducing ordering is AMD. For the wide stencils of
//! RPIM (a node couples to every node within about `2 (alpha_s + 1) d_c`),
//! ordering by recursive coordinate bisection with the graph separator last
//! gives less fill on 2D bodies; `docs/elastic-bench.md` has the numbers.

use super::assembly::Stiffness;
use crate::geometry::Point;

/// Leaf size below which the remaining nodes are ordered as they are.
const LEAF: usize = 64;

/// Node adjacency of `K` (node level, symmetric, without self loops).
fn node_graph(k: &Stiffness) -> Vec<Vec<u32>> {
    let n = k.ndof / 2;
    let mut adj = vec![Vec::new(); n];
    for node in 0..n {
        let c = 2 * node + 1;
        for p in k.col_ptr[c]..k.col_ptr[c + 1] {
            let r = k.row_idx[p] / 2;
            if r != node && k.row_idx[p].is_multiple_of(2) {
                adj[node].push(r as u32);
                adj[r].push(node as u32);
            }
        }
    }
    adj
}

fn dissect(ids: &mut [u32], pts: &[Point], adj: &[Vec<u32>], side: &mut [u8], out: &mut Vec<u32>) {
    if ids.len() <= LEAF {
        out.extend_from_slice(ids);
        return;
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for &i in ids.iter() {
        for d in 0..2 {
            lo[d] = lo[d].min(pts[i as usize][d]);
            hi[d] = hi[d].max(pts[i as usize][d]);
        }
    }
    let axis = if hi[0] - lo[0] >= hi[1] - lo[1] { 0 } else { 1 };
    let mid = ids.len() / 2;
    ids.select_nth_unstable_by(mid, |a, b| {
        pts[*a as usize][axis].total_cmp(&pts[*b as usize][axis])
    });
    // side: 1 = left, 2 = right, 3 = separator (0 = not in this subproblem)
    for (k, &i) in ids.iter().enumerate() {
        side[i as usize] = if k < mid { 1 } else { 2 };
    }
    let mut left = Vec::with_capacity(mid);
    let mut right = Vec::with_capacity(ids.len() - mid);
    let mut sep = Vec::new();
    for &i in &ids[mid..] {
        if adj[i as usize].iter().any(|&j| side[j as usize] == 1) {
            sep.push(i);
        } else {
            right.push(i);
        }
    }
    left.extend_from_slice(&ids[..mid]);
    for &i in ids.iter() {
        side[i as usize] = 0;
    }
    if sep.len() * 2 > ids.len() {
        // No useful separator (tiny or degenerate part).
        out.extend_from_slice(ids);
        return;
    }
    dissect(&mut left, pts, adj, side, out);
    dissect(&mut right, pts, adj, side, out);
    out.extend_from_slice(&sep);
}

/// Fill-reducing ordering of the dofs: `order[new] = old`.
pub fn nested_dissection(k: &Stiffness, points: &[Point]) -> Vec<usize> {
    nested_dissection_of(k, points, &[])
}

/// Nested dissection of the nodes not in `last`, then those of `last` in
/// its order.
fn nested_dissection_of(k: &Stiffness, points: &[Point], last: &[u32]) -> Vec<usize> {
    let adj = node_graph(k);
    let flagged = flags(points.len(), last);
    let mut ids: Vec<u32> = (0..points.len() as u32)
        .filter(|&i| !flagged[i as usize])
        .collect();
    let mut side = vec![0u8; points.len()];
    let mut out = Vec::with_capacity(points.len());
    dissect(&mut ids, points, &adj, &mut side, &mut out);
    out.extend_from_slice(last);
    out.iter()
        .flat_map(|&i| [2 * i as usize, 2 * i as usize + 1])
        .collect()
}

/// faer's AMD on the dofs of the nodes not in `last` (the pattern of `K`
/// restricted to them), then the dofs of those of `last` in its order.
fn amd_of(k: &Stiffness, last: &[u32]) -> Vec<usize> {
    use faer::dyn_stack::{MemBuffer, MemStack};
    let flagged = flags(k.ndof / 2, last);
    let mut sub = vec![usize::MAX; k.ndof];
    let mut kept = Vec::new();
    for d in 0..k.ndof {
        if !flagged[d / 2] {
            sub[d] = kept.len();
            kept.push(d);
        }
    }
    let ns = kept.len();
    let mut col_ptr = vec![0usize];
    let mut row_idx = Vec::new();
    for &c in &kept {
        for p in k.col_ptr[c]..k.col_ptr[c + 1] {
            let r = sub[k.row_idx[p]];
            if r != usize::MAX {
                row_idx.push(r);
            }
        }
        col_ptr.push(row_idx.len());
    }
    let nnz = row_idx.len();
    let sym = faer::sparse::SymbolicSparseColMat::new_checked(ns, ns, col_ptr, None, row_idx);
    let (mut fwd, mut inv) = (vec![0usize; ns], vec![0usize; ns]);
    let mut mem = MemBuffer::new(faer::sparse::linalg::amd::order_maybe_unsorted_scratch::<
        usize,
    >(ns, nnz));
    let ordered = faer::sparse::linalg::amd::order_maybe_unsorted(
        &mut fwd,
        &mut inv,
        sym.as_ref(),
        Default::default(),
        MemStack::new(&mut mem),
    );
    let mut out: Vec<usize> = match ordered {
        Ok(_) => fwd.iter().map(|&i| kept[i]).collect(),
        Err(_) => kept.clone(),
    };
    out.extend(
        last.iter()
            .flat_map(|&i| [2 * i as usize, 2 * i as usize + 1]),
    );
    out
}

/// `n` flags, set on the nodes of `nodes`.
fn flags(n: usize, nodes: &[u32]) -> Vec<bool> {
    let mut f = vec![false; n];
    for &i in nodes {
        f[i as usize] = true;
    }
    f
}

/// The fill-reducing ordering of a body with contact (`order[new] = old`):
/// the nodes of `contact` (those the contact rows touch) last in its order, the
/// others ordered by nested dissection above `nd_min_nodes` nodes, by AMD
/// below. With them last, the trailing block of the Cholesky factor on
/// their dofs gives `G K^-1 G^T` without a solve per row of `G`
/// ([`super::FactorizedStiffness::condensed_flexibility`]).
/// Returns the ordering and its name (`contact_last_nested_dissection` or
/// `contact_last_amd`).
pub fn contact_last(
    k: &Stiffness,
    points: &[Point],
    contact: &[u32],
    nd_min_nodes: usize,
) -> (Vec<usize>, &'static str) {
    if points.len() > nd_min_nodes {
        (
            nested_dissection_of(k, points, contact),
            "contact_last_nested_dissection",
        )
    } else {
        (amd_of(k, contact), "contact_last_amd")
    }
}

/// The ordering of a body with contact: [`contact_last`]'s nested
/// dissection above `nd_min_nodes` nodes; below, AMD's or the nested
/// dissection's, whichever factor has fewer entries (their symbolic
/// factorisations: on a square body AMD has less fill below about 30,000
/// nodes, but on a long strip pressed along its length,
/// `benches/block-friction-2000.toml` with 22,011 nodes, its factor has
/// 1.07e8 entries against the dissection's 3.5e7). Returns the ordering
/// and its name.
pub fn contact_last_fewest_entries(
    k: &Stiffness,
    points: &[Point],
    contact: &[u32],
    nd_min_nodes: usize,
) -> Result<(Vec<usize>, &'static str), crate::error::Error> {
    let dissection = contact_last(k, points, contact, 0);
    if points.len() > nd_min_nodes {
        return Ok(dissection);
    }
    let amd = contact_last(k, points, contact, usize::MAX);
    let fewer =
        super::solve::factor_entries(k, &amd.0)? <= super::solve::factor_entries(k, &dissection.0)?;
    Ok(if fewer { amd } else { dissection })
}

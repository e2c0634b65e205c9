//! Pairs whose slave node the supports hold: a held tangential motion
//! (the support carries the shear) or a held normal motion (no LCP row).

use nalgebra::DVector;

use crate::contact::pairs::ContactPair;

/// A tangent component below this counts as zero when deciding whether the
/// supports fix a node's tangential motion.
pub const TANGENT_FIXED_TOL: f64 = 1e-8;

/// Marks a frictional or tangentially adhesive `pair` normal-only when the
/// supports fix its slave node's tangential motion (`fixed` is the slave
/// body's fixed-dof mask): the
/// support then carries the shear. Its slip is then the slave node's own
/// motion (global unknowns from `slave_dof0`) against the master's part of
/// the tangential row (the unknowns in `master_range`), not the
/// interpolation at the tributary point: that point's neighbours move
/// while the node is held.
pub fn mark_supported_tangent(
    pair: &mut ContactPair,
    fixed: &[bool],
    slave_dof0: usize,
    master_range: Option<std::ops::Range<usize>>,
) {
    let j = pair.slave_node as usize;
    let s = [-pair.normal[1], pair.normal[0]];
    let free_x = !fixed[2 * j] && s[0].abs() > TANGENT_FIXED_TOL;
    let free_y = !fixed[2 * j + 1] && s[1].abs() > TANGENT_FIXED_TOL;
    // A frictionless pair has no tangential row to drop and slides with
    // the body at its point.
    if free_x || free_y || !pair.rows.law.has_tangential() {
        pair.rows.held_slip = None;
        return;
    }
    let sign = if pair.slave_is_body2 { 1.0 } else { -1.0 };
    let mut row = vec![(slave_dof0, sign * s[0]), (slave_dof0 + 1, sign * s[1])];
    if let Some(range) = master_range {
        row.extend(
            pair.rows
                .tangential
                .iter()
                .filter(|(d, _)| range.contains(d))
                .copied(),
        );
    }
    pair.rows.held_slip = Some(row);
}

/// Whether the supports prescribe `pair`'s normal motion: every component
/// of `n` at its slave node is on a fixed unknown (`slave_fixed` is the
/// slave body's fixed-dof mask), against a master that cannot move either
/// (`master` is `None` for a rigid master, else the global range of the
/// master's unknowns and its fixed-dof mask: every master unknown in the
/// pair's row is fixed).
///
/// Such a pair gets no LCP row: the slave node's own unknowns drop out of
/// its row and what is left of its tributary mean depends on its
/// neighbours' pairs, which makes `S = G K^-1 G^T` singular. A roller's
/// free direction still takes part: a free normal keeps the pair in the
/// LCP (docs/contact.md, "Supports on contact nodes").
pub fn is_supported(
    pair: &ContactPair,
    slave_fixed: &[bool],
    master: Option<(std::ops::Range<usize>, &[bool])>,
) -> bool {
    let j = pair.slave_node as usize;
    let n = pair.normal;
    let normal_free = (!slave_fixed[2 * j] && n[0].abs() > TANGENT_FIXED_TOL)
        || (!slave_fixed[2 * j + 1] && n[1].abs() > TANGENT_FIXED_TOL);
    let master_fixed = match master {
        None => true,
        Some((range, fixed)) => pair
            .rows
            .normal
            .iter()
            .filter(|(d, _)| range.contains(d))
            .all(|(d, _)| fixed[d - range.start]),
    };
    !normal_free && master_fixed
}

/// The gap and slip of a supported pair ([`is_supported`]) from the
/// prescribed motions alone: its initial gap, the slave node's own
/// displacement (at global unknowns `slave_dofs`, `None` for a rigid slave),
/// the master part of its rows over `master_range`, and the accumulated
/// rigid motions `rigid = [normal, tangential]`.
pub fn supported_gap(
    pair: &ContactPair,
    u: &DVector<f64>,
    slave_dofs: Option<usize>,
    master_range: Option<std::ops::Range<usize>>,
    rigid: [f64; 2],
) -> (f64, f64) {
    let sign = if pair.slave_is_body2 { 1.0 } else { -1.0 };
    let n = pair.normal;
    let (mut gap, mut slip) = (pair.rows.gap0 + rigid[0], rigid[1]);
    if let Some(d0) = slave_dofs {
        let (ux, uy) = (u[d0], u[d0 + 1]);
        gap += sign * (n[0] * ux + n[1] * uy);
        slip += sign * (-n[1] * ux + n[0] * uy);
    }
    if let Some(range) = master_range {
        for &(d, v) in &pair.rows.normal {
            if range.contains(&d) {
                gap += v * u[d];
            }
        }
        for &(d, v) in &pair.rows.tangential {
            if range.contains(&d) {
                slip += v * u[d];
            }
        }
    }
    (gap, slip)
}

//! The contact condensation's share of the estimate: each interface's LCP
//! rows, traction components and trailing-block unknowns, and the dense
//! blocks the condensation and the steps hold at their peaks.

use crate::scene::Problem;

/// The sizes of one interface's condensation: its LCP rows per pair are
/// the nodes of its slave edge (a rectangle's edge, a sector's arc, a
/// hole; `4 sqrt(n)` otherwise), 3 rows each with friction or tangential
/// adhesion, 1 otherwise.
#[derive(Debug, Clone, Copy)]
pub(super) struct ContactSize {
    /// LCP rows.
    pub(super) rows: u64,
    /// Traction components (rows of `G`).
    pub(super) components: f64,
    /// Unknowns the rows of `G` touch (the trailing block of the factor):
    /// the slave nodes' two, and with a deformable master its support
    /// nodes along the edge, a band about `alpha_s + 1` nodes deep.
    pub(super) touched: f64,
}

pub(super) fn contact_sizes(problem: &Problem) -> Vec<ContactSize> {
    problem
        .interfaces
        .iter()
        .map(|it| {
            let (body, edge) = match problem.body_index(&it.body2) {
                Some(i) => (i, &it.edge2),
                None => match problem.body_index(&it.body1) {
                    Some(i) => (i, &it.edge1),
                    None => {
                        return ContactSize {
                            rows: 0,
                            components: 0.0,
                            touched: 0.0,
                        }
                    }
                },
            };
            let master = problem
                .bodies
                .iter()
                .position(|b| b.name == it.body1 || b.name == it.body2)
                .filter(|&m| m != body);
            let on_edge = problem.bodies[body].nodes_on(edge);
            // The contact layer's own row layout of the interface's law.
            let form = it.law.form();
            let band = master.map_or(0.0, |m| problem.bodies[m].settings.rpim.alpha_s + 1.0);
            ContactSize {
                rows: (on_edge * form.rows() as f64) as u64,
                components: on_edge * form.components() as f64,
                touched: 2.0 * on_edge * (1.0 + band),
            }
        })
        .collect()
}

/// Bytes of the condensation from the factor's trailing block
/// (`FactorizedStiffness::condensed_flexibility`) at the larger of its two
/// peaks: while `S` is formed and inverted (the dense block on the touched
/// unknowns `c`, `c^2`, beside `L_cc^-1 G_c^T`, `c x components`; then
/// `Y`, `S` in the factor's and in the pairs' order; then
/// [`INVERSE_COPIES`] `components^2` matrices), and during the steps (`S^-1`
/// beside `M'` and the LCP method's working copy, [`lcp_working_copies`]
/// `rows^2`).
///
/// `touched` holds the trailing block's unknowns per block (one figure for
/// the early estimate, which does not split them by body; per body once
/// the factorisation has ordered them last).
pub(super) fn condensation_bytes(touched: &[f64], nc: f64, (rows, working): (f64, f64)) -> f64 {
    let c: f64 = touched.iter().sum();
    let blocks: f64 = touched.iter().map(|t| t * t).sum();
    let forming = (blocks + c * nc)
        .max(c * nc + 2.0 * nc * nc)
        .max(INVERSE_COPIES * nc * nc);
    let stepping = nc * nc + (1.0 + working) * rows * rows;
    8.0 * forming.max(stepping)
}

/// The LCP method's working memory during a step, in `rows^2` matrices
/// beside `M'`. A symmetric `M'` (every interface frictionless, Eq. 4.27)
/// goes to block pivoting first, which writes the equilibrated copy and
/// factorises the free set: one. A frictional one goes to Lemke, which
/// walks through the scaling without the copy and holds one column of its
/// basis inverse per pivot ([`lcp`]'s tableau): [`LEMKE_WALK_FRACTION`].
pub(super) fn lcp_working_copies(problem: &Problem) -> f64 {
    if problem.interfaces.iter().any(|it| it.law.mu > 0.0) {
        LEMKE_WALK_FRACTION
    } else {
        1.0
    }
}

/// The columns of Lemke's basis inverse a frictional step's walk holds,
/// as a fraction of its rows: the walks of `scenes/cattaneo-mindlin.toml`
/// pivot on 30 % of their rows, the 5,001-pair block's on 3 of 15,001; a
/// longer walk holds up to all of them (and a refactorisation a second
/// copy), beyond the estimate.
const LEMKE_WALK_FRACTION: f64 = 0.25;

/// Dense `components x components` matrices held at once while `S^-1` is
/// formed (`S`, its Cholesky factor, the factor's inverse and `S^-1`).
/// Measured (peak RSS per stage) on the 2,001- and 5,001-pair frictional
/// blocks (`benches/block-friction-{2000,5000}.toml`, docs/scale.md).
const INVERSE_COPIES: f64 = 4.0;

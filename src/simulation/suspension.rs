//! Suspended bodies: supports that leave rigid-body modes `R` free.
//!
//! Such a body gets the Eq. 4.20 regularisation `alpha_sd E A_j / A` on
//! node `j`'s diagonal (`A` the body's area, so that the term is a
//! stiffness in every unit system) (the nodal shape functions are Kronecker deltas, so
//! `N_j^T N_j` at node `j` is the identity on its two unknowns), which makes
//! `K_sd` factorisable. The free modes are then removed exactly
//! (`ContactModel::with_rigid_modes`): the body's flexibility only ever sees
//! loads balanced against `R`, the contact must balance the rest
//! (`R^T (F + C tau) = 0`), and the modes' amplitude comes from the closed
//! pairs. What remains of `alpha_sd` is an `O(alpha_sd)` softening of the
//! elastic part; the step is repeated with the spring forces
//! `alpha_sd E A u_perp` of the previous pass added to the load
//! ([`spring_fixed_point`]), a fixed point of `K u = F + C tau`, which
//! converges at the rate `alpha_sd E A / E` in a few passes. The results
//! agree to round-off for every `alpha_sd` in the paper's range
//! 1e-5 .. 1e-10.
#![allow(non_snake_case)]

use std::rc::Rc;

use nalgebra::{DMatrix, DVector};

use crate::contact::{CondensationPath, Flexibility};
use crate::error::Error;
use crate::mechanics::condensed_factor::CondensedInverse;
use crate::mechanics::ordering::{contact_last, contact_last_fewest_entries};
use crate::mechanics::rigid_modes::free_rigid_modes;
use crate::mechanics::{FactorSize, FactorizedStiffness, SymbolicStiffness};
use crate::model::ND_MIN_NODES;
use crate::scene::BuiltBody;
use crate::simulation::resources::Guard;

/// Passes of the alpha_sd fixed point at most.
pub const MAX_SD_PASSES: usize = 8;
/// The alpha_sd fixed point stops when the displacement increment changes
/// by less than this, relative to its size.
pub const SD_RTOL: f64 = 1e-9;
/// Or when its last [`SD_ROUND_OFF_PASSES`] changes all stayed below this:
/// the round-off of a slender body's solves (its bending flexibility is
/// `(L/t)^3` times its contact compliance) lets the passes wander at
/// 1e-9 .. 1e-7 of the increment without converging further. The
/// independent checks then judge the last pass.
pub const SD_ROUND_OFF_RTOL: f64 = 1e-7;
/// See [`SD_ROUND_OFF_RTOL`].
pub const SD_ROUND_OFF_PASSES: usize = 3;

/// The projection that makes a suspended body's flexibility blind to its
/// free modes: `(R, D R (R^T D R)^-1)`.
pub type ModeProjection = (DMatrix<f64>, DMatrix<f64>);

/// A body's factorisation as a [`Flexibility`] (fixed unknowns give zero).
/// For a suspended body the projection makes it
/// `F_perp = K_sd^-1 (I - D R (R^T D R)^-1 R^T)` (see
/// `ContactModel::with_rigid_modes`).
#[derive(Clone)]
pub struct BodyFlexibility {
    stiffness: Rc<FactorizedStiffness>,
    projection: Option<ModeProjection>,
}

impl Flexibility for BodyFlexibility {
    fn ndof(&self) -> usize {
        self.stiffness.ndof()
    }
    fn solve_in_place(&self, rhs: &mut DMatrix<f64>) {
        if let Some((R, DRW)) = &self.projection {
            let rt = R.transpose() * &*rhs;
            *rhs -= DRW * rt;
        }
        let (n, m) = rhs.shape();
        let mut x = faer::Mat::<f64>::from_fn(n, m, |i, j| rhs[(i, j)]);
        self.stiffness.solve_in_place(x.as_mut());
        for j in 0..m {
            for i in 0..n {
                rhs[(i, j)] = x[(i, j)];
            }
        }
        if let Some((R, DRW)) = &self.projection {
            // Exactly, R^T D u = 0. The solve's round-off error, amplified
            // by cond(K_sd) ~ 1 / alpha_sd, lies along the soft modes R:
            // project it out.
            let c = DRW.transpose() * &*rhs;
            *rhs -= R * c;
        }
    }
    /// From the factor's trailing block
    /// ([`FactorizedStiffness::condensed_flexibility`]) where it is small
    /// enough, else by solves. For a suspended body
    /// `G F_perp G^T = B^T K_sd^-1 B` with `B = G^T - D R W (R^T G^T)`, the
    /// low-rank part passed along.
    /// Without a low-rank part (a held body), by a QL factorisation of
    /// `L_tt^-1 G_c^T` where it is cheap
    /// ([`FactorizedStiffness::condensed_inverse`]; the Schur complement
    /// route unless `LCRPIM_CONDENSATION=ql`).
    fn condensed_inverse(&self, gt: &[Vec<(usize, f64)>]) -> Option<CondensedInverse> {
        if self.projection.is_some() || forced_multi_rhs() {
            return None;
        }
        self.stiffness
            .condensed_inverse(gt, self.max_trailing_block(gt), !forced_ql())
    }
    fn flexibility_of(&self, gt: &[Vec<(usize, f64)>]) -> (DMatrix<f64>, CondensationPath) {
        let max_block = self.max_trailing_block(gt);
        let forced = forced_multi_rhs();
        let s = match &self.projection {
            _ if forced => None,
            None => self.stiffness.condensed_flexibility(gt, None, max_block),
            Some((R, DRW)) => {
                let Q = DMatrix::from_fn(R.ncols(), gt.len(), |k, c| {
                    gt[c].iter().map(|&(d, v)| v * R[(d, k)]).sum()
                });
                self.stiffness
                    .condensed_flexibility(gt, Some((DRW, &Q)), max_block)
            }
        };
        match s {
            Some(s) => (s, CondensationPath::TrailingBlock),
            None => (
                crate::contact::flexibility::multi_rhs_flexibility(self, gt),
                CondensationPath::MultiRhs,
            ),
        }
    }
}

impl BodyFlexibility {
    /// The trailing block may hold as many entries as the dense columns of
    /// the solves would (it is smaller still when the contact nodes come
    /// last: then it has about as many rows as the rows of G touch).
    fn max_trailing_block(&self, gt: &[Vec<(usize, f64)>]) -> usize {
        let entries: usize = gt.iter().map(Vec::len).sum();
        ((self.ndof() * gt.len()) as f64)
            .sqrt()
            .max(4.0 * entries as f64) as usize
    }
}

/// `LCRPIM_CONDENSATION=multi_rhs` (see [`ENV_KNOBS`]).
fn forced_multi_rhs() -> bool {
    std::env::var("LCRPIM_CONDENSATION").is_ok_and(|v| v == "multi_rhs")
}

/// `LCRPIM_CONDENSATION=ql` (see [`ENV_KNOBS`]).
fn forced_ql() -> bool {
    std::env::var("LCRPIM_CONDENSATION").is_ok_and(|v| v == "ql")
}

/// Environment knobs, for benchmarks and round-off studies only:
/// `LCRPIM_CONDENSATION=multi_rhs` forces the multi-right-hand-side
/// condensation, `LCRPIM_CONDENSATION=ql` the QL factor of `S` and its
/// inverse where the Schur complement route would be taken, `LCRPIM_CONTACT_ORDER=amd` faer's AMD on every unknown
/// (the contact nodes not last; the trailing block then covers most of the
/// factor, so the condensation falls back to solves on all but tiny
/// bodies), `LCRPIM_CONTACT_ORDER=contact_last_amd` or
/// `contact_last_nested_dissection` the contact nodes last with that
/// ordering of the others at every size.
pub const ENV_KNOBS: [&str; 2] = ["LCRPIM_CONDENSATION", "LCRPIM_CONTACT_ORDER"];

/// Every deformable body factorised, suspended ones regularised.
pub struct FactorisedBodies {
    /// First global unknown of each body.
    pub offsets: Vec<usize>,
    /// Global unknowns.
    pub ndof: usize,
    /// Per body.
    pub flexibilities: Vec<BodyFlexibility>,
    /// Per body, its free rigid-body modes (zero columns when supported).
    pub modes: Vec<DMatrix<f64>>,
    /// The regularising diagonal `alpha_sd E A_j` over the global unknowns
    /// (zero on bodies that need none).
    pub springs: DVector<f64>,
}

impl FactorisedBodies {
    /// Factorises every body's `K`, adding Eq. 4.20's `alpha_sd E A_j` to
    /// the bodies whose supports leave rigid-body modes free.
    pub fn new(bodies: &[BuiltBody], alpha_sd: f64) -> Result<Self, Error> {
        Self::with_contact_nodes(bodies, alpha_sd, &[])
    }

    /// As [`FactorisedBodies::new`], with the nodes that contact rows touch
    /// (`contact[i]`: body `i`'s, in the order the pairs first touch them;
    /// missing or empty: none) ordered last in the factorisation
    /// ([`contact_last`]), so that the condensation takes the factor's
    /// trailing block.
    pub fn with_contact_nodes(
        bodies: &[BuiltBody],
        alpha_sd: f64,
        contact: &[Vec<u32>],
    ) -> Result<Self, Error> {
        Self::with_contact_nodes_guarded(bodies, alpha_sd, contact, None)
    }

    /// As [`FactorisedBodies::with_contact_nodes`], with the resource
    /// guard's second check ([`Guard::before_numeric`]) before each body's
    /// numeric factorisation.
    pub fn with_contact_nodes_guarded(
        bodies: &[BuiltBody],
        alpha_sd: f64,
        contact: &[Vec<u32>],
        guard: Option<&mut Guard>,
    ) -> Result<Self, Error> {
        let mut offsets = Vec::new();
        let mut ndof = 0;
        // Every body's symbolic factorisation first, so that the guard
        // checks the exact sizes of all the factors before any is
        // allocated.
        let mut symbolic = Vec::new();
        let mut modes = Vec::new();
        let mut springs: Vec<f64> = Vec::new();
        for b in bodies {
            offsets.push(ndof);
            ndof += b.model.ndof();
            let mut k = b.model.stiffness();
            let mut diag = vec![0.0; b.model.ndof()];
            let R = free_rigid_modes(&b.model.nodes, &b.fixed);
            let mut projection = None;
            if R.ncols() > 0 {
                // Eq. 4.20's `A_j` as a fraction of the body's area: the
                // paper's `alpha_sd E A_j` is a stiffness only for bodies of
                // size near 1 (2-D stiffness entries scale with `E`, areas
                // with length^2), so in millimetres it was 1e6 times stiffer
                // and the fixed point did not converge. As a fraction, the
                // springs add up to `alpha_sd E` in every unit system and
                // for every node count, and the fixed point converges at
                // the rate alpha_sd.
                let cells = &b.model.cells.cells;
                let body_area: f64 = cells.iter().map(|c| c.area).sum();
                let areas: Vec<f64> = cells.iter().map(|c| c.area / body_area).collect();
                for (j, a) in areas.iter().enumerate() {
                    let v = alpha_sd * b.model.material.E * a;
                    diag[2 * j] = v;
                    diag[2 * j + 1] = v;
                }
                k.add_suspension(alpha_sd, b.model.material.E, &areas);
                let D = DVector::from_column_slice(&diag);
                let DR = DMatrix::from_fn(R.nrows(), R.ncols(), |i, j| D[i] * R[(i, j)]);
                let W = (R.transpose() * &DR)
                    .try_inverse()
                    .ok_or_else(|| Error::numerical("R^T D R is singular"))?;
                projection = Some((R.clone(), DR * W));
            }
            modes.push(R);
            springs.extend(diag);
            let knob = std::env::var("LCRPIM_CONTACT_ORDER").unwrap_or_default();
            let plain = knob == "amd";
            let nd_min = match knob.as_str() {
                "contact_last_amd" => Some(usize::MAX),
                "contact_last_nested_dissection" => Some(0),
                _ => None,
            };
            let (order, name) = match contact
                .get(symbolic.len())
                .filter(|c| !plain && !c.is_empty())
            {
                Some(c) => match nd_min {
                    Some(nd_min) => {
                        let (o, name) = contact_last(&k, &b.model.nodes, c, nd_min);
                        (Some(o), name)
                    }
                    None => {
                        let (o, name) =
                            contact_last_fewest_entries(&k, &b.model.nodes, c, ND_MIN_NODES)?;
                        (Some(o), name)
                    }
                },
                None => (None, "amd"),
            };
            let trailing = match &order {
                Some(_) => 2 * contact[symbolic.len()].len(),
                None => 0,
            };
            symbolic.push((
                SymbolicStiffness::new(k, b.fixed.clone(), order, name)?,
                trailing,
                projection,
            ));
        }
        if let Some(g) = guard {
            let sizes: Vec<(usize, FactorSize)> = symbolic
                .iter()
                .enumerate()
                .map(|(i, (s, _, _))| (i, s.size()))
                .collect();
            // The contact nodes' two unknowns each, ordered last: the
            // trailing blocks of the condensation.
            let trailing: Vec<usize> = symbolic.iter().map(|(_, t, _)| *t).collect();
            g.trailing_blocks(&trailing);
            g.before_numeric(&sizes)?;
        }
        let mut flexibilities = Vec::new();
        for (s, _, projection) in symbolic {
            flexibilities.push(BodyFlexibility {
                stiffness: Rc::new(s.factorize()?),
                projection,
            });
        }
        Ok(Self {
            offsets,
            ndof,
            flexibilities,
            modes,
            springs: DVector::from_vec(springs),
        })
    }

    /// Whether some body needed the regularisation.
    pub fn any_suspended(&self) -> bool {
        self.modes.iter().any(|m| m.ncols() > 0)
    }

    /// The free rigid-body modes of all bodies as global columns.
    pub fn global_modes(&self) -> DMatrix<f64> {
        let total: usize = self.modes.iter().map(|m| m.ncols()).sum();
        let mut R = DMatrix::zeros(self.ndof, total);
        let mut col = 0;
        for (i, m) in self.modes.iter().enumerate() {
            R.view_mut((self.offsets[i], col), (m.nrows(), m.ncols()))
                .copy_from(m);
            col += m.ncols();
        }
        R
    }

    /// Body `i`'s factorised (regularised) stiffness.
    pub fn stiffness(&self, i: usize) -> &FactorizedStiffness {
        &self.flexibilities[i].stiffness
    }

    /// `K u` of body `i` with its unregularised `K`, from the stored
    /// (regularised) one: `K_sd u - D u`, `D` the Eq. 4.20 diagonal. No
    /// second assembly of `K`.
    pub fn stiffness_times(&self, i: usize, u: &[f64]) -> Vec<f64> {
        let mut ku = self.stiffness(i).stiffness().mul_vec(u);
        if self.is_suspended(i) {
            let o = self.offsets[i];
            for (d, v) in ku.iter_mut().enumerate() {
                *v -= self.springs[o + d] * u[d];
            }
        }
        ku
    }

    /// Whether body `i` is suspended.
    pub fn is_suspended(&self, i: usize) -> bool {
        self.flexibilities[i].projection.is_some()
    }

    /// The spring forces `alpha_sd E A u_perp` of a displacement increment:
    /// of its elastic part only, since the free rigid-body motion `R c` is
    /// exact and loads no spring (`K R = 0`).
    pub fn spring_forces(&self, u: &DVector<f64>) -> DVector<f64> {
        let mut u_perp = u.clone();
        for (i, f) in self.flexibilities.iter().enumerate() {
            if let Some((R, DRW)) = &f.projection {
                let o = self.offsets[i];
                let n_b = R.nrows();
                let ub = u_perp.rows(o, n_b).clone_owned();
                let c = DRW.transpose() * &ub;
                u_perp.rows_mut(o, n_b).copy_from(&(ub - R * c));
            }
        }
        self.springs.component_mul(&u_perp)
    }
}

/// What [`spring_fixed_point`] ended with.
#[derive(Debug, Clone)]
pub struct FixedPoint<T> {
    /// The last pass's result.
    pub value: T,
    /// Passes run.
    pub passes: usize,
    /// Whether the increment met `rtol` within the allowed passes.
    pub converged: bool,
    /// The change of the increment between passes, relative to its size,
    /// pass by pass (empty after one pass).
    pub changes: Vec<f64>,
}

impl<T> FixedPoint<T> {
    /// Why it did not converge, and what to change: the changes shrinking
    /// by less than a factor 2 per pass is a slow contraction (`alpha_sd E`
    /// against a soft elastic mode of the body: a smaller `alpha_sd`
    /// contracts faster), changes that stop shrinking are the round-off of
    /// the regularised stiffness, which grows as `alpha_sd` shrinks (a
    /// larger `alpha_sd`, or a support, lowers it).
    pub fn diagnosis(&self, alpha_sd: f64) -> String {
        let c = &self.changes;
        let shown: Vec<String> = c.iter().map(|v| format!("{v:.1e}")).collect();
        let last = c.len();
        let stalled = last >= 3 && c[last - 1] >= 0.5 * c[last - 3];
        let rate = match last {
            0 | 1 => f64::NAN,
            _ => c[last - 1] / c[last - 2],
        };
        let what = if stalled && rate > 0.9 {
            format!(
                "the changes stall at {:.1e}: the round-off of Eq. 4.20's regularised \
                 stiffness, which grows as alpha_sd shrinks; take a larger alpha_sd (now \
                 {alpha_sd:e}) or give the body a support that holds its rigid motion",
                c[last - 1]
            )
        } else {
            format!(
                "the changes shrink by {rate:.2} per pass: a slow contraction, alpha_sd E \
                 against a soft elastic mode of the body (a slender one bends easily); take \
                 a smaller alpha_sd (now {alpha_sd:e}), more passes, or give the body a support"
            )
        };
        format!("changes per pass {}; {what}", shown.join(", "))
    }
}

/// The alpha_sd fixed point of `K u = F + C tau`: `pass(extra)` solves the
/// step with the extra load `extra` and returns its result and displacement
/// increment; `springs(u)` gives the spring forces of an increment, added to
/// the next pass. Stops when the increment changes by at most `rtol`
/// relative to its size, or its last [`SD_ROUND_OFF_PASSES`] changes stayed
/// below [`SD_ROUND_OFF_RTOL`] (settled at round-off), or after
/// `max_passes`. With `suspended == false` one pass is exact.
pub fn spring_fixed_point<T>(
    suspended: bool,
    max_passes: usize,
    rtol: f64,
    n: usize,
    mut pass: impl FnMut(&DVector<f64>) -> Result<(T, DVector<f64>), Error>,
    springs: impl Fn(&DVector<f64>) -> DVector<f64>,
) -> Result<FixedPoint<T>, Error> {
    let mut extra = DVector::<f64>::zeros(n);
    let mut last_u: Option<DVector<f64>> = None;
    let mut passes = 0;
    let mut changes = Vec::new();
    loop {
        passes += 1;
        let (value, u) = pass(&extra)?;
        if !suspended {
            return Ok(FixedPoint {
                value,
                passes,
                converged: true,
                changes,
            });
        }
        let size = u.amax().max(f64::MIN_POSITIVE);
        let mut done = false;
        if let Some(lu) = &last_u {
            let change = (&u - lu).amax();
            changes.push(change / size);
            let settled = changes.len() >= SD_ROUND_OFF_PASSES
                && changes[changes.len() - SD_ROUND_OFF_PASSES..]
                    .iter()
                    .all(|&c| c <= SD_ROUND_OFF_RTOL);
            done = change <= rtol * size || settled;
        }
        if done || passes >= max_passes {
            return Ok(FixedPoint {
                value,
                passes,
                converged: done,
                changes,
            });
        }
        extra = springs(&u);
        last_u = Some(u);
    }
}

/// An LCP that fails with a suspended body often means that nothing holds
/// it (pulled away from its only contact, or slid off it): name each such
/// body with the net load its contacts must balance.
pub(crate) fn with_free_body_hint(
    e: Error,
    built: &[BuiltBody],
    bodies: &FactorisedBodies,
    step_loads: &[Vec<f64>],
) -> Error {
    let Error::Step {
        step,
        source: source @ crate::error::ContactError::LcpFailed { .. },
    } = e
    else {
        return e;
    };
    let mut hints = Vec::new();
    for (i, b) in built.iter().enumerate() {
        if !bodies.is_suspended(i) {
            continue;
        }
        let nodes = &b.model.nodes;
        let n = nodes.len() as f64;
        let c = nodes
            .iter()
            .fold([0.0, 0.0], |a, p| [a[0] + p[0] / n, a[1] + p[1] / n]);
        let (mut fx, mut fy, mut m, mut total) = (0.0, 0.0, 0.0, 0.0);
        for (j, p) in nodes.iter().enumerate() {
            let (gx, gy) = (step_loads[i][2 * j], step_loads[i][2 * j + 1]);
            fx += gx;
            fy += gy;
            m += (p[0] - c[0]) * gy - (p[1] - c[1]) * gx;
            total += gx.abs() + gy.abs();
        }
        // Balanced (or no) load: nothing pulls it anywhere.
        if fx.hypot(fy) <= 1e-12 * total && total > 0.0 || total == 0.0 {
            continue;
        }
        hints.push(format!(
            "body '{}' has no support that fixes it and carries a net load ({fx:.4e}, {fy:.4e}) \
             with moment {m:.4e} about its centroid, which only its contacts can balance: if \
             that load pulls it away from them or slides it beyond their friction, nothing \
             holds it (add a support, or a contact on the side the load points to)",
            b.model.name
        ));
    }
    if hints.is_empty() {
        return Error::Step { step, source };
    }
    Error::numerical(format!("step {step}: {source}; {}", hints.join("; ")))
}

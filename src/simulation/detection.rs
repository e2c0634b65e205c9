//! Contact detection on the configuration a step reaches: the pairs of
//! every interface are found again with the rigid bodies where the step
//! moves them, and where a slave point outside the pairs in use has come
//! into contact (its gap from the displacements is negative). When the set
//! of pairs or their projections change, the step is solved again from its
//! start with the new pairs (each pair's history carried over by its slave
//! node), until they are stable: as an FE code searches contact again
//! within an increment.
//!
//! Small strain stays. A rigid master (moved, rotated or force-controlled)
//! may slide by any distance: the slave is paired where the displacements
//! put it (`pairs::build_pairs_on`). Against a deformable master it is so
//! only with `sliding = "finite"`; otherwise it is paired in its reference
//! geometry and may slide little (`verify::SMALL_SLIDING_RTOL`). `max_gap`
//! is the initial search radius: a pair
//! beyond it comes in when it closes, never is a closing pair left out.

use std::collections::{BTreeSet, HashMap};

use nalgebra::DVector;

use crate::contact::law::PairState;
use crate::contact::pairs::{dot_sparse, ContactPair};
use crate::contact::PairResult;
use crate::geometry::{Domain, Point};
use crate::scene::{Problem, RigidMove};
use crate::simulation::pairing::PairMap;

/// A step whose pairs are still changing after this many solves fails.
pub const MAX_DETECTION_PASSES: usize = 12;
/// Two pairings are the same when their rows agree to this (relative to
/// the largest coefficient) and their gaps to this times the length scale.
const SAME_RTOL: f64 = 1e-12;

/// Whether the run needs detection: an interface with a search radius
/// (`max_gap`) or finite sliding, a rigid body that moves or turns, or a
/// force-controlled one.
/// Otherwise the pairs, built once
/// on the reference geometry, are those of every configuration.
pub fn needed(problem: &Problem, steps: &[(f64, Vec<RigidMove>)]) -> bool {
    problem
        .interfaces
        .iter()
        .any(|i| i.max_gap.is_some() || i.finite_sliding)
        || problem.rigids.iter().any(|r| !r.free.is_empty())
        || steps.iter().any(|s| {
            s.1.iter()
                .any(|m| m.displacement != [0.0, 0.0] || m.rotation != 0.0)
        })
}

/// The rigid bodies' domains translated by `shift` (one per rigid body:
/// `SceneOutlines::detection_shift`).
pub fn moved(domains: &[Domain], shift: &[Point]) -> Vec<Domain> {
    domains
        .iter()
        .zip(shift)
        .map(|(d, s)| d.translated(*s))
        .collect()
}

/// Per interface, the slave nodes of the pairs in use plus those of the
/// candidates that penetrate with the displacements `u` (their gaps from
/// the candidates' own rows, built with the masters translated to where
/// the step left them, plus `turned`, per candidate, the normal gap of the
/// rigid bodies' rotations so far).
pub fn in_contact(
    current: &[Vec<ContactPair>],
    (candidates, turned): (&[Vec<ContactPair>], &[[f64; 2]]),
    u: &DVector<f64>,
) -> Vec<BTreeSet<u32>> {
    let mut g = 0;
    current
        .iter()
        .zip(candidates)
        .map(|(cur, cand)| {
            let mut taken: BTreeSet<u32> = cur.iter().map(|p| p.slave_node).collect();
            for c in cand {
                let rotated = turned.get(g).map_or(0.0, |t| t[0]);
                g += 1;
                if c.rows.gap0 + rotated + dot_sparse(&c.rows.normal, u) < 0.0 {
                    taken.insert(c.slave_node);
                }
            }
            taken
        })
        .collect()
}

/// Whether `next` pairs the same slave nodes as `current`, with the same
/// rows and the same gaps once `current`'s rigid shifts (`rigid_total`, per
/// global pair) are added: then the pairing in use is that of the
/// configuration reached, and the step stands.
pub fn same_pairing(
    current: &[Vec<ContactPair>],
    rigid_total: &[[f64; 2]],
    next: &[Vec<ContactPair>],
    length: f64,
) -> bool {
    let same_row = |a: &[(usize, f64)], b: &[(usize, f64)]| row_change(a, b) <= SAME_RTOL;
    let mut g = 0;
    for (cur, nxt) in current.iter().zip(next) {
        if cur.len() != nxt.len() {
            return false;
        }
        for (c, n) in cur.iter().zip(nxt) {
            let shift = rigid_total.get(g).map_or(0.0, |s| s[0]);
            g += 1;
            if c.slave_node != n.slave_node
                || (c.rows.gap0 + shift - n.rows.gap0).abs() > SAME_RTOL * length
                || !same_row(&c.rows.normal, &n.rows.normal)
                || !same_row(&c.rows.tangential, &n.rows.tangential)
            {
                return false;
            }
        }
    }
    true
}

/// A pairing that still changes after the last detection pass is taken
/// when it changes by less than this: its slave nodes the same, and its
/// rows (relative to their largest coefficient) and gaps (relative to the
/// length scale) within it of the pairing the pass solved with. A
/// deformable master's rows move with the displacements (finite sliding),
/// and the passes converge on them linearly (a tenth per pass on a block
/// overhanging its foundation's end: 5.4e-12 at the 12th pass) or stall at
/// the round-off of a suspended body's solves (4.4e-12 for a half-disk
/// pressed by a pressure): both were refused (a review, 2026-12-25).
pub const SETTLED_RTOL: f64 = 1e-9;

/// A pass whose pairing changed by less than this fraction of the change
/// of the pass before no longer converges ([`stalled`]).
const STALL_FRACTION: f64 = 0.5;

/// Whether the passes have stalled at round-off: the pairing's change
/// (`change`, from [`pairing_change`]; `None` when its slave nodes
/// changed) is within [`SETTLED_RTOL`] and no smaller than
/// [`STALL_FRACTION`] of the previous pass's (`last`). Then more passes
/// only repeat the round-off of the solves: the 2,001-pair strips under
/// finite sliding (`benches/two-blocks-friction-2001.toml`) converged by
/// a factor of about 500 a pass to round-off (about 1e-12) by the fifth
/// or sixth pass and then wandered there until the twelfth (116 s); now
/// they stop at the seventh (81 s). A pairing converging linearly (a tenth
/// a pass) goes on until it stands or the passes run out.
pub fn stalled(change: Option<f64>, last: Option<f64>) -> bool {
    match (change, last) {
        (Some(c), Some(l)) => c <= SETTLED_RTOL && c >= STALL_FRACTION * l,
        _ => false,
    }
}

/// How the pairing `next` differs from `current` (with `current`'s rigid
/// shifts, as [`same_pairing`]): `None` when their slave nodes differ,
/// else the largest relative change of a row or a gap and where.
pub fn pairing_change(
    interfaces: &[&str],
    (current, rigid_total): (&[Vec<ContactPair>], &[[f64; 2]]),
    next: &[Vec<ContactPair>],
    length: f64,
) -> Result<(f64, String), String> {
    let mut worst = (0.0_f64, String::new());
    let mut g = 0;
    for ((cur, nxt), name) in current.iter().zip(next).zip(interfaces) {
        let nodes = |ps: &[ContactPair]| ps.iter().map(|p| p.slave_node).collect::<Vec<_>>();
        if nodes(cur) != nodes(nxt) {
            return Err(format!(
                "interface '{name}': its pairs' slave nodes change ({} pairs, then {})",
                cur.len(),
                nxt.len()
            ));
        }
        for (k, (c, n)) in cur.iter().zip(nxt).enumerate() {
            let shift = rigid_total.get(g).map_or(0.0, |s| s[0]);
            g += 1;
            let gap = (c.rows.gap0 + shift - n.rows.gap0).abs() / length;
            let rows = row_change(&c.rows.normal, &n.rows.normal)
                .max(row_change(&c.rows.tangential, &n.rows.tangential));
            let change = gap.max(rows);
            if change > worst.0 || (change.is_nan() && !worst.0.is_nan()) {
                worst = (
                    change,
                    format!(
                        "interface '{name}' pair {k}: its rows change by {rows:.1e} of their \
                         largest coefficient, its gap by {gap:.1e} of the length scale"
                    ),
                );
            }
        }
    }
    Ok(worst)
}

/// The largest difference of two rows (sorted by unknown, as
/// `pairs::compress` leaves them), an unknown missing from one counting as
/// 0 there, relative to their largest coefficient. An entry that comes in
/// or drops out with a coefficient near 0 is a small change, not a new
/// row: a deformable master's mortar shares move continuously over its
/// nodes under finite sliding, and the 2,001-pair strips
/// (`benches/two-blocks-friction-2001.toml`) were refused after 12 passes
/// for a row whose entries differed (read as an infinite change).
fn row_change(a: &[(usize, f64)], b: &[(usize, f64)]) -> f64 {
    let scale = a.iter().chain(b).fold(0.0_f64, |m, e| m.max(e.1.abs()));
    let (mut i, mut j, mut worst) = (0, 0, 0.0_f64);
    while i < a.len() || j < b.len() {
        let d = match (a.get(i), b.get(j)) {
            (Some(x), Some(y)) if x.0 == y.0 => {
                (i, j) = (i + 1, j + 1);
                x.1 - y.1
            }
            (Some(x), Some(y)) if x.0 < y.0 => {
                i += 1;
                x.1
            }
            (Some(x), None) => {
                i += 1;
                x.1
            }
            (_, Some(y)) => {
                j += 1;
                y.1
            }
            (None, None) => break,
        };
        if d.is_nan() {
            return f64::NAN;
        }
        worst = worst.max(d.abs());
    }
    if worst == 0.0 {
        0.0
    } else {
        worst / scale
    }
}

/// Per interface and slave node, the model index of its pair in the
/// pairing `current` (supported pairs have none): where a pair's history
/// is found in results over `current`'s model pairs.
pub fn model_index(
    current: &[Vec<ContactPair>],
    current_map: &PairMap,
) -> HashMap<(usize, u32), usize> {
    let mut index = HashMap::new();
    let mut g = 0;
    for (i, pairs) in current.iter().enumerate() {
        for p in pairs {
            if let Some(m) = current_map.model_of[g] {
                index.insert((i, p.slave_node), m);
            }
            g += 1;
        }
    }
    index
}

/// The results to start a step again from with new pairs: each model pair
/// of `next` takes the tractions, slip, state and bond of the pair on the
/// same interface and slave node at the step's start (`start`, the results
/// over the model pairs of the pairing the step started with, found
/// through its [`model_index`]: not those of an intermediate pass, whose
/// pairs `start` does not hold); its gap is its own `gap0 + G u` with the
/// displacements `u` at the step's start. A new pair starts unloaded.
/// Also each pair's gap as the step began, which decides whether it is
/// bonded (adhesion holds only where a pair was closed then): that of its
/// history, whose own gap is measured before the step's moves, and
/// infinite for a new pair (nothing touched there as the step began). The
/// carried gap itself is measured from the masters the step has already
/// moved, so a master pulled away would read as open from the start.
pub fn carried_over(
    (old, start): (&HashMap<(usize, u32), usize>, &[PairResult]),
    (next, next_map): (&[Vec<ContactPair>], &PairMap),
    u: &DVector<f64>,
) -> (Vec<PairResult>, Vec<f64>) {
    let mut out = Vec::new();
    let mut start_gaps = Vec::new();
    let mut g = 0;
    for (i, pairs) in next.iter().enumerate() {
        for p in pairs {
            if next_map.model_of[g].is_some() {
                let gap = p.rows.gap0 + dot_sparse(&p.rows.normal, u);
                let history = old.get(&(i, p.slave_node)).copied();
                start_gaps.push(history.map_or(f64::INFINITY, |m| start[m].gap));
                let r = match history {
                    Some(m) => PairResult { gap, ..start[m] },
                    None => PairResult {
                        pressure: 0.0,
                        shear: 0.0,
                        gap,
                        slip_increment: 0.0,
                        slip: 0.0,
                        state: if gap > 0.0 {
                            PairState::Open
                        } else if p.rows.law.has_tangential() {
                            PairState::Slip
                        } else {
                            PairState::Closed
                        },
                        debonded: false,
                    },
                };
                out.push(r);
            }
            g += 1;
        }
    }
    (out, start_gaps)
}

/// The extrapolation of [`PassExtrapolation`] is used only within
/// `-MAX_EXTRAPOLATION <= gamma <= 1`; outside, the passes take the
/// displacements as they are.
const MAX_EXTRAPOLATION: f64 = 20.0;

/// Nor for `|gamma|` below this: the guess would move by less than this
/// fraction of the last pass's change, not worth building a second pairing
/// in the pass (the 601-pair strips converge by 1/500 a pass, `gamma`
/// about -0.002, and building both pairings took their steps from 2.3-2.6
/// to 2.9-3.5 s).
const MIN_EXTRAPOLATION: f64 = 0.05;

/// The detection passes are a fixed point: the pairing built from the
/// displacements `g` is solved for `u = F(g)`, and the step stands when the
/// pairing of `u` is the one it was solved with. Each pass builds the next
/// pairing from `u`; where the passes converge linearly, by the factor
/// `rho` a pass, Anderson's extrapolation of depth 1 builds it from
/// `u - gamma (u - u_prev)`, `gamma = r . (r - r_prev) / |r - r_prev|^2`,
/// `r = u - g` (for a constant `rho`, `gamma = rho / (rho - 1)`: the limit
/// of the sequence). The acceptance does not change: the pairing of the
/// displacements reached, compared with the one solved with. It saves
/// three passes on a block overhanging its foundation (12 -> 9; outputs
/// within 9e-13); the moved punches, whose `gamma` is below
/// [`MIN_EXTRAPOLATION`], are solved as before. Two elastic
/// cylinders under finite sliding (`scenes/cattaneo-mindlin.toml` with
/// `sliding = "finite"`), whose passes converge by about a half a pass,
/// still fail after 12 (2.5e-6, 2.4e-5 without it).
#[derive(Debug, Default)]
pub struct PassExtrapolation {
    /// The displacements the pairing in use was built from (`None`: the
    /// step's first pairing).
    guess: Option<Vec<f64>>,
    /// The pass before: its guess and the displacements it reached.
    previous: Option<(Vec<f64>, Vec<f64>)>,
}

impl PassExtrapolation {
    /// After a pass reached `u` with the pairing built from the last guess:
    /// the displacements to build the next pairing from, `None` for `u`
    /// itself.
    pub fn next(&mut self, u: &[f64]) -> Option<Vec<f64>> {
        let out = match (&self.guess, &self.previous) {
            (Some(g), Some((g0, u0))) if g.len() == u.len() && u0.len() == u.len() => {
                let (mut num, mut den) = (0.0, 0.0);
                for i in 0..u.len() {
                    let r = u[i] - g[i];
                    let dr = r - (u0[i] - g0[i]);
                    num += r * dr;
                    den += dr * dr;
                }
                let gamma = num / den;
                let useful = gamma.abs() >= MIN_EXTRAPOLATION;
                (den > 0.0 && useful && (-MAX_EXTRAPOLATION..=1.0).contains(&gamma))
                    .then(|| u.iter().zip(u0).map(|(a, b)| a - gamma * (a - b)).collect())
            }
            _ => None,
        };
        self.previous = self.guess.take().map(|g| (g, u.to_vec()));
        self.guess = Some(out.clone().unwrap_or_else(|| u.to_vec()));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_compare_as_sparse_vectors() {
        let a = [(0, 1.0), (2, -0.5)];
        assert_eq!(row_change(&a, &a), 0.0);
        // An entry coming in near 0 is a small change, not a new row.
        let b = [(0, 1.0), (1, 1e-13), (2, -0.5)];
        assert!((row_change(&a, &b) - 1e-13).abs() < 1e-20);
        assert!((row_change(&b, &a) - 1e-13).abs() < 1e-20);
        // Different unknowns with their whole weight: a change of 1.
        let c = [(0, 1.0), (3, -0.5)];
        assert_eq!(row_change(&a, &c), 0.5);
        assert!(row_change(&a, &[(0, f64::NAN)]).is_nan());
    }

    #[test]
    fn a_linear_fixed_point_is_extrapolated_to_its_limit() {
        // F(g) = 1 + 0.5 (g - 1): u_k -> 1 by a half a pass from g = 0.
        let f = |g: &[f64]| g.iter().map(|x| 1.0 + 0.5 * (x - 1.0)).collect::<Vec<_>>();
        let mut ex = PassExtrapolation::default();
        let mut g = vec![0.0, 3.0];
        let mut guesses = Vec::new();
        for _ in 0..3 {
            let u = f(&g);
            g = ex.next(&u).unwrap_or(u);
            guesses.push(g.clone());
        }
        // Plain passes first (no history), then the limit itself.
        assert_eq!(guesses[0], vec![0.5, 2.0]);
        assert_eq!(guesses[1], vec![0.75, 1.5]);
        assert!(
            guesses[2].iter().all(|x| (x - 1.0).abs() < 1e-14),
            "{guesses:?}"
        );
    }

    #[test]
    fn passes_stall_only_within_the_settled_bar_and_without_progress() {
        assert!(stalled(Some(1e-12), Some(1.5e-12)));
        assert!(stalled(Some(1e-12), Some(2e-12)));
        // Still converging (a tenth a pass), or not yet settled.
        assert!(!stalled(Some(1e-11), Some(1e-10)));
        assert!(!stalled(Some(1e-8), Some(1e-8)));
        // The first pass, or slave nodes that change.
        assert!(!stalled(Some(1e-12), None));
        assert!(!stalled(None, Some(1e-12)));
    }
}

//! The resource guard: what a scene will need, estimated from the scene
//! alone before anything is built, compared with what the machine has, and
//! checked again once the factors' exact sizes are known ([`Guard`]).
//!
//! The early estimate, per body: the node count (exact for the generators,
//! the node lines of a node file), the support size (nodes within
//! `alpha_s d_c`, at least `MIN_SUPPORT`), the neighbours each node couples
//! to in `K` and, from them, the fill of the sparse Cholesky factor, which
//! dominates the memory of large bodies; plus the dense condensation of the
//! contact rows (the factor's trailing block on the unknowns they touch,
//! `S` and the LCP). The fill model is fitted to measured factors
//! (docs/resources.md): `nnz(L) per node = 60.5 n^0.38` up to
//! `ND_MIN_NODES` (AMD), `2822 (n / ND_MIN_NODES)^0.22` above (nested
//! dissection), at 113 coupled neighbours, scaled by `(coupled / 113)^0.85`.
//! A run whose early estimate exceeds the limit (the machine's available
//! memory unless `--max-memory` says otherwise) by more than
//! [`EARLY_TOLERANCE`] is refused with exit status 2 before anything is
//! built; the others are built, and the second check ([`Guard`]) refuses
//! with the same error, before the numeric factorisation allocates the
//! factor, a run whose refined estimate exceeds the limit.

use std::f64::consts::PI;

use serde::Serialize;

use super::linear_solver::{self, LinearMethod};
use crate::error::Error;
use crate::mechanics::FactorSize;
use crate::model::ND_MIN_NODES;
use crate::rpim::support::MIN_SUPPORT;
use crate::scene::Problem;

mod condensation;
use condensation::{condensation_bytes, contact_sizes, lcp_working_copies};

/// Most nodes in one body (node indices are `u32`, with two unknowns each
/// and room to spare), whatever the memory limit.
pub const MAX_NODES: u64 = 100_000_000;

/// Largest support (nodes) a scene may ask for: the RPIM moment matrix of a
/// support of `s` nodes costs `s^3` per integration point, and a support of
/// the whole body makes `K` dense. The paper's supports (Table 1,
/// `alpha_s = 1.5 .. 4`) hold 7 .. 50 nodes.
pub const MAX_SUPPORT: f64 = 400.0;

/// Bytes per stored entry of the Cholesky factor (its value; the
/// supernodal row indices are per supernode).
const BYTES_PER_FACTOR_ENTRY: f64 = 8.0;
/// Bytes per node of a built body (nodes, cells, shape functions, smoothed
/// strains), measured.
const BUILT_BYTES_PER_NODE: f64 = 5400.0;
/// Bytes per node of the factorisation besides the factor: `K` (value and
/// row index per entry, about 200 entries per node), its copy with the
/// fixed unknowns eliminated, the symbolic factorisation and the numeric
/// workspace, measured.
const FACTORISATION_BYTES_PER_NODE: f64 = 13000.0;
/// Of which freed once the factor is computed (the copy of `K`, the
/// numeric workspace), before the condensation allocates its dense blocks.
const FREED_BYTES_PER_NODE: f64 = 6500.0;
/// Bytes per node of the conjugate-gradient solve besides the
/// preconditioner's factor: `K` (value and row index per entry, about 200
/// entries per node, no reduced copy), the linear-triangle stiffness and its
/// factorisation's workspace, the iteration's vectors and the threads'
/// accumulators, measured (docs/elastic-bench.md).
const ITERATIVE_BYTES_PER_NODE: f64 = 5000.0;
/// A polar grid (an ungraded sector or quarter plate) against a
/// rectangle's: memory per node and fill, measured on the Hertz cylinder
/// at 3,317 and 13,033 nodes.
const POLAR_BYTES_PER_NODE: f64 = 1.25;
/// See [`POLAR_BYTES_PER_NODE`].
const POLAR_FILL: f64 = 1.12;
/// The executable and its libraries, and the allocator's own: the `lcrpim`
/// binary's jemalloc backs its arenas with transparent huge pages, which
/// adds about 24 MB whatever the run (`scenes/block-frictionless.toml`:
/// 18.4 MB peak with glibc's malloc, 42.3 MB with jemalloc; 552 and 563
/// MB on `benches/block-friction-large.toml`).
const BASE_BYTES: f64 = 34e6;

/// What the allocator's arenas add to the resident memory after the
/// refined estimate measures it (`VmRSS`): huge pages that the threads'
/// arenas touch later, 6 to 10 MB on the small bundled scenes
/// (docs/resources.md).
const ALLOCATOR_GROWTH_BYTES: f64 = 12e6;

/// What one body needs.
#[derive(Debug, Clone, Serialize)]
pub struct BodyEstimate {
    /// Body name.
    pub name: String,
    /// Nodes.
    pub nodes: u64,
    /// Nodes per support.
    pub support: f64,
    /// Stored entries of the Cholesky factor (of `K`, or of the
    /// preconditioner's linear-triangle stiffness with conjugate gradients).
    pub factor_entries: f64,
    /// Bytes.
    pub bytes: f64,
    /// The solver its `K u = f` takes ([`linear_solver::choose`]).
    pub linear_solver: LinearMethod,
}

/// What a scene needs.
#[derive(Debug, Clone, Serialize)]
pub struct Estimate {
    /// Per deformable body.
    pub bodies: Vec<BodyEstimate>,
    /// Contact LCP rows (1 per pair frictionless, 3 otherwise).
    pub contact_rows: u64,
    /// Traction components of the contact rows (rows of `G`).
    pub contact_components: f64,
    /// Unknowns the rows of `G` touch (the factor's trailing block).
    pub contact_touched: f64,
    /// The LCP method's working memory in `rows^2` matrices beside `M'`.
    pub lcp_working_copies: f64,
    /// Bytes of the whole run (bodies, condensation, executable).
    pub bytes: f64,
    /// The limit it was checked against (bytes).
    pub limit: f64,
    /// Where the limit comes from (`available memory`, `--max-memory`).
    pub limit_source: String,
}

/// Nodes within `alpha_s d_c` of a point on a regular grid (`d_c` = the
/// spacing), at least [`MIN_SUPPORT`], at most the body.
fn support_nodes(alpha_s: f64, nodes: f64) -> f64 {
    (PI * alpha_s * alpha_s).max(MIN_SUPPORT as f64).min(nodes)
}

/// Stored entries of the Cholesky factor of a body of `nodes` nodes whose
/// supports have radius `alpha_s d_c`: two nodes couple when their supports
/// meet at a point of a cell, within about `(2 alpha_s + 1) d_c`.
///
/// Per node, fitted to the factors of the block and the elastic square
/// (docs/resources.md): `60.5 n^0.38` up to [`ND_MIN_NODES`] nodes (AMD,
/// or AMD with the contact nodes last, which leaves about the same fill),
/// `2822 (n / ND_MIN_NODES)^0.22` above (the nested dissection), at 113
/// coupled neighbours, scaled by `(coupled / 113)^0.85`.
fn factor_entries(alpha_s: f64, nodes: f64) -> f64 {
    let coupled = (PI * (2.0 * alpha_s + 1.0).powi(2)).min(nodes);
    let nd = ND_MIN_NODES as f64;
    let at_113 = if nodes <= nd {
        60.5 * nodes.powf(0.38)
    } else {
        2822.0 * (nodes / nd).powf(0.22)
    };
    let per_node = at_113 * (coupled / 113.0).powf(0.85);
    let dofs = 2.0 * nodes;
    (per_node * nodes).min(dofs * (dofs + 1.0) / 2.0)
}

/// Stored entries of the Cholesky factor of the linear-triangle stiffness
/// of `nodes` nodes (the conjugate gradients' preconditioner, about 7
/// neighbours per node), fitted to the elastic square's factors
/// (docs/elastic-bench.md): `nnz(L) per node = 22 n^0.21`.
fn linear_triangle_factor_entries(nodes: f64) -> f64 {
    22.0 * nodes.powf(0.21) * nodes
}

/// The estimate of `problem`; `limit` bytes (none: the machine's
/// available memory).
pub fn estimate(problem: &Problem, limit: Option<f64>) -> Result<Estimate, Error> {
    let mut bodies = Vec::new();
    let mut bytes = BASE_BYTES;
    // Freed by the last factorisation before the condensation allocates.
    let mut freed: f64 = 0.0;
    let (limit, limit_source) = match limit {
        Some(l) => (l, "--max-memory".to_string()),
        None => match available_memory() {
            Some(l) => (l, "the memory available on this machine".to_string()),
            None => (
                8e9,
                "a default of 8 GB (available memory unknown)".to_string(),
            ),
        },
    };
    for (i, b) in problem.bodies.iter().enumerate() {
        let nf = b.nodes as f64;
        let alpha_s = b.settings.rpim.alpha_s;
        let (fill, per_node) = if b.polar {
            (POLAR_FILL, POLAR_BYTES_PER_NODE)
        } else {
            (1.0, 1.0)
        };
        let factor = (fill * factor_entries(alpha_s, nf)).min(nf * (2.0 * nf + 1.0));
        let direct = BYTES_PER_FACTOR_ENTRY * factor
            + per_node * (BUILT_BYTES_PER_NODE + FACTORISATION_BYTES_PER_NODE) * nf;
        let p1_factor = linear_triangle_factor_entries(nf);
        let iterative = BYTES_PER_FACTOR_ENTRY * p1_factor
            + per_node * (BUILT_BYTES_PER_NODE + ITERATIVE_BYTES_PER_NODE) * nf;
        let method = linear_solver::choose(
            problem,
            i,
            BASE_BYTES + direct,
            BASE_BYTES + iterative,
            limit,
        )?;
        let (factor, body_bytes) = match method {
            LinearMethod::Direct => {
                freed += per_node * FREED_BYTES_PER_NODE * nf;
                (factor, direct)
            }
            LinearMethod::Iterative => (p1_factor, iterative),
        };
        bytes += body_bytes;
        bodies.push(BodyEstimate {
            name: b.name.clone(),
            nodes: b.nodes,
            support: support_nodes(alpha_s, nf),
            factor_entries: factor,
            bytes: body_bytes,
            linear_solver: method,
        });
    }
    let sizes = contact_sizes(problem);
    let rows = sizes.iter().map(|s| s.rows).sum();
    let components: f64 = sizes.iter().map(|s| s.components).sum();
    let touched: f64 = sizes.iter().map(|s| s.touched).sum();
    // The condensation's blocks reuse what the factorisations freed.
    let working = lcp_working_copies(problem);
    bytes += (condensation_bytes(&[touched], components, (rows as f64, working)) - freed).max(0.0);
    Ok(Estimate {
        bodies,
        contact_rows: rows,
        lcp_working_copies: working,
        contact_components: components,
        contact_touched: touched,
        bytes,
        limit,
        limit_source,
    })
}

/// How far the early estimate may exceed the limit before the run is
/// refused without building it: the early estimate is 0.95 to 1.4 of the
/// measured peak (docs/resources.md), so a run it puts up to 25 % over the
/// limit may still fit; it is built and the second check ([`Guard`]), which
/// is within a few per cent, decides before the factor is allocated. The
/// bodies built by then hold about a third of the peak.
pub const EARLY_TOLERANCE: f64 = 1.25;

/// [`EARLY_TOLERANCE`] for a run with a body solved by conjugate gradients,
/// whose early estimate is closer: 0.93 of the peak at 10^5 nodes and 1.13
/// at 10^6 (docs/elastic-bench.md#conjugate-gradients), so that a run put
/// 10 % over the limit may still fit, and one 20 % over (a square of
/// 2 * 10^6 nodes on a machine of 24 GB) is refused before it is built.
pub const ITERATIVE_EARLY_TOLERANCE: f64 = 1.1;

/// Estimates `problem` and refuses it (exit status 2) when a support would
/// exceed [`MAX_SUPPORT`] nodes or the early memory estimate the limit by
/// more than [`EARLY_TOLERANCE`] ([`ITERATIVE_EARLY_TOLERANCE`] with
/// conjugate gradients).
pub fn check(problem: &Problem, limit: Option<f64>) -> Result<Estimate, Error> {
    let e = estimate(problem, limit)?;
    for (i, b) in e.bodies.iter().enumerate() {
        if b.nodes > MAX_NODES {
            return Err(Error::scene(
                format!("body[{i}].geometry"),
                format!(
                    "about {} nodes in body '{}'; at most {MAX_NODES} per body",
                    b.nodes, b.name
                ),
            ));
        }
        if b.support > MAX_SUPPORT {
            return Err(Error::scene(
                &problem.bodies[i].alpha_s_field,
                format!(
                    "supports of about {:.0} nodes in body '{}' ({} nodes): the RPIM moment \
                     matrix costs s^3 per point and K becomes dense; at most {MAX_SUPPORT} nodes \
                     per support (the paper's alpha_s = 1.5 .. 4 gives 7 .. 50)",
                    b.support, b.name, b.nodes
                ),
            ));
        }
    }
    let iterative = e
        .bodies
        .iter()
        .any(|b| b.linear_solver == LinearMethod::Iterative);
    let tolerance = if iterative {
        ITERATIVE_EARLY_TOLERANCE
    } else {
        EARLY_TOLERANCE
    };
    if e.bytes > e.limit * tolerance {
        let (i, largest) = e
            .bodies
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.bytes.total_cmp(&b.1.bytes))
            .expect("a validated scene has a body");
        return Err(refusal(
            &e,
            e.bytes,
            e.contact_rows,
            i,
            &match largest.linear_solver {
                LinearMethod::Iterative => format!(
                    "conjugate gradients with a preconditioner factor of about {:.2e} entries",
                    largest.factor_entries
                ),
                LinearMethod::Direct => {
                    let hint = if linear_solver::iterative_excluded(problem).is_none() {
                        " (analysis.linear_solver = \"iterative\" needs far less)"
                    } else {
                        ""
                    };
                    format!(
                        "a Cholesky factor of about {:.2e} entries{hint}",
                        largest.factor_entries
                    )
                }
            },
        ));
    }
    Ok(e)
}

/// The guard's refusal: the run needs about `bytes`, more than the limit;
/// `i` the body named, `factor` what is said of its factor.
fn refusal(e: &Estimate, bytes: f64, rows: u64, i: usize, factor: &str) -> Error {
    let b = &e.bodies[i];
    Error::scene(
        format!("body[{i}].geometry"),
        format!(
            "the run needs about {} (body '{}': {} nodes, {factor}; {rows} contact rows) but \
             the limit is {} ({}); use fewer nodes or raise the limit with --max-memory",
            human_bytes(bytes),
            b.name,
            b.nodes,
            human_bytes(e.limit),
            e.limit_source
        ),
    )
}

/// Headroom of the second check over what it counts: the numeric
/// factorisation's transients beyond its workspace, the allocator's slack
/// and the steps' vectors (up to 6 % of the peak in `VmRSS` traces of the
/// blocks and bundled scenes of docs/resources.md).
pub const REFINED_MARGIN: f64 = 1.03;

/// The guard's second check, once the bodies are built and the symbolic
/// Cholesky factorisations of all of them have given the factors' exact
/// sizes, before the numeric factorisations allocate them: the memory the
/// process holds now (`VmRSS`: the bodies and their `K`), plus the factors
/// (8 bytes per entry), plus the larger of one numeric factorisation's
/// transients (its copy of `K` and its workspace) and the condensation's
/// dense blocks with the trailing blocks' exact sizes and the candidate
/// pairs' rows, times [`REFINED_MARGIN`]. A run whose refined estimate
/// exceeds the limit is refused there with the same error as the early
/// check, which then names the factor's exact size.
#[derive(Debug, Clone)]
pub struct Guard {
    early: Estimate,
    /// Per body: the unknowns of its factor's trailing block (the contact
    /// nodes' ones, ordered last); none: the early estimate's.
    trailing: Option<Vec<f64>>,
    /// The candidate pairs' LCP rows and traction components; none: the
    /// early estimate's.
    sizes: Option<(f64, f64)>,
    refined: Option<f64>,
}

impl Guard {
    /// The second check of a run whose early estimate `early` passed.
    pub fn new(early: &Estimate) -> Self {
        Self {
            early: early.clone(),
            trailing: None,
            sizes: None,
            refined: None,
        }
    }

    /// The early estimate (before the bodies were built).
    pub fn early(&self) -> &Estimate {
        &self.early
    }

    /// The estimate of the peak: the last refined one, else the early one.
    pub fn bytes(&self) -> f64 {
        self.refined.unwrap_or(self.early.bytes)
    }

    /// Records the contact's exact sizes once its candidate pairs are
    /// built: `rows` LCP rows and `components` traction components (rows
    /// of `G`), at most the condensation's (`max_gap` may drop pairs).
    pub fn contact_sizes(&mut self, rows: usize, components: usize) {
        self.sizes = Some((rows as f64, components as f64));
    }

    /// Records the unknowns of each body's trailing block (`dofs[i]`, 0 for
    /// a body without contact): the condensation's dense blocks.
    pub fn trailing_blocks(&mut self, dofs: &[usize]) {
        self.trailing = Some(dofs.iter().map(|&d| d as f64).collect());
    }

    /// The second check before the numeric factorisations of the bodies
    /// `factors` (index, size from its symbolic factorisation), in turn,
    /// their factors kept: refuses (exit status 2) when the refined estimate
    /// exceeds the limit. Called again for later bodies (the elastic runs,
    /// which drop each body's factor before the next), it keeps the largest
    /// estimate.
    pub fn before_numeric(&mut self, factors: &[(usize, FactorSize)]) -> Result<(), Error> {
        let kept: f64 = factors.iter().map(|(_, s)| 8.0 * s.entries as f64).sum();
        // One numeric factorisation at a time: the copy of `K` it
        // factorises and its workspace, freed when it is done.
        let transient = factors
            .iter()
            .map(|(_, s)| (s.scratch_bytes + s.reduced_bytes) as f64)
            .fold(0.0, f64::max);
        let held = current_memory().unwrap_or_else(|| self.modelled_held(factors));
        let e = &self.early;
        let touched = match &self.trailing {
            Some(t) => t.clone(),
            None => vec![e.contact_touched],
        };
        let (rows, components) = self
            .sizes
            .unwrap_or((e.contact_rows as f64, e.contact_components));
        let condensation = condensation_bytes(&touched, components, (rows, e.lcp_working_copies));
        // The numeric factorisations' peak, or the condensation's after
        // them.
        let bytes =
            (held + kept + transient.max(condensation) + ALLOCATOR_GROWTH_BYTES) * REFINED_MARGIN;
        let bytes = bytes
            .max(peak_memory().unwrap_or(0.0))
            .max(self.refined.unwrap_or(0.0));
        self.refined = Some(bytes);
        if bytes > e.limit {
            let &(i, size) = factors
                .iter()
                .max_by_key(|(_, s)| s.entries)
                .expect("a check names a body");
            return Err(refusal(
                e,
                bytes,
                rows as u64,
                i,
                &format!(
                    "a Cholesky factor of {} entries (from its symbolic factorisation)",
                    size.entries
                ),
            ));
        }
        Ok(())
    }

    /// What the process holds before the numeric factorisations of
    /// `factors` where the system does not say (`VmRSS`): the bodies built
    /// and their `K`.
    fn modelled_held(&self, factors: &[(usize, FactorSize)]) -> f64 {
        let bodies = &self.early.bodies;
        let built: f64 = bodies
            .iter()
            .map(|b| BUILT_BYTES_PER_NODE * b.nodes as f64)
            .sum();
        // `K` about as large as its reduced copy.
        let stiffness: f64 = factors.iter().map(|(_, s)| s.reduced_bytes as f64).sum();
        BASE_BYTES + built + stiffness
    }

    /// The summary's memory report with the measured peak.
    pub fn report(&self) -> crate::simulation::summary::MemoryReport {
        crate::simulation::summary::MemoryReport {
            estimate_bytes: self.bytes(),
            initial_estimate_bytes: self.early.bytes,
            peak_bytes: peak_memory(),
            limit_bytes: self.early.limit,
        }
    }
}

/// The resident memory of this process now (`VmRSS`), in bytes.
pub fn current_memory() -> Option<f64> {
    status_kb("VmRSS:")
}

/// `MemAvailable` of `/proc/meminfo`, in bytes.
pub fn available_memory() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// The peak resident memory of this process so far (`VmHWM`), in bytes.
pub fn peak_memory() -> Option<f64> {
    status_kb("VmHWM:")
}

/// A `kB` line of `/proc/self/status`, in bytes.
fn status_kb(key: &str) -> Option<f64> {
    let text = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = text.lines().find(|l| l.starts_with(key))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// `1.2 GB`, `340 MB`.
pub fn human_bytes(b: f64) -> String {
    if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else {
        format!("{:.0} MB", b / 1e6)
    }
}

/// Parses `--max-memory`: a number of bytes with an optional `K`, `M`,
/// `G` or `T` suffix (powers of 1000), e.g. `32G`.
pub fn parse_bytes(s: &str) -> Result<f64, String> {
    let t = s.trim();
    let (num, mult) = match t.chars().last() {
        Some('K' | 'k') => (&t[..t.len() - 1], 1e3),
        Some('M' | 'm') => (&t[..t.len() - 1], 1e6),
        Some('G' | 'g') => (&t[..t.len() - 1], 1e9),
        Some('T' | 't') => (&t[..t.len() - 1], 1e12),
        _ => (t, 1.0),
    };
    match num.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v * mult),
        _ => Err(format!(
            "expected a positive size such as 8G or 500M, got '{s}'"
        )),
    }
}

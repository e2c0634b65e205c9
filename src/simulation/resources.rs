//! The resource guard: what a scene will need, estimated from the scene
//! alone before anything is built, compared with what the machine has.
//!
//! Per body: the node count (exact for the generators, the node lines of a
//! node file), the support size (nodes within `alpha_s d_c`, at least
//! `MIN_SUPPORT`), the neighbours each node couples to in `K` and, from
//! them, the fill of the sparse Cholesky factor, which dominates the memory
//! of large bodies; plus the dense condensation of the contact rows (the
//! factor's trailing block on the unknowns they touch, `S` and the LCP).
//! The fill model is fitted to measured factors (docs/resources.md,
//! `cargo bench --bench elastic_stages`): `nnz(L) per node = 74 n^0.323`
//! at 113 coupled neighbours, scaled by `(coupled / 113)^0.85`. A run whose
//! estimate exceeds the limit (the machine's available memory unless
//! `--max-memory` says otherwise) is refused with exit status 2 before
//! anything is allocated.

use std::f64::consts::PI;

use serde::Serialize;

use crate::error::Error;
use crate::rpim::support::MIN_SUPPORT;
use crate::scene::Problem;

/// Most nodes in one body (node indices are `u32`, with two unknowns each
/// and room to spare), whatever the memory limit.
pub const MAX_NODES: u64 = 100_000_000;

/// Largest support (nodes) a scene may ask for: the RPIM moment matrix of a
/// support of `s` nodes costs `s^3` per integration point, and a support of
/// the whole body makes `K` dense. The paper's supports (Table 1,
/// `alpha_s = 1.5 .. 4`) hold 7 .. 50 nodes.
pub const MAX_SUPPORT: f64 = 400.0;

/// Bytes per stored entry of the Cholesky factor (value, index, supernodal
/// workspace), fitted with [`BYTES_PER_NODE`] to the measured peaks.
const BYTES_PER_FACTOR_ENTRY: f64 = 16.0;
/// Bytes per node besides the factor (cells, shape functions, `K`).
const BYTES_PER_NODE: f64 = 6000.0;
/// The executable and its libraries.
const BASE_BYTES: f64 = 16e6;

/// What one body needs.
#[derive(Debug, Clone, Serialize)]
pub struct BodyEstimate {
    /// Body name.
    pub name: String,
    /// Nodes.
    pub nodes: u64,
    /// Nodes per support.
    pub support: f64,
    /// Stored entries of the Cholesky factor.
    pub factor_entries: f64,
    /// Bytes.
    pub bytes: f64,
}

/// What a scene needs.
#[derive(Debug, Clone, Serialize)]
pub struct Estimate {
    /// Per deformable body.
    pub bodies: Vec<BodyEstimate>,
    /// Contact LCP rows (1 per pair frictionless, 3 otherwise).
    pub contact_rows: u64,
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
fn factor_entries(alpha_s: f64, nodes: f64) -> f64 {
    let coupled = (PI * (2.0 * alpha_s + 1.0).powi(2)).min(nodes);
    let per_node = 74.0 * nodes.powf(0.323) * (coupled / 113.0).powf(0.85);
    let dofs = 2.0 * nodes;
    (per_node * nodes).min(dofs * (dofs + 1.0) / 2.0)
}

/// The sizes of one interface's condensation: its LCP rows per pair are
/// the nodes of its slave edge (a rectangle's edge, a sector's arc, a
/// hole; `4 sqrt(n)` otherwise), 3 rows each with friction or tangential
/// adhesion, 1 otherwise.
#[derive(Debug, Clone, Copy)]
struct ContactSize {
    /// LCP rows.
    rows: u64,
    /// Traction components (rows of `G`).
    components: f64,
    /// Unknowns the rows of `G` touch (the trailing block of the factor):
    /// the slave nodes' two, and with a deformable master its support
    /// nodes along the edge, a band about `alpha_s + 1` nodes deep.
    touched: f64,
}

fn contact_sizes(problem: &Problem) -> Vec<ContactSize> {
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
/// (`FactorizedStiffness::condensed_flexibility`): the dense block on the
/// touched unknowns `c` (`c^2`) and `L_cc^-1 G_c^T` (`c x components`),
/// then the dense matrices of the components (`S`, its factor and
/// inverse, the independence test, the rigid-mode removal: about 8 of
/// them) and of the LCP rows (`M`, the law blocks, the solver's copies:
/// about 6).
fn condensation_bytes(sizes: &[ContactSize]) -> f64 {
    let c: f64 = sizes.iter().map(|s| s.touched).sum();
    let nc: f64 = sizes.iter().map(|s| s.components).sum();
    let rows: f64 = sizes.iter().map(|s| s.rows as f64).sum();
    8.0 * (c * c + c * nc + 8.0 * nc * nc + 6.0 * rows * rows)
}

/// The estimate of `problem`; `limit` bytes (none: the machine's
/// available memory).
pub fn estimate(problem: &Problem, limit: Option<f64>) -> Result<Estimate, Error> {
    let mut bodies = Vec::new();
    let mut bytes = BASE_BYTES;
    for b in &problem.bodies {
        let nf = b.nodes as f64;
        let alpha_s = b.settings.rpim.alpha_s;
        let factor = factor_entries(alpha_s, nf);
        let body_bytes = BYTES_PER_FACTOR_ENTRY * factor + BYTES_PER_NODE * nf;
        bytes += body_bytes;
        bodies.push(BodyEstimate {
            name: b.name.clone(),
            nodes: b.nodes,
            support: support_nodes(alpha_s, nf),
            factor_entries: factor,
            bytes: body_bytes,
        });
    }
    let sizes = contact_sizes(problem);
    let rows = sizes.iter().map(|s| s.rows).sum();
    bytes += condensation_bytes(&sizes);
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
    Ok(Estimate {
        bodies,
        contact_rows: rows,
        bytes,
        limit,
        limit_source,
    })
}

/// Estimates `problem` and refuses it (exit status 2) when a support would
/// exceed [`MAX_SUPPORT`] nodes or the memory the limit.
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
    if e.bytes > e.limit {
        let (i, largest) = e
            .bodies
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.bytes.total_cmp(&b.1.bytes))
            .expect("a validated scene has a body");
        return Err(Error::scene(
            format!("body[{i}].geometry"),
            format!(
                "the run needs about {} (body '{}': {} nodes, a Cholesky factor of about \
                 {:.2e} entries; {} contact rows) but the limit is {} ({}); use fewer \
                 nodes or raise the limit with --max-memory",
                human_bytes(e.bytes),
                largest.name,
                largest.nodes,
                largest.factor_entries,
                e.contact_rows,
                human_bytes(e.limit),
                e.limit_source
            ),
        ));
    }
    Ok(e)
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
    let text = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = text.lines().find(|l| l.starts_with("VmHWM:"))?;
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

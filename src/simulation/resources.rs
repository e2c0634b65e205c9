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
use std::io::Read;
use std::path::Path;

use serde::Serialize;

use crate::error::Error;
use crate::geometry::nodes;
use crate::rpim::support::MIN_SUPPORT;
use crate::scene::schema::GeometrySpec;
use crate::scene::{open_regular_file, rectangle_base, refinement, Scene, MAX_NODE_FILE_BYTES};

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

/// Nodes of a generated geometry, or of a node file relative to `base`.
fn node_count(field: &str, geometry: &GeometrySpec, base: &Path) -> Result<u64, Error> {
    let n = match geometry {
        GeometrySpec::Rectangle { .. } => {
            let (cols, rows) = rectangle_grid(geometry).unwrap_or((0, 0));
            (cols as u64).saturating_mul(rows as u64)
        }
        GeometrySpec::PlateWithHole {
            nx, ny, hole_nodes, ..
        } => (*nx as u64)
            .saturating_mul(*ny as u64)
            .saturating_add(*hole_nodes as u64),
        GeometrySpec::QuarterPlateWithHole {
            arc_nodes,
            radial_nodes,
            ..
        } => (*arc_nodes as u64).saturating_mul(*radial_nodes as u64),
        GeometrySpec::Sector {
            centre,
            radius,
            theta0,
            theta1,
            rings,
            arc_nodes,
            refine,
        } => match refine {
            None => sector_nodes(*theta1 - *theta0 >= 360.0 - 1e-9, *rings, *arc_nodes),
            Some(z) => refinement(z)
                .sector_node_estimate(
                    *centre,
                    *radius,
                    theta0.to_radians(),
                    (theta1 - theta0).to_radians(),
                    radius / *rings as f64,
                )
                .min(u64::MAX as f64) as u64,
        },
        GeometrySpec::Polygon { nodes_file, .. } => {
            node_lines(&format!("{field}.nodes_file"), &base.join(nodes_file))?
        }
    };
    Ok(n)
}

/// Nodes of `nodes::sector`, counted ring by ring; an upper bound when
/// the rings are too many to count one by one (each ring has at most half
/// the outer ring's segments on average plus the minimum and one).
fn sector_nodes(full: bool, rings: usize, arc_nodes: usize) -> u64 {
    if rings > 10_000_000 {
        let bound = rings as f64 * (arc_nodes as f64 / 2.0 + 5.0);
        return bound.min(u64::MAX as f64) as u64;
    }
    nodes::sector_node_count(full, rings, arc_nodes)
}

/// The nodes of a node file as [`crate::geometry::nodes::parse_nodes`]
/// reads them: the lines with something before a `#` (comment and blank
/// lines are not nodes). Refused when it is not a regular file, is larger
/// than [`MAX_NODE_FILE_BYTES`] or holds a NUL byte (a binary file, found in
/// its first block of bytes, not after reading it all).
fn node_lines(field: &str, path: &Path) -> Result<u64, Error> {
    let file = open_regular_file(field, path, MAX_NODE_FILE_BYTES)?;
    let mut counter = NodeLineCounter::default();
    let mut buf = vec![0u8; 1 << 16];
    let mut reader = std::io::BufReader::new(file);
    loop {
        let k = reader.read(&mut buf).map_err(|e| Error::io(path, e))?;
        if k == 0 {
            break;
        }
        counter.feed(&buf[..k]).map_err(|at| {
            Error::scene(
                field,
                format!(
                    "{}: a NUL byte at byte {at}: not a text file of 'x y' lines",
                    path.display()
                ),
            )
        })?;
    }
    Ok(counter.finish())
}

/// Counts the node lines of a node file fed in blocks of bytes.
#[derive(Debug, Default)]
struct NodeLineCounter {
    nodes: u64,
    /// Bytes fed so far.
    offset: u64,
    /// The current line is past a `#`.
    in_comment: bool,
    /// The current line has a character other than white space before any
    /// `#`.
    has_content: bool,
}

impl NodeLineCounter {
    /// Feeds the next bytes; `Err(offset)` at a NUL byte.
    fn feed(&mut self, bytes: &[u8]) -> Result<(), u64> {
        for (i, &b) in bytes.iter().enumerate() {
            match b {
                0 => return Err(self.offset + i as u64),
                b'\n' => {
                    self.nodes += u64::from(self.has_content);
                    self.in_comment = false;
                    self.has_content = false;
                }
                _ if self.in_comment => {}
                b'#' => self.in_comment = true,
                _ if b.is_ascii_whitespace() => {}
                _ => self.has_content = true,
            }
        }
        self.offset += bytes.len() as u64;
        Ok(())
    }

    /// The node lines, the last one included.
    fn finish(&self) -> u64 {
        self.nodes + u64::from(self.has_content)
    }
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

/// The columns and rows of a rectangle's grid (validated: `nx, ny >= 2`),
/// graded as [`crate::geometry::grading::graded_rectangle`] places them;
/// `None` for other geometries.
fn rectangle_grid(geometry: &GeometrySpec) -> Option<(usize, usize)> {
    let GeometrySpec::Rectangle {
        origin,
        width,
        height,
        nx,
        ny,
        refine,
    } = geometry
    else {
        return None;
    };
    Some(match refine {
        None => (*nx, *ny),
        Some(z) => {
            let r = refinement(z);
            let base = rectangle_base(*width, *height, *nx, *ny);
            (
                r.column_count(origin[0], origin[0] + width, base[0]),
                r.row_count(origin[1], origin[1] + height, base[1]),
            )
        }
    })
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

fn contact_sizes(scene: &Scene, nodes: &[(String, u64)]) -> Vec<ContactSize> {
    scene
        .interfaces
        .iter()
        .map(|it| {
            let (body, edge) = match scene.bodies.iter().position(|b| b.name == it.body2) {
                Some(i) => (i, &it.edge2),
                None => match scene.bodies.iter().position(|b| b.name == it.body1) {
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
            let master = scene
                .bodies
                .iter()
                .position(|b| b.name == it.body1 || b.name == it.body2)
                .filter(|&m| m != body);
            let n = nodes[body].1 as f64;
            let on_edge = match (&scene.bodies[body].geometry, edge.as_str()) {
                (g @ GeometrySpec::Rectangle { .. }, e) => {
                    let (cols, rows) = rectangle_grid(g).unwrap_or((0, 0));
                    if matches!(e, "bottom" | "top") {
                        cols as f64
                    } else {
                        rows as f64
                    }
                }
                (GeometrySpec::Sector { arc_nodes, .. }, "arc") => *arc_nodes as f64,
                (GeometrySpec::PlateWithHole { hole_nodes, .. }, "hole") => *hole_nodes as f64,
                _ => 4.0 * n.sqrt(),
            };
            // The contact layer's own row layout of the interface's law.
            let form = crate::scene::interface_law(it).form();
            let band = master.map_or(0.0, |m| {
                scene.bodies[m].rpim.unwrap_or(scene.rpim).alpha_s + 1.0
            });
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

/// The estimate of `scene` (node files relative to `base`); `limit` bytes
/// (none: the machine's available memory).
pub fn estimate(scene: &Scene, base: &Path, limit: Option<f64>) -> Result<Estimate, Error> {
    let mut nodes = Vec::new();
    for (i, b) in scene.bodies.iter().enumerate() {
        let n = node_count(&format!("body[{i}].geometry"), &b.geometry, base)?;
        nodes.push((b.name.clone(), n));
    }
    let mut bodies = Vec::new();
    let mut bytes = BASE_BYTES;
    for (i, (name, n)) in nodes.iter().enumerate() {
        let alpha_s = scene.bodies[i].rpim.unwrap_or(scene.rpim).alpha_s;
        let nf = *n as f64;
        let factor = factor_entries(alpha_s, nf);
        let body_bytes = BYTES_PER_FACTOR_ENTRY * factor + BYTES_PER_NODE * nf;
        bytes += body_bytes;
        bodies.push(BodyEstimate {
            name: name.clone(),
            nodes: *n,
            support: support_nodes(alpha_s, nf),
            factor_entries: factor,
            bytes: body_bytes,
        });
    }
    let sizes = contact_sizes(scene, &nodes);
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

/// Estimates `scene` and refuses it (exit status 2) when a support would
/// exceed [`MAX_SUPPORT`] nodes or the memory the limit.
pub fn check(scene: &Scene, base: &Path, limit: Option<f64>) -> Result<Estimate, Error> {
    let e = estimate(scene, base, limit)?;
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
            let field = if scene.bodies[i].rpim.is_some() {
                format!("body[{i}].rpim.alpha_s")
            } else {
                "rpim.alpha_s".to_string()
            };
            return Err(Error::scene(
                field,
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

#[cfg(test)]
mod tests {
    use super::NodeLineCounter;

    fn count(text: &[u8]) -> Result<u64, u64> {
        let mut c = NodeLineCounter::default();
        // Fed in two blocks, split inside a line.
        let (a, b) = text.split_at(text.len() / 2);
        c.feed(a)?;
        c.feed(b)?;
        Ok(c.finish())
    }

    #[test]
    fn node_lines_are_those_the_parser_reads() {
        // (what, text, nodes): each case a branch of the counter.
        let cases: [(&str, &[u8], u64); 6] = [
            ("plain lines", b"0 0\n1 0\n0 1\n", 3),
            ("no final newline", b"0 0\n1 0", 2),
            (
                "comments and blanks",
                b"# header\n\n   \n0 0 # a node\n#1 1\n\t\n1 0\n",
                2,
            ),
            ("CRLF", b"0 0\r\n1 0\r\n", 2),
            ("only comments", b"#\n#\n#\n", 0),
            ("empty", b"", 0),
        ];
        for (what, text, nodes) in cases {
            let parsed = crate::geometry::nodes::parse_nodes(std::str::from_utf8(text).unwrap())
                .unwrap()
                .len() as u64;
            assert_eq!(parsed, nodes, "{what}: the parser");
            assert_eq!(count(text), Ok(nodes), "{what}");
        }
    }

    #[test]
    fn a_nul_byte_is_refused_where_it_is() {
        assert_eq!(count(b"0 0\n\0\0\0"), Err(4));
        assert_eq!(count(&[0u8; 1000]), Err(0));
    }
}

//! Shared helpers for the integration tests.
#![allow(dead_code)]
use std::path::{Path, PathBuf};

use lcrpim::geometry::{nodes, Domain, NodeSet};
use lcrpim::mechanics::{Material, PlaneMode};
use lcrpim::rpim::RpimParams;
use lcrpim::scene::parse_scene;
use lcrpim::simulation::{simulate_with, Results, SimulationOptions, MAX_SD_PASSES};
use lcrpim::BodyModel;

pub const MAT: Material = Material { E: 100.0, nu: 0.3 };

pub fn model(name: &str, domain: Domain, set: NodeSet, mode: PlaneMode) -> BodyModel {
    BodyModel::new(name, domain, set.points, MAT, mode, RpimParams::default())
        .expect("model builds")
}

pub fn rect(nx: usize, ny: usize, alpha_ir: f64, seed: u64) -> (Domain, NodeSet) {
    let (d, mut s) = nodes::rectangle(0.0, 0.0, 2.0, 1.0, nx, ny).unwrap();
    nodes::irregularize(&d, &mut s, alpha_ir, seed).unwrap();
    (d, s)
}

pub fn plate(alpha_ir: f64, seed: u64) -> (Domain, NodeSet) {
    let (d, mut s) =
        nodes::plate_with_hole(0.0, 0.0, 2.0, 2.0, 15, 15, [1.0, 1.0], 0.4, 24).unwrap();
    nodes::irregularize(&d, &mut s, alpha_ir, seed).unwrap();
    (d, s)
}

/// Linear field used by the patch tests.
pub fn linear(x: [f64; 2]) -> [f64; 2] {
    [
        1e-3 * (1.0 + 2.0 * x[0] + 3.0 * x[1]),
        1e-3 * (-1.0 + 1.5 * x[0] - 0.5 * x[1]),
    ]
}

/// Essential conditions imposing `field` on every boundary node: the
/// `fixed` flags and prescribed values `up`, interleaved per dof.
pub fn boundary_field(
    m: &BodyModel,
    field: impl Fn([f64; 2]) -> [f64; 2],
) -> (Vec<bool>, Vec<f64>) {
    let n = m.nodes.len();
    let mut fixed = vec![false; 2 * n];
    let mut up = vec![0.0; 2 * n];
    for (i, segs) in m.boundary.segments_of_node.iter().enumerate() {
        if !segs.is_empty() {
            let u = field(m.nodes[i]);
            fixed[2 * i] = true;
            fixed[2 * i + 1] = true;
            up[2 * i] = u[0];
            up[2 * i + 1] = u[1];
        }
    }
    (fixed, up)
}

// ---- Scene text, paths and files shared by the scene-level tests. ----

/// Material of the paper's block (Sec. 5.1).
pub const BLOCK_E: f64 = 100.0;
pub const BLOCK_NU: f64 = 0.35;

/// Paper Sec. 5.1: a 4 x 4 block (`n x n` nodes, irregular by `alpha_ir`,
/// seed 7) on a rigid foundation, `u_x = 0` on its left edge and pressure
/// 1.0 on its top; `iface` goes into the interface table and `contact` into
/// `[contact]`. Without friction or supports in y it is held by the contact
/// only (suspended).
pub fn block_scene(n: usize, alpha_ir: f64, iface: &str, contact: &str) -> String {
    let irr = if alpha_ir > 0.0 {
        format!("irregularity = {{ alpha_ir = {alpha_ir}, seed = 7 }}\n")
    } else {
        String::new()
    };
    format!(
        r#"
[analysis]
plane = "plane_stress"

[[body]]
name = "block"
material = {{ E = {BLOCK_E}, nu = {BLOCK_NU} }}
geometry = {{ shape = "rectangle", origin = [0.0, 1.0], width = 4.0, height = 4.0, nx = {n}, ny = {n} }}
{irr}
[[body.bc]]
edge = "left"
ux = 0.0

[[body.load]]
edge = "top"
pressure = 1.0

[[rigid]]
name = "foundation"
origin = [0.0, 0.0]
width = 5.0
height = 1.0

[[interface]]
name = "base"
body1 = "foundation"
edge1 = "top"
body2 = "block"
edge2 = "bottom"
{iface}

[contact]
{contact}
"#
    )
}

/// A 6 x 6 node block supported on its left (`u_x`) and bottom (`u_y`)
/// edges beside a rigid foundation, with no interface (append
/// [`RIGID_IFACE`] for one).
pub const RIGID_BASE: &str = r#"
[analysis]
plane = "plane_stress"

[[body]]
name = "block"
material = { E = 100.0, nu = 0.35 }
geometry = { shape = "rectangle", origin = [0.0, 1.0], width = 4.0, height = 4.0, nx = 6, ny = 6 }
[[body.bc]]
edge = "left"
ux = 0.0
[[body.bc]]
edge = "bottom"
uy = 0.0
[[body.load]]
edge = "top"
pressure = 1.0

[[rigid]]
name = "foundation"
origin = [0.0, 0.0]
width = 5.0
height = 1.0
"#;

/// The frictionless interface between [`RIGID_BASE`]'s foundation and block.
pub const RIGID_IFACE: &str = r#"
[[interface]]
name = "base"
body1 = "foundation"
edge1 = "top"
body2 = "block"
edge2 = "bottom"
"#;

/// Parses `text` (named `<test>`, node files relative to `.`) and simulates
/// it with the given `alpha_sd` (None: the default) and pass cap.
pub fn try_simulate(
    text: &str,
    alpha_sd: Option<f64>,
    max_sd_passes: usize,
) -> Result<Results, lcrpim::Error> {
    let scene = parse_scene(text, Path::new("<test>")).unwrap();
    let options = SimulationOptions {
        alpha_sd,
        max_sd_passes,
        ..SimulationOptions::default()
    };
    simulate_with(&scene, Path::new("."), &options)
}

/// [`try_simulate`] with the default pass cap, which must succeed.
pub fn simulate_text(text: &str, alpha_sd: Option<f64>) -> Results {
    try_simulate(text, alpha_sd, MAX_SD_PASSES).unwrap()
}

/// Every pair of the first interface open after the first step, with no
/// traction and the gap `gap`, and no body displaced: a scene that
/// nothing brings into contact.
pub fn assert_untouched(r: &Results, gap: f64) {
    for p in &r.pairs[0][0] {
        assert_eq!(p.state.as_str(), "open", "{p:?}");
        assert!(
            p.pressure.abs() < 1e-12 && (p.gap - gap).abs() < 1e-12,
            "{p:?}"
        );
    }
    assert!(worst(r.u[0].iter().map(|v| v.abs())) < 1e-12);
}

/// The block's interface under a shear bound `a_s + mu p`: (slip pairs, max
/// shear excess over the bound, max |slip| of stuck pairs).
pub fn friction_stats(r: &Results, mu: f64, a_s: f64) -> (usize, f64, f64) {
    let recs = &r.pairs[0][0];
    let slip = recs
        .iter()
        .filter(|p| p.state == lcrpim::contact::PairState::Slip)
        .count();
    let excess = recs
        .iter()
        .map(|p| p.shear.abs() - (a_s + mu * p.pressure))
        .fold(f64::NEG_INFINITY, f64::max);
    // Pair 0 sits on the symmetry line x = 0 where u_x is fixed: the support
    // carries its shear and it has no tangential LCP row (summary:
    // `tangential_dropped`); its slip is its node's, which the support holds.
    assert_eq!(r.summary.interfaces[0].tangential_dropped, 1);
    let stuck = worst(
        recs.iter()
            .filter(|p| p.state == lcrpim::contact::PairState::Stick)
            .map(|p| p.slip.abs()),
    );
    (slip, excess, stuck)
}

/// `path` under the crate root.
pub fn crate_path(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// A shipped scene, `scenes/{name}.toml`.
pub fn scene_path(name: &str) -> PathBuf {
    crate_path(&format!("scenes/{name}.toml"))
}

/// A fresh path in the temp directory, unique to this test process and
/// `name`, removed if an earlier run left it (not created).
pub fn fresh_path(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lcrpim-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// [`fresh_path`], created empty.
pub fn fresh_dir(name: &str) -> PathBuf {
    let d = fresh_path(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A comma-separated file: its header line and the fields of every other line.
pub fn read_csv(path: &Path) -> (String, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines.next().unwrap_or_default().to_string();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

/// Field `k` of a CSV row as a number.
pub fn num(row: &[String], k: usize) -> f64 {
    row[k]
        .parse()
        .unwrap_or_else(|e| panic!("field {k} of {row:?}: {e}"))
}

/// The largest of `values` (0 for none): the worst error of a test.
pub fn worst(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().fold(0.0, f64::max)
}

/// One data array of a `.vtu` file, decoded.
#[derive(Debug, Clone)]
pub struct VtuArray {
    pub components: usize,
    pub values: Vec<f64>,
}

/// A `.vtu` file as the tests read it: every array decoded from its
/// base64 binary form, its `UInt64` byte-count header checked against the
/// data and its type.
#[derive(Debug, Clone)]
pub struct Vtu {
    pub n_points: usize,
    pub n_cells: usize,
    pub points: Vec<[f64; 3]>,
    pub connectivity: Vec<usize>,
    pub offsets: Vec<usize>,
    pub types: Vec<u8>,
    pub point_data: std::collections::BTreeMap<String, VtuArray>,
    pub cell_data: std::collections::BTreeMap<String, VtuArray>,
    pub field_data: std::collections::BTreeMap<String, VtuArray>,
}

fn decode_array(node: roxmltree::Node<'_, '_>) -> (String, VtuArray) {
    use base64::Engine;
    assert_eq!(node.attribute("format"), Some("binary"));
    let name = node.attribute("Name").expect("Name").to_string();
    let components: usize = node
        .attribute("NumberOfComponents")
        .unwrap_or("1")
        .parse()
        .unwrap();
    let text: String = node
        .text()
        .unwrap_or("")
        .chars()
        .filter(|c| !c.is_whitespace())
        .collect();
    let raw = base64::engine::general_purpose::STANDARD
        .decode(text)
        .unwrap_or_else(|e| panic!("{name}: base64 {e}"));
    let bytes = u64::from_le_bytes(raw[..8].try_into().unwrap()) as usize;
    let data = &raw[8..];
    assert_eq!(bytes, data.len(), "{name}: header byte count");
    let values: Vec<f64> = match node.attribute("type").expect("type") {
        "Float64" => data
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect(),
        "Int64" => data
            .chunks_exact(8)
            .map(|c| i64::from_le_bytes(c.try_into().unwrap()) as f64)
            .collect(),
        "Int32" => data
            .chunks_exact(4)
            .map(|c| i32::from_le_bytes(c.try_into().unwrap()) as f64)
            .collect(),
        "UInt8" => data.iter().map(|&b| b as f64).collect(),
        t => panic!("{name}: unexpected type {t}"),
    };
    let size = match node.attribute("type").unwrap() {
        "Float64" | "Int64" => 8,
        "Int32" => 4,
        _ => 1,
    };
    assert_eq!(values.len() * size, data.len(), "{name}: whole values");
    (name, VtuArray { components, values })
}

/// Parses a `.vtu` written by lcrpim and checks its structure: one piece,
/// every point array `n_points` tuples, every cell array `n_cells`,
/// offsets increasing to the connectivity length, indices in range.
pub fn read_vtu(path: &Path) -> Vtu {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "VTKFile");
    assert_eq!(root.attribute("type"), Some("UnstructuredGrid"));
    assert_eq!(root.attribute("header_type"), Some("UInt64"));
    assert_eq!(root.attribute("byte_order"), Some("LittleEndian"));
    fn find<'a, 'i>(n: roxmltree::Node<'a, 'i>, tag: &str) -> roxmltree::Node<'a, 'i> {
        n.children()
            .find(|c| c.has_tag_name(tag))
            .unwrap_or_else(|| panic!("no <{tag}>"))
    }
    let grid = find(root, "UnstructuredGrid");
    let pieces: Vec<_> = grid
        .children()
        .filter(|c| c.has_tag_name("Piece"))
        .collect();
    assert_eq!(pieces.len(), 1);
    let piece = pieces[0];
    let n_points: usize = piece.attribute("NumberOfPoints").unwrap().parse().unwrap();
    let n_cells: usize = piece.attribute("NumberOfCells").unwrap().parse().unwrap();
    let arrays = |n: roxmltree::Node<'_, '_>| {
        n.children()
            .filter(|c| c.has_tag_name("DataArray"))
            .map(decode_array)
            .collect::<std::collections::BTreeMap<_, _>>()
    };
    let field_data = grid
        .children()
        .find(|c| c.has_tag_name("FieldData"))
        .map(arrays)
        .unwrap_or_default();
    let point_data = arrays(find(piece, "PointData"));
    let cell_data = arrays(find(piece, "CellData"));
    for (name, a) in &point_data {
        assert_eq!(
            a.values.len(),
            n_points * a.components,
            "point array {name}"
        );
    }
    for (name, a) in &cell_data {
        assert_eq!(a.values.len(), n_cells * a.components, "cell array {name}");
    }
    let pts = arrays(find(piece, "Points"));
    let p = pts.values().next().expect("Points array");
    assert_eq!((p.components, p.values.len()), (3, 3 * n_points));
    let points = p
        .values
        .chunks_exact(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    let cells = arrays(find(piece, "Cells"));
    let as_usize =
        |name: &str| -> Vec<usize> { cells[name].values.iter().map(|&v| v as usize).collect() };
    let connectivity = as_usize("connectivity");
    let offsets = as_usize("offsets");
    let types: Vec<u8> = cells["types"].values.iter().map(|&v| v as u8).collect();
    assert_eq!(offsets.len(), n_cells);
    assert_eq!(types.len(), n_cells);
    assert!(offsets.windows(2).all(|w| w[0] < w[1]));
    assert_eq!(offsets.last().copied().unwrap_or(0), connectivity.len());
    assert!(connectivity.iter().all(|&i| i < n_points));
    Vtu {
        n_points,
        n_cells,
        points,
        connectivity,
        offsets,
        types,
        point_data,
        cell_data,
        field_data,
    }
}

/// The `(timestep, part, name, file)` entries of a `.pvd` collection.
pub fn read_pvd(path: &Path) -> Vec<(usize, usize, String, String)> {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let root = doc.root_element();
    assert_eq!(root.attribute("type"), Some("Collection"));
    root.descendants()
        .filter(|n| n.has_tag_name("DataSet"))
        .map(|n| {
            (
                n.attribute("timestep").unwrap().parse().unwrap(),
                n.attribute("part").unwrap().parse().unwrap(),
                n.attribute("name").unwrap().to_string(),
                n.attribute("file").unwrap().to_string(),
            )
        })
        .collect()
}

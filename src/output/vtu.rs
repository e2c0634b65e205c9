//! ParaView output: VTK XML `UnstructuredGrid` files (`.vtu`) with binary
//! data, and a `.pvd` collection over the load steps.
//!
//! Every data array is `format="binary"`: a little-endian `UInt64` byte
//! count followed by the values, the whole base64-encoded inline (VTK's
//! own uncompressed binary layout, `header_type="UInt64"`), so a file is
//! still well-formed XML.
//!
//! Three kinds of piece, each its own file per step:
//!
//! - a deformable body ([`body_piece`]): each clipped Voronoi cell is a
//!   `VTK_POLYGON` (one per loop of a cell split in pieces or with a hole)
//!   and each node a `VTK_VERTEX`; the points are the cell points (vertices
//!   and edge midpoints) followed by the nodes. Cell data `kind` (0 cell,
//!   1 node) and `node`; point data `displacement` (z = 0), `sxx`, `syy`,
//!   `sxy`, `szz`, `von_mises`, `exx`, `eyy`, `exy` (tensor shear strain,
//!   half the engineering `gxy`), and as ccx2paraview writes CalculiX's
//!   results, `S` (6 components `SXX SYY SZZ SXY SYZ SZX`), `S_Mises` and
//!   `S_Principal` (`Min Mid Max Worst`). At a node they are its own values; at a
//!   cell point the displacement is the RPIM interpolation and the stress
//!   and strain the mean of the cells sharing the point (the smoothed
//!   strain is constant per cell).
//! - a rigid body ([`rigid_piece`]): each segment of its outline a
//!   `VTK_LINE` (not one `VTK_POLY_LINE` per loop, which meshio cannot
//!   read), drawn where the body is after the step (translated, and
//!   turned by its small rotation); point data `translation`, its
//!   accumulated translation (prescribed or, force-controlled, solved).
//! - an interface's contact pairs ([`pairs_piece`]): one `VTK_VERTEX` per
//!   pair at its reference point, point data `pair`, `pressure`, `shear`,
//!   `gap`, `slip` and `state` ([`state_code`]).
//!
//! Every piece carries field data `step` and `load_factor`.

use std::fmt::Write;

use base64::Engine;

use crate::contact::law::PairState;
use crate::contact::record::PairRecord;
use crate::geometry::voronoi::Cells;
use crate::geometry::Point;
use crate::mechanics::{Material, PlaneMode};
pub use crate::output::stress::{
    principal_stresses, szz, von_mises, S_COMPONENTS, S_PRINCIPAL_COMPONENTS,
};
use crate::rpim::ShapeValues;

/// The stress arrays a CalculiX user's ParaView state reads
/// (ccx2paraview's names): `S` (6 components, [`S_COMPONENTS`], `SYZ =
/// SZX = 0` in the plane), `S_Mises` and `S_Principal`
/// ([`S_PRINCIPAL_COMPONENTS`]); `szz` per point.
pub(crate) fn ccx_stress_arrays(stress: &[[f64; 3]], szz: &[f64]) -> Vec<Array> {
    let mut tensor = Vec::with_capacity(6 * stress.len());
    let mut principal = Vec::with_capacity(4 * stress.len());
    for (s, &z) in stress.iter().zip(szz) {
        tensor.extend([s[0], s[1], z, s[2], 0.0, 0.0]);
        let [min, mid, max] = principal_stresses(*s, z);
        let worst = if min.abs() > max.abs() { min } else { max };
        principal.extend([min, mid, max, worst]);
    }
    vec![
        Array::tuples("S", &S_COMPONENTS, tensor),
        Array::scalars(
            "S_Mises",
            stress
                .iter()
                .zip(szz)
                .map(|(s, z)| von_mises(*s, *z))
                .collect(),
        ),
        Array::tuples("S_Principal", &S_PRINCIPAL_COMPONENTS, principal),
    ]
}

/// VTK cell type of a single point.
pub const VTK_VERTEX: u8 = 1;
/// VTK cell type of a line segment.
pub const VTK_LINE: u8 = 3;
/// VTK cell type of a polygon.
pub const VTK_POLYGON: u8 = 7;

/// The integer written as `state` in the pair files, one per
/// [`PairState`]: open 0, debonded 1, bonded 2, stick 3, slip 4, closed 5,
/// supported 6.
pub fn state_code(s: PairState) -> i32 {
    match s {
        PairState::Open => 0,
        PairState::Debonded => 1,
        PairState::Bonded => 2,
        PairState::Stick => 3,
        PairState::Slip => 4,
        PairState::Closed => 5,
        PairState::Supported => 6,
    }
}

/// The values of one data array.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// `Float64`.
    F64(Vec<f64>),
    /// `Int32`.
    I32(Vec<i32>),
    /// `Int64`.
    I64(Vec<i64>),
    /// `UInt8`.
    U8(Vec<u8>),
}

impl Values {
    fn len(&self) -> usize {
        match self {
            Values::F64(v) => v.len(),
            Values::I32(v) => v.len(),
            Values::I64(v) => v.len(),
            Values::U8(v) => v.len(),
        }
    }

    fn type_name(&self) -> &'static str {
        match self {
            Values::F64(_) => "Float64",
            Values::I32(_) => "Int32",
            Values::I64(_) => "Int64",
            Values::U8(_) => "UInt8",
        }
    }

    fn le_bytes(&self) -> Vec<u8> {
        match self {
            Values::F64(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Values::I32(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Values::I64(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Values::U8(v) => v.clone(),
        }
    }
}

/// A named data array with `components` values per tuple.
#[derive(Debug, Clone, PartialEq)]
pub struct Array {
    /// `Name`.
    pub name: String,
    /// `NumberOfComponents`.
    pub components: usize,
    /// The values, tuple after tuple.
    pub values: Values,
    /// `ComponentName0`, `ComponentName1`, ...: the components' names
    /// (none: ParaView numbers them).
    pub component_names: Vec<&'static str>,
}

impl Array {
    /// A scalar `Float64` array.
    pub fn scalars(name: &str, v: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            components: 1,
            values: Values::F64(v),
            component_names: Vec::new(),
        }
    }

    /// A `Float64` array of `names.len()` named components per tuple.
    pub fn tuples(name: &str, names: &[&'static str], v: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            components: names.len(),
            values: Values::F64(v),
            component_names: names.to_vec(),
        }
    }

    /// A 3-component `Float64` array from 2D vectors (z = 0).
    pub fn vectors(name: &str, v: &[[f64; 2]]) -> Self {
        Self {
            name: name.into(),
            components: 3,
            values: Values::F64(v.iter().flat_map(|p| [p[0], p[1], 0.0]).collect()),
            component_names: Vec::new(),
        }
    }

    /// A scalar `Int32` array.
    pub fn ints(name: &str, v: Vec<i32>) -> Self {
        Self {
            name: name.into(),
            components: 1,
            values: Values::I32(v),
            component_names: Vec::new(),
        }
    }
}

/// One `UnstructuredGrid` piece: points in the plane, cells as
/// (type, point indices), point, cell and field data.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Piece {
    /// Point coordinates (z = 0).
    pub points: Vec<Point>,
    /// Cells: VTK type and point indices.
    pub cells: Vec<(u8, Vec<usize>)>,
    /// One value per point.
    pub point_data: Vec<Array>,
    /// One value per cell.
    pub cell_data: Vec<Array>,
    /// Whole-piece values (one tuple each).
    pub field_data: Vec<Array>,
}

/// Step number and load factor, as field data.
pub fn step_fields(step: usize, factor: f64) -> Vec<Array> {
    vec![
        Array::ints("step", vec![i32::try_from(step).unwrap_or(i32::MAX)]),
        Array::scalars("load_factor", vec![factor]),
    ]
}

fn write_array(s: &mut String, a: &Array, tuples_attr: bool) {
    let engine = base64::engine::general_purpose::STANDARD;
    let data = a.values.le_bytes();
    let mut raw = (data.len() as u64).to_le_bytes().to_vec();
    raw.extend_from_slice(&data);
    let tuples = if tuples_attr {
        format!(
            r#" NumberOfTuples="{}""#,
            a.values.len() / a.components.max(1)
        )
    } else {
        String::new()
    };
    let names: String = a
        .component_names
        .iter()
        .enumerate()
        .map(|(k, n)| format!(r#" ComponentName{k}="{}""#, xml_attr(n)))
        .collect();
    let _ = writeln!(
        s,
        r#"<DataArray type="{}" Name="{}" NumberOfComponents="{}"{names}{tuples} format="binary">"#,
        a.values.type_name(),
        xml_attr(&a.name),
        a.components
    );
    s.push_str(&engine.encode(raw));
    s.push_str("\n</DataArray>\n");
}

/// The `.vtu` text of one piece.
pub fn vtu(piece: &Piece) -> String {
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\"?>\n");
    s.push_str(
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" \
         header_type=\"UInt64\">\n<UnstructuredGrid>\n",
    );
    if !piece.field_data.is_empty() {
        s.push_str("<FieldData>\n");
        for a in &piece.field_data {
            write_array(&mut s, a, true);
        }
        s.push_str("</FieldData>\n");
    }
    let _ = writeln!(
        s,
        r#"<Piece NumberOfPoints="{}" NumberOfCells="{}">"#,
        piece.points.len(),
        piece.cells.len()
    );
    let section = |s: &mut String, tag: &str, arrays: &[Array]| {
        let _ = writeln!(s, "<{tag}>");
        for a in arrays {
            write_array(s, a, false);
        }
        let _ = writeln!(s, "</{tag}>");
    };
    section(&mut s, "PointData", &piece.point_data);
    section(&mut s, "CellData", &piece.cell_data);
    let points = Array::vectors("Points", &piece.points);
    section(&mut s, "Points", std::slice::from_ref(&points));
    let mut connectivity = Vec::new();
    let mut offsets = Vec::with_capacity(piece.cells.len());
    for (_, ids) in &piece.cells {
        connectivity.extend(ids.iter().map(|&i| i as i64));
        offsets.push(connectivity.len() as i64);
    }
    let cells = [
        Array {
            name: "connectivity".into(),
            components: 1,
            values: Values::I64(connectivity),
            component_names: Vec::new(),
        },
        Array {
            name: "offsets".into(),
            components: 1,
            values: Values::I64(offsets),
            component_names: Vec::new(),
        },
        Array {
            name: "types".into(),
            components: 1,
            values: Values::U8(piece.cells.iter().map(|c| c.0).collect()),
            component_names: Vec::new(),
        },
    ];
    section(&mut s, "Cells", &cells);
    s.push_str("</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    s
}

/// One data set of a `.pvd` collection.
#[derive(Debug, Clone, PartialEq)]
pub struct CollectionEntry {
    /// `timestep`: the load step number (1-based). The load factor is not
    /// used because it may repeat (loading, unloading); each file carries
    /// it as field data `load_factor`.
    pub step: usize,
    /// `part`: which piece (body, rigid body, interface) this file is; the
    /// same number in every step.
    pub part: usize,
    /// `name`: the piece's name, e.g. `block` or `contact_base`.
    pub name: String,
    /// The file, relative to the `.pvd`.
    pub file: String,
}

/// The `.pvd` text of a collection.
pub fn pvd(entries: &[CollectionEntry]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" \
         byte_order=\"LittleEndian\">\n<Collection>\n",
    );
    for e in entries {
        let _ = writeln!(
            s,
            r#"<DataSet timestep="{}" group="" part="{}" name="{}" file="{}"/>"#,
            e.step,
            e.part,
            xml_attr(&e.name),
            xml_attr(&e.file)
        );
    }
    s.push_str("</Collection>\n</VTKFile>\n");
    s
}

/// A deformable body's fields after a step.
pub struct BodyFields<'a> {
    /// Cells and their points.
    pub cells: &'a Cells,
    /// Node coordinates.
    pub nodes: &'a [Point],
    /// Nodal displacements, interleaved.
    pub u: &'a [f64],
    /// Smoothed stresses `[sxx, syy, sxy]` per node (cell).
    pub stress: &'a [[f64; 3]],
    /// Smoothed strains `[exx, eyy, gxy]` per node (cell).
    pub strain: &'a [[f64; 3]],
    /// Shape function values at the cell points, to interpolate the
    /// displacement there; without them the mean of the nodal
    /// displacements of the cells sharing the point.
    pub point_values: Option<&'a [ShapeValues]>,
    /// Material, for `szz`.
    pub material: &'a Material,
    /// Plane stress or strain, for `szz`.
    pub mode: PlaneMode,
}

/// The cells of a body as polygon loops (consecutive edges chain a -> b),
/// each with its cell (node) index.
fn polygons(cells: &Cells) -> Vec<(usize, Vec<usize>)> {
    let mut polys = Vec::new();
    for (i, c) in cells.cells.iter().enumerate() {
        let mut cur: Vec<usize> = Vec::new();
        for e in &c.edges {
            if cur.is_empty() {
                cur.push(e.a as usize);
            }
            if e.b as usize == cur[0] {
                polys.push((i, std::mem::take(&mut cur)));
            } else {
                cur.push(e.b as usize);
            }
        }
        if !cur.is_empty() {
            polys.push((i, cur));
        }
    }
    polys
}

/// The piece of a deformable body (see the module doc).
pub fn body_piece(b: &BodyFields<'_>, step: usize, factor: f64) -> Piece {
    let polys = polygons(b.cells);
    let np = b.cells.points.len();
    let nn = b.nodes.len();
    // Means over the cells sharing each cell point.
    let mut count = vec![0usize; np];
    let mut ubar = vec![[0.0; 2]; np];
    let mut sbar = vec![[0.0; 3]; np];
    let mut ebar = vec![[0.0; 3]; np];
    for (i, c) in b.cells.cells.iter().enumerate() {
        let mut seen: Vec<u32> = c.edges.iter().flat_map(|e| [e.a, e.m, e.b]).collect();
        seen.sort_unstable();
        seen.dedup();
        for p in seen {
            let p = p as usize;
            count[p] += 1;
            for d in 0..2 {
                ubar[p][d] += b.u[2 * i + d];
            }
            for k in 0..3 {
                sbar[p][k] += b.stress[i][k];
                ebar[p][k] += b.strain[i][k];
            }
        }
    }
    for p in 0..np {
        let w = 1.0 / count[p].max(1) as f64;
        ubar[p] = [ubar[p][0] * w, ubar[p][1] * w];
        for k in 0..3 {
            sbar[p][k] *= w;
            ebar[p][k] *= w;
        }
        if let Some(v) = b.point_values {
            let mut up = [0.0; 2];
            for (&k, &n) in v[p].nodes.iter().zip(&v[p].n) {
                up[0] += n * b.u[2 * k as usize];
                up[1] += n * b.u[2 * k as usize + 1];
            }
            ubar[p] = up;
        }
    }
    let disp: Vec<[f64; 2]> = ubar
        .into_iter()
        .chain((0..nn).map(|k| [b.u[2 * k], b.u[2 * k + 1]]))
        .collect();
    let stress: Vec<[f64; 3]> = sbar.into_iter().chain(b.stress.iter().copied()).collect();
    let strain: Vec<[f64; 3]> = ebar.into_iter().chain(b.strain.iter().copied()).collect();
    let zz: Vec<f64> = stress.iter().map(|s| szz(*s, b.material, b.mode)).collect();
    let component = |v: &[[f64; 3]], k: usize, f: f64| v.iter().map(|s| f * s[k]).collect();
    let point_data = vec![
        Array::vectors("displacement", &disp),
        Array::scalars("sxx", component(&stress, 0, 1.0)),
        Array::scalars("syy", component(&stress, 1, 1.0)),
        Array::scalars("sxy", component(&stress, 2, 1.0)),
        Array::scalars("szz", zz.clone()),
        Array::scalars(
            "von_mises",
            stress
                .iter()
                .zip(&zz)
                .map(|(s, z)| von_mises(*s, *z))
                .collect(),
        ),
        Array::scalars("exx", component(&strain, 0, 1.0)),
        Array::scalars("eyy", component(&strain, 1, 1.0)),
        Array::scalars("exy", component(&strain, 2, 0.5)),
    ];
    let mut point_data = point_data;
    point_data.extend(ccx_stress_arrays(&stress, &zz));
    let owner: Vec<usize> = polys.iter().map(|p| p.0).chain(0..nn).collect();
    let mut cells: Vec<(u8, Vec<usize>)> = polys
        .into_iter()
        .map(|(_, ids)| (VTK_POLYGON, ids))
        .collect();
    let npoly = cells.len();
    cells.extend((0..nn).map(|k| (VTK_VERTEX, vec![np + k])));
    let cell_data = vec![
        Array::ints(
            "kind",
            (0..cells.len()).map(|k| i32::from(k >= npoly)).collect(),
        ),
        Array::ints(
            "node",
            owner
                .iter()
                .map(|&i| i32::try_from(i).unwrap_or(i32::MAX))
                .collect(),
        ),
    ];
    Piece {
        points: b.cells.points.iter().chain(b.nodes).copied().collect(),
        cells,
        point_data,
        cell_data,
        field_data: step_fields(step, factor),
    }
}

/// The piece of a rigid body: each segment of its outline's loops,
/// moved by its rigid motion, as a line.
///
/// `rotation` is its small rotation `theta` about its reference point `c`:
/// a point `p` moves by `translation + theta e_z x (p - c)`; the
/// `translation` array is that of `c`.
pub fn rigid_piece(
    loops: &[Vec<Point>],
    (translation, rotation): ([f64; 2], (f64, Point)),
    step: usize,
    factor: f64,
) -> Piece {
    let (theta, c) = rotation;
    let mut points = Vec::new();
    let mut cells = Vec::new();
    for l in loops.iter().filter(|l| !l.is_empty()) {
        let first = points.len();
        points.extend(l.iter().map(|p| {
            let moved = [p[0] + translation[0], p[1] + translation[1]];
            if theta == 0.0 {
                moved
            } else {
                [
                    moved[0] - theta * (p[1] - c[1]),
                    moved[1] + theta * (p[0] - c[0]),
                ]
            }
        }));
        let last = points.len() - 1;
        cells.extend(
            (first..=last).map(|a| (VTK_LINE, vec![a, if a == last { first } else { a + 1 }])),
        );
    }
    let n = points.len();
    Piece {
        points,
        cells,
        point_data: vec![Array::vectors("translation", &vec![translation; n])],
        cell_data: Vec::new(),
        field_data: step_fields(step, factor),
    }
}

/// The piece of an interface's pairs: one vertex per pair.
pub fn pairs_piece(recs: &[PairRecord], step: usize, factor: f64) -> Piece {
    let f = |g: fn(&PairRecord) -> f64| recs.iter().map(g).collect::<Vec<f64>>();
    Piece {
        points: recs.iter().map(|r| r.x).collect(),
        cells: (0..recs.len()).map(|k| (VTK_VERTEX, vec![k])).collect(),
        point_data: vec![
            Array::ints(
                "pair",
                recs.iter()
                    .map(|r| i32::try_from(r.pair).unwrap_or(i32::MAX))
                    .collect(),
            ),
            Array::scalars("pressure", f(|r| r.pressure)),
            Array::scalars("shear", f(|r| r.shear)),
            Array::scalars("gap", f(|r| r.gap)),
            Array::scalars("slip", f(|r| r.slip)),
            Array::ints("state", recs.iter().map(|r| state_code(r.state)).collect()),
        ],
        cell_data: Vec::new(),
        field_data: step_fields(step, factor),
    }
}

/// Escapes text for an XML attribute.
fn xml_attr(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binary_array_is_header_then_little_endian_values() {
        let mut s = String::new();
        write_array(&mut s, &Array::scalars("a", vec![1.0, -2.5]), false);
        let b64 = s.lines().nth(1).unwrap();
        let raw = base64::engine::general_purpose::STANDARD
            .decode(b64)
            .unwrap();
        assert_eq!(raw.len(), 8 + 16);
        assert_eq!(u64::from_le_bytes(raw[..8].try_into().unwrap()), 16);
        assert_eq!(f64::from_le_bytes(raw[8..16].try_into().unwrap()), 1.0);
        assert_eq!(f64::from_le_bytes(raw[16..].try_into().unwrap()), -2.5);
    }

    #[test]
    fn every_state_has_its_own_code() {
        let all = [
            PairState::Open,
            PairState::Debonded,
            PairState::Bonded,
            PairState::Stick,
            PairState::Slip,
            PairState::Closed,
            PairState::Supported,
        ];
        let codes: Vec<i32> = all.iter().map(|s| state_code(*s)).collect();
        assert_eq!(codes, [0, 1, 2, 3, 4, 5, 6]);
    }
}

//! The study manifest (`scenes/paper/studies.toml`): each study names a
//! base scene and lists its cases, each case a set of overrides of the
//! base scene's TOML keys (dotted paths, array elements by index:
//! `"body.0.geometry.nx" = 41`, `"interface.0.mu" = 0.2`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use lcrpim::error::Error;
use lcrpim::scene::{parse_scene, Scene};

/// What the report computes for a study beyond the common table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Analysis {
    /// Profiles and the common table only.
    Profiles,
    /// The Hertz tables (paper Tables 2 and 3).
    Hertz,
    /// The spread over the cases (paper Table 1, Fig. 11).
    Spread,
    /// Each case a refinement of the one before: the change of the
    /// interface totals.
    Refinement,
    /// Two cylinders pressed, then sheared and unloaded: the stick zone and
    /// shear against Cattaneo-Mindlin and Mindlin-Deresiewicz, per step.
    CattaneoMindlin,
}

/// A reference curve (CalculiX CSV: columns `x`, `pressure`, `shear`,
/// `slip`, optionally `gap` and `status`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reference {
    /// CSV file, relative to the manifest.
    pub file: String,
    /// Legend label.
    pub label: String,
    /// Multiplies the reference's shear and slip to put them in our
    /// tangent `s = (-n_y, n_x)` (-1 where our `s` is `-x`).
    #[serde(default = "one")]
    pub tangential_sign: f64,
    /// Node count of the reference model (convergence plots).
    #[serde(default)]
    pub nodes: Option<f64>,
    /// Its wall time in seconds (convergence plots).
    #[serde(default)]
    pub seconds: Option<f64>,
}

fn one() -> f64 {
    1.0
}

/// One case of a study.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Case name (unique in its study).
    pub name: String,
    /// Overrides of the base scene: dotted key -> value.
    #[serde(default)]
    pub set: toml::Table,
    /// Index into the study's `references` this case is compared with.
    #[serde(default)]
    pub reference: Option<usize>,
    /// Numbers the report prints beside ours (e.g. the paper's values).
    #[serde(default)]
    pub data: BTreeMap<String, f64>,
    /// The curve of a convergence plot this case belongs to (default
    /// "LC-RPIM").
    #[serde(default)]
    pub series: Option<String>,
    /// A fine grid, run only with `lcrpim reproduce --fine` (it would
    /// take the default run past its time budget).
    #[serde(default)]
    pub fine: bool,
}

/// A convergence plot: error against the finest reference versus nodes
/// and wall time.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Convergence {
    /// `"hertz_p0"` (the fitted p0 against the reference's `p0` in its JSON
    /// beside the CSV) or `"pressure"` (the largest `|p / p_ref - 1|` over
    /// the study's window).
    pub metric: String,
    /// Index into `references` of the finest reference; none: the study's
    /// last case (our finest run) is the reference.
    #[serde(default)]
    pub reference: Option<usize>,
    /// Indices into `references` of reference runs to plot as points of
    /// their own (their node counts and wall times from the manifest).
    #[serde(default)]
    pub others: Vec<usize>,
}

/// One study: a base scene and its cases.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Study {
    /// Name for `--only` and file names (`A-Z a-z 0-9 -`).
    pub name: String,
    /// Paper section, e.g. `5.1.1`.
    pub section: String,
    /// Title.
    pub title: String,
    /// The paper figure(s) it reproduces.
    #[serde(default)]
    pub figure: String,
    /// Base scene, relative to the manifest.
    pub scene: String,
    /// What the report computes.
    pub analysis: Analysis,
    /// Interfaces to plot (all when empty).
    #[serde(default)]
    pub interfaces: Vec<String>,
    /// Quantities to plot: `pressure`, `shear`, `slip`, `gap`.
    pub plots: Vec<String>,
    /// Reference curves overlaid on every plot.
    #[serde(default)]
    pub references: Vec<Reference>,
    /// `[x0, x1]`: the window of the pressure comparison.
    #[serde(default)]
    pub window: Option<[f64; 2]>,
    /// A convergence plot of the cases.
    #[serde(default)]
    pub convergence: Option<Convergence>,
    /// What the report says of the study (Markdown), before its tables.
    #[serde(default)]
    pub notes: String,
    /// The cases.
    pub case: Vec<Case>,
}

/// The manifest.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// The studies, in report order.
    pub study: Vec<Study>,
}

/// A case ready to run: its scene and where its node files are.
#[derive(Debug, Clone)]
pub struct PreparedCase {
    /// Study index.
    pub study: usize,
    /// Case index in the study.
    pub case: usize,
    /// The scene with the case's overrides.
    pub scene: Scene,
}

const QUANTITIES: [&str; 4] = ["pressure", "shear", "slip", "gap"];

/// Reads and checks the manifest at `path`; every case's scene is built
/// and validated, so that bad input fails before anything runs.
pub fn load_manifest(path: &Path) -> Result<(Manifest, Vec<PreparedCase>), Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let manifest: Manifest = toml::from_str(&text).map_err(|e| Error::Parse {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut prepared = Vec::new();
    let field = |s: usize, rest: String| format!("{}: study[{s}]{rest}", path.display());
    let mut names = Vec::new();
    for (si, st) in manifest.study.iter().enumerate() {
        if st.name.is_empty()
            || !st
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-')
        {
            return Err(Error::scene(
                field(si, ".name".into()),
                "1 or more characters from A-Z a-z 0-9 -",
            ));
        }
        if names.contains(&st.name) {
            return Err(Error::scene(
                field(si, ".name".into()),
                format!("study '{}' given twice", st.name),
            ));
        }
        names.push(st.name.clone());
        for (k, q) in st.plots.iter().enumerate() {
            if !QUANTITIES.contains(&q.as_str()) {
                return Err(Error::scene(
                    field(si, format!(".plots[{k}]")),
                    format!("'{q}' is none of {QUANTITIES:?}"),
                ));
            }
        }
        for (k, r) in st.references.iter().enumerate() {
            if !dir.join(&r.file).is_file() {
                return Err(Error::scene(
                    field(si, format!(".references[{k}].file")),
                    format!("{} is not a file", dir.join(&r.file).display()),
                ));
            }
        }
        if let Some(c) = &st.convergence {
            if !["hertz_p0", "pressure"].contains(&c.metric.as_str()) {
                return Err(Error::scene(
                    field(si, ".convergence.metric".into()),
                    "\"hertz_p0\" or \"pressure\"",
                ));
            }
            for &k in c.reference.iter().chain(&c.others) {
                if k >= st.references.len() {
                    return Err(Error::scene(
                        field(si, ".convergence".into()),
                        format!("reference {k} is not in `references`"),
                    ));
                }
            }
        }
        if st.case.is_empty() {
            return Err(Error::scene(field(si, ".case".into()), "no cases"));
        }
        let base_path = dir.join(&st.scene);
        let base_text =
            std::fs::read_to_string(&base_path).map_err(|e| Error::io(&base_path, e))?;
        let base: toml::Table = toml::from_str(&base_text).map_err(|e| Error::Parse {
            path: base_path.clone(),
            message: e.to_string(),
        })?;
        let mut case_names = Vec::new();
        for (ci, case) in st.case.iter().enumerate() {
            let at = |rest: &str| field(si, format!(".case[{ci}]{rest}"));
            if case_names.contains(&case.name) {
                return Err(Error::scene(at(".name"), "case given twice"));
            }
            case_names.push(case.name.clone());
            if let Some(r) = case.reference {
                if r >= st.references.len() {
                    return Err(Error::scene(
                        at(".reference"),
                        format!("{r} is not in `references`"),
                    ));
                }
            }
            let mut table = base.clone();
            for (key, value) in &case.set {
                set_key(&mut table, key, value.clone())
                    .map_err(|m| Error::scene(at(&format!(".set.\"{key}\"")), m))?;
            }
            let text = toml::to_string(&table)
                .map_err(|e| Error::scene(at(".set"), format!("cannot write the scene: {e}")))?;
            let label = PathBuf::from(format!(
                "{} [{} / {}]",
                base_path.display(),
                st.name,
                case.name
            ));
            let scene = parse_scene(&text, &label).map_err(|e| match e {
                Error::Scene { field, message } => Error::Scene {
                    field: format!(
                        "{} [{} / {}]: {field}",
                        base_path.display(),
                        st.name,
                        case.name
                    ),
                    message,
                },
                e => e,
            })?;
            prepared.push(PreparedCase {
                study: si,
                case: ci,
                scene,
            });
        }
    }
    Ok((manifest, prepared))
}

/// Sets the dotted `key` (array elements by index) of `table` to `value`.
/// A missing last component, or missing tables on the way, are created;
/// an index past an array's end is an error.
pub fn set_key(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err("an empty component in the key".into());
    }
    let mut root = toml::Value::Table(std::mem::take(table));
    let result = set_in(&mut root, &parts, value);
    if let toml::Value::Table(t) = root {
        *table = t;
    }
    result
}

fn set_in(root: &mut toml::Value, parts: &[&str], value: toml::Value) -> Result<(), String> {
    let mut cur = root;
    for (i, part) in parts.iter().enumerate() {
        let last = i + 1 == parts.len();
        match cur {
            toml::Value::Table(t) => {
                if last {
                    t.insert(part.to_string(), value);
                    return Ok(());
                }
                cur = t
                    .entry(part.to_string())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            }
            toml::Value::Array(a) => {
                let k = part
                    .parse::<usize>()
                    .map_err(|_| format!("'{part}' must index an array"))?;
                let len = a.len();
                let v = a
                    .get_mut(k)
                    .ok_or_else(|| format!("index {k} past the array's {len} elements"))?;
                if last {
                    *v = value;
                    return Ok(());
                }
                cur = v;
            }
            _ => {
                return Err(format!(
                    "'{}' is a value, not a table or array",
                    parts[..i].join(".")
                ))
            }
        }
    }
    Ok(())
}

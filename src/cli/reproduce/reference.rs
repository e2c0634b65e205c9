//! The CalculiX reference curves of the studies, and the pressure error of
//! a run against one.

use std::path::Path;

use lcrpim::contact::record::PairRecord;
use lcrpim::error::Error;

/// A reference curve read from a CalculiX CSV (and its JSON beside it).
#[derive(Debug, Clone, Default)]
pub struct ReferenceCurve {
    /// Abscissa `x` (undeformed).
    pub x: Vec<f64>,
    /// Pressure per undeformed length.
    pub pressure: Vec<f64>,
    /// Shear, in our tangent (the manifest's `tangential_sign` applied).
    pub shear: Vec<f64>,
    /// Slip, likewise.
    pub slip: Vec<f64>,
    /// Gap, where the file has one.
    pub gap: Option<Vec<f64>>,
    /// `stick` / `slip` / `closed` per node, where the file has it.
    pub status: Option<Vec<String>>,
    /// The JSON of scalars beside the CSV, if there is one.
    pub json: Option<serde_json::Value>,
}

impl ReferenceCurve {
    /// Linear interpolation of the pressure at `x` (none outside the
    /// curve).
    pub fn pressure_at(&self, x: f64) -> Option<f64> {
        let i = self.x.iter().position(|&v| v >= x)?;
        if i == 0 {
            return (self.x[0] == x).then(|| self.pressure[0]);
        }
        let (x0, x1) = (self.x[i - 1], self.x[i]);
        let t = (x - x0) / (x1 - x0);
        Some(self.pressure[i - 1] + t * (self.pressure[i] - self.pressure[i - 1]))
    }

    /// The smallest `x` of a node marked `slip`, if any.
    pub fn slip_start(&self) -> Option<f64> {
        let st = self.status.as_ref()?;
        self.x
            .iter()
            .zip(st)
            .filter(|(_, s)| s.as_str() == "slip")
            .map(|(x, _)| *x)
            .reduce(f64::min)
    }
}

/// Reads a reference CSV (and `<stem>.json` beside it, if present).
pub fn read_reference(path: &Path, tangential_sign: f64) -> Result<ReferenceCurve, Error> {
    let mut rdr = ::csv::Reader::from_path(path).map_err(|e| Error::Parse {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let headers = rdr
        .headers()
        .map_err(|e| Error::Parse {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?
        .clone();
    let col = |name: &str| headers.iter().position(|h| h == name);
    let need = |name: &str| {
        col(name).ok_or_else(|| Error::Parse {
            path: path.to_path_buf(),
            message: format!("no column `{name}`"),
        })
    };
    let (cx, cp, cs, cl) = (need("x")?, need("pressure")?, need("shear")?, need("slip")?);
    let (cg, cst) = (col("gap"), col("status"));
    let mut r = ReferenceCurve {
        gap: cg.map(|_| Vec::new()),
        status: cst.map(|_| Vec::new()),
        ..Default::default()
    };
    for (line, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| Error::Parse {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        let num = |c: usize| -> Result<f64, Error> {
            rec.get(c)
                .and_then(|s| s.trim().parse::<f64>().ok())
                .ok_or_else(|| Error::Parse {
                    path: path.to_path_buf(),
                    message: format!("row {}: column {} is not a number", line + 2, c + 1),
                })
        };
        r.x.push(num(cx)?);
        r.pressure.push(num(cp)?);
        r.shear.push(tangential_sign * num(cs)?);
        r.slip.push(tangential_sign * num(cl)?);
        if let (Some(c), Some(g)) = (cg, r.gap.as_mut()) {
            g.push(num(c)?);
        }
        if let (Some(c), Some(s)) = (cst, r.status.as_mut()) {
            s.push(rec.get(c).unwrap_or("").to_string());
        }
    }
    let json = path.with_extension("json");
    if json.is_file() {
        let text = std::fs::read_to_string(&json).map_err(|e| Error::io(&json, e))?;
        r.json = serde_json::from_str(&text).ok();
    }
    Ok(r)
}

/// Largest `|p / p_ref - 1|` over the closed pairs with `x` in `window`.
pub fn pressure_error(recs: &[PairRecord], reference: &ReferenceCurve, window: [f64; 2]) -> f64 {
    recs.iter()
        .filter(|p| !p.state.is_open() && p.x[0] >= window[0] && p.x[0] <= window[1])
        .filter_map(|p| Some((p.pressure / reference.pressure_at(p.x[0])? - 1.0).abs()))
        .fold(0.0, f64::max)
}

/// The same between two of our runs (the reference's pairs as a curve).
pub(crate) fn records_curve(recs: &[PairRecord]) -> ReferenceCurve {
    let mut s: Vec<&PairRecord> = recs.iter().collect();
    s.sort_by(|a, b| a.x[0].total_cmp(&b.x[0]));
    ReferenceCurve {
        x: s.iter().map(|p| p.x[0]).collect(),
        pressure: s.iter().map(|p| p.pressure).collect(),
        shear: s.iter().map(|p| p.shear).collect(),
        slip: s.iter().map(|p| p.slip).collect(),
        ..Default::default()
    }
}

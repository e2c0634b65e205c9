//! The report of `lcrpim reproduce`: `report.md`, one SVG per figure and
//! convergence plot, one CSV per table.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use crate::contact::law::PairState;
use crate::contact::profile::hertz_line_contact;
use crate::contact::record::PairRecord;
use crate::error::Error;
use crate::mechanics::PlaneMode;
use crate::output::figure::{figure_svg, Panel, Series, Style};
use crate::reproduce::manifest::{Analysis, Manifest, Reference, Study};
use crate::reproduce::CaseRun;
use crate::scene::Scene;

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

/// What the report reads off one interface of a case (last step).
#[derive(Debug, Clone, Default)]
pub struct CaseMetrics {
    /// Interface name.
    pub interface: String,
    /// Pairs, and by state.
    pub pairs: usize,
    /// States counted (`stick`, `slip`, `closed`, `open`, ...).
    pub states: BTreeMap<String, usize>,
    /// Total normal and tangential force on the interface.
    pub normal_force: f64,
    /// Total tangential force.
    pub tangential_force: f64,
    /// Largest pair pressure and where (`x`).
    pub peak_pressure: f64,
    /// Where it is.
    pub peak_x: f64,
    /// Pressure of the pair with the smallest `x`.
    pub first_pressure: f64,
    /// Pressure and shear of the pair with the largest `x`.
    pub last_pressure: f64,
    /// Its shear.
    pub last_shear: f64,
    /// Largest `|slip|`.
    pub max_slip: f64,
    /// Smallest `x` of a pair in `slip`.
    pub slip_start: Option<f64>,
    /// Largest pair spacing (for "within one spacing").
    pub spacing: f64,
    /// Hertz fit of the pairs in compression `(p0, a)`: the summary's
    /// (`InterfaceProfile::hertz_peak`, `hertz_half_width`).
    pub hertz: Option<(f64, f64)>,
    /// Pairs in compression and their length.
    pub contact_length: f64,
}

/// The metrics of every interface of a finished case.
pub fn case_metrics(scene: &Scene, r: &crate::simulation::Results) -> Vec<CaseMetrics> {
    let last = r.pairs.len().saturating_sub(1);
    let step = &r.summary.steps[r.summary.steps.len() - 1];
    scene
        .interfaces
        .iter()
        .enumerate()
        .map(|(i, it)| {
            let recs: &[PairRecord] = r.pairs.get(last).and_then(|s| s.get(i)).map_or(&[], |v| v);
            let mut sorted: Vec<&PairRecord> = recs.iter().collect();
            sorted.sort_by(|a, b| a.x[0].total_cmp(&b.x[0]));
            let mut m = CaseMetrics {
                interface: it.name.clone(),
                pairs: recs.len(),
                normal_force: step.normal_force.get(i).copied().unwrap_or(0.0),
                tangential_force: step.tangential_force.get(i).copied().unwrap_or(0.0),
                ..Default::default()
            };
            for p in &sorted {
                *m.states.entry(p.state.as_str().into()).or_default() += 1;
                if p.pressure > m.peak_pressure {
                    m.peak_pressure = p.pressure;
                    m.peak_x = p.x[0];
                }
                m.max_slip = m.max_slip.max(p.slip.abs());
                if p.state == PairState::Slip {
                    m.slip_start = Some(m.slip_start.map_or(p.x[0], |s: f64| s.min(p.x[0])));
                }
                if !p.state.is_open() && p.pressure > 0.0 {
                    m.contact_length += p.length;
                }
            }
            for w in sorted.windows(2) {
                m.spacing = m
                    .spacing
                    .max((w[1].x[0] - w[0].x[0]).hypot(w[1].x[1] - w[0].x[1]));
            }
            if let (Some(f), Some(l)) = (sorted.first(), sorted.last()) {
                m.first_pressure = f.pressure;
                m.last_pressure = l.pressure;
                m.last_shear = l.shear;
            }
            // The run summary's fit, so that report and summary.json agree.
            m.hertz = step
                .profiles
                .get(i)
                .and_then(|pr| pr.hertz_peak.zip(pr.hertz_half_width));
            m
        })
        .collect()
}

/// Largest `|p / p_ref - 1|` over the closed pairs with `x` in `window`.
pub fn pressure_error(recs: &[PairRecord], reference: &ReferenceCurve, window: [f64; 2]) -> f64 {
    recs.iter()
        .filter(|p| !p.state.is_open() && p.x[0] >= window[0] && p.x[0] <= window[1])
        .filter_map(|p| Some((p.pressure / reference.pressure_at(p.x[0])? - 1.0).abs()))
        .fold(0.0, f64::max)
}

/// The same between two of our runs (the reference's pairs as a curve).
fn records_curve(recs: &[PairRecord]) -> ReferenceCurve {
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

fn pct(v: f64) -> String {
    if v.is_finite() {
        format!("{:+.2} %", 100.0 * v)
    } else {
        "-".into()
    }
}

fn num(v: f64) -> String {
    if !v.is_finite() {
        "-".into()
    } else if v == 0.0 {
        "0".into()
    } else if (1e-3..1e5).contains(&v.abs()) {
        format!("{v:.4}")
    } else {
        format!("{v:.3e}")
    }
}

/// A table: CSV file and Markdown.
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn new(header: &[&str]) -> Self {
        Self {
            header: header.iter().map(|s| s.to_string()).collect(),
            rows: Vec::new(),
        }
    }
    fn markdown(&self) -> String {
        let mut s = format!("| {} |\n|", self.header.join(" | "));
        for _ in &self.header {
            s.push_str("---|");
        }
        s.push('\n');
        for r in &self.rows {
            let _ = writeln!(s, "| {} |", r.join(" | "));
        }
        s
    }
    fn csv(&self) -> Result<Vec<u8>, Error> {
        let mut w = ::csv::Writer::from_writer(Vec::new());
        let e = |e: ::csv::Error| Error::numerical(format!("CSV: {e}"));
        w.write_record(&self.header).map_err(e)?;
        for r in &self.rows {
            w.write_record(r).map_err(e)?;
        }
        w.into_inner()
            .map_err(|e| Error::numerical(format!("CSV: {e}")))
    }
}

struct Out {
    md: String,
    files: Vec<(String, Vec<u8>)>,
}

impl Out {
    fn table(&mut self, name: &str, caption: &str, t: &Table) -> Result<(), Error> {
        let _ = writeln!(
            self.md,
            "{caption} ([`{name}`]({name})):\n\n{}",
            t.markdown()
        );
        self.files.push((name.to_string(), t.csv()?));
        Ok(())
    }
    fn figure(&mut self, name: &str, title: &str, panels: &[Panel]) -> Result<(), Error> {
        let svg = figure_svg(title, panels, 900).map_err(|e| Error::Output {
            path: name.into(),
            message: e,
        })?;
        let _ = writeln!(self.md, "![{title}]({name})\n");
        self.files.push((name.to_string(), svg.into_bytes()));
        Ok(())
    }
}

fn e_star(scene: &Scene) -> f64 {
    let m = &scene.bodies[0].material;
    match scene.analysis.plane {
        PlaneMode::PlaneStrain => m.E / (1.0 - m.nu * m.nu),
        _ => m.E,
    }
}

/// The files of the report: `report.md` first.
pub fn build(
    manifest: &Manifest,
    runs: &[CaseRun],
    base: &Path,
    seconds: f64,
) -> Result<Vec<(String, Vec<u8>)>, Error> {
    let mut out = Out {
        md: String::new(),
        files: Vec::new(),
    };
    let failed: Vec<&CaseRun> = runs.iter().filter(|r| r.results.is_err()).collect();
    let _ = writeln!(
        out.md,
        "# LC-RPIM, paper Section 5 reproduced\n\n\
         Written by `lcrpim reproduce` from `scenes/paper/studies.toml` (the dimensions chosen \
         where the paper's OCR text lost them are in `scenes/paper/README.md`). \
         {} cases in {:.1} s of simulation (wall time, this machine); {} failed.\n",
        runs.len(),
        seconds,
        failed.len()
    );
    for f in &failed {
        let st = &manifest.study[f.study];
        let _ = writeln!(
            out.md,
            "- **failed**: {} / {}: {}",
            st.name,
            st.case[f.case].name,
            f.results.as_ref().err().map_or("", |s| s.as_str())
        );
    }
    out.md.push('\n');
    for (si, st) in manifest.study.iter().enumerate() {
        let mine: Vec<&CaseRun> = runs.iter().filter(|r| r.study == si).collect();
        if mine.is_empty() {
            continue;
        }
        study_section(&mut out, st, &mine, base)?;
    }
    let mut files = vec![("report.md".to_string(), out.md.into_bytes())];
    files.extend(out.files);
    Ok(files)
}

fn study_section(out: &mut Out, st: &Study, runs: &[&CaseRun], base: &Path) -> Result<(), Error> {
    let _ = writeln!(
        out.md,
        "## {} {} ({})\n\nStudy `{}`, base scene `scenes/paper/{}`{}.\n\n{}\n",
        st.section,
        st.title,
        if st.figure.is_empty() {
            "-"
        } else {
            &st.figure
        },
        st.name,
        st.scene,
        if st.figure.is_empty() {
            String::new()
        } else {
            format!(", paper {}", st.figure)
        },
        st.notes.trim()
    );
    let refs: Vec<(&Reference, ReferenceCurve)> = st
        .references
        .iter()
        .map(|r| Ok((r, read_reference(&base.join(&r.file), r.tangential_sign)?)))
        .collect::<Result<_, Error>>()?;
    let ok: Vec<(&CaseRun, &crate::simulation::Results)> = runs
        .iter()
        .filter_map(|r| r.results.as_ref().ok().map(|res| (*r, res)))
        .collect();
    for r in runs.iter().filter(|r| r.results.is_err()) {
        let _ = writeln!(
            out.md,
            "**Case {} failed**: {}\n",
            st.case[r.case].name,
            r.results.as_ref().err().map_or("", |s| s.as_str())
        );
    }
    let Some((first, _)) = ok.first() else {
        return Ok(());
    };
    // Figures: one per interface, a panel per quantity.
    let interfaces: Vec<(usize, String)> = first
        .scene
        .interfaces
        .iter()
        .enumerate()
        .filter(|(_, it)| st.interfaces.is_empty() || st.interfaces.contains(&it.name))
        .map(|(i, it)| (i, it.name.clone()))
        .collect();
    let units = &first.scene.units;
    let lu = units.length.clone().unwrap_or_else(|| "length".into());
    let su = units.stress.clone().unwrap_or_else(|| "stress".into());
    for (ii, iname) in &interfaces {
        let mut panels = Vec::new();
        for q in &st.plots {
            let value = |p: &PairRecord| match q.as_str() {
                "pressure" => p.pressure,
                "shear" => p.shear,
                "slip" => p.slip,
                _ => p.gap,
            };
            let mut series = Vec::new();
            for (run, res) in &ok {
                let Some(recs) = res.pairs.last().and_then(|s| s.get(*ii)) else {
                    continue;
                };
                let mut pts: Vec<(f64, f64)> = recs.iter().map(|p| (p.x[0], value(p))).collect();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                series.push(Series {
                    label: st.case[run.case].name.clone(),
                    points: pts,
                    style: Style::Line,
                });
            }
            for (r, curve) in &refs {
                let ys = match q.as_str() {
                    "pressure" => Some(&curve.pressure),
                    "shear" => Some(&curve.shear),
                    "slip" => Some(&curve.slip),
                    _ => curve.gap.as_ref(),
                };
                if let Some(ys) = ys {
                    series.push(Series {
                        label: r.label.clone(),
                        points: curve.x.iter().copied().zip(ys.iter().copied()).collect(),
                        style: Style::Dashed,
                    });
                }
            }
            if q == "pressure" {
                for (run, _) in &ok {
                    if let Some(h) = run
                        .scene
                        .interfaces
                        .get(*ii)
                        .and_then(|it| it.hertz.as_ref())
                    {
                        let (a, p0) = hertz_line_contact(h.load, h.radius, e_star(&run.scene));
                        series.push(Series {
                            label: format!("Hertz, F = {}", h.load),
                            points: (0..=100)
                                .map(|k| {
                                    let x = a * k as f64 / 100.0;
                                    (x, p0 * (1.0 - (x / a).powi(2)).max(0.0).sqrt())
                                })
                                .collect(),
                            style: Style::Dashed,
                        });
                    }
                }
            }
            panels.push(Panel {
                caption: format!("{q} along '{iname}'"),
                x_label: format!("x ({lu})"),
                y_label: if q == "slip" || q == "gap" {
                    format!("{q} ({lu})")
                } else {
                    format!("{q} ({su})")
                },
                log: false,
                series,
            });
        }
        out.figure(
            &format!("{}-{iname}.svg", st.name),
            &if st.figure.is_empty() {
                format!("{}: interface '{iname}'", st.title)
            } else {
                format!("{} ({}): interface '{iname}'", st.title, st.figure)
            },
            &panels,
        )?;
    }
    // The common table.
    let mut t = Table::new(&[
        "case",
        "nodes",
        "seconds",
        "interface",
        "pairs",
        "states",
        "normal force",
        "tangential force",
        "p first",
        "p peak",
        "x of peak",
        "max |slip|",
        "slip from x",
        "vs reference",
        "ref slip from x",
        "worst balance",
    ]);
    for (run, res) in &ok {
        let case = &st.case[run.case];
        let step = &res.summary.steps[res.summary.steps.len() - 1];
        let balance = step
            .checks
            .force_balance
            .value
            .max(step.checks.moment_balance.value);
        for (m, (ii, _)) in case_metrics(&run.scene, res)
            .iter()
            .enumerate()
            .filter(|(i, _)| interfaces.iter().any(|(j, _)| j == i))
            .map(|(i, m)| (m, (i, ())))
        {
            let (vs, rslip) = match (case.reference, st.window) {
                (Some(k), Some(w)) => {
                    let recs = &res.pairs[res.pairs.len() - 1][ii];
                    (
                        format!(
                            "{} ({})",
                            pct(pressure_error(recs, &refs[k].1, w)),
                            refs[k].0.label
                        ),
                        refs[k].1.slip_start().map_or("-".into(), num),
                    )
                }
                _ => ("-".into(), "-".into()),
            };
            let states: Vec<String> = m.states.iter().map(|(k, v)| format!("{k} {v}")).collect();
            t.rows.push(vec![
                case.name.clone(),
                run.nodes().to_string(),
                format!("{:.3}", run.seconds),
                m.interface.clone(),
                m.pairs.to_string(),
                states.join(", "),
                num(m.normal_force),
                num(m.tangential_force),
                num(m.first_pressure),
                num(m.peak_pressure),
                num(m.peak_x),
                num(m.max_slip),
                m.slip_start.map_or("-".into(), num),
                vs,
                rslip,
                format!("{balance:.1e}"),
            ]);
        }
    }
    let window = st
        .window
        .map_or(String::new(), |w| format!("; 'vs reference' is the largest |p / p_ref - 1| over the closed pairs with {} <= x <= {}", w[0], w[1]));
    out.table(
        &format!("{}.csv", st.name),
        &format!(
            "Per case and interface, after the last step (forces per unit thickness; 'worst balance' is the largest relative force or moment imbalance of any body{window})"
        ),
        &t,
    )?;
    match st.analysis {
        Analysis::Profiles => {}
        Analysis::Hertz => hertz_tables(out, st, &ok, &refs)?,
        Analysis::Spread => spread_table(out, st, &ok)?,
        Analysis::Refinement => refinement_table(out, st, &ok)?,
    }
    if st.convergence.is_some() {
        convergence(out, st, &ok, &refs)?;
    }
    Ok(())
}

fn hertz_tables(
    out: &mut Out,
    st: &Study,
    ok: &[(&CaseRun, &crate::simulation::Results)],
    refs: &[(&Reference, ReferenceCurve)],
) -> Result<(), Error> {
    let mut t2 = Table::new(&[
        "case",
        "F",
        "nodes",
        "Hertz p0",
        "CalculiX p0",
        "paper ABAQUS p0",
        "paper LC-RPIM p0",
        "ours p0",
        "CalculiX vs Hertz",
        "paper LC-RPIM vs Hertz",
        "ours vs Hertz",
        "ours vs CalculiX",
    ]);
    let mut t3 = Table::new(&[
        "case",
        "F",
        "nodes",
        "Hertz a",
        "CalculiX a",
        "paper ABAQUS a",
        "paper LC-RPIM a",
        "ours a",
        "CalculiX vs Hertz",
        "paper LC-RPIM vs Hertz",
        "ours vs Hertz",
        "ours vs CalculiX",
    ]);
    for (run, res) in ok {
        let case = &st.case[run.case];
        let Some(h) = run.scene.interfaces[0].hertz.as_ref() else {
            continue;
        };
        let (a_h, p0_h) = hertz_line_contact(h.load, h.radius, e_star(&run.scene));
        let m = &case_metrics(&run.scene, res)[0];
        let (p0, a) = m.hertz.unwrap_or((f64::NAN, f64::NAN));
        let ccx = case
            .reference
            .and_then(|k| refs[k].1.json.as_ref())
            .map(|j| {
                (
                    j.get("p0").and_then(|v| v.as_f64()).unwrap_or(f64::NAN),
                    j.get("a").and_then(|v| v.as_f64()).unwrap_or(f64::NAN),
                )
            })
            .unwrap_or((f64::NAN, f64::NAN));
        let d = |k: &str| case.data.get(k).copied().unwrap_or(f64::NAN);
        let rel = |x: f64, r: f64| x / r - 1.0;
        t2.rows.push(vec![
            case.name.clone(),
            num(h.load),
            run.nodes().to_string(),
            num(p0_h),
            num(ccx.0),
            num(d("abaqus_p0")),
            num(d("paper_p0")),
            num(p0),
            pct(rel(ccx.0, p0_h)),
            pct(rel(d("paper_p0"), p0_h)),
            pct(rel(p0, p0_h)),
            pct(rel(p0, ccx.0)),
        ]);
        t3.rows.push(vec![
            case.name.clone(),
            num(h.load),
            run.nodes().to_string(),
            num(a_h),
            num(ccx.1),
            num(d("abaqus_a")),
            num(d("paper_a")),
            num(a),
            pct(rel(ccx.1, a_h)),
            pct(rel(d("paper_a"), a_h)),
            pct(rel(a, a_h)),
            pct(rel(a, ccx.1)),
        ]);
    }
    out.table(
        &format!("{}-table2.csv", st.name),
        "Table 2, peak pressure p0 (ours: the least-squares Hertz ellipse through the pairs in compression, distances from the first contact point, as in summary.json; CalculiX: its `p0`)",
        &t2,
    )?;
    out.table(
        &format!("{}-table3.csv", st.name),
        "Table 3, contact half-width a (ours: the fitted ellipse's zero; CalculiX: its last node in contact)",
        &t3,
    )
}

fn spread_table(
    out: &mut Out,
    st: &Study,
    ok: &[(&CaseRun, &crate::simulation::Results)],
) -> Result<(), Error> {
    let Some((c0, r0)) = ok.first() else {
        return Ok(());
    };
    let m0 = case_metrics(&c0.scene, r0);
    let mut t = Table::new(&[
        "case",
        "p peak",
        "p peak vs first case",
        "max |slip|",
        "max |slip| vs first case",
        "largest |p - p_first case| / p peak of first case (pair by pair, by x)",
    ]);
    let mut spread_p: f64 = 0.0;
    let mut spread_s: f64 = 0.0;
    let mut spread_profile: f64 = 0.0;
    let first_curve = records_curve(&r0.pairs[r0.pairs.len() - 1][0]);
    for (run, res) in ok {
        let m = &case_metrics(&run.scene, res)[0];
        let dp = m.peak_pressure / m0[0].peak_pressure - 1.0;
        let ds = m.max_slip / m0[0].max_slip - 1.0;
        let prof = res.pairs[res.pairs.len() - 1][0]
            .iter()
            .filter_map(|p| Some((p.pressure - first_curve.pressure_at(p.x[0])?).abs()))
            .fold(0.0, f64::max)
            / m0[0].peak_pressure;
        spread_p = spread_p.max(dp.abs());
        spread_s = spread_s.max(ds.abs());
        spread_profile = spread_profile.max(prof);
        t.rows.push(vec![
            st.case[run.case].name.clone(),
            num(m.peak_pressure),
            pct(dp),
            num(m.max_slip),
            pct(ds),
            pct(prof),
        ]);
    }
    out.table(
        &format!("{}-spread.csv", st.name),
        &format!(
            "Spread over the cases against the first: peak pressure up to {}, largest slip up to {}, pressure profile up to {} of the peak",
            pct(spread_p),
            pct(spread_s),
            pct(spread_profile)
        ),
        &t,
    )
}

fn refinement_table(
    out: &mut Out,
    st: &Study,
    ok: &[(&CaseRun, &crate::simulation::Results)],
) -> Result<(), Error> {
    let mut t = Table::new(&[
        "case",
        "nodes",
        "interface",
        "normal force",
        "change",
        "tangential force",
        "change (of the normal force)",
        "contact length",
        "change",
    ]);
    let mut prev: Option<Vec<CaseMetrics>> = None;
    for (run, res) in ok {
        let ms = case_metrics(&run.scene, res);
        for (k, m) in ms.iter().enumerate() {
            let (dn, dt, dl) = match prev.as_ref().and_then(|p| p.get(k)) {
                Some(p) => (
                    pct(m.normal_force / p.normal_force - 1.0),
                    pct((m.tangential_force - p.tangential_force) / p.normal_force.abs()),
                    pct(m.contact_length / p.contact_length - 1.0),
                ),
                None => ("-".into(), "-".into(), "-".into()),
            };
            t.rows.push(vec![
                st.case[run.case].name.clone(),
                run.nodes().to_string(),
                m.interface.clone(),
                num(m.normal_force),
                dn,
                num(m.tangential_force),
                dt,
                num(m.contact_length),
                dl,
            ]);
        }
        prev = Some(ms);
    }
    out.table(
        &format!("{}-refinement.csv", st.name),
        "Interface totals under refinement (each case against the one before)",
        &t,
    )
}

/// A convergence curve: its label, (nodes, error) and (seconds, error).
type ConvergenceCurve = (String, Vec<(f64, f64)>, Vec<(f64, f64)>);

fn convergence(
    out: &mut Out,
    st: &Study,
    ok: &[(&CaseRun, &crate::simulation::Results)],
    refs: &[(&Reference, ReferenceCurve)],
) -> Result<(), Error> {
    let Some(c) = &st.convergence else {
        return Ok(());
    };
    let window = st.window.unwrap_or([f64::NEG_INFINITY, f64::INFINITY]);
    let (ref_curve, ref_label, ours_to_skip) = match c.reference {
        Some(k) => (refs[k].1.clone(), refs[k].0.label.clone(), None),
        None => {
            let (run, res) = ok[ok.len() - 1];
            (
                records_curve(&res.pairs[res.pairs.len() - 1][0]),
                format!("our finest run ({})", st.case[run.case].name),
                Some(run.case),
            )
        }
    };
    let ref_p0 = ref_curve
        .json
        .as_ref()
        .and_then(|j| j.get("p0"))
        .and_then(|v| v.as_f64())
        .unwrap_or(f64::NAN);
    let error = |res: &crate::simulation::Results, run: &CaseRun| -> f64 {
        match c.metric.as_str() {
            "hertz_p0" => case_metrics(&run.scene, res)[0]
                .hertz
                .map_or(f64::NAN, |(p0, _)| (p0 / ref_p0 - 1.0).abs()),
            _ => pressure_error(&res.pairs[res.pairs.len() - 1][0], &ref_curve, window),
        }
    };
    let mut t = Table::new(&["run", "nodes", "wall s", "error"]);
    // One curve per `series` of the cases, in their order.
    let mut ours: Vec<ConvergenceCurve> = Vec::new();
    for (run, res) in ok {
        if Some(run.case) == ours_to_skip {
            continue;
        }
        let e = error(res, run);
        let n = run.nodes() as f64;
        let label = st.case[run.case]
            .series
            .clone()
            .unwrap_or_else(|| "LC-RPIM".into());
        let k = match ours.iter().position(|s| s.0 == label) {
            Some(k) => k,
            None => {
                ours.push((label, Vec::new(), Vec::new()));
                ours.len() - 1
            }
        };
        ours[k].1.push((n, e));
        ours[k].2.push((run.seconds, e));
        t.rows.push(vec![
            format!("LC-RPIM {}", st.case[run.case].name),
            run.nodes().to_string(),
            format!("{:.3}", run.seconds),
            format!("{e:.3e}"),
        ]);
    }
    let mut ccx_n = Vec::new();
    let mut ccx_t = Vec::new();
    for &k in &c.others {
        let (r, curve) = &refs[k];
        let e = match c.metric.as_str() {
            "hertz_p0" => curve
                .json
                .as_ref()
                .and_then(|j| j.get("p0"))
                .and_then(|v| v.as_f64())
                .map_or(f64::NAN, |p| (p / ref_p0 - 1.0).abs()),
            _ => {
                // Nodes of the reference as pairs: pressure at its nodes.
                curve
                    .x
                    .iter()
                    .zip(&curve.pressure)
                    .filter(|(x, _)| **x >= window[0] && **x <= window[1])
                    .filter_map(|(&x, &p)| Some((p / ref_curve.pressure_at(x)? - 1.0).abs()))
                    .fold(0.0, f64::max)
            }
        };
        if let (Some(n), Some(s)) = (r.nodes, r.seconds) {
            ccx_n.push((n, e));
            ccx_t.push((s, e));
        }
        t.rows.push(vec![
            r.label.clone(),
            r.nodes.map_or("-".into(), |n| format!("{n}")),
            r.seconds.map_or("-".into(), |s| format!("{s}")),
            format!("{e:.3e}"),
        ]);
    }
    let what = match c.metric.as_str() {
        "hertz_p0" => "|p0 / p0_ref - 1|".to_string(),
        _ => format!(
            "max |p / p_ref - 1| for {} <= x <= {}",
            window[0], window[1]
        ),
    };
    let mk = |pts: Vec<(f64, f64)>, label: &str| Series {
        label: label.into(),
        points: pts,
        style: Style::Line,
    };
    let panels = [
        Panel {
            caption: format!("error ({what}) against {ref_label} vs nodes"),
            x_label: "nodes".into(),
            y_label: "relative error".into(),
            log: true,
            series: ours
                .iter()
                .map(|s| mk(s.1.clone(), &s.0))
                .chain(std::iter::once(mk(ccx_n, "CalculiX 2.20")))
                .collect(),
        },
        Panel {
            caption: "the same vs wall time (LC-RPIM: simulate; CalculiX: ccx, 1 thread)".into(),
            x_label: "wall time (s)".into(),
            y_label: "relative error".into(),
            log: true,
            series: ours
                .iter()
                .map(|s| mk(s.2.clone(), &s.0))
                .chain(std::iter::once(mk(ccx_t, "CalculiX 2.20")))
                .collect(),
        },
    ];
    out.figure(
        &format!("{}-convergence.svg", st.name),
        &format!("{}: error against {ref_label}", st.title),
        &panels,
    )?;
    out.table(
        &format!("{}-convergence.csv", st.name),
        &format!("Convergence and cost ({what} against {ref_label}; CalculiX wall times as given with each reference (`seconds` in studies.toml, from `shared/reference/ccx/README.md` or the study's notes), not measured beside ours)"),
        &t,
    )
}

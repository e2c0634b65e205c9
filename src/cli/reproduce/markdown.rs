//! The report of `lcrpim reproduce`: `report.md`, one SVG per figure and
//! convergence plot, one CSV per table.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use crate::cli::reproduce::cattaneo::cattaneo_mindlin_tables;
use crate::cli::reproduce::convergence::convergence;
use crate::cli::reproduce::manifest::{Analysis, Manifest, Reference, Study};
use crate::cli::reproduce::metrics::case_metrics;
use crate::cli::reproduce::out::{e_star, Out};
use crate::cli::reproduce::reference::{pressure_error, read_reference, ReferenceCurve};
use crate::cli::reproduce::table::{num, pct, Table};
use crate::cli::reproduce::tables::{hertz_tables, refinement_table, spread_table};
use crate::cli::reproduce::CaseRun;
use lcrpim::contact::profile::hertz_line_contact;
use lcrpim::contact::record::PairRecord;
use lcrpim::error::Error;
use lcrpim::output::figure::{Panel, Series, Style};

/// A study's runs that succeeded, with their results.
type Solved<'a> = [(&'a CaseRun, &'a lcrpim::simulation::Results)];
/// A study's base scene as a path from the repository root (`scene` is
/// relative to `scenes/paper/`, where the manifest is).
fn scene_shown(scene: &str) -> String {
    let mut parts = vec!["scenes", "paper"];
    for part in scene.split('/') {
        match part {
            ".." => {
                parts.pop();
            }
            "." => {}
            _ => parts.push(part),
        }
    }
    parts.join("/")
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
        "## {} {} ({})\n\nStudy `{}`, base scene `{}`{}.\n\n{}\n",
        st.section,
        st.title,
        if st.figure.is_empty() {
            "-"
        } else {
            &st.figure
        },
        st.name,
        scene_shown(&st.scene),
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
    let ok: Vec<(&CaseRun, &lcrpim::simulation::Results)> = runs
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
    let interfaces = interface_figures(out, st, first, &ok, &refs)?;
    common_table(out, st, &ok, &refs, &interfaces)?;
    match st.analysis {
        Analysis::Profiles => {}
        Analysis::Hertz => hertz_tables(out, st, &ok, &refs)?,
        Analysis::Spread => spread_table(out, st, &ok)?,
        Analysis::Refinement => refinement_table(out, st, &ok)?,
        Analysis::CattaneoMindlin => cattaneo_mindlin_tables(out, st, &ok)?,
    }
    if st.convergence.is_some() {
        convergence(out, st, &ok, &refs)?;
    }
    Ok(())
}

/// One figure per interface of the study, a panel per quantity; returns
/// the interfaces (index, name).
fn interface_figures(
    out: &mut Out,
    st: &Study,
    first: &CaseRun,
    ok: &Solved<'_>,
    refs: &[(&Reference, ReferenceCurve)],
) -> Result<Vec<(usize, String)>, Error> {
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
        // Along x, or along y for an interface that runs vertically (the
        // coordinate of the pairs' larger spread).
        let spread = |d: usize| {
            let v = ok
                .iter()
                .filter_map(|(_, res)| res.pairs.last()?.get(*ii))
                .flatten()
                .map(|p| p.x[d]);
            v.clone().fold(f64::NEG_INFINITY, f64::max) - v.fold(f64::INFINITY, f64::min)
        };
        let axis = usize::from(spread(1) > spread(0));
        let axis_name = ["x", "y"][axis];
        let mut panels = Vec::new();
        for q in &st.plots {
            let value = |p: &PairRecord| match q.as_str() {
                "pressure" => p.pressure,
                "shear" => p.shear,
                "slip" => p.slip,
                _ => p.gap,
            };
            let mut series = Vec::new();
            // The colour (solid series) of each case, for its reference
            // and its Hertz curve.
            let mut colour_of = BTreeMap::new();
            for (run, res) in ok {
                let Some(recs) = res.pairs.last().and_then(|s| s.get(*ii)) else {
                    continue;
                };
                colour_of.insert(run.case, series.len());
                let mut pts: Vec<(f64, f64)> = recs.iter().map(|p| (p.x[axis], value(p))).collect();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                series.push(Series {
                    label: st.case[run.case].name.clone(),
                    points: pts,
                    style: Style::Line,
                });
            }
            for (k, (r, curve)) in refs.iter().enumerate() {
                let case = ok
                    .iter()
                    .find(|(run, _)| st.case[run.case].reference == Some(k))
                    .and_then(|(run, _)| colour_of.get(&run.case));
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
                        style: case.map_or(Style::Dashed, |&c| Style::DashedLike(c)),
                    });
                }
            }
            if q == "pressure" {
                for (run, _) in ok {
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
                            style: colour_of
                                .get(&run.case)
                                .map_or(Style::Dashed, |&c| Style::DottedLike(c)),
                        });
                    }
                }
            }
            // A quantity that is zero everywhere (shear on a frictionless
            // interface) gets no panel of zeros.
            if series.iter().all(|s| s.points.iter().all(|p| p.1 == 0.0)) {
                continue;
            }
            panels.push(Panel {
                caption: format!("{q} along '{iname}'"),
                x_label: format!("{axis_name} ({lu})"),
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
    Ok(interfaces)
}

/// The table every study has: per case and interface, after the last step.
fn common_table(
    out: &mut Out,
    st: &Study,
    ok: &Solved<'_>,
    refs: &[(&Reference, ReferenceCurve)],
    interfaces: &[(usize, String)],
) -> Result<(), Error> {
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
    for (run, res) in ok {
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
    )
}

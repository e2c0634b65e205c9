//! The convergence studies: error against a reference vs nodes and wall
//! time, a plot and a table.

use crate::cli::reproduce::manifest::{Reference, Study};
use crate::cli::reproduce::metrics::case_metrics;
use crate::cli::reproduce::out::Out;
use crate::cli::reproduce::reference::{pressure_error, records_curve, ReferenceCurve};
use crate::cli::reproduce::table::Table;
use crate::cli::reproduce::CaseRun;
use lcrpim::error::Error;
use lcrpim::output::figure::{Panel, Series, Style};

/// A convergence curve: its label, (nodes, error) and (seconds, error).
type ConvergenceCurve = (String, Vec<(f64, f64)>, Vec<(f64, f64)>);

pub(crate) fn convergence(
    out: &mut Out,
    st: &Study,
    ok: &[(&CaseRun, &lcrpim::simulation::Results)],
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
    let error = |res: &lcrpim::simulation::Results, run: &CaseRun| -> f64 {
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

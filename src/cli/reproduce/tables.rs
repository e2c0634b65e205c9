//! The tables of the Hertz, spread (Table 1) and refinement studies.

use crate::cli::reproduce::manifest::{Reference, Study};
use crate::cli::reproduce::metrics::{case_metrics, CaseMetrics};
use crate::cli::reproduce::out::{e_star, Out};
use crate::cli::reproduce::reference::{records_curve, ReferenceCurve};
use crate::cli::reproduce::table::{num, pct, Table};
use crate::cli::reproduce::CaseRun;
use lcrpim::contact::profile::hertz_line_contact;
use lcrpim::error::Error;

pub(crate) fn hertz_tables(
    out: &mut Out,
    st: &Study,
    ok: &[(&CaseRun, &lcrpim::simulation::Results)],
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

pub(crate) fn spread_table(
    out: &mut Out,
    st: &Study,
    ok: &[(&CaseRun, &lcrpim::simulation::Results)],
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

pub(crate) fn refinement_table(
    out: &mut Out,
    st: &Study,
    ok: &[(&CaseRun, &lcrpim::simulation::Results)],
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

//! The Cattaneo-Mindlin study: per case (a grid) and step, the stick zone
//! fitted to the stuck pairs against `a sqrt(1 - Q / (mu P))`, the shear
//! against Cattaneo-Mindlin, the unloading step against Mindlin-Deresiewicz
//! (all through [`lcrpim::contact::cattaneo_mindlin`], as the scene's test),
//! and a plot of `shear / (mu p0)` against `x / a` with the theory.

use crate::cli::reproduce::manifest::Study;
use crate::cli::reproduce::out::Out;
use crate::cli::reproduce::table::{num, pct, Table};
use crate::cli::reproduce::CaseRun;
use lcrpim::contact::cattaneo_mindlin::{
    loading_shear, loading_step, unloading_shear, unloading_step, CattaneoContact, LoadingStep,
    UnloadingStep,
};
use lcrpim::error::Error;
use lcrpim::mechanics::PlaneMode;
use lcrpim::output::figure::{Panel, Series, Style};
use lcrpim::scene::schema::GeometrySpec;
use lcrpim::scene::Scene;
use lcrpim::simulation::Results;

/// A step of a case, read against the theory.
enum StepReading {
    Loading(LoadingStep),
    Unloading(UnloadingStep),
    /// Loaded again after an unloading: no closed-form answer here.
    Reloading,
}

/// The contact of the scene's first interface: its `mu`, the contact
/// modulus of its two bodies and their effective radius (both must be
/// sectors or disks).
fn contact_of(scene: &Scene, study: &str) -> Result<CattaneoContact, Error> {
    let field = format!("study '{study}'");
    let it = scene
        .interfaces
        .first()
        .ok_or_else(|| Error::scene(&field, "Cattaneo-Mindlin needs an interface"))?;
    let mut compliance = 0.0;
    let mut curvature = 0.0;
    for name in [&it.body1, &it.body2] {
        let body = scene
            .bodies
            .iter()
            .find(|b| &b.name == name)
            .ok_or_else(|| {
                Error::scene(
                    &field,
                    format!("Cattaneo-Mindlin needs two elastic bodies; '{name}' is not one"),
                )
            })?;
        let GeometrySpec::Sector { radius, .. } = body.geometry else {
            return Err(Error::scene(
                &field,
                format!("Cattaneo-Mindlin needs cylinders: body '{name}' is not a sector"),
            ));
        };
        let m = &body.material;
        compliance += match scene.analysis.plane.mode() {
            PlaneMode::PlaneStrain => (1.0 - m.nu * m.nu) / m.E,
            _ => 1.0 / m.E,
        };
        curvature += 1.0 / radius;
    }
    Ok(CattaneoContact {
        mu: it.mu,
        e_star: 1.0 / compliance,
        radius: 1.0 / curvature,
    })
}

/// Every step of a case against the theory: loading while `|Q|` grows,
/// Mindlin-Deresiewicz while it falls from its peak.
fn read_steps(res: &Results, contact: &CattaneoContact) -> Vec<StepReading> {
    let mut readings = Vec::new();
    let mut peak: Option<(usize, f64)> = None;
    let mut unloaded = false;
    for (k, step) in res.summary.steps.iter().enumerate() {
        let (p, q) = (step.normal_force[0], step.tangential_force[0].abs());
        let pairs = &res.pairs[k][0];
        let reading = match peak {
            Some((kp, q_star)) if q < q_star => {
                unloaded = true;
                StepReading::Unloading(unloading_step(
                    &res.pairs[kp][0],
                    pairs,
                    p,
                    q_star,
                    q,
                    contact,
                ))
            }
            _ if unloaded => StepReading::Reloading,
            _ => {
                peak = Some((k, q));
                StepReading::Loading(loading_step(pairs, p, q, contact))
            }
        };
        readings.push(reading);
    }
    readings
}

/// The study's tables and plot (the last case solved is plotted).
pub(crate) fn cattaneo_mindlin_tables(
    out: &mut Out,
    st: &Study,
    ok: &[(&CaseRun, &Results)],
) -> Result<(), Error> {
    let mut loading = Table::new(&[
        "case",
        "nodes",
        "seconds",
        "step",
        "Q / (mu P)",
        "a (Hertz)",
        "c theory",
        "c fitted",
        "c / c_theory - 1",
        "shear error / (mu p0)",
        "at the stick-slip transition",
    ]);
    let mut unloading = Table::new(&[
        "case",
        "nodes",
        "step",
        "Q* / (mu P)",
        "Q / (mu P)",
        "c*",
        "pairs in reversed slip",
        "of them not reversed",
        "shear error / (mu p0), away from c*",
    ]);
    let mut last = None;
    for (run, res) in ok {
        let contact = contact_of(&run.scene, &st.name)?;
        let readings = read_steps(res, &contact);
        let case = &st.case[run.case].name;
        for (k, reading) in readings.iter().enumerate() {
            match reading {
                StepReading::Loading(s) => {
                    let (fitted, error) = match &s.c_fitted {
                        Ok(c) => (num(*c), pct(c / s.c_theory - 1.0)),
                        Err(e) => ("-".into(), e.clone()),
                    };
                    loading.rows.push(vec![
                        case.clone(),
                        run.nodes().to_string(),
                        format!("{:.3}", run.seconds),
                        (k + 1).to_string(),
                        format!("{:.3}", s.ratio),
                        num(s.a),
                        num(s.c_theory),
                        fitted,
                        error,
                        format!("{:.4}", s.shear_error),
                        format!("{:.4}", s.transition_error),
                    ]);
                }
                StepReading::Unloading(u) => unloading.rows.push(vec![
                    case.clone(),
                    run.nodes().to_string(),
                    (k + 1).to_string(),
                    format!("{:.3}", u.peak_ratio),
                    format!("{:.3}", u.ratio),
                    num(u.c_star),
                    u.reversed.to_string(),
                    u.not_reversed.to_string(),
                    format!("{:.4}", u.shear_error),
                ]),
                StepReading::Reloading => {}
            }
        }
        last = Some((*run, *res, contact, readings));
    }
    out.table(
        &format!("{}-stick-zone.csv", st.name),
        "Loading steps under refinement: the stick zone's half-width c fitted to the stuck pairs' \
         slip deficit (its square is linear in x^2) against a sqrt(1 - Q / (mu P)), a and p0 from \
         Hertz for the measured P; the largest shear error over the slip zones and the stick zone \
         below 0.9 c, and over the rest (the theory's kink at c)",
        &loading,
    )?;
    if !unloading.rows.is_empty() {
        out.table(
            &format!("{}-unloading.csv", st.name),
            "Unloading (Mindlin-Deresiewicz): Q taken back from its peak Q*; slip reverses beyond \
             c* = a sqrt(1 - (Q* - Q) / (2 mu P)); the shear error away from c* (0.1 a)",
            &unloading,
        )?;
    }
    if let Some((run, res, contact, readings)) = last {
        let panels = profile_panels(res, &contact, &readings);
        out.figure(
            &format!("{}-shear.svg", st.name),
            &format!(
                "Cattaneo-Mindlin, {}: shear / (mu p0), theory dotted",
                st.case[run.case].name
            ),
            &panels,
        )?;
    }
    Ok(())
}

/// One step's curve in the plot: its panel (0 loading, 1 unloading),
/// Hertz's `a` and `p0`, its legend, and the theory's `tau / (mu p0)` at `x`.
struct StepCurve {
    panel: usize,
    a: f64,
    p0: f64,
    label: String,
    theory: Box<dyn Fn(f64) -> f64>,
}

/// Below this `Q / (mu P)` a step has no tangential load (round-off).
const NO_TANGENTIAL_LOAD: f64 = 1e-6;

/// Two panels: the loading steps with `Q > 0` and the unloading steps,
/// each with its theory dotted in its colour.
fn profile_panels(
    res: &Results,
    contact: &CattaneoContact,
    readings: &[StepReading],
) -> Vec<Panel> {
    let mut panels = [
        ("loading: Cattaneo-Mindlin", Vec::new()),
        ("unloading: Mindlin-Deresiewicz", Vec::new()),
    ];
    // The direction of the load: the central shear's sign at the peak.
    let mut sign = 1.0;
    for (k, reading) in readings.iter().enumerate() {
        let pairs = &res.pairs[k][0];
        let curve = match reading {
            StepReading::Loading(s) if s.ratio > NO_TANGENTIAL_LOAD => {
                if let Some(centre) = pairs
                    .iter()
                    .min_by(|x, y| x.x[0].abs().total_cmp(&y.x[0].abs()))
                {
                    sign = centre.shear.signum();
                }
                let (a, c) = (s.a, s.c_theory);
                StepCurve {
                    panel: 0,
                    a,
                    p0: s.p0,
                    label: format!("step {}, Q/(mu P) = {:.2}", k + 1, s.ratio),
                    theory: Box::new(move |x| loading_shear(a, c, x)),
                }
            }
            StepReading::Unloading(u) => {
                let (a, c, c_star) = (u.a, u.c, u.c_star);
                StepCurve {
                    panel: 1,
                    a,
                    p0: u.p0,
                    label: format!(
                        "step {}, Q/(mu P) = {:.2} after {:.2}",
                        k + 1,
                        u.ratio,
                        u.peak_ratio
                    ),
                    theory: Box::new(move |x| unloading_shear(a, c, c_star, x)),
                }
            }
            _ => continue,
        };
        let StepCurve {
            panel,
            a,
            p0,
            label,
            theory,
        } = curve;
        let mut points: Vec<(f64, f64)> = pairs
            .iter()
            .filter(|pr| pr.x[0].abs() <= 1.2 * a)
            .map(|pr| (pr.x[0] / a, sign * pr.shear / (contact.mu * p0)))
            .collect();
        points.sort_by(|u, v| u.0.total_cmp(&v.0));
        let series = &mut panels[panel].1;
        let colour = series.len() / 2;
        series.push(Series {
            label,
            points,
            style: Style::Line,
        });
        series.push(Series {
            label: format!("theory, step {}", k + 1),
            points: (-100..=100)
                .map(|i| {
                    let x = a * i as f64 / 100.0;
                    (x / a, theory(x))
                })
                .collect(),
            style: Style::DottedLike(colour),
        });
    }
    panels
        .into_iter()
        .filter(|(_, series)| !series.is_empty())
        .map(|(caption, series)| Panel {
            caption: caption.into(),
            x_label: "x / a".into(),
            y_label: "shear / (mu p0)".into(),
            log: false,
            series,
        })
        .collect()
}

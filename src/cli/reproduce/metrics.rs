//! What the report reads off each interface of a finished case.

use std::collections::BTreeMap;

use lcrpim::contact::law::PairState;
use lcrpim::contact::record::PairRecord;
use lcrpim::scene::Scene;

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
    /// (`InterfaceProfile::hertz_fit`).
    pub hertz: Option<(f64, f64)>,
    /// Pairs in compression and their length.
    pub contact_length: f64,
}

/// The metrics of every interface of a finished case.
pub fn case_metrics(scene: &Scene, r: &lcrpim::simulation::Results) -> Vec<CaseMetrics> {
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
                .and_then(|pr| pr.hertz_fit)
                .map(|f| (f.peak, f.half_width));
            m
        })
        .collect()
}

//! A step's pair results in the scene's terms: every pair in global
//! numbering (the supported ones with their prescribed gaps), the records
//! and totals per interface, and the interface summaries.

use std::collections::BTreeMap;

use nalgebra::DVector;

use crate::contact::law::{PairState, STATE_REL_TOL};
use crate::contact::pairs::{supported_gap, ContactPair};
use crate::contact::record::PairRecord;
use crate::contact::{ContactModel, PairResult, StepReport};
use crate::scene::Problem;
use crate::simulation::pairing::PairMap;
use crate::simulation::summary::InterfaceSummary;

/// What the pairs of a step add up to.
pub(crate) struct PairTotals {
    /// `sum L_c tau_n` per interface.
    pub(crate) normal: Vec<f64>,
    /// `sum L_c tau_s` per interface.
    pub(crate) tangential: Vec<f64>,
    /// Pairs per state name.
    pub(crate) states: BTreeMap<String, usize>,
    /// `C tau`: the pair forces over the global unknowns.
    pub(crate) contact_force: DVector<f64>,
}

/// Per interface the step's pair records, and their totals.
pub(crate) fn pair_records(
    interfaces: &[Vec<ContactPair>],
    results: &[PairResult],
    ndof: usize,
) -> (Vec<Vec<PairRecord>>, PairTotals) {
    let mut off = 0;
    let mut step_records = Vec::new();
    let mut totals = PairTotals {
        normal: Vec::new(),
        tangential: Vec::new(),
        states: BTreeMap::new(),
        contact_force: DVector::zeros(ndof),
    };
    let fc = &mut totals.contact_force;
    for pairs in interfaces {
        let mut recs = Vec::new();
        let (mut sn, mut st) = (0.0, 0.0);
        for (j, p) in pairs.iter().enumerate() {
            let r = results[off + j];
            sn += p.rows.length * r.pressure;
            st += p.rows.length * r.shear;
            for &(d, v) in &p.rows.normal {
                fc[d] += p.rows.length * r.pressure * v;
            }
            for &(d, v) in &p.rows.tangential {
                fc[d] += p.rows.length * r.shear * v;
            }
            *totals
                .states
                .entry(r.state.as_str().to_string())
                .or_insert(0) += 1;
            recs.push(PairRecord {
                pair: j,
                x: p.x,
                normal: p.normal,
                pressure: r.pressure,
                shear: r.shear,
                gap: r.gap,
                slip: r.slip,
                state: r.state,
                length: p.rows.length,
            });
        }
        off += pairs.len();
        totals.normal.push(sn);
        totals.tangential.push(st);
        step_records.push(recs);
    }
    (step_records, totals)
}

/// Per interface: pairs, LCP rows, dropped tangential rows, supported
/// pairs and the law.
pub(crate) fn interface_summaries(
    problem: &Problem,
    interfaces: &[Vec<ContactPair>],
    pair_map: &PairMap,
    model: &ContactModel,
) -> Vec<InterfaceSummary> {
    let dropped = model.tangential_dropped();
    let forms = model.layout().map(|l| l.forms.clone()).unwrap_or_default();
    let (mut first, mut first_model) = (0, 0);
    let mut out = Vec::new();
    for (it, p) in problem.interfaces.iter().zip(interfaces) {
        let global = first..first + p.len();
        let in_model = global
            .clone()
            .filter(|&g| !pair_map.is_supported(g))
            .count();
        let range = first_model..first_model + in_model;
        let notes = global
            .filter(|&g| pair_map.is_supported(g))
            .map(|g| {
                format!(
                    "{}: the supports prescribe its normal motion, so it has no LCP row and \
                     carries no traction (state open if its gap is open, else supported: the \
                     support carries the contact reaction)",
                    pair_map.where_is[g]
                )
            })
            .collect();
        out.push(InterfaceSummary {
            name: it.name.clone(),
            pairs: p.len(),
            lcp_rows: forms[range.clone()].iter().map(|f| f.rows()).sum(),
            tangential_dropped: dropped.iter().filter(|d| range.contains(d)).count(),
            supported: p.len() - in_model,
            notes,
            law: it.law,
        });
        first += p.len();
        first_model += in_model;
    }
    out
}

/// Every pair's result in global numbering: the model's for the LCP pairs,
/// and for the supported ones no traction, with gap and slip from the
/// prescribed motions ([`supported_gap`]).
pub(crate) fn all_pair_results(
    interfaces: &[Vec<ContactPair>],
    pair_map: &PairMap,
    report: &StepReport,
    u: &DVector<f64>,
    rigid_total: &[[f64; 2]],
) -> Vec<PairResult> {
    interfaces
        .iter()
        .flatten()
        .enumerate()
        .map(|(g, p)| match pair_map.model_of[g] {
            Some(m) => report.pairs[m],
            None => {
                let (slave, master) = pair_map.sides[g].clone();
                let (gap, slip) = supported_gap(p, u, slave, master, rigid_total[g]);
                let closed = gap <= STATE_REL_TOL * p.rows.length;
                PairResult {
                    pressure: 0.0,
                    shear: 0.0,
                    gap,
                    slip_increment: 0.0,
                    slip,
                    state: if closed {
                        PairState::Supported
                    } else {
                        PairState::Open
                    },
                    debonded: false,
                }
            }
        })
        .collect()
}

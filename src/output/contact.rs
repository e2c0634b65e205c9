//! The per-interface CSV of a step's contact pairs.

use crate::contact::record::PairRecord;
use crate::output::csv::{finish, memory_writer, number};

/// `pair,x,y,pressure,shear,gap,slip,state`, through the `csv` crate,
/// numbers by [`number`].
pub fn pairs_csv(recs: &[PairRecord]) -> std::io::Result<Vec<u8>> {
    let mut w = memory_writer();
    w.write_record([
        "pair", "x", "y", "pressure", "shear", "gap", "slip", "state",
    ])?;
    for r in recs {
        let mut row = vec![r.pair.to_string()];
        row.extend(
            [r.x[0], r.x[1], r.pressure, r.shear, r.gap, r.slip]
                .iter()
                .map(|&v| number(v)),
        );
        row.push(r.state.as_str().to_string());
        w.write_record(&row)?;
    }
    finish(w)
}

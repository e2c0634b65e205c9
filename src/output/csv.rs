//! Per-node CSV: `body,node,x,y,ux,uy,sxx,syy,sxy`, written through the
//! `csv` crate so that every field is quoted when it needs to be (RFC 4180:
//! a comma, a quote or a line break in a field).

/// One body's rows.
pub struct BodyResult<'a> {
    /// Body name.
    pub name: &'a str,
    /// Node coordinates.
    pub nodes: &'a [[f64; 2]],
    /// Displacements, interleaved.
    pub u: &'a [f64],
    /// Smoothed stresses per node.
    pub stress: &'a [[f64; 3]],
}

/// A CSV writer into memory; the caller writes the bytes atomically.
pub(crate) fn memory_writer() -> ::csv::Writer<Vec<u8>> {
    ::csv::WriterBuilder::new()
        .terminator(::csv::Terminator::Any(b'\n'))
        .from_writer(Vec::new())
}

/// The bytes of a finished in-memory writer.
pub(crate) fn finish(w: ::csv::Writer<Vec<u8>>) -> std::io::Result<Vec<u8>> {
    w.into_inner()
        .map_err(|e| std::io::Error::other(e.to_string()))
}

/// Formats the CSV for several bodies. Numbers are written with `{:e}`
/// (shortest round-trip exponent form). Fails only if the CSV writer does.
pub fn nodes_csv(bodies: &[BodyResult<'_>]) -> std::io::Result<Vec<u8>> {
    let mut w = memory_writer();
    w.write_record(["body", "node", "x", "y", "ux", "uy", "sxx", "syy", "sxy"])?;
    for b in bodies {
        for (i, p) in b.nodes.iter().enumerate() {
            let st = b.stress[i];
            let nums = [p[0], p[1], b.u[2 * i], b.u[2 * i + 1], st[0], st[1], st[2]];
            let mut row = vec![b.name.to_string(), i.to_string()];
            row.extend(nums.iter().map(|v| format!("{v:e}")));
            w.write_record(&row)?;
        }
    }
    finish(w)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_name_with_a_comma_a_quote_and_a_newline_is_quoted() {
        // Scene names cannot hold these characters (validation), but the
        // writer must not depend on it.
        let name = "a,b \"c\"\nd";
        let nodes = [[0.5, -1.0]];
        let u = [1e-3, 2.0];
        let stress = [[1.0, 2.0, 3.0]];
        let bytes = nodes_csv(&[BodyResult {
            name,
            nodes: &nodes,
            u: &u,
            stress: &stress,
        }])
        .unwrap();
        let text = String::from_utf8(bytes.clone()).unwrap();
        assert!(text.contains("\"a,b \"\"c\"\"\nd\""), "{text}");
        let mut r = ::csv::Reader::from_reader(bytes.as_slice());
        let rows: Vec<::csv::StringRecord> = r.records().map(|r| r.unwrap()).collect();
        assert_eq!(rows.len(), 1);
        assert_eq!(rows[0].len(), 9);
        assert_eq!(&rows[0][0], name);
        assert_eq!(rows[0][2].parse::<f64>().unwrap(), 0.5);
        assert_eq!(rows[0][5].parse::<f64>().unwrap(), 2.0);
        assert_eq!(rows[0][8].parse::<f64>().unwrap(), 3.0);
    }

    #[test]
    fn plain_names_are_not_quoted() {
        let bytes = nodes_csv(&[BodyResult {
            name: "block_1",
            nodes: &[[1.0, 2.0]],
            u: &[0.0, 0.0],
            stress: &[[0.0; 3]],
        }])
        .unwrap();
        assert_eq!(
            String::from_utf8(bytes).unwrap(),
            "body,node,x,y,ux,uy,sxx,syy,sxy\nblock_1,0,1e0,2e0,0e0,0e0,0e0,0e0,0e0\n"
        );
    }
}

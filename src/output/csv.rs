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

/// A number as a CSV field: the shortest decimal that reads back as the
/// same `f64` (`2.612625900570244`, `0`, `-0.5`), in plain notation from
/// [`PLAIN_MIN`] up to [`PLAIN_MAX`] in magnitude and in exponent notation
/// beyond (`1.5e-12`, `3e20`), where plain digits would run to dozens of
/// zeros; `NaN`, `inf` and `-inf` as Rust writes them. Lossless either way.
pub fn number(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || (PLAIN_MIN..PLAIN_MAX).contains(&a) || !a.is_finite() {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// The smallest magnitude [`number`] writes in plain notation.
pub const PLAIN_MIN: f64 = 1e-6;
/// The magnitude from which [`number`] writes exponent notation.
pub const PLAIN_MAX: f64 = 1e16;

/// Formats the CSV for several bodies, numbers by [`number`]. Fails only if
/// the CSV writer does.
pub fn nodes_csv(bodies: &[BodyResult<'_>]) -> std::io::Result<Vec<u8>> {
    let mut w = memory_writer();
    w.write_record(["body", "node", "x", "y", "ux", "uy", "sxx", "syy", "sxy"])?;
    for b in bodies {
        for (i, p) in b.nodes.iter().enumerate() {
            let st = b.stress[i];
            let nums = [p[0], p[1], b.u[2 * i], b.u[2 * i + 1], st[0], st[1], st[2]];
            let mut row = vec![b.name.to_string(), i.to_string()];
            row.extend(nums.iter().map(|&v| number(v)));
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
            "body,node,x,y,ux,uy,sxx,syy,sxy\nblock_1,0,1,2,0,0,0,0,0\n"
        );
    }

    #[test]
    fn numbers_are_shortest_plain_decimals_and_round_trip() {
        // (value, text): each case a branch of `number`.
        let cases = [
            (2.612625900570244, "2.612625900570244"),
            (0.0, "0"),
            (-0.0, "-0"),
            (-0.5, "-0.5"),
            (7.570619e-4, "0.0007570619"),
            (1e-6, "0.000001"),
            (9.99e-7, "9.99e-7"),
            (1.5e-12, "1.5e-12"),
            (123456789012345.6, "123456789012345.6"),
            (1e16, "1e16"),
            (f64::MAX, "1.7976931348623157e308"),
            (f64::MIN_POSITIVE, "2.2250738585072014e-308"),
            (f64::INFINITY, "inf"),
        ];
        for (v, text) in cases {
            assert_eq!(number(v), text);
            let back: f64 = text.parse().unwrap();
            assert_eq!(back.to_bits(), v.to_bits(), "{text}");
        }
        // Lossless over many magnitudes and digits.
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        for _ in 0..100_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let v = f64::from_bits(x);
            if v.is_finite() {
                assert_eq!(number(v).parse::<f64>().unwrap().to_bits(), v.to_bits());
            }
        }
    }
}

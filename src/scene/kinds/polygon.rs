//! `shape = "polygon"`: a general polygon with holes, its nodes read from
//! a file.

use std::io::Read;
use std::path::Path;

use super::GeometryKind;
use crate::error::Error;
use crate::geometry::nodes::{self, NodeSet};
use crate::geometry::Domain;
use crate::scene::files::{open_regular_file, read_regular_file, MAX_NODE_FILE_BYTES};
use crate::scene::numbers::{at_least, finite};
use crate::scene::schema::HoleSpec;

pub(super) struct Polygon<'a> {
    pub(super) outer: &'a [[f64; 2]],
    pub(super) outer_edges: &'a [String],
    pub(super) holes: &'a [HoleSpec],
    pub(super) nodes_file: &'a str,
}

impl GeometryKind for Polygon<'_> {
    fn validate(&self, g: &str) -> Result<(), Error> {
        let (outer, outer_edges) = (self.outer, self.outer_edges);
        at_least(&format!("{g}.outer"), outer.len(), 3)?;
        if outer_edges.len() != outer.len() {
            return Err(Error::scene(
                format!("{g}.outer_edges"),
                "needs one edge name per outer segment",
            ));
        }
        for (k, v) in outer.iter().enumerate() {
            finite(&format!("{g}.outer[{k}]"), v[0])?;
            finite(&format!("{g}.outer[{k}]"), v[1])?;
        }
        for (h, hole) in self.holes.iter().enumerate() {
            at_least(&format!("{g}.holes[{h}].points"), hole.points.len(), 3)?;
        }
        if self.nodes_file.is_empty() {
            return Err(Error::scene(format!("{g}.nodes_file"), "must name a file"));
        }
        Ok(())
    }

    /// The polygon with its holes and the nodes of its file; the node
    /// spacing is the square root of the bounding box's area per node.
    fn domain_and_nodes(&self, base: &Path) -> Result<(Domain, NodeSet), Error> {
        let path = base.join(self.nodes_file);
        let mut loops = vec![(self.outer.to_vec(), self.outer_edges.to_vec())];
        for h in self.holes {
            loops.push((h.points.clone(), vec![h.edge.clone(); h.points.len()]));
        }
        let domain = Domain::from_named_loops(loops)?;
        let text = read_regular_file("nodes_file", &path, MAX_NODE_FILE_BYTES)?;
        let pts = nodes::parse_nodes(&text)?;
        let (lo, hi) = domain.bbox();
        let h = ((hi[0] - lo[0]) * (hi[1] - lo[1]) / pts.len().max(1) as f64).sqrt();
        Ok((
            domain,
            NodeSet {
                points: pts,
                spacing: [h, h],
            },
        ))
    }

    fn node_estimate(&self, field: &str, base: &Path) -> Result<u64, Error> {
        node_lines(&format!("{field}.nodes_file"), &base.join(self.nodes_file))
    }

    fn edge_nodes(&self) -> Vec<(String, f64)> {
        Vec::new()
    }

    fn edge_names(&self) -> Vec<String> {
        self.outer_edges
            .iter()
            .cloned()
            .chain(self.holes.iter().map(|h| h.edge.clone()))
            .collect()
    }
}

/// The nodes of a node file as [`crate::geometry::nodes::parse_nodes`]
/// reads them: the lines with something before a `#` (comment and blank
/// lines are not nodes). Refused when it is not a regular file, is larger
/// than [`MAX_NODE_FILE_BYTES`] or holds a NUL byte (a binary file, found in
/// its first block of bytes, not after reading it all).
fn node_lines(field: &str, path: &Path) -> Result<u64, Error> {
    // A file that cannot be opened (missing, unreadable) is the field's
    // error: the bare path said nothing of where it was named.
    let file = open_regular_file(field, path, MAX_NODE_FILE_BYTES).map_err(|e| match e {
        Error::Io { .. } => Error::scene(field, e.to_string()),
        other => other,
    })?;
    let mut counter = NodeLineCounter::default();
    let mut buf = vec![0u8; 1 << 16];
    let mut reader = std::io::BufReader::new(file);
    loop {
        let k = reader.read(&mut buf).map_err(|e| Error::io(path, e))?;
        if k == 0 {
            break;
        }
        counter.feed(&buf[..k]).map_err(|at| {
            Error::scene(
                field,
                format!(
                    "{}: a NUL byte at byte {at}: not a text file of 'x y' lines",
                    path.display()
                ),
            )
        })?;
    }
    Ok(counter.finish())
}

/// Counts the node lines of a node file fed in blocks of bytes.
#[derive(Debug, Default)]
struct NodeLineCounter {
    nodes: u64,
    /// Bytes fed so far.
    offset: u64,
    /// The current line is past a `#`.
    in_comment: bool,
    /// The current line has a character other than white space before any
    /// `#`.
    has_content: bool,
}

impl NodeLineCounter {
    /// Feeds the next bytes; `Err(offset)` at a NUL byte.
    fn feed(&mut self, bytes: &[u8]) -> Result<(), u64> {
        for (i, &b) in bytes.iter().enumerate() {
            match b {
                0 => return Err(self.offset + i as u64),
                b'\n' => {
                    self.nodes += u64::from(self.has_content);
                    self.in_comment = false;
                    self.has_content = false;
                }
                _ if self.in_comment => {}
                b'#' => self.in_comment = true,
                _ if b.is_ascii_whitespace() => {}
                _ => self.has_content = true,
            }
        }
        self.offset += bytes.len() as u64;
        Ok(())
    }

    /// The node lines, the last one included.
    fn finish(&self) -> u64 {
        self.nodes + u64::from(self.has_content)
    }
}

#[cfg(test)]
mod tests {
    use super::NodeLineCounter;

    fn count(text: &[u8]) -> Result<u64, u64> {
        let mut c = NodeLineCounter::default();
        // Fed in two blocks, split inside a line.
        let (a, b) = text.split_at(text.len() / 2);
        c.feed(a)?;
        c.feed(b)?;
        Ok(c.finish())
    }

    #[test]
    fn node_lines_are_those_the_parser_reads() {
        // (what, text, nodes): each case a branch of the counter.
        let cases: [(&str, &[u8], u64); 6] = [
            ("plain lines", b"0 0\n1 0\n0 1\n", 3),
            ("no final newline", b"0 0\n1 0", 2),
            (
                "comments and blanks",
                b"# header\n\n   \n0 0 # a node\n#1 1\n\t\n1 0\n",
                2,
            ),
            ("CRLF", b"0 0\r\n1 0\r\n", 2),
            ("only comments", b"#\n#\n#\n", 0),
            ("empty", b"", 0),
        ];
        for (what, text, nodes) in cases {
            let parsed = crate::geometry::nodes::parse_nodes(std::str::from_utf8(text).unwrap())
                .unwrap()
                .len() as u64;
            assert_eq!(parsed, nodes, "{what}: the parser");
            assert_eq!(count(text), Ok(nodes), "{what}");
        }
    }

    #[test]
    fn a_nul_byte_is_refused_where_it_is() {
        assert_eq!(count(b"0 0\n\0\0\0"), Err(4));
        assert_eq!(count(&[0u8; 1000]), Err(0));
    }
}

//! Per-node CSV: `body,node,x,y,ux,uy,sxx,syy,sxy`.

use std::fmt::Write;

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

/// Formats the CSV for several bodies.
pub fn nodes_csv(bodies: &[BodyResult<'_>]) -> String {
    let mut s = String::from("body,node,x,y,ux,uy,sxx,syy,sxy\n");
    for b in bodies {
        for (i, p) in b.nodes.iter().enumerate() {
            let st = b.stress[i];
            let _ = writeln!(
                s,
                "{},{},{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
                b.name,
                i,
                p[0],
                p[1],
                b.u[2 * i],
                b.u[2 * i + 1],
                st[0],
                st[1],
                st[2]
            );
        }
    }
    s
}

//! The three-point rule on a cell edge (Eq. 2.11): the start, mid and end
//! points with weights `L/4 (1, 2, 1)`. The smoothed strains, the traction
//! loads and the contact tributaries all integrate with it, on the same
//! shared cell points, so that uniform stress states are reproduced exactly.

use crate::geometry::CellEdge;

/// Relative weights of the start, mid and end point.
pub const WEIGHTS: [f64; 3] = [1.0, 2.0, 1.0];

/// One over the sum of [`WEIGHTS`]: the rule is `SCALE L sum_i w_i f(x_i)`.
pub const SCALE: f64 = 0.25;

/// The piece `[f0, f1]` of the edge (fractions of its length from the
/// start) that each point stands for: as long as its weight.
pub const PIECES: [(f64, f64); 3] = [(0.0, 0.25), (0.25, 0.75), (0.75, 1.0)];

/// The rule's points of a cell edge (indices into `Cells::points`) with their
/// relative weights: `(a, 1), (m, 2), (b, 1)`.
pub fn points(e: &CellEdge) -> [(u32, f64); 3] {
    [(e.a, WEIGHTS[0]), (e.m, WEIGHTS[1]), (e.b, WEIGHTS[2])]
}

/// The absolute weight `L/4 w` of a point with relative weight `w` on an
/// edge of length `length`.
pub fn weight(length: f64, w: f64) -> f64 {
    SCALE * length * w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_sum_to_the_length_and_pieces_match_them() {
        let l = 3.0;
        let total: f64 = WEIGHTS.iter().map(|&w| weight(l, w)).sum();
        assert_eq!(total, l);
        for (k, (f0, f1)) in PIECES.into_iter().enumerate() {
            assert_eq!((f1 - f0) * l, weight(l, WEIGHTS[k]));
        }
        assert_eq!(PIECES[0].0, 0.0);
        assert_eq!(PIECES[2].1, 1.0);
    }
}

//! A uniform grid over a deformed outline's segments, so that the
//! geometric check's point-in-outline and nearest-segment queries read the
//! segments near the point instead of all of them (a long interface has
//! 10^4 segments per body and as many samples against them). The answers
//! are those of the brute-force loops: the same arithmetic per segment, the
//! same tie-break (the first segment in loop order), and the even-odd count
//! of a ray, cast along the axis whose side of the grid is nearest.

use crate::geometry::Point;

/// Outlines with fewer segments are searched by brute force.
pub(super) const MIN_GRID_SEGMENTS: usize = 64;

/// One segment: its loop, its index in the loop, and the range of cells its
/// bounding box covers (`[col_lo, col_hi, row_lo, row_hi]`).
#[derive(Debug, Clone, Copy)]
struct Segment {
    l: usize,
    i: usize,
    cells: [usize; 4],
}

/// The grid: cell `(col, row)` lists the segments whose bounding box meets
/// it.
#[derive(Debug, Clone)]
pub(super) struct SegmentGrid {
    lo: Point,
    cell: f64,
    cols: usize,
    rows: usize,
    segments: Vec<Segment>,
    cells: Vec<Vec<u32>>,
}

/// The segment `i` of loop `l`: from point `i` to the next.
fn ends(loops: &[Vec<Point>], l: usize, i: usize) -> (Point, Point) {
    let lp = &loops[l];
    (lp[i], lp[(i + 1) % lp.len()])
}

impl SegmentGrid {
    /// The grid of `loops`' segments within the box `[lo, hi]`, about one
    /// segment per cell.
    pub(super) fn new(loops: &[Vec<Point>], lo: Point, hi: Point) -> Self {
        let count: usize = loops.iter().map(Vec::len).sum();
        let (w, h) = ((hi[0] - lo[0]).max(0.0), (hi[1] - lo[1]).max(0.0));
        let mean_length = loops
            .iter()
            .enumerate()
            .flat_map(|(l, lp)| (0..lp.len()).map(move |i| (l, i)))
            .map(|(l, i)| {
                let (a, b) = ends(loops, l, i);
                (b[0] - a[0]).hypot(b[1] - a[1])
            })
            .sum::<f64>()
            / count.max(1) as f64;
        let by_area = (w * h / count.max(1) as f64).sqrt();
        let mut cell = mean_length.max(by_area).max(f64::MIN_POSITIVE);
        // At most about four cells per segment along the longer side.
        cell = cell.max(w.max(h) / (4 * count.max(1)) as f64);
        let cols = ((w / cell).floor() as usize + 1).max(1);
        let rows = ((h / cell).floor() as usize + 1).max(1);
        let mut grid = Self {
            lo,
            cell,
            cols,
            rows,
            segments: Vec::with_capacity(count),
            cells: vec![Vec::new(); cols * rows],
        };
        for (l, lp) in loops.iter().enumerate() {
            for i in 0..lp.len() {
                let (a, b) = ends(loops, l, i);
                let (c0, r0) = grid.cell_of([a[0].min(b[0]), a[1].min(b[1])]);
                let (c1, r1) = grid.cell_of([a[0].max(b[0]), a[1].max(b[1])]);
                let id = grid.segments.len() as u32;
                grid.segments.push(Segment {
                    l,
                    i,
                    cells: [c0, c1, r0, r1],
                });
                for r in r0..=r1 {
                    for c in c0..=c1 {
                        grid.cells[r * cols + c].push(id);
                    }
                }
            }
        }
        grid
    }

    /// The cell holding `p` (clamped to the grid).
    fn cell_of(&self, p: Point) -> (usize, usize) {
        let at = |x: f64, lo: f64, n: usize| {
            let k = ((x - lo) / self.cell).floor();
            if k.is_nan() || k < 0.0 {
                0
            } else {
                (k as usize).min(n - 1)
            }
        };
        (
            at(p[0], self.lo[0], self.cols),
            at(p[1], self.lo[1], self.rows),
        )
    }

    /// Whether `p` lies inside `loops` (even-odd rule over every loop), by
    /// a ray from `p` to the nearest side of the grid: `+x` counts the
    /// segments that straddle `p`'s height (half-open) to its right, as the
    /// brute-force loop does; the other rays alike in their axis. Each
    /// segment is counted in the first cell of its box along the ray.
    pub(super) fn contains(&self, loops: &[Vec<Point>], p: Point) -> bool {
        let (c, r) = self.cell_of(p);
        let reach = [self.cols - 1 - c, c, self.rows - 1 - r, r];
        let dir = (0..4).min_by_key(|&d| reach[d]).unwrap_or(0);
        let mut inside = false;
        for k in 0..=reach[dir] {
            let (cc, rr) = match dir {
                0 => (c + k, r),
                1 => (c - k, r),
                2 => (c, r + k),
                _ => (c, r - k),
            };
            for &id in &self.cells[rr * self.cols + cc] {
                let s = self.segments[id as usize];
                let [c0, c1, r0, r1] = s.cells;
                let first = match dir {
                    0 => cc == c0.max(c),
                    1 => cc == c1.min(c),
                    2 => rr == r0.max(r),
                    _ => rr == r1.min(r),
                };
                if !first {
                    continue;
                }
                let (a, b) = ends(loops, s.l, s.i);
                // The ray runs along axis `u` (x for directions 0 and 1, y
                // for 2 and 3), forwards for 0 and 2; the segment crosses it
                // where it straddles the ray's line `v = p_v`.
                let (u, v) = if dir < 2 { (0, 1) } else { (1, 0) };
                let crosses = (a[v] > p[v]) != (b[v] > p[v]) && {
                    let at = a[u] + (p[v] - a[v]) * (b[u] - a[u]) / (b[v] - a[v]);
                    if dir % 2 == 0 {
                        p[u] < at
                    } else {
                        p[u] > at
                    }
                };
                if crosses {
                    inside = !inside;
                }
            }
        }
        inside
    }

    /// The nearest segment to `p` as `(squared distance, loop, index)`, the
    /// first in loop order among equals: rings of cells around `p`'s until
    /// no unseen segment can be nearer.
    pub(super) fn nearest(
        &self,
        loops: &[Vec<Point>],
        p: Point,
        distance2: impl Fn(Point, Point, Point) -> f64,
    ) -> (f64, usize, usize) {
        let (c, r) = self.cell_of(p);
        let mut best = (f64::INFINITY, usize::MAX, usize::MAX);
        let max_ring = (self.cols.max(self.rows)) as isize;
        for ring in 0..=max_ring {
            let bound = (ring as f64 - 1.0).max(0.0) * self.cell;
            if ring > 0 && best.0 < bound * bound {
                break;
            }
            let (c, r, ring_u) = (c as isize, r as isize, ring);
            for rr in (r - ring_u)..=(r + ring_u) {
                if rr < 0 || rr >= self.rows as isize {
                    continue;
                }
                let on_edge_row = rr == r - ring_u || rr == r + ring_u;
                let step = if on_edge_row { 1 } else { (2 * ring_u).max(1) };
                let mut cc = c - ring_u;
                while cc <= c + ring_u {
                    if cc >= 0 && cc < self.cols as isize {
                        for &id in &self.cells[rr as usize * self.cols + cc as usize] {
                            let s = self.segments[id as usize];
                            let (a, b) = ends(loops, s.l, s.i);
                            let cand = (distance2(a, b, p), s.l, s.i);
                            if cand.0 < best.0
                                || (cand.0 == best.0 && (cand.1, cand.2) < (best.1, best.2))
                            {
                                best = cand;
                            }
                        }
                    }
                    cc += step;
                }
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use super::super::{contains_by_loops as brute_contains, nearest_by_loops as brute_nearest};

    fn bounds(loops: &[Vec<Point>]) -> (Point, Point) {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for p in loops.iter().flatten() {
            for d in 0..2 {
                lo[d] = lo[d].min(p[d]);
                hi[d] = hi[d].max(p[d]);
            }
        }
        (lo, hi)
    }

    #[test]
    fn the_grid_answers_as_the_brute_force_loops() {
        // A wavy disk with a square hole, and a long thin strip whose edges
        // are split into many segments (a long interface).
        let disk: Vec<Point> = (0..400)
            .map(|k| {
                let t = k as f64 / 400.0 * std::f64::consts::TAU;
                let r = 1.0 + 0.05 * (7.0 * t).sin();
                [r * t.cos(), r * t.sin()]
            })
            .collect();
        let hole: Vec<Point> = vec![[-0.3, -0.3], [-0.3, 0.3], [0.3, 0.3], [0.3, -0.3]];
        let mut strip: Vec<Point> = (0..=500).map(|k| [k as f64 * 0.1, 0.0]).collect();
        strip.extend((0..=500).rev().map(|k| [k as f64 * 0.1, 0.1]));
        for loops in [vec![disk, hole], vec![strip]] {
            let (lo, hi) = bounds(&loops);
            let grid = SegmentGrid::new(&loops, lo, hi);
            let mut seed: u64 = 12345;
            let mut next = || {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (seed >> 11) as f64 / (1u64 << 53) as f64
            };
            let mut inside = 0;
            for k in 0..4000 {
                let mut p = [
                    lo[0] + next() * (hi[0] - lo[0]),
                    lo[1] + next() * (hi[1] - lo[1]),
                ];
                if k % 10 == 0 {
                    // On a vertex's height or abscissa: the rays' ties.
                    let v = loops[0][k % loops[0].len()];
                    p = if k % 20 == 0 {
                        [p[0], v[1]]
                    } else {
                        [v[0], p[1]]
                    };
                }
                let want = brute_contains(&loops, p);
                let (d2, l, i) = brute_nearest(&loops, p);
                let got = grid.nearest(&loops, p, super::super::segment_distance2);
                assert_eq!(got, (d2, l, i), "nearest at {p:?}");
                // Points on the outline may count either way; elsewhere the
                // parity is the same along every ray.
                if d2 > 1e-20 {
                    assert_eq!(grid.contains(&loops, p), want, "contains at {p:?}");
                }
                inside += want as usize;
            }
            assert!(inside > 100, "{inside}");
        }
    }
}

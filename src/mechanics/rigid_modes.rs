//! The rigid-body modes of a body (translations in x and y, rotation) and
//! which of them the essential conditions leave free: the one analysis used
//! by the elastic solve ([`check_rigid_modes`]) and by the contact driver
//! ([`free_rigid_modes`], which the Eq. 4.20 suspension term then holds).
//!
//! A rigid motion is free when it vanishes on every fixed dof. The test is a
//! rank test of the three modes restricted to the fixed dofs, written in the
//! basis of the support itself: translations and the rotation about the
//! fixed nodes' centroid `c`, divided by their radius `h` (largest distance
//! from `c`). All three columns are then O(1) whatever the units, the size
//! of the body or its aspect ratio, so the test is scale-invariant: the
//! support decides, not how far the body reaches beyond it. (A basis about
//! the body's centroid makes a long strip clamped at one end look free to
//! rotate: its rotation about the clamp is a tiny correction there.)

use crate::error::Error;
use crate::geometry::Point;
use nalgebra::{DMatrix, Matrix3, SymmetricEigen, Vector3};

/// Smallest over largest singular value of the rigid modes restricted to
/// the fixed dofs (in the support's basis, see the module doc) at or below
/// which a combination of them counts as free. An exactly free mode comes
/// out at round-off (~1e-8 on this ratio, the square root of the Gram
/// matrix's eigenvalue round-off); any real support gives O(1e-2) or more
/// (a 1e6 x 1 strip clamped on a short edge: ~0.5).
pub const RIGID_MODE_RTOL: f64 = 1e-6;

/// The Gram matrix of the rigid modes on the fixed dofs, in the support's
/// basis, with its eigen-decomposition.
struct SupportModes {
    /// Centroid of the fixed nodes (of all nodes when none is fixed).
    centre: Point,
    /// Their radius (1 if zero).
    radius: f64,
    /// Eigen-decomposition of `A^T A`, `A` the rows of `[t_x, t_y, r]` at
    /// the fixed dofs with `r = (-(y - c_y), x - c_x) / h`.
    eig: SymmetricEigen<f64, nalgebra::U3>,
}

impl SupportModes {
    fn new(nodes: &[Point], fixed: &[bool]) -> Self {
        let held = |k: usize| fixed[2 * k] || fixed[2 * k + 1];
        let support: Vec<Point> = (0..nodes.len())
            .filter(|&k| held(k))
            .map(|k| nodes[k])
            .collect();
        let pts = if support.is_empty() { nodes } else { &support };
        let m = pts.len().max(1) as f64;
        let c = pts
            .iter()
            .fold([0.0, 0.0], |a, p| [a[0] + p[0] / m, a[1] + p[1] / m]);
        let h = pts
            .iter()
            .map(|p| (p[0] - c[0]).hypot(p[1] - c[1]))
            .fold(0.0, f64::max);
        let h = if h > 0.0 { h } else { 1.0 };
        let mut g = Matrix3::<f64>::zeros();
        for (k, p) in nodes.iter().enumerate() {
            let (dx, dy) = ((p[0] - c[0]) / h, (p[1] - c[1]) / h);
            for (dof, row) in [(2 * k, [1.0, 0.0, -dy]), (2 * k + 1, [0.0, 1.0, dx])] {
                if fixed[dof] {
                    let a = Vector3::from(row);
                    g += a * a.transpose();
                }
            }
        }
        Self {
            centre: c,
            radius: h,
            eig: g.symmetric_eigen(),
        }
    }

    /// Number of free modes: eigenvalues at or below
    /// `RIGID_MODE_RTOL^2` of the largest (all three if nothing is fixed).
    fn free_count(&self) -> usize {
        let lmax = self.eig.eigenvalues.max();
        if lmax <= 0.0 {
            return 3;
        }
        let tol = RIGID_MODE_RTOL * RIGID_MODE_RTOL * lmax;
        self.eig.eigenvalues.iter().filter(|&&l| l <= tol).count()
    }

    /// The least-held mode in words: a rotation about a point or a
    /// translation along a direction. `extent` is the body's size, below
    /// whose 1e-12 round-off prints as 0.
    fn describe_weakest(&self, extent: f64) -> String {
        let (imin, _) = self.eig.eigenvalues.argmin();
        if self.eig.eigenvalues.max() <= 0.0 {
            return "no dof is fixed: the body is free to translate and rotate".to_string();
        }
        // The free mode: a + w r is a rotation about a point unless w = 0.
        let v = self.eig.eigenvectors.column(imin);
        let (a, b, w) = (v[0], v[1], v[2]);
        let (c, h) = (self.centre, self.radius);
        if w.abs() > RIGID_MODE_RTOL * a.hypot(b) {
            let snap = |v: f64| if v.abs() < 1e-12 * extent { 0.0 } else { v };
            let (x0, y0) = (snap(c[0] - b * h / w), snap(c[1] + a * h / w));
            format!("the body is free to rotate about [{x0:.6e}, {y0:.6e}]")
        } else {
            let s = a.hypot(b);
            format!(
                "the body is free to translate along [{:.3}, {:.3}]",
                a / s,
                b / s
            )
        }
    }
}

/// Checks that the essential conditions (the `fixed` dof mask, dofs
/// interleaved) hold all three rigid modes of a body with these nodes (rank
/// 3 on the fixed dofs, [`RIGID_MODE_RTOL`]). A body held only by the
/// Eq. 4.20 suspension term should not be checked.
pub fn check_rigid_modes(nodes: &[Point], fixed: &[bool]) -> Result<(), Error> {
    if fixed.len() != 2 * nodes.len() {
        return Err(Error::numerical(
            "fixed mask length differs from the number of dofs",
        ));
    }
    let modes = SupportModes::new(nodes, fixed);
    if modes.free_count() == 0 {
        return Ok(());
    }
    let c = modes.centre;
    let extent = nodes
        .iter()
        .map(|p| (p[0] - c[0]).hypot(p[1] - c[1]))
        .fold(modes.radius, f64::max);
    Err(Error::numerical(format!(
        "{} (rigid modes on the {} fixed dofs have rank < 3): nothing holds it; add a \
         [[body.bc]] that fixes it (e.g. a `point` with ux or uy), or an [[interface]] \
         that presses it against another body",
        modes.describe_weakest(extent),
        fixed.iter().filter(|&&f| f).count()
    )))
}

/// The nodes' centroid.
fn centroid(nodes: &[Point]) -> Point {
    let n = nodes.len();
    let c = nodes
        .iter()
        .fold([0.0, 0.0], |a, p| [a[0] + p[0], a[1] + p[1]]);
    [c[0] / n as f64, c[1] / n as f64]
}

/// The rigid-body modes (translations and the rotation about the nodes'
/// centroid) that the supports leave free: columns over the body's
/// unknowns, zero on the supported ones, orthonormal. How many are free is
/// decided by [`check_rigid_modes`]'s scale-invariant rank test; the columns
/// are the eigenvectors of the smallest eigenvalues of the modes' Gram
/// matrix on the fixed dofs, in the basis about the body's centroid.
#[allow(non_snake_case)]
pub fn free_rigid_modes(nodes: &[Point], fixed: &[bool]) -> DMatrix<f64> {
    let n = nodes.len();
    let free = SupportModes::new(nodes, fixed).free_count();
    let c = centroid(nodes);
    let mut C = DMatrix::zeros(2 * n, 3);
    for (j, p) in nodes.iter().enumerate() {
        C[(2 * j, 0)] = 1.0;
        C[(2 * j + 1, 1)] = 1.0;
        C[(2 * j, 2)] = -(p[1] - c[1]);
        C[(2 * j + 1, 2)] = p[0] - c[0];
    }
    // Null space of the modes restricted to the supported unknowns.
    let mut A = DMatrix::<f64>::zeros(3, 3);
    for d in 0..2 * n {
        if fixed[d] {
            let r = C.row(d);
            A += r.transpose() * r;
        }
    }
    let eig = A.symmetric_eigen();
    // The `free` smallest eigenvalues, kept in the decomposition's order.
    let mut order: Vec<usize> = (0..3).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let mut chosen = order[..free].to_vec();
    chosen.sort_unstable();
    let mut R = DMatrix::zeros(2 * n, chosen.len());
    for (k, &m) in chosen.iter().enumerate() {
        let mut v = &C * eig.eigenvectors.column(m);
        for d in 0..2 * n {
            if fixed[d] {
                v[d] = 0.0;
            }
        }
        R.set_column(k, &v.normalize());
    }
    R
}

/// Names the free rigid-body modes `R` (columns of [`free_rigid_modes`])
/// for an error message: "translation x", "translation y", "rotation", or
/// the mix of the three when a mode is not aligned with one of them.
#[allow(non_snake_case)]
pub fn describe_modes(nodes: &[Point], R: &DMatrix<f64>) -> String {
    let c = centroid(nodes);
    let mut names = Vec::new();
    for k in 0..R.ncols() {
        // Components along the unit translations and the rotation.
        let mut a = [0.0; 3];
        for (j, p) in nodes.iter().enumerate() {
            let (ux, uy) = (R[(2 * j, k)], R[(2 * j + 1, k)]);
            a[0] += ux;
            a[1] += uy;
            a[2] += -(p[1] - c[1]) * ux + (p[0] - c[0]) * uy;
        }
        let norm = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        let labels = ["translation x", "translation y", "rotation"];
        let main = (0..3).find(|&i| a[i].abs() >= (1.0 - 1e-9) * norm);
        names.push(match main {
            Some(i) => labels[i].to_string(),
            None => format!(
                "a mix of translation x, translation y and rotation ({:.3}, {:.3}, {:.3})",
                a[0] / norm,
                a[1] / norm,
                a[2] / norm
            ),
        });
    }
    names.join(", ")
}

/// The combinations of the columns of `modes` that every row of `held`
/// (a constraint row's values on the modes, e.g. contact rows of `G`)
/// leaves at zero: the modes those rows cannot hold.
pub fn modes_not_held(modes: &DMatrix<f64>, held: &[Vec<f64>]) -> DMatrix<f64> {
    let k = modes.ncols();
    if held.is_empty() {
        return modes.clone();
    }
    let a = DMatrix::from_fn(held.len(), k, |r, c| held[r][c]);
    let gram = a.transpose() * &a;
    let eig = nalgebra::SymmetricEigen::new(gram);
    let top = eig.eigenvalues.iter().copied().fold(0.0, f64::max);
    let null: Vec<usize> = (0..k)
        .filter(|&j| eig.eigenvalues[j] <= 1e-20 * top.max(f64::MIN_POSITIVE))
        .collect();
    let mut out = DMatrix::zeros(modes.nrows(), null.len());
    for (c, &j) in null.iter().enumerate() {
        out.set_column(c, &(modes * eig.eigenvectors.column(j)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An `nx x ny` grid on `[0, w] x [0, h]` with both dofs fixed at x = 0.
    fn clamped_strip(w: f64, h: f64, nx: usize, ny: usize) -> (Vec<Point>, Vec<bool>) {
        let mut nodes = Vec::new();
        for i in 0..nx {
            for j in 0..ny {
                nodes.push([
                    w * i as f64 / (nx - 1) as f64,
                    h * j as f64 / (ny - 1) as f64,
                ]);
            }
        }
        let fixed = nodes.iter().flat_map(|p| [p[0] == 0.0; 2]).collect();
        (nodes, fixed)
    }

    #[test]
    fn a_long_strip_clamped_at_one_end_is_held() {
        // Regression: about the body's centroid the rotation held by the
        // clamp is a 1e-6 correction, and the strip was reported free to rotate.
        for (w, h) in [(1e6, 1.0), (1.0, 1e-6), (1e-3, 1e-9), (1.0, 1.0)] {
            let (nodes, fixed) = clamped_strip(w, h, 11, 3);
            assert!(check_rigid_modes(&nodes, &fixed).is_ok(), "{w} x {h}");
            assert_eq!(free_rigid_modes(&nodes, &fixed).ncols(), 0, "{w} x {h}");
        }
    }

    #[test]
    fn free_modes_are_independent_of_units() {
        // (fixed dofs, free modes): nothing, a pin, a pin and an x-roller on
        // the same horizontal line, rollers in y along the bottom.
        for scale in [1e-6, 1.0, 1e6] {
            let (nodes, _) = clamped_strip(2.0 * scale, scale, 5, 3);
            let at = |p: Point| nodes.iter().position(|q| *q == p).unwrap();
            let (o, r) = (at([0.0, 0.0]), at([2.0 * scale, 0.0]));
            let mut pin = vec![false; 2 * nodes.len()];
            pin[2 * o] = true;
            pin[2 * o + 1] = true;
            let mut pin_roller = pin.clone();
            pin_roller[2 * r] = true;
            let bottom: Vec<bool> = nodes.iter().flat_map(|p| [false, p[1] == 0.0]).collect();
            let none = vec![false; 2 * nodes.len()];
            for (fixed, free) in [(&none, 3), (&pin, 1), (&pin_roller, 1), (&bottom, 1)] {
                assert_eq!(free_rigid_modes(&nodes, fixed).ncols(), free, "{scale}");
                assert!(check_rigid_modes(&nodes, fixed).is_err());
            }
            let all = free_rigid_modes(&nodes, &none);
            assert_eq!(
                describe_modes(&nodes, &all),
                "translation x, translation y, rotation"
            );
            let along = free_rigid_modes(&nodes, &bottom);
            assert_eq!(describe_modes(&nodes, &along), "translation x");
        }
    }
}

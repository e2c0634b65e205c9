//! The rigid-body modes a body's supports leave free (placeholder moved
//! from the contact driver; the layers branch replaces it).
#![allow(non_snake_case)]

use nalgebra::DMatrix;

/// Relative size below which a rigid-body mode counts as untouched by the
/// supports.
pub const RIGID_MODE_RTOL: f64 = 1e-10;

/// The rigid-body modes (translations and the rotation about the centroid)
/// that the supports leave free: columns over the body's unknowns, zero on
/// the supported ones, orthonormal.
pub fn free_rigid_modes(nodes: &[[f64; 2]], fixed: &[bool]) -> DMatrix<f64> {
    let n = nodes.len();
    let c = nodes
        .iter()
        .fold([0.0, 0.0], |a, p| [a[0] + p[0], a[1] + p[1]]);
    let c = [c[0] / n as f64, c[1] / n as f64];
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
    let scale = (0..3)
        .map(|k| C.column(k).norm_squared())
        .fold(0.0, f64::max);
    let eig = A.symmetric_eigen();
    let mut cols = Vec::new();
    for k in 0..3 {
        if eig.eigenvalues[k] <= RIGID_MODE_RTOL * scale {
            cols.push(&C * eig.eigenvectors.column(k));
        }
    }
    let mut R = DMatrix::zeros(2 * n, cols.len());
    for (k, v) in cols.iter().enumerate() {
        let mut v = v.clone();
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
pub fn describe_modes(nodes: &[[f64; 2]], R: &DMatrix<f64>) -> String {
    let n = nodes.len();
    let c = nodes
        .iter()
        .fold([0.0, 0.0], |a, p| [a[0] + p[0], a[1] + p[1]]);
    let c = [c[0] / n as f64, c[1] / n as f64];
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

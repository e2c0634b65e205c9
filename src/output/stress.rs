//! The stress a result file reports besides `sxx syy sxy`: `szz` of the
//! plane mode, von Mises, the principal stresses, and the arrays of a
//! CalculiX result as ccx2paraview writes it (`S`, `S_Mises`,
//! `S_Principal`).

use crate::mechanics::{Material, PlaneMode};

/// `szz`: `nu (sxx + syy)` in plane strain, 0 in plane stress.
pub fn szz(s: [f64; 3], material: &Material, mode: PlaneMode) -> f64 {
    match mode {
        PlaneMode::PlaneStrain => material.nu * (s[0] + s[1]),
        PlaneMode::PlaneStress => 0.0,
    }
}

/// The names of the 6 components of `S`, in CalculiX's order (that of its
/// `.frd` files and of ccx2paraview, and ParaView's for a symmetric
/// tensor: XX, YY, ZZ, XY, YZ, ZX).
pub const S_COMPONENTS: [&str; 6] = ["SXX", "SYY", "SZZ", "SXY", "SYZ", "SZX"];

/// The names of the components of `S_Principal`, as ccx2paraview writes
/// them: the eigenvalues of `S` ascending, and the one of largest
/// magnitude.
pub const S_PRINCIPAL_COMPONENTS: [&str; 4] = ["Min", "Mid", "Max", "Worst"];

/// The principal stresses of `(sxx, syy, sxy)` with `szz` (a principal
/// stress itself: the plane carries no `syz`, `szx`), ascending: the
/// in-plane pair `(sxx + syy)/2 -+ sqrt(((sxx - syy)/2)^2 + sxy^2)` and
/// `szz`.
pub fn principal_stresses(s: [f64; 3], szz: f64) -> [f64; 3] {
    let centre = 0.5 * (s[0] + s[1]);
    let radius = (0.5 * (s[0] - s[1])).hypot(s[2]);
    let mut p = [centre - radius, centre + radius, szz];
    p.sort_by(f64::total_cmp);
    p
}

/// The von Mises stress of `(sxx, syy, sxy)` with `szz`.
pub fn von_mises(s: [f64; 3], szz: f64) -> f64 {
    let (a, b, c) = (s[0] - s[1], s[1] - szz, szz - s[0]);
    (0.5 * (a * a + b * b + c * c) + 3.0 * s[2] * s[2]).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn von_mises_of_known_states() {
        // Uniaxial: sigma. Pure shear: sqrt(3) tau. Plane strain
        // hydrostatic in-plane with nu = 0.5 would be 0; with szz = sxx =
        // syy it is 0 exactly.
        assert_eq!(von_mises([2.0, 0.0, 0.0], 0.0), 2.0);
        assert!((von_mises([0.0, 0.0, 1.0], 0.0) - 3f64.sqrt()).abs() < 1e-15);
        assert_eq!(von_mises([1.5, 1.5, 0.0], 1.5), 0.0);
    }

    #[test]
    fn principal_stresses_of_known_states() {
        // (what, (sxx, syy, sxy), szz, principal ascending)
        let cases = [
            ("uniaxial", [2.0, 0.0, 0.0], 0.0, [0.0, 0.0, 2.0]),
            ("pure shear", [0.0, 0.0, 1.0], 0.0, [-1.0, 0.0, 1.0]),
            ("szz the largest", [1.0, -1.0, 0.0], 3.0, [-1.0, 1.0, 3.0]),
            (
                "uniaxial at 45 degrees",
                [1.0, 1.0, 1.0],
                0.0,
                [0.0, 0.0, 2.0],
            ),
        ];
        for (what, s, z, want) in cases {
            let p = principal_stresses(s, z);
            for k in 0..3 {
                assert!((p[k] - want[k]).abs() < 1e-12, "{what}: {p:?}");
            }
            // The invariants: trace and von Mises.
            assert!(
                (p.iter().sum::<f64>() - (s[0] + s[1] + z)).abs() < 1e-12,
                "{what}"
            );
            let (a, b, c) = (p[0] - p[1], p[1] - p[2], p[2] - p[0]);
            let vm = (0.5 * (a * a + b * b + c * c)).sqrt();
            assert!((vm - von_mises(s, z)).abs() < 1e-12, "{what}");
        }
    }

    #[test]
    fn szz_by_plane_mode() {
        let m = Material { E: 1.0, nu: 0.25 };
        assert_eq!(szz([1.0, 3.0, 7.0], &m, PlaneMode::PlaneStrain), 1.0);
        assert_eq!(szz([1.0, 3.0, 7.0], &m, PlaneMode::PlaneStress), 0.0);
    }
}

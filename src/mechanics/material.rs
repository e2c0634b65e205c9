//! Isotropic linear elasticity in plane stress or plane strain (Eq. 4.4).

use crate::error::Error;

/// Plane stress or plane strain.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlaneMode {
    /// `sigma_zz = 0`.
    PlaneStress,
    /// `eps_zz = 0`: plane stress `D` with `E/(1-nu^2)`, `nu/(1-nu)`.
    PlaneStrain,
}

/// Young's modulus and Poisson's ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(non_snake_case)]
pub struct Material {
    /// Young's modulus, > 0.
    pub E: f64,
    /// Poisson's ratio, 0 <= nu < 0.5.
    pub nu: f64,
}

impl Material {
    /// Checks `E > 0` and `0 <= nu < 0.5`; errors name the field.
    pub fn validate(&self) -> Result<(), Error> {
        if !(self.E.is_finite() && self.E > 0.0) {
            return Err(Error::invalid_parameter(
                "E",
                format!("Young's modulus must be finite and > 0, got {}", self.E),
            ));
        }
        if !(self.nu.is_finite() && (0.0..0.5).contains(&self.nu)) {
            return Err(Error::invalid_parameter(
                "nu",
                format!(
                    "Poisson's ratio must satisfy 0 <= nu < 0.5, got {}",
                    self.nu
                ),
            ));
        }
        Ok(())
    }

    /// The 3x3 elasticity matrix `D` (Voigt: xx, yy, xy with engineering shear).
    #[allow(non_snake_case)]
    pub fn d_matrix(&self, mode: PlaneMode) -> [[f64; 3]; 3] {
        let (E, nu) = match mode {
            PlaneMode::PlaneStress => (self.E, self.nu),
            // Eq. 4.4
            PlaneMode::PlaneStrain => (
                self.E / (1.0 - self.nu * self.nu),
                self.nu / (1.0 - self.nu),
            ),
        };
        let f = E / (1.0 - nu * nu);
        [
            [f, f * nu, 0.0],
            [f * nu, f, 0.0],
            [0.0, 0.0, f * (1.0 - nu) / 2.0],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plane_strain_matches_the_3d_law() {
        // Plane strain D from Eq. 4.4 equals the 3D Lame form.
        let m = Material { E: 210.0, nu: 0.3 };
        let d = m.d_matrix(PlaneMode::PlaneStrain);
        let lam = m.E * m.nu / ((1.0 + m.nu) * (1.0 - 2.0 * m.nu));
        let mu = m.E / (2.0 * (1.0 + m.nu));
        assert!((d[0][0] - (lam + 2.0 * mu)).abs() < 1e-12);
        assert!((d[0][1] - lam).abs() < 1e-12);
        assert!((d[2][2] - mu).abs() < 1e-12);
        let s = m.d_matrix(PlaneMode::PlaneStress);
        assert!((s[0][0] - m.E / (1.0 - m.nu * m.nu)).abs() < 1e-12);
    }

    #[test]
    fn validation() {
        // (E, nu, ok?)
        for (e, nu, ok) in [
            (1.0, 0.0, true),
            (1.0, 0.49, true),
            (0.0, 0.3, false),
            (1.0, 0.5, false),
            (1.0, -0.1, false),
            (f64::NAN, 0.3, false),
            (1.0, f64::INFINITY, false),
        ] {
            assert_eq!(
                Material { E: e, nu }.validate().is_ok(),
                ok,
                "E={e} nu={nu}"
            );
        }
    }
}

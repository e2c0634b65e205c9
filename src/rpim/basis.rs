//! The multiquadric radial basis (Eq. 2.5): `R(r) = (r^2 + c^2)^q`, with
//! `c = alpha_c d_c`, here in coordinates already scaled by `d_c`, so that
//! `c = alpha_c`.

/// MQ value from the squared distance `r2` and the squared shape constant `c2`.
#[inline]
pub fn mq(r2: f64, c2: f64, q: f64) -> f64 {
    (r2 + c2).powf(q)
}

/// Derivative `dR/d(r2)`, so that `dR/dx = 2 (x - x_i) dR/d(r2)`.
#[inline]
pub fn mq_dr2(r2: f64, c2: f64, q: f64) -> f64 {
    q * (r2 + c2).powf(q - 1.0)
}

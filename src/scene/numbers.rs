//! The checks every scene number goes through: finite, of a magnitude
//! whose products stay finite, positive or counted where it must be; each
//! error names the field.

use crate::error::Error;

/// Puts the path `p` in front of a nested error's field or parameter name.
pub(super) fn prefix(p: &str, e: Error) -> Error {
    match e {
        Error::Scene { field, message } => Error::scene(format!("{p}.{field}"), message),
        Error::InvalidParameter { name, message } => Error::scene(format!("{p}.{name}"), message),
        other => other,
    }
}

/// Every number of a scene is at most this in magnitude (and a positive
/// one at least its inverse), so that a product of two stays finite and
/// nonzero: `E = 1e200` or `mu = 1e308` would overflow the arithmetic
/// into NaN.
pub const MAX_MAGNITUDE: f64 = 1e100;

pub(super) fn finite(field: &str, v: f64) -> Result<(), Error> {
    if v.is_finite() && v.abs() <= MAX_MAGNITUDE {
        Ok(())
    } else {
        Err(Error::scene(
            field,
            format!("must be a finite number of magnitude at most {MAX_MAGNITUDE:e}, got {v:e}"),
        ))
    }
}

pub(super) fn positive(field: &str, v: f64) -> Result<(), Error> {
    if v.is_finite() && (1.0 / MAX_MAGNITUDE..=MAX_MAGNITUDE).contains(&v) {
        Ok(())
    } else {
        Err(Error::scene(
            field,
            format!(
                "must be finite and in [{:e}, {MAX_MAGNITUDE:e}], got {v:e}",
                1.0 / MAX_MAGNITUDE
            ),
        ))
    }
}

pub(super) fn at_least(field: &str, v: usize, min: usize) -> Result<(), Error> {
    if v >= min {
        Ok(())
    } else {
        Err(Error::scene(field, format!("must be >= {min}, got {v}")))
    }
}

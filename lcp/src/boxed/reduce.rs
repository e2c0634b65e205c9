//! The boxed LCP as an MLCP, the exact fallback: with `z_i = lo_i + x_i`
//! or `z_i = hi_i - s_i`,
//!
//! - both bounds infinite: `z_i` is free and `w_i = 0` an equality row;
//! - `lo_i` finite only: `x_i >= 0` with `w_i >= 0`, `x_i w_i = 0`;
//! - `hi_i` finite only: `s_i >= 0` with `-w_i >= 0`, `s_i w_i = 0`;
//! - both finite, `lo_i < hi_i`: `w = w+ - y` with `y_i >= 0` new:
//!   `x_i ⊥ w_i + y_i >= 0` and `y_i ⊥ hi_i - lo_i - x_i >= 0`;
//! - `lo_i = hi_i`: `z_i` fixed, moved into q (no condition on `w_i`).
//!
//! The MLCP is solved by [`crate::solve_mlcp`] (its LCP by block pivoting,
//! Lemke and the rest), and its answer mapped back and judged on the box.

use crate::dense::Dense;
use crate::{BoxedLcp, LcpError, Mlcp};

/// How one z of the box maps to the MLCP's unknowns.
#[derive(Debug, Clone, Copy)]
enum Role {
    Fixed,
    /// Free unknown `u_k`.
    Free(usize),
    /// `z = lo + v_k`.
    Lower(usize),
    /// `z = hi - v_k`.
    Upper(usize),
    /// `z = lo + v_k`, with `v_l` the multiplier of the upper bound.
    Both(usize, usize),
}

/// The MLCP of a boxed LCP and the map back.
pub(crate) struct Reduced {
    pub(crate) mlcp: Option<Mlcp>,
    roles: Vec<Role>,
}

impl Reduced {
    /// Builds the MLCP (`None` when every z is fixed).
    pub(crate) fn new(p: &BoxedLcp) -> Result<Self, LcpError> {
        let len = p.dim();
        let (lo, hi) = (p.lo(), p.hi());
        let n_free = (0..len)
            .filter(|&i| !lo[i].is_finite() && !hi[i].is_finite())
            .count();
        let (mut nf, mut nc) = (0, 0);
        let mut roles = Vec::with_capacity(len);
        let mut extra = Vec::new();
        for i in 0..len {
            let role = match (lo[i].is_finite(), hi[i].is_finite()) {
                _ if lo[i] == hi[i] => Role::Fixed,
                (false, false) => {
                    nf += 1;
                    Role::Free(nf - 1)
                }
                (true, false) => {
                    nc += 1;
                    Role::Lower(nc - 1)
                }
                (false, true) => {
                    nc += 1;
                    Role::Upper(nc - 1)
                }
                (true, true) => {
                    nc += 1;
                    extra.push(i);
                    Role::Both(nc - 1, usize::MAX)
                }
            };
            roles.push(role);
        }
        // The upper multipliers of two-sided indices come last.
        for (k, &i) in extra.iter().enumerate() {
            if let Role::Both(v, _) = roles[i] {
                roles[i] = Role::Both(v, nc + k);
            }
        }
        let m = nc + extra.len();
        let size = n_free + m;
        if size == 0 {
            return Ok(Self { mlcp: None, roles });
        }
        // Unknown index (in the MLCP's (u, v)) of each role, and the sign.
        let col = |role: Role| -> Option<(usize, f64)> {
            match role {
                Role::Fixed => None,
                Role::Free(k) => Some((k, 1.0)),
                Role::Lower(k) | Role::Both(k, _) => Some((n_free + k, 1.0)),
                Role::Upper(k) => Some((n_free + k, -1.0)),
            }
        };
        // The constant part of z: lo, hi or the fixed value.
        let z0: Vec<f64> = (0..len)
            .map(|i| match roles[i] {
                Role::Fixed | Role::Lower(_) | Role::Both(..) => lo[i],
                Role::Upper(_) => hi[i],
                Role::Free(_) => 0.0,
            })
            .collect();
        let w0 = p.w_accurate(&z0);
        let mut mat = Dense::zeros(size, size);
        let mut q = vec![0.0; size];
        let a = p.dense();
        for i in 0..len {
            // Row of w_i in the MLCP, and its sign.
            let (row, sign) = match roles[i] {
                Role::Fixed => continue,
                Role::Free(k) => (k, 1.0),
                Role::Lower(k) | Role::Both(k, _) => (n_free + k, 1.0),
                Role::Upper(k) => (n_free + k, -1.0),
            };
            q[row] = sign * w0[i];
            for j in 0..len {
                if let Some((c, s)) = col(roles[j]) {
                    mat[(row, c)] += sign * s * a[(i, j)];
                }
            }
            if let Role::Both(k, l) = roles[i] {
                // w_i + y_i, and y_i's row: hi - lo - x_i.
                mat[(row, n_free + l)] += 1.0;
                let yrow = n_free + l;
                mat[(yrow, n_free + k)] = -1.0;
                q[yrow] = hi[i] - lo[i];
            }
        }
        let mlcp = Mlcp::from_dense(n_free, m, mat, q)?;
        Ok(Self {
            mlcp: Some(mlcp),
            roles,
        })
    }

    /// `z` of the box from the MLCP's `(u, v)`.
    pub(crate) fn z_of(&self, p: &BoxedLcp, u: &[f64], v: &[f64]) -> Vec<f64> {
        let (lo, hi) = (p.lo(), p.hi());
        self.roles
            .iter()
            .enumerate()
            .map(|(i, r)| match *r {
                Role::Fixed => lo[i],
                Role::Free(k) => u[k],
                Role::Lower(k) | Role::Both(k, _) => (lo[i] + v[k]).min(hi[i]),
                Role::Upper(k) => hi[i] - v[k],
            })
            .collect()
    }
}

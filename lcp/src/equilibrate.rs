//! Equilibration: an equivalent LCP with rows and columns of M near unit
//! size, by exact scaling with powers of 2.
//!
//! For positive diagonal `D1`, `D2` and `c > 0`,
//!
//! ```text
//! LCP(q, M)  has solution z   iff   LCP(c D1 q, D1 M D2)  has  z' = c D2^-1 z,
//! ```
//!
//! since `w' = c D1 w` and complementarity survives positive scaling. All of
//! `D1`, `D2` and `c` are powers of 2, so `M'`, `q'` and the map back
//! `z = D2 z' / c` are exact (barring entries pushed out of the normal
//! range). `D1` and `D2` come from a few rounds of Ruiz's scaling
//! (divide each row and column by the square root of its largest entry),
//! rounded to powers of 2; `c` brings `||q'||_inf` near 1. A matrix whose
//! symmetric part is positive semidefinite is scaled symmetrically
//! (`D1 = D2`), which keeps it PSD (and symmetric when it is); any other
//! matrix gets two-sided scaling, which keeps the P property.
//!
//! Rows and columns whose largest entry is in `[1/4, 4]` are left alone,
//! as is q with `||q||_inf` in `[2^-8, 2^8]`: well-scaled data are solved
//! as given.

use std::cell::OnceCell;

use crate::classify::Entries;
use crate::dense::{amax, Dense};
use crate::scan::ColumnScan;
use crate::Lcp;

/// Ruiz rounds at most; each halves the log of the row/column imbalance.
const MAX_ROUNDS: usize = 64;
/// A row or column with largest entry in `[2^-DEAD_BAND, 2^DEAD_BAND]`
/// is not rescaled.
const DEAD_BAND: f64 = 2.0;
/// q is not rescaled when `||q||_inf` is in `[2^-Q_DEAD_BAND, 2^Q_DEAD_BAND]`.
const Q_DEAD_BAND: f64 = 8.0;

/// `2^e`, exactly (clamped to the normal range).
fn pow2(e: i32) -> f64 {
    let e = e.clamp(-1022, 1023);
    f64::from_bits(((e + 1023) as u64) << 52)
}

/// The exponent of the power of 2 nearest `1 / sqrt(x)`, 0 inside the
/// dead band or for x = 0.
fn ruiz_exponent(x: f64) -> i32 {
    if x == 0.0 || !x.is_finite() {
        return 0;
    }
    let l = x.log2();
    if l.abs() <= DEAD_BAND {
        0
    } else {
        -((l / 2.0).round() as i32)
    }
}

/// `D1 M D2` (`D1 = 2^row`, `D2 = 2^col`) in one pass that writes it (no
/// copy first, into `buffer` when given) and scans each column while it is
/// in cache.
fn scaled_matrix(
    m: &Dense,
    row: &[i32],
    col: &[i32],
    buffer: Option<Vec<f64>>,
) -> (Dense, ColumnScan) {
    let n = m.nrows();
    let rs: Vec<f64> = row.iter().map(|&e| pow2(e)).collect();
    let mut data = buffer.unwrap_or_else(|| Vec::with_capacity(n * n));
    data.clear();
    let mut scan = ColumnScan::empty(n);
    for (j, &e) in col.iter().enumerate() {
        let cj = pow2(e);
        let start = data.len();
        data.extend(m.col(j).iter().zip(&rs).map(|(&v, &ri)| v * ri * cj));
        scan.add_column(j, &data[start..]);
    }
    (Dense::from_col_major(n, n, data), scan.finish())
}

/// The [`ColumnScan`] of `D1 M D2` (`D1 = 2^row`, `D2 = 2^col`) without
/// writing it: each scaled column (the entries `scaled_matrix` writes) is
/// formed in a buffer of n and scanned.
fn scaled_scan(m: &Dense, row: &[i32], col: &[i32]) -> ColumnScan {
    let n = m.nrows();
    let rs: Vec<f64> = row.iter().map(|&e| pow2(e)).collect();
    let mut buffer = vec![0.0; n];
    let mut scan = ColumnScan::empty(n);
    for (j, &e) in col.iter().enumerate() {
        let cj = pow2(e);
        for (b, (&v, &ri)) in buffer.iter_mut().zip(m.col(j).iter().zip(&rs)) {
            *b = v * ri * cj;
        }
        scan.add_column(j, &buffer);
    }
    scan.finish()
}

/// `D1 M D2` read entry by entry from M and the diagonals, never written.
pub(crate) struct ScaledView<'a> {
    m: &'a Dense,
    d1: &'a [f64],
    d2: &'a [f64],
}

impl Entries for ScaledView<'_> {
    fn order(&self) -> usize {
        self.m.nrows()
    }

    #[inline]
    fn at(&self, i: usize, j: usize) -> f64 {
        // The expression of `scaled_matrix`, hence the same bits.
        self.m[(i, j)] * self.d1[i] * self.d2[j]
    }
}

/// An equilibrated problem and the exact map between its answers and the
/// original's.
///
/// The scaled matrix is written only when a method asks for the scaled
/// problem ([`Equilibrated::lcp`]); the screens read it through
/// [`Equilibrated::view`] and Lemke through [`Equilibrated::scaling`].
#[derive(Debug, Clone)]
pub(crate) struct Equilibrated<'a> {
    /// The original problem.
    original: &'a Lcp,
    /// `LCP(c D1 q, D1 M D2)`, once written (never when that is the
    /// original problem).
    scaled: OnceCell<Lcp>,
    /// Whether the scaling is the identity.
    identity: bool,
    /// Whether M is rescaled (else only q is).
    rescaled: bool,
    /// `c D1 q`.
    q: Vec<f64>,
    /// The diagonals of `D1` and `D2`.
    d1: Vec<f64>,
    d2: Vec<f64>,
    /// The scan of the scaled M, written in the same pass.
    scan: Option<ColumnScan>,
    /// The exponents of `D1` (rows).
    row: Vec<i32>,
    /// The exponents of `D2` (columns).
    col: Vec<i32>,
    /// The exponent of `c`.
    q_exp: i32,
}

impl<'a> Equilibrated<'a> {
    /// Equilibrates `lcp`; `symmetric` asks for `D1 = D2`; `scan` is
    /// `ColumnScan::of(lcp.dense())` (its row and column maxima are the
    /// first round's); `write` asks for the scaled matrix now (when the
    /// methods that will run need it: one pass that writes and scans),
    /// otherwise it is written on demand.
    ///
    /// Each later round scans the scaled matrix, formed from the original M
    /// and the exponents so far (exact: powers of 2), each column while it
    /// is in cache (with `write`, writing it in the same pass): the scan's
    /// maxima give the next round's exponents, and when those are all zero
    /// (after one round on most data) the scan is the scaled matrix's.
    /// Well-scaled data (the common case) cost no pass beyond `scan` and
    /// no copy.
    pub(crate) fn new(lcp: &'a Lcp, symmetric: bool, scan: &ColumnScan, write: bool) -> Self {
        let n = lcp.dim();
        let m = lcp.dense();
        let exponents = |row_max: &[f64], col_max: &[f64]| -> (Vec<i32>, Vec<i32>) {
            if symmetric {
                // max over the row and the column keeps D1 = D2 and
                // handles a nonsymmetric M with PSD symmetric part.
                let e: Vec<i32> = (0..n)
                    .map(|i| ruiz_exponent(row_max[i].max(col_max[i])))
                    .collect();
                (e.clone(), e)
            } else {
                (
                    row_max.iter().map(|&x| ruiz_exponent(x)).collect(),
                    col_max.iter().map(|&x| ruiz_exponent(x)).collect(),
                )
            }
        };
        let mut row = vec![0i32; n];
        let mut col = vec![0i32; n];
        let (mut r, mut c) = exponents(&scan.row_max, &scan.col_max);
        let mut written: Option<Dense> = None;
        let mut scaled_scan_so_far: Option<ColumnScan> = None;
        let mut rounds = 0;
        while rounds < MAX_ROUNDS && !r.iter().chain(&c).all(|&e| e == 0) {
            for i in 0..n {
                row[i] += r[i];
                col[i] += c[i];
            }
            rounds += 1;
            let s = if write {
                let buffer = written.take().map(Dense::into_data);
                let (d, s) = scaled_matrix(m, &row, &col, buffer);
                written = Some(d);
                s
            } else {
                scaled_scan(m, &row, &col)
            };
            (r, c) = exponents(&s.row_max, &s.col_max);
            scaled_scan_so_far = Some(s);
        }
        let rescaled = scaled_scan_so_far.is_some();
        let mut q: Vec<f64> = (0..n).map(|i| lcp.q()[i] * pow2(row[i])).collect();
        let q_inf = amax(&q);
        let q_exp = if q_inf > 0.0 && q_inf.log2().abs() > Q_DEAD_BAND {
            -(q_inf.log2().round() as i32)
        } else {
            0
        };
        for v in q.iter_mut() {
            *v *= pow2(q_exp);
        }
        // Finite unless a power of 2 overflowed, which the scan's maximum
        // and q show (M = [[1e-300, 0], [1, 0]], q = (-1e10, -1) raises the
        // first row by 2^996 and its q past the largest double): then the
        // problem is solved as given.
        let overflowed = scaled_scan_so_far
            .as_ref()
            .is_some_and(|s| !s.amax.is_finite())
            || q.iter().any(|v| !v.is_finite());
        if overflowed {
            return Self::identity_of(lcp);
        }
        let identity = q_exp == 0 && !rescaled;
        let scaled = OnceCell::new();
        if let Some(m) = written {
            let _ = scaled.set(Lcp::from_finite(m, q.clone()));
        }
        let scaled_scan = if identity {
            None
        } else {
            // Only q scaled: M and its scan are the original's.
            Some(scaled_scan_so_far.unwrap_or_else(|| scan.clone()))
        };
        Self {
            original: lcp,
            scaled,
            identity,
            rescaled,
            q,
            d1: row.iter().map(|&e| pow2(e)).collect(),
            d2: col.iter().map(|&e| pow2(e)).collect(),
            scan: scaled_scan,
            row,
            col,
            q_exp,
        }
    }

    /// The identity scaling of `lcp`.
    fn identity_of(lcp: &'a Lcp) -> Self {
        let n = lcp.dim();
        Self {
            original: lcp,
            scaled: OnceCell::new(),
            identity: true,
            rescaled: false,
            q: lcp.q().to_vec(),
            d1: vec![1.0; n],
            d2: vec![1.0; n],
            scan: None,
            row: vec![0; n],
            col: vec![0; n],
            q_exp: 0,
        }
    }

    /// The [`ColumnScan`] of the equilibrated matrix, when there is one.
    pub(crate) fn scan(&self) -> Option<&ColumnScan> {
        self.scan.as_ref()
    }

    /// The equilibrated problem, written on the first call; `None` when the
    /// scaling is the identity (the original problem is solved as given).
    pub(crate) fn lcp(&self) -> Option<&Lcp> {
        if self.identity {
            return None;
        }
        Some(self.scaled.get_or_init(|| {
            let m = self.original.dense();
            if self.rescaled {
                let (d, _) = scaled_matrix(m, &self.row, &self.col, None);
                Lcp::from_finite(d, self.q.clone())
            } else {
                Lcp::from_dense(m.clone(), self.q.clone()).expect("scaling q by a power of 2")
            }
        }))
    }

    /// The equilibrated problem if it has been written.
    pub(crate) fn written(&self) -> Option<&Lcp> {
        self.scaled.get()
    }

    /// The equilibrated matrix read through the original (no copy).
    pub(crate) fn view(&self) -> ScaledView<'_> {
        ScaledView {
            m: self.original.dense(),
            d1: &self.d1,
            d2: &self.d2,
        }
    }

    /// The equilibrated `q` and the diagonals `(D1, D2)`: the problem is
    /// `LCP(q, D1 M D2)` with M the original's.
    pub(crate) fn scaling(&self) -> (&[f64], (&[f64], &[f64])) {
        (&self.q, (&self.d1, &self.d2))
    }

    /// Whether the scaling is the identity.
    pub(crate) fn is_identity(&self) -> bool {
        self.identity
    }

    /// The original problem's `z = D2 z' / c` from the equilibrated `z'`.
    pub(crate) fn unscale(&self, z: &[f64]) -> Vec<f64> {
        (0..z.len())
            .map(|j| z[j] * pow2(self.col[j]) * pow2(-self.q_exp))
            .collect()
    }

    /// A covering vector for the equilibrated problem on which Lemke walks
    /// the same path as with `d` on the original: `D1 d`, divided by a power
    /// of 2 to bring its largest entry near 1 (a positive multiple of the
    /// cover gives the same path).
    pub(crate) fn cover(&self, d: &[f64]) -> Vec<f64> {
        let scaled: Vec<f64> = d
            .iter()
            .zip(&self.row)
            .map(|(&v, &e)| v * pow2(e))
            .collect();
        let top = scaled.iter().fold(0.0_f64, |a, &v| a.max(v));
        let e = -(top.log2().round() as i32);
        scaled.iter().map(|&v| v * pow2(e)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn powers_of_two_are_exact() {
        assert_eq!(pow2(0), 1.0);
        assert_eq!(pow2(-3), 0.125);
        assert_eq!(pow2(500), 2f64.powi(500));
        assert_eq!(pow2(-1022), f64::MIN_POSITIVE);
    }

    #[test]
    fn badly_scaled_rows_are_brought_near_one_and_map_back_exactly() {
        let lcp = Lcp::from_rows(2, &[1e12, 3e12, 2e-9, 5e-9], &[-1e-150, 7e-150]).unwrap();
        let e = Equilibrated::new(&lcp, false, &ColumnScan::of(lcp.dense()), false);
        assert!(!e.is_identity());
        for i in 0..2 {
            let r = e
                .lcp()
                .unwrap()
                .m_entry(i, 0)
                .abs()
                .max(e.lcp().unwrap().m_entry(i, 1).abs());
            assert!((0.25..=4.0).contains(&r), "row {i}: {r:e}");
        }
        let qi = e.lcp().unwrap().q_amax();
        assert!((2f64.powi(-8)..=2f64.powi(8)).contains(&qi), "{qi:e}");
        // w' = c D1 (M z + q) with z = D2 z' / c, entry by entry.
        let zp = vec![0.75, 1.5];
        let z = e.unscale(&zp);
        let w = lcp.w_of(&z);
        let wp = e.lcp().unwrap().w_of(&zp);
        for i in 0..2 {
            let back = w[i] * pow2(e.row[i]) * pow2(e.q_exp);
            assert!(
                (back - wp[i]).abs() <= 1e-15 * amax(&wp),
                "{back:e} {:e}",
                wp[i]
            );
        }
    }

    #[test]
    fn well_scaled_data_are_left_alone() {
        let lcp = Lcp::from_rows(2, &[2.0, 1.0, 1.0, 2.0], &[-5.0, -6.0]).unwrap();
        assert!(Equilibrated::new(&lcp, true, &ColumnScan::of(lcp.dense()), true).is_identity());
        assert!(Equilibrated::new(&lcp, false, &ColumnScan::of(lcp.dense()), false).is_identity());
    }
}

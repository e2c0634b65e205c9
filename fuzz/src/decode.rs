//! Turning fuzzer bytes into a small LCP, and the invariants every solver
//! must keep on it.
//!
//! Shared by the cargo-fuzz targets (`fuzz/fuzz_targets/*.rs`, through the
//! `lcp_fuzz` library) and by the stable replay test
//! `lcp/tests/fuzz_corpus_replay.rs` (through `#[path]`), so that a corpus
//! file means the same problem in both. Deliberately dependency-free: only
//! `lcp` and `nalgebra`, no `arbitrary`.
//!
//! Layout of the input (missing bytes read as 0, extra bytes are ignored):
//!
//! ```text
//! byte 0   n = 1 + b % 12
//! byte 1   family = b % 6 (see `Family`)
//! byte 2   M is scaled by 2^(b % 9 - 4)
//! byte 3   q is scaled by 2^(b % 9 - 4)
//! then     the family's entries of M (row-major), then q
//! ```
//!
//! Every value is a small integer times a power of two, so the constructed
//! matrices are exactly what the family promises (the Gram products are
//! exact in f64, the P-matrices are exactly diagonally dominant).
// `!(x <= tol)` is deliberate: NaN must fail the checks.
#![allow(
    dead_code,
    clippy::neg_cmp_op_on_partial_ord,
    clippy::needless_range_loop
)]

use std::fmt;

use nalgebra::DMatrix;

use lcpsolve::{Lcp, LcpSolution, LcpStatus, Residual};

/// The largest n a fuzz case has.
pub const MAX_DIM: usize = 12;
/// The oracle (`lcpsolve::all_solutions`, 2^n bases) is consulted for n <= this.
pub const ORACLE_DIM: usize = 8;

/// How M is built from the bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// Every entry `i16 / 256` (in [-128, 128)): any matrix at all.
    Random,
    /// Off-diagonal `i16 / 256`, diagonal `(1 + f) * sum_j |m_ij| + c` with
    /// `f` in [1/16, 1] and `c` in [16, 136]: strictly row diagonally
    /// dominant with a positive diagonal, hence a P-matrix, and every
    /// principal submatrix has `||M_aa^-1||_inf <= 1/16`.
    DiagDominant,
    /// `A^T A` with `A_ij = i8 / 32`: symmetric positive semidefinite,
    /// possibly singular (exact in f64).
    Gram,
    /// `A^T A + (K - K^T) + s I` with `A_ij = i8 / 32`, `K_ij = i8 / 64` and
    /// `s` in [1, 17): positive definite, nonsymmetric, a P-matrix.
    PdSkew,
    /// Entries of M in {-2, ..., 2} and of q in {-3, ..., 3}: degenerate
    /// ties everywhere.
    SmallInt,
    /// Lower triangular, diagonally dominant as in `DiagDominant`: a
    /// P-matrix.
    Triangular,
}

impl Family {
    fn of(b: u8) -> Self {
        match b % 6 {
            0 => Family::Random,
            1 => Family::DiagDominant,
            2 => Family::Gram,
            3 => Family::PdSkew,
            4 => Family::SmallInt,
            _ => Family::Triangular,
        }
    }

    /// Whether the family is a P-matrix by construction.
    pub fn is_p_matrix(self) -> bool {
        matches!(
            self,
            Family::DiagDominant | Family::PdSkew | Family::Triangular
        )
    }

    /// Whether the family is (exactly) positive semidefinite by construction.
    pub fn is_psd(self) -> bool {
        matches!(self, Family::Gram | Family::PdSkew)
    }
}

/// One decoded fuzz case. Its `Debug` prints a snippet to paste into a
/// regression test.
#[derive(Clone, PartialEq)]
pub struct FuzzCase {
    /// How M was built.
    pub family: Family,
    /// The dimension.
    pub n: usize,
    /// M, row-major.
    pub m: Vec<f64>,
    /// q.
    pub q: Vec<f64>,
}

impl fmt::Debug for FuzzCase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let list = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        writeln!(
            f,
            "// FuzzCase {{ family: {:?}, n: {} }}",
            self.family, self.n
        )?;
        writeln!(f, "let lcp = lcpsolve::Lcp::from_rows(")?;
        writeln!(f, "    {},", self.n)?;
        writeln!(f, "    &[")?;
        for row in self.m.chunks(self.n) {
            writeln!(f, "        {},", list(row))?;
        }
        writeln!(f, "    ],")?;
        writeln!(f, "    &[{}],", list(&self.q))?;
        write!(f, ").unwrap();")
    }
}

/// Reads bytes, giving 0 once they run out.
struct Reader<'a> {
    data: &'a [u8],
    pos: usize,
}

impl Reader<'_> {
    fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }
    fn i8(&mut self) -> f64 {
        f64::from(self.u8() as i8)
    }
    fn i16(&mut self) -> f64 {
        let lo = self.u8();
        let hi = self.u8();
        f64::from(i16::from_le_bytes([lo, hi]))
    }
}

fn pow2(b: u8) -> f64 {
    2f64.powi(i32::from(b % 9) - 4)
}

/// Decodes any byte string (including the empty one) into a case.
pub fn decode(data: &[u8]) -> FuzzCase {
    let mut r = Reader { data, pos: 0 };
    let n = 1 + usize::from(r.u8()) % MAX_DIM;
    let family = Family::of(r.u8());
    let m_scale = pow2(r.u8());
    let q_scale = pow2(r.u8());
    let mut m = DMatrix::<f64>::zeros(n, n);
    let dominant = |r: &mut Reader<'_>, m: &mut DMatrix<f64>, lower: bool| {
        for i in 0..n {
            for j in 0..n {
                if i != j && (!lower || j < i) {
                    m[(i, j)] = r.i16() / 256.0;
                }
            }
        }
        for i in 0..n {
            let off: f64 = (0..n).filter(|&j| j != i).map(|j| m[(i, j)].abs()).sum();
            let b = r.u8();
            let f = (1.0 + f64::from(b % 16)) / 16.0;
            let c = 16.0 + f64::from(b / 16) * 8.0;
            m[(i, i)] = (1.0 + f) * off + c;
        }
    };
    let gram = |r: &mut Reader<'_>| {
        let mut a = DMatrix::<f64>::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                a[(i, j)] = r.i8() / 32.0;
            }
        }
        a.transpose() * &a
    };
    match family {
        Family::Random => {
            for i in 0..n {
                for j in 0..n {
                    m[(i, j)] = r.i16() / 256.0;
                }
            }
        }
        Family::DiagDominant => dominant(&mut r, &mut m, false),
        Family::Triangular => dominant(&mut r, &mut m, true),
        Family::Gram => m = gram(&mut r),
        Family::PdSkew => {
            m = gram(&mut r);
            let mut k = DMatrix::<f64>::zeros(n, n);
            for i in 0..n {
                for j in 0..n {
                    k[(i, j)] = r.i8() / 64.0;
                }
            }
            let s = 1.0 + f64::from(r.u8()) / 16.0;
            m += &k - k.transpose() + DMatrix::identity(n, n) * s;
        }
        Family::SmallInt => {
            for i in 0..n {
                for j in 0..n {
                    m[(i, j)] = f64::from(r.u8() % 5) - 2.0;
                }
            }
        }
    }
    let q: Vec<f64> = (0..n)
        .map(|_| match family {
            Family::SmallInt => f64::from(r.u8() % 7) - 3.0,
            _ => r.i16() / 256.0,
        })
        .map(|v| v * q_scale)
        .collect();
    let mut rows = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            rows.push(m[(i, j)] * m_scale);
        }
    }
    FuzzCase {
        family,
        n,
        m: rows,
        q,
    }
}

impl FuzzCase {
    /// The problem (always valid: finite, square, n >= 1).
    pub fn lcp(&self) -> Lcp {
        Lcp::from_rows(self.n, &self.m, &self.q).expect("a decoded case is a valid LCP")
    }

    /// Whether M is a P-matrix: by construction, or proven by the crate's
    /// cheap checks.
    pub fn is_p_matrix(&self, lcp: &Lcp) -> bool {
        self.family.is_p_matrix() || lcpsolve::MatrixClass::of(lcp).p_matrix
    }
}

/// Which solver a target exercises.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// `lcpsolve::Lemke::default()`.
    Lemke,
    /// `lcpsolve::Dantzig::default()`.
    Dantzig,
}

fn fail(case: &FuzzCase, target: Target, sol: &LcpSolution, what: String) -> ! {
    panic!(
        "{target:?} invariant violated: {what}\nstatus = {:?}, pivots = {}, z = {:?}, residual = {:?}\n{case:?}",
        sol.status,
        sol.pivots,
        sol.z.as_slice(),
        sol.residual
    );
}

/// Runs `target` on `case` and panics (with a pasteable reproduction) when
/// an invariant fails:
///
/// - the solver returns `Ok` (default settings are valid) without panicking;
/// - `z` and `w` have n entries and `w` is `M z + q`;
/// - a `Solved` answer has `Residual::of_accurate(&lcp, &z).natural <= 1e-12`
///   recomputed here, with `z, w >= -1e-12 max(1, |q|)`, and its residual
///   with an accurately computed w (`accurate_residual`) is below 1e-8;
/// - on a P-matrix by construction the status is `Solved` (both methods are
///   proven there), or `Inaccurate` only where the bar is below the
///   rounding floor of `M z + q` in double precision;
/// - for n <= 8: a `Solved` answer on a P-matrix is the oracle's unique
///   solution (when the oracle finds one); `Infeasible` never comes with an
///   oracle solution (certified by `accurate_residual`); nor does
///   Lemke's `RayTermination` on an (exactly) PSD matrix, where a ray
///   proves that there is no solution.
///
/// Returns the solution for the caller's statistics.
pub fn check(target: Target, case: &FuzzCase) -> LcpSolution {
    use lcpsolve::LcpSolver;
    let lcp = case.lcp();
    let n = case.n;
    let result = match target {
        Target::Lemke => lcpsolve::Lemke::default().solve(&lcp),
        Target::Dantzig => lcpsolve::Dantzig::default().solve(&lcp),
    };
    let sol = match result {
        Ok(s) => s,
        Err(e) => panic!("{target:?} returned Err({e}) with default settings\n{case:?}"),
    };
    // Every status is one of the enum (exhaustive match: a new variant must
    // be considered here).
    match sol.status {
        LcpStatus::Solved
        | LcpStatus::RayTermination
        | LcpStatus::Infeasible
        | LcpStatus::MaxPivots
        | LcpStatus::OutsideClass
        | LcpStatus::Inaccurate
        | LcpStatus::NumericalFailure => {}
    }
    if sol.z.len() != n || sol.w.len() != n {
        fail(
            case,
            target,
            &sol,
            format!(
                "z has {} and w {} entries, n = {n}",
                sol.z.len(),
                sol.w.len()
            ),
        );
    }
    let q_inf = case.q.iter().fold(0.0_f64, |a, &v| a.max(v.abs()));
    let scale = q_inf.max(1.0);
    let tol = lcpsolve::SOLVED_TOLERANCE * scale;
    if sol.status == LcpStatus::Solved {
        // Recomputed independently, by hand and through the crate.
        let mut worst = 0.0_f64;
        for i in 0..n {
            let wi: f64 = (0..n).map(|j| case.m[i * n + j] * sol.z[j]).sum::<f64>() + case.q[i];
            let zi = sol.z[i];
            // `wi` is rounded differently from the crate's (which computes
            // w in about double precision): allow that rounding (n terms)
            // on top of the bar.
            let round = 4.0
                * (n as f64)
                * f64::EPSILON
                * ((0..n)
                    .map(|j| (case.m[i * n + j] * sol.z[j]).abs())
                    .sum::<f64>()
                    + case.q[i].abs());
            if !(zi >= -tol) || !(wi >= -tol - round) {
                fail(
                    case,
                    target,
                    &sol,
                    format!("Solved but z[{i}] = {zi:e}, w[{i}] = {wi:e}"),
                );
            }
            worst = worst.max((zi.min(wi).abs() - round).max(0.0));
        }
        if !(worst <= tol) {
            fail(
                case,
                target,
                &sol,
                format!("Solved but |min(z, w)|_inf = {worst:e} > {tol:e} (by hand)"),
            );
        }
        let r = Residual::of_accurate(&lcp, &sol.z);
        if !(r.natural <= lcpsolve::SOLVED_TOLERANCE) {
            fail(
                case,
                target,
                &sol,
                format!("Solved but Residual::of_accurate gives r = {:e}", r.natural),
            );
        }
        // The claim must survive an accurate w: a residual that passes by
        // rounding alone while the true one is far above the bar is a
        // wrong answer (1e-8 leaves room for ill-conditioned P-matrices,
        // whose best double z has a true residual above the bar).
        let accurate = accurate_residual(case, sol.z.as_slice());
        if !(accurate <= 1e-8) {
            fail(
                case,
                target,
                &sol,
                format!("Solved, but with an accurate w the residual is {accurate:e}"),
            );
        }
        let w = lcp.w_accurate(&sol.z);
        if dist(w.as_slice(), sol.w.as_slice()) > 0.0 {
            fail(case, target, &sol, "the returned w is not M z + q".into());
        }
    }
    if case.family.is_p_matrix() && sol.status != LcpStatus::Solved {
        // The one excuse: `Inaccurate` where the bar is within 10x of the
        // worst-case rounding of `w = M z + q` itself for this z (about
        // `n eps max_i sum_j |m_ij z_j|`), which no method can beat.
        let floor = rounding_floor(case, sol.z.as_slice());
        let excused = sol.status == LcpStatus::Inaccurate
            && floor >= 0.1 * lcpsolve::SOLVED_TOLERANCE
            && sol.residual.natural <= 100.0 * floor;
        if !excused {
            fail(
                case,
                target,
                &sol,
                format!("not Solved on a P-matrix (rounding floor of w: {floor:e})"),
            );
        }
    }
    if n <= ORACLE_DIM {
        let p = case.is_p_matrix(&lcp);
        let check_p = p && sol.status == LcpStatus::Solved;
        let check_infeasible = sol.status == LcpStatus::Infeasible;
        let check_ray = target == Target::Lemke
            && case.family.is_psd()
            && sol.status == LcpStatus::RayTermination;
        if check_p || check_infeasible || check_ray {
            let oracle = lcpsolve::all_solutions(&lcp).expect("n <= 16");
            // Only oracle answers that pass the bar with an accurately
            // computed w count: on a near-singular basis the oracle can
            // return a huge z whose rounded w passes the bar by rounding
            // alone, which exact arithmetic refutes.
            let certified: Vec<&Vec<f64>> = oracle
                .iter()
                .filter(|o| accurate_residual(case, o.as_slice()) <= lcpsolve::SOLVED_TOLERANCE)
                .collect();
            if check_p {
                // A P-matrix has one solution. No certified oracle answer is
                // the oracle's miss (an ill-conditioned basis); two mean
                // that M is not P after all, when only the cheap checks
                // said so (`MatrixClass` trusts an unshifted Cholesky, which
                // passes on some exactly singular Gram matrices).
                if certified.len() >= 2 && case.family.is_p_matrix() {
                    fail(
                        case,
                        target,
                        &sol,
                        format!(
                            "the oracle finds {} solutions of a P-matrix",
                            certified.len()
                        ),
                    );
                }
                if let [o] = certified.as_slice() {
                    let amax = |v: &[f64]| v.iter().fold(0.0_f64, |a, x| a.max(x.abs()));
                    let zs = amax(&sol.z).max(amax(o)).max(1.0);
                    if dist(o.as_slice(), sol.z.as_slice()) > 1e-6 * zs {
                        fail(
                            case,
                            target,
                            &sol,
                            format!(
                                "P-matrix: z differs from the oracle's solution {:?}",
                                o.as_slice()
                            ),
                        );
                    }
                }
            }
            if (check_infeasible || check_ray) && !certified.is_empty() {
                fail(
                    case,
                    target,
                    &sol,
                    format!(
                        "{:?}, but the oracle solves it: z = {:?}",
                        sol.status,
                        certified[0].as_slice()
                    ),
                );
            }
        }
    }
    sol
}

/// The worst-case rounding of `w = M z + q` in double precision, scaled as
/// the crate's residual (no absolute floor):
/// `n eps max_i (sum_j |m_ij z_j| + |q_i|) / |q|_inf` (for q = 0, over
/// `|M|_inf |z|_inf`, or 1). A residual below it certifies nothing. (It
/// used to divide by `max(1, |q|_inf)`, the bar's old absolute floor,
/// which excused nothing on tiny data: fuzz finding
/// `triangular_n7_rows_1e-100_1e-100_p_matrix_not_solved`.)
pub fn rounding_floor(case: &FuzzCase, z: &[f64]) -> f64 {
    let n = case.n;
    let terms = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| (case.m[i * n + j] * z[j]).abs())
                .sum::<f64>()
                + case.q[i].abs()
        })
        .fold(0.0_f64, f64::max);
    terms * (n as f64) * f64::EPSILON / residual_scale(case, z)
}

/// The crate's residual scale: `|q|_inf`, for q = 0 `|M|_inf |z|_inf`
/// (1 when that is 0 or not finite).
pub fn residual_scale(case: &FuzzCase, z: &[f64]) -> f64 {
    let n = case.n;
    let q_inf = case.q.iter().fold(0.0_f64, |a, &v| a.max(v.abs()));
    if q_inf > 0.0 {
        return q_inf;
    }
    let m_inf = (0..n)
        .map(|i| (0..n).map(|j| case.m[i * n + j].abs()).sum::<f64>())
        .fold(0.0_f64, f64::max);
    let s = m_inf * z.iter().fold(0.0_f64, |a, &v| a.max(v.abs()));
    if s > 0.0 && s.is_finite() {
        s
    } else {
        1.0
    }
}

/// `w = M z + q` computed as if in twice the working precision (Ogita,
/// Rump and Oishi's Dot2: error-free TwoProduct by FMA and TwoSum), so that
/// its error is about `eps |w_i| + n^2 eps^2 sum_j |m_ij z_j|` rather than
/// `n eps sum_j |m_ij z_j|`.
pub fn accurate_w(case: &FuzzCase, z: &[f64]) -> Vec<f64> {
    let n = case.n;
    (0..n)
        .map(|i| {
            let (mut s, mut c) = (case.q[i], 0.0_f64);
            for j in 0..n {
                let a = case.m[i * n + j];
                let p = a * z[j];
                let ep = a.mul_add(z[j], -p);
                let t = s + p;
                let bb = t - s;
                let es = (s - (t - bb)) + (p - bb);
                s = t;
                c += ep + es;
            }
            s + c
        })
        .collect()
}

/// The natural residual `|min(z, w)|_inf / max(1, |q|_inf)` with `w` from
/// [`accurate_w`]: it certifies an answer whose rounded residual cannot.
pub fn accurate_residual(case: &FuzzCase, z: &[f64]) -> f64 {
    let q_inf = case.q.iter().fold(0.0_f64, |a, &v| a.max(v.abs()));
    let w = accurate_w(case, z);
    let mut r = 0.0_f64;
    for (zi, wi) in z.iter().zip(&w) {
        let m = zi.min(*wi);
        if m.is_nan() {
            return f64::NAN;
        }
        r = r.max(m.abs());
    }
    r / q_inf.max(1.0)
}

/// Parses arbitrary text as a Siconos file: never panics; an accepted
/// problem is valid and survives a dense round trip exactly.
pub fn check_parse(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Ok(lcp) = lcpsolve::parse_siconos(&text, "<fuzz>") {
        let n = lcp.dim();
        assert!(n >= 1 && lcp.dim() == n && lcp.m_col_major().len() == n * n);
        assert!(lcp
            .m_col_major()
            .iter()
            .chain(lcp.q().iter())
            .all(|v| v.is_finite()));
        let again = lcpsolve::parse_siconos(&lcpsolve::to_siconos_dense(&lcp), "<round trip>")
            .expect("the dense writer's output parses");
        assert!(again == lcp, "the dense round trip changed the problem");
    }
}

/// The target a corpus directory (`fuzz/corpus*/<dir>`, `fuzz/artifacts/<dir>`)
/// belongs to: `Some(Some(solver))`, `Some(None)` for `parse`, `None` if unknown.
pub fn target_of_dir(dir: &str) -> Option<Option<Target>> {
    match dir {
        "lemke" => Some(Some(Target::Lemke)),
        "dantzig" => Some(Some(Target::Dantzig)),
        "parse" => Some(None),
        _ => None,
    }
}

/// `max_i |a_i - b_i|`.
fn dist(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
}

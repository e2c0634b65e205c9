"""scipy sparse M (CSR, CSC, COO, ...) gives exactly what the dense M gives."""

import numpy as np
import pytest

import lcpsolve

sp = pytest.importorskip("scipy.sparse")


def tridiagonal(n, rng):
    main = 4 + rng.uniform(0, 1, n)
    off = rng.uniform(-1, 1, n - 1)
    return sp.diags([off, main, off[::-1]], [-1, 0, 1], format="csr")


FORMATS = ["csr", "csc", "coo", "lil", "dok", "bsr", "csr_array", "coo_array"]


def convert(S, fmt):
    if fmt.endswith("_array"):
        return getattr(sp, fmt)(S)
    return S.asformat(fmt)


@pytest.mark.parametrize("fmt", FORMATS)
def test_sparse_input_equals_dense(fmt):
    rng = np.random.default_rng(11)
    S = tridiagonal(40, rng)
    q = rng.standard_normal(40)
    dense = lcpsolve.solve_lcp(S.toarray(), q)
    r = lcpsolve.solve_lcp(convert(S, fmt), q)
    assert r.status is dense.status is lcpsolve.Status.SOLVED
    assert (r.method, r.pivots, r.residual) == (dense.method, dense.pivots, dense.residual)
    assert np.array_equal(r.z, dense.z) and np.array_equal(r.w, dense.w)
    for method in ("lemke", "dantzig", "bpp", "qp"):
        a = lcpsolve.solve_lcp(convert(S, fmt), q, method=method)
        b = lcpsolve.solve_lcp(S.toarray(), q, method=method)
        assert a.status is b.status and np.array_equal(a.z, b.z), method


def test_duplicate_coo_entries_are_summed_as_scipy_does():
    rows = np.array([0, 0, 1, 1, 1])
    cols = np.array([0, 0, 1, 1, 0])
    vals = np.array([1.0, 2.0, 1.5, 1.5, 1.0])
    C = sp.coo_matrix((vals, (rows, cols)), shape=(2, 2))
    q = np.array([-1.0, -2.0])
    assert np.array_equal(C.toarray(), [[3.0, 0.0], [1.0, 3.0]])
    a, b = lcpsolve.solve_lcp(C, q), lcpsolve.solve_lcp(C.toarray(), q)
    assert np.array_equal(a.z, b.z) and a.solved


def test_integer_sparse_and_unsorted_indices():
    # Row indices unsorted within each column: [[2, 1], [1, 2]].
    C = sp.csc_matrix(
        (np.array([1, 2, 2, 1], dtype=np.int32), np.array([1, 0, 1, 0]), np.array([0, 2, 4])),
        shape=(2, 2),
    )
    assert not C.has_sorted_indices
    assert np.array_equal(C.toarray(), [[2, 1], [1, 2]])
    r = lcpsolve.solve_lcp(C, [-5, -6])
    assert r.solved and np.allclose(r.z, [4 / 3, 7 / 3], rtol=0, atol=1e-14)


def test_bad_sparse_input_raises():
    with pytest.raises(lcpsolve.LcpError, match="square"):
        lcpsolve.solve_lcp(sp.csr_matrix(np.ones((2, 3))), np.ones(2))
    bad = sp.csr_matrix(np.array([[1.0, 0.0], [0.0, 1.0]]))
    bad.data[1] = np.nan
    with pytest.raises(lcpsolve.LcpError, match=r"M\[1\]\[1\] = NaN"):
        lcpsolve.solve_lcp(bad, np.ones(2))
    with pytest.raises(lcpsolve.LcpError, match="sparse"):
        lcpsolve.solve_lcp(np.eye(2), sp.csr_matrix(np.ones((1, 2))))
    with pytest.raises(lcpsolve.LcpError, match="real numbers"):
        lcpsolve.solve_lcp(sp.csr_matrix(np.eye(2) * 1j), np.ones(2))


def test_write_siconos_takes_sparse(tmp_path):
    S = tridiagonal(6, np.random.default_rng(3))
    q = np.arange(6.0) - 3
    lcpsolve.write_siconos(tmp_path / "s.dat", S, q)
    M, q2 = lcpsolve.read_siconos(tmp_path / "s.dat")
    assert np.array_equal(M, S.toarray()) and np.array_equal(q2, q)


def test_a_malformed_csc_raises_lcp_error_not_a_panic():
    # A review (2026-12-25): scipy's constructor does not check indptr, and
    # an entry past the data panicked in Rust (PanicException, which
    # `except Exception` does not catch).
    C = sp.csc_matrix((np.ones(3), [0, 1, 0], [0, 5, 3]), shape=(2, 2))
    with pytest.raises(lcpsolve.LcpError, match="indptr"):
        lcpsolve.solve_lcp(C, np.ones(2))

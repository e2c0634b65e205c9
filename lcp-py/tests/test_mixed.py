"""solve_mlcp and solve_boxed: known answers, the rigid-body case A = 0,
a planted boxed problem, bad input, and agreement with `lcrpim mlcp`."""

import json
import subprocess

import numpy as np
import pytest

import lcpsolve
from conftest import REPO

INF = np.inf


def test_rigid_body_with_a_zero():
    # A = 0, C = [1 1], D = [1; 1], B = I, a = -2, b = (0, 1).
    r = lcpsolve.solve_mlcp(
        np.zeros((1, 1)), [[1.0, 1.0]], [[1.0], [1.0]], np.eye(2), [-2.0], [0.0, 1.0]
    )
    assert r.solved and r.method == "pivot"
    assert r.residual <= 1e-12 and r.residual_row_relative <= 1e-12
    np.testing.assert_allclose(r.v, [1.5, 0.5], rtol=0, atol=1e-14)
    np.testing.assert_allclose(r.u, [-1.5], rtol=0, atol=1e-14)
    s = lcpsolve.solve_mlcp(
        np.zeros((1, 1)), [[1.0, 1.0]], [[1.0], [1.0]], np.eye(2), [-2.0], [0.0, 1.0],
        method="schur",
    )
    assert s.status is lcpsolve.Status.NUMERICAL_FAILURE


def test_mlcp_empty_sides():
    # m = 0: the linear system 2 u = 4; n = 0: an LCP.
    r = lcpsolve.solve_mlcp([[2.0]], None, None, None, [-4.0], [])
    assert r.solved and r.u.tolist() == [2.0] and r.v.size == 0
    r = lcpsolve.solve_mlcp(None, None, None, [[2.0, 1.0], [1.0, 2.0]], [], [-5.0, -6.0])
    want = lcpsolve.solve_lcp([[2.0, 1.0], [1.0, 2.0]], [-5.0, -6.0])
    assert r.solved
    np.testing.assert_allclose(r.v, want.z, rtol=0, atol=1e-15)


def test_boxed_planted_and_every_method():
    rng = np.random.default_rng(7)
    n = 8
    g = rng.uniform(-1, 1, (n, n))
    M = g @ g.T / n + 0.1 * np.eye(n)
    lo = np.array([-1.0, 0.0, -INF, -INF, 0.5, -1.0, 0.0, -2.0])
    hi = np.array([1.0, INF, 1.0, INF, 0.5, 1.0, 2.0, 2.0])
    z = np.array([1.0, 0.0, 1.0, 0.3, 0.5, -0.2, 0.0, 2.0])  # planted
    w = np.array([-0.5, 0.7, -0.2, 0.0, 0.9, 0.0, 0.4, -1.1])
    q = w - M @ z
    for method in ["auto", "bpp", "mlcp", "pgs"]:
        r = lcpsolve.solve_boxed(M, q, lo, hi, method=method)
        assert r.solved, (method, r.status)
        assert r.residual <= 1e-12
        np.testing.assert_allclose(r.z, z, rtol=0, atol=1e-9)


def test_bad_input_raises_lcp_error():
    with pytest.raises(lcpsolve.LcpError, match="lo = 2 > hi = 1"):
        lcpsolve.solve_boxed([[1.0]], [0.0], [2.0], [1.0])
    with pytest.raises(lcpsolve.LcpError, match="not one of"):
        lcpsolve.solve_boxed([[1.0]], [0.0], [0.0], [1.0], method="dantzig")
    with pytest.raises(lcpsolve.LcpError, match="C is 1 x 1, expected 1 x 2"):
        lcpsolve.solve_mlcp([[1.0]], [[1.0]], [[1.0], [1.0]], np.eye(2), [0.0], [0.0, 0.0])
    with pytest.raises(lcpsolve.LcpError, match="not finite"):
        lcpsolve.solve_mlcp([[np.nan]], [[1.0]], [[1.0]], [[1.0]], [0.0], [0.0])
    with pytest.raises(lcpsolve.LcpError, match="tolerance"):
        lcpsolve.solve_mlcp([[1.0]], [[1.0]], [[1.0]], [[1.0]], [0.0], [0.0], tolerance=2.0)


def test_the_m3n2_file_agrees_with_the_command_line(lcrpim_bin):
    # m3n2_mlcp.dat, blocks copied from the file (n = 2, m = 3).
    path = REPO / "lcp" / "tests" / "data" / "mlcp" / "m3n2_mlcp.dat"
    out = subprocess.run([str(lcrpim_bin), "mlcp", str(path), "--json"],
                         capture_output=True, text=True, check=True)
    cli = json.loads(out.stdout)
    tok = path.read_text().split()
    # 14 header tokens (flags, n, m, blocks, storage, sizes), M (25 values)
    # and q (5), then the ABCD part, row by row.
    nums = [float(t) for t in tok[14:]]
    rest = nums[25 + 5:]
    A = np.array(rest[0:4]).reshape(2, 2)
    B = np.array(rest[4:13]).reshape(3, 3)
    C = np.array(rest[13:19]).reshape(2, 3)
    D = np.array(rest[19:25]).reshape(3, 2)
    a, b = rest[25:27], rest[27:30]
    r = lcpsolve.solve_mlcp(A, C, D, B, a, b)
    assert r.solved and cli["status"] == "solved"
    np.testing.assert_allclose(r.v, cli["z"], rtol=0, atol=1e-14)
    np.testing.assert_allclose(r.u, cli["u"], rtol=0, atol=1e-14)


def test_sparse_blocks_are_taken_as_solve_lcp_takes_m():
    # A review (2026-12-25): a scipy sparse block read "A must hold real
    # numbers, its dtype is object".
    sp = pytest.importorskip("scipy.sparse")
    dense = lcpsolve.solve_mlcp(
        np.zeros((1, 1)), [[1.0, 1.0]], [[1.0], [1.0]], np.eye(2), [-2.0], [0.0, 1.0]
    )
    sparse = lcpsolve.solve_mlcp(
        sp.csr_matrix(np.zeros((1, 1))),
        sp.csr_matrix([[1.0, 1.0]]),
        [[1.0], [1.0]],
        sp.identity(2),
        [-2.0],
        [0.0, 1.0],
    )
    assert sparse.solved and np.array_equal(sparse.v, dense.v)

"""Bad input raises LcpError (a ValueError) or OSError with the Rust
message; any numeric dtype and memory order is accepted; the module's
names (statuses, methods, version) are the Rust crate's."""

import math
import re

import numpy as np
import pytest

import lcpsolve
from conftest import REPO

M2 = np.array([[2.0, 1.0], [1.0, 2.0]])
Q2 = np.array([-5.0, -6.0])


def test_lcp_error_is_a_value_error():
    assert issubclass(lcpsolve.LcpError, ValueError)


@pytest.mark.parametrize(
    "M,q,message",
    [
        (np.array([[np.nan, 1.0], [1.0, 2.0]]), Q2, r"M\[0\]\[0\] = NaN is not finite"),
        (M2, np.array([-5.0, np.inf]), r"q\[1\] = inf is not finite"),
        (np.array([[1.0, 2.0], [3.0, np.inf]]), Q2, r"M\[1\]\[1\] = inf"),
        (np.ones((2, 3)), Q2, "M must be square, it is 2 x 3"),
        (M2, np.ones(3), "q has 3 entries but M is 2 x 2"),
        (np.ones(4), Q2, r"M must be a 2-D array, it has shape \(4,\)"),
        (np.ones((2, 2, 1)), Q2, "M must be a 2-D array"),
        (M2, np.ones((2, 1)), r"q must be a 1-D array, it has shape \(2, 1\)"),
        (np.zeros((0, 0)), np.zeros(0), r"empty \(n = 0\)"),
        (M2 * 1j, Q2, "M must hold real numbers, its dtype is complex128"),
        (np.array([["a", "b"], ["c", "d"]]), Q2, "M must hold real numbers"),
        ([[1.0, 2.0], [3.0]], Q2, "M is not an array of numbers"),
        (M2, ["x", "y"], "q must hold real numbers"),
    ],
)
def test_bad_problems_raise_with_the_place(M, q, message):
    with pytest.raises(lcpsolve.LcpError, match=message):
        lcpsolve.solve_lcp(M, q)


def test_unknown_method_lists_the_methods():
    with pytest.raises(lcpsolve.LcpError) as e:
        lcpsolve.solve_lcp(M2, Q2, method="simplex")
    assert "simplex" in str(e.value)
    assert "auto, lemke, dantzig, bpp, qp, enumerate, pgs" in str(e.value)
    with pytest.raises(TypeError, match="method must be a str"):
        lcpsolve.solve_lcp(M2, Q2, method=1)


@pytest.mark.parametrize("tol", [math.nan, 0.0, -1e-3, 1.0, 2.5, math.inf])
def test_a_tolerance_outside_0_1_raises(tol):
    with pytest.raises(lcpsolve.LcpError, match="tolerance"):
        lcpsolve.solve_lcp(M2, Q2, tolerance=tol)


def test_a_tolerance_that_is_no_number_raises():
    with pytest.raises(lcpsolve.LcpError, match="tolerance must be a number"):
        lcpsolve.solve_lcp(M2, Q2, tolerance="tight")


@pytest.mark.parametrize("mp", [0, -1, 1.5, True, "10"])
def test_a_bad_pivot_limit_raises(mp):
    with pytest.raises(lcpsolve.LcpError, match="max_pivots"):
        lcpsolve.solve_lcp(M2, Q2, max_pivots=mp)


def test_enumeration_refuses_large_problems():
    n = 40
    with pytest.raises(lcpsolve.LcpError, match="enumerat"):
        lcpsolve.solve_lcp(np.eye(n), -np.ones(n), method="enumerate")


def test_file_errors(tmp_path):
    with pytest.raises(FileNotFoundError, match="no_such.dat"):
        lcpsolve.read_siconos(tmp_path / "no_such.dat")
    with pytest.raises(lcpsolve.LcpError, match="not a regular file"):
        lcpsolve.read_siconos(tmp_path)
    bad = tmp_path / "bad.dat"
    bad.write_text("2\n0\n2\n2\n2 2\n1 0\n0 x\n1 1\n")
    with pytest.raises(lcpsolve.LcpError, match="bad.dat") as e:
        lcpsolve.read_siconos(bad)
    assert re.search(r"line \d", str(e.value)), str(e.value)
    with pytest.raises(FileNotFoundError):
        lcpsolve.write_siconos(tmp_path / "no" / "dir" / "x.dat", M2, Q2)
    with pytest.raises(lcpsolve.LcpError, match="not finite"):
        lcpsolve.write_siconos(tmp_path / "nan.dat", M2, [np.nan, 1.0])
    assert not (tmp_path / "nan.dat").exists()


@pytest.mark.parametrize(
    "convert_m,convert_q",
    [
        (lambda a: a.astype(np.float32), lambda v: v.astype(np.float32)),
        (lambda a: a.astype(np.int64), lambda v: v.astype(np.int64)),
        (lambda a: a.astype(np.int8), lambda v: v.astype(np.int16)),
        (np.asfortranarray, lambda v: v),
        (lambda a: a.tolist(), lambda v: v.tolist()),
        (lambda a: np.repeat(np.repeat(a, 2, 0), 2, 1)[::2, ::2], lambda v: np.repeat(v, 2)[::2]),
        (lambda a: a.T.copy().T, tuple),
    ],
)
def test_any_numeric_dtype_and_order_is_converted(convert_m, convert_q):
    # Entries exact in every dtype, so the converted problem is the same one.
    M = np.array([[4.0, 1.0, 0.0], [2.0, 5.0, 1.0], [0.0, -1.0, 3.0]])
    q = np.array([-3.0, 2.0, -7.0])
    ref = lcpsolve.solve_lcp(M, q)
    r = lcpsolve.solve_lcp(convert_m(M), convert_q(q))
    assert r.solved and np.array_equal(r.z, ref.z)
    assert r.z.dtype == np.float64


def test_the_status_enum_is_the_rust_status_list():
    from lcpsolve import _lcpsolve

    assert [s.value for s in lcpsolve.Status] == list(_lcpsolve.status_names())
    assert lcpsolve.Status("solved") is lcpsolve.Status.SOLVED
    assert lcpsolve.Status.SOLVED == "solved" and str(lcpsolve.Status.INFEASIBLE) == "infeasible"


def test_methods_and_version():
    assert lcpsolve.methods() == ["auto", "lemke", "dantzig", "bpp", "qp", "enumerate", "pgs"]
    cargo = (REPO / "lcp-py" / "Cargo.toml").read_text()
    version = re.search(r'^version = "([^"]+)"', cargo, re.M).group(1)
    assert lcpsolve.__version__ == version


def test_the_result_says_what_ran():
    r = lcpsolve.solve_lcp(M2, Q2, method="lemke")
    assert r.method == "lemke" and r.pivots >= 1 and r.seconds >= 0
    assert [a.method for a in r.attempts] == ["lemke"]
    assert r.attempts[0].status is lcpsolve.Status.SOLVED


def test_a_huge_sparse_file_under_an_address_limit_is_an_lcp_error(tmp_path):
    # 0 blocks, n = 20000, q = -1: 60 KB that declare 3.2 GB per dense copy
    # of M; refused by the reader of the Rust crate before it allocates.
    import subprocess
    import sys

    n = 20000
    path = tmp_path / "zero.dat"
    path.write_text(f"{n}\n1\n{n}\n{n}\n0\n" + " ".join(["-1"] * n) + "\n")
    child = (
        "import resource, sys\n"
        "resource.setrlimit(resource.RLIMIT_AS, (6_000_000_000, 6_000_000_000))\n"
        "import lcpsolve\n"
        "try:\n"
        "    lcpsolve.read_siconos(sys.argv[1])\n"
        "except lcpsolve.LcpError as e:\n"
        "    print('LcpError:', e)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", child, str(path)], capture_output=True, text=True
    )
    assert out.returncode == 0, out.stderr
    assert "LcpError:" in out.stdout and "12.8 GB" in out.stdout, out.stdout


def test_a_problem_too_large_for_memory_raises_before_copying():
    # A review (2026-12-25): a 40000 x 40000 view (here 100000) of one value (8 bytes of
    # data) was copied into Rust and the failed allocation aborted the
    # interpreter. Its dense copies need 320 GB: refused first.
    big = np.broadcast_to(0.0, (100000, 100000))
    with pytest.raises(lcpsolve.LcpError, match="this process may use"):
        lcpsolve.solve_lcp(big, np.ones(100000))


def test_settings_that_float_would_take_but_are_no_numbers_raise():
    # A review (2026-12-25): tolerance="1e-3" was taken, a masked entry's
    # hidden value was used, and max_pivots=2**70 raised OverflowError.
    for bad in ["1e-3", b"1e-3", True]:
        with pytest.raises(lcpsolve.LcpError, match="tolerance must be a number"):
            lcpsolve.solve_lcp(M2, Q2, tolerance=bad)
        with pytest.raises(lcpsolve.LcpError, match="relaxation must be a number"):
            lcpsolve.solve_lcp(M2, Q2, method="pgs", relaxation=bad)
    masked = np.ma.array(M2, mask=[[False, True], [False, False]])
    with pytest.raises(lcpsolve.LcpError, match="masked entries"):
        lcpsolve.solve_lcp(masked, Q2)
    assert lcpsolve.solve_lcp(np.ma.array(M2), Q2).solved
    with pytest.raises(lcpsolve.LcpError, match="max_pivots must be at most"):
        lcpsolve.solve_lcp(M2, Q2, max_pivots=2**70)

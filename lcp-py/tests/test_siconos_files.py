"""Every Siconos file of the Rust test suite, solved from Python by every
method, gives what the Rust command line `lcrpim lcp FILE --json` gives:
the same status, method, pivots, residual and, bit for bit, z and w."""

import re

import numpy as np
import pytest

import lcpsolve
from conftest import REPO, SICONOS_DIR

FILES = sorted(p.name for p in SICONOS_DIR.glob("*.dat"))


def test_the_files_are_those_of_the_rust_suite():
    rust = (REPO / "lcp" / "tests" / "siconos.rs").read_text()
    listed = set(re.findall(r'"(lcp_[A-Za-z0-9_]+\.dat)"', rust))
    assert listed and listed == set(FILES)


def independent_dense_read(path):
    """The dense format read here, in Python: n, storage 0, sizes, then
    M column-major (each line a column), then q."""
    tok = path.read_text().split()
    n, storage = int(tok[0]), int(tok[1])
    assert storage == 0
    vals = np.array(tok[6 : 6 + n * n + n], dtype=float)
    return vals[: n * n].reshape(n, n, order="F"), vals[n * n :]


@pytest.mark.parametrize("name", FILES)
def test_the_reader_gives_the_file_s_matrix(name):
    path = SICONOS_DIR / name
    M, q = lcpsolve.read_siconos(path)
    assert M.dtype == np.float64 and q.dtype == np.float64
    assert M.shape == (len(q), len(q))
    if name == "lcp_deudeu_block.dat":  # sparse-block storage of lcp_deudeu
        M_ref, q_ref = independent_dense_read(SICONOS_DIR / "lcp_deudeu.dat")
    else:
        M_ref, q_ref = independent_dense_read(path)
    assert np.array_equal(M, M_ref) and np.array_equal(q, q_ref)


@pytest.mark.parametrize("method", lcpsolve.methods())
@pytest.mark.parametrize("name", FILES)
def test_python_and_rust_agree(name, method, rust_json):
    path = SICONOS_DIR / name
    M, q = lcpsolve.read_siconos(path)
    r = lcpsolve.solve_lcp(M, q, method=method)
    ref = rust_json(path, "--solver", method)
    assert r.status.value == ref["status"], (r, ref["attempts"])
    assert r.method == ref["solver"]
    assert r.pivots == ref["pivots"]
    assert r.residual == ref["residual"]
    assert np.array_equal(r.z, np.array(ref["z"], dtype=float)), (r.z, ref["z"])
    assert np.array_equal(r.w, np.array(ref["w"], dtype=float))
    assert [a.method for a in r.attempts] == [a["solver"] for a in ref["attempts"]]
    assert [a.status.value for a in r.attempts] == [a["status"] for a in ref["attempts"]]


@pytest.mark.parametrize("name", FILES)
def test_auto_solves_every_file(name):
    # As lcp/tests/siconos.rs asserts for the Rust API.
    r = lcpsolve.solve_lcp(*lcpsolve.read_siconos(SICONOS_DIR / name))
    assert r.status is lcpsolve.Status.SOLVED and r.solved
    assert r.residual <= 1e-12


@pytest.mark.parametrize("name", FILES)
def test_write_then_read_round_trips(name, tmp_path, rust_json):
    M, q = lcpsolve.read_siconos(SICONOS_DIR / name)
    out = tmp_path / "copy.dat"
    lcpsolve.write_siconos(out, M, q)
    M2, q2 = lcpsolve.read_siconos(out)
    assert np.array_equal(M, M2) and np.array_equal(q, q2)
    # The Rust command line reads the written file as the original.
    a, b = rust_json(SICONOS_DIR / name), rust_json(out)
    assert (a["status"], a["z"], a["solver"]) == (b["status"], b["z"], b["solver"])

"""Random P-matrices (numpy's seeded generator): the answer meets the
residual definition recomputed here in numpy, the pivoting methods agree on
the unique solution, and the Rust command line gives the same z."""

import numpy as np
import pytest

import lcpsolve

EPS = np.finfo(float).eps


def p_matrix(rng, n, family):
    A = rng.standard_normal((n, n))
    spd = A.T @ A / n + np.eye(n)  # symmetric positive definite
    if family == "spd":
        return spd
    if family == "pd+skew":  # nonsymmetric positive definite
        S = rng.standard_normal((n, n))
        return spd + (S - S.T)
    if family == "triangular":
        # A P-matrix whose symmetric part is indefinite: unit diagonal, the
        # strict lower triangle ~ 4 / sqrt(n) (as lcp/tests/common keeps
        # cond(M) moderate), under a permutation similarity (which keeps P).
        T = np.eye(n) + np.tril(rng.uniform(-1, 1, (n, n)), -1) * 4 * np.sqrt(4 / max(n, 4))
        p = rng.permutation(n)
        return T[np.ix_(p, p)]
    raise ValueError(family)


CASES = [(seed, n, family)
         for seed, n in [(1, 3), (2, 8), (3, 20), (4, 60)]
         for family in ("spd", "pd+skew", "triangular")]


def numpy_residual(M, q, z):
    w = M @ z + q
    return np.abs(np.minimum(z, w)).max() / np.abs(q).max(), w


@pytest.mark.parametrize("seed,n,family", CASES)
def test_the_answer_meets_the_residual_recomputed_in_numpy(seed, n, family):
    rng = np.random.default_rng(seed)
    M = p_matrix(rng, n, family)
    q = rng.standard_normal(n) * 10
    for method in ("auto", "lemke", "dantzig", "bpp"):
        r = lcpsolve.solve_lcp(M, q, method=method)
        assert r.status is lcpsolve.Status.SOLVED, (method, r)
        assert r.z.shape == (n,) and r.w.shape == (n,)
        r_np, w_np = numpy_residual(M, q, r.z)
        assert r_np <= 1e-12, (method, r_np)
        # w is M z + q (the module's in about twice the precision).
        scale = np.abs(M) @ np.abs(r.z) + np.abs(q)
        assert np.all(np.abs(r.w - w_np) <= 4 * n * EPS * scale), method
        # The module's residual is the definition above, up to rounding of w.
        bound = 4 * n * EPS * scale.max() / np.abs(q).max()
        assert abs(r.residual - r_np) <= bound, (method, r.residual, r_np)


@pytest.mark.parametrize("seed,n,family", CASES)
def test_the_methods_find_the_unique_solution(seed, n, family):
    rng = np.random.default_rng(seed)
    M = p_matrix(rng, n, family)
    q = rng.standard_normal(n)
    zs = {m: lcpsolve.solve_lcp(M, q, method=m).z for m in ("lemke", "dantzig", "bpp", "auto")}
    ref = zs["lemke"]
    for m, z in zs.items():
        assert np.abs(z - ref).max() <= 1e-9 * max(1.0, np.abs(ref).max()), m
    if n <= 12:
        z_enum = lcpsolve.solve_lcp(M, q, method="enumerate").z
        assert np.abs(z_enum - ref).max() <= 1e-9 * max(1.0, np.abs(ref).max())


@pytest.mark.parametrize("seed,n,family", CASES)
def test_rust_gives_the_same_answer(seed, n, family, tmp_path, rust_json):
    rng = np.random.default_rng(seed)
    M = p_matrix(rng, n, family)
    q = rng.standard_normal(n)
    path = tmp_path / "p.dat"
    lcpsolve.write_siconos(path, M, q)
    r = lcpsolve.solve_lcp(M, q)
    ref = rust_json(path)
    assert r.status.value == ref["status"] == "solved"
    assert r.method == ref["solver"]
    assert np.array_equal(r.z, np.array(ref["z"], dtype=float))


def test_a_ray_is_a_status_not_an_exception():
    # M = -I, q = -e: w = -z - e < 0 for every z >= 0, so no solution.
    n = 3
    r = lcpsolve.solve_lcp(-np.eye(n), -np.ones(n), method="lemke")
    assert r.status is lcpsolve.Status.RAY_TERMINATION and not r.solved
    r = lcpsolve.solve_lcp(-np.eye(n), -np.ones(n))
    assert r.status is not lcpsolve.Status.SOLVED
    assert r.attempts and all(not a.status is lcpsolve.Status.SOLVED for a in r.attempts)


def test_max_pivots_is_the_pivot_limit():
    # Murty's problem takes Lemke 2^n pivots (README, lcp/tests/murty.rs).
    n = 8
    M = np.eye(n) + 2 * np.triu(np.ones((n, n)), 1)
    q = -np.array([2.0**n - 2.0**i for i in range(n)])
    r = lcpsolve.solve_lcp(M, q, method="lemke", max_pivots=10)
    assert r.status is lcpsolve.Status.MAX_PIVOTS
    r = lcpsolve.solve_lcp(M, q, method="lemke", max_pivots=2**n)
    assert r.status is lcpsolve.Status.SOLVED and r.pivots == 2**n


def test_the_tolerance_is_the_bar():
    rng = np.random.default_rng(7)
    M = p_matrix(rng, 10, "spd")
    q = rng.standard_normal(10)
    r = lcpsolve.solve_lcp(M, q, tolerance=1e-6)
    assert r.solved and r.residual <= 1e-6

"""The settings the Rust crate has, through Python: equilibrate, warm_start,
and projected Gauss-Seidel ("pgs"); messages name `method`, as the keyword."""
import numpy as np
import pytest

import lcpsolve


def random_p_problem(n, seed):
    rng = np.random.default_rng(seed)
    a = rng.standard_normal((n, n))
    m = a @ a.T + n * np.eye(n)  # SPD and diagonally dominant enough for PGS
    z = np.where(rng.random(n) < 0.5, rng.random(n) + 0.1, 0.0)
    w = np.where(z > 0, 0.0, rng.random(n) + 0.1)
    return m, w - m @ z, z


def test_equilibrate_off_and_on_both_solve_a_badly_scaled_problem():
    m, q, z = random_p_problem(30, 1)
    d = np.logspace(-6, 6, 30)
    ms, qs = (d[:, None] * m), d * q  # rows scaled: the same solution
    for eq in (True, False):
        r = lcpsolve.solve_lcp(ms, qs, equilibrate=eq)
        assert r.status is lcpsolve.Status.SOLVED, (eq, r)
        assert np.allclose(r.z, z, rtol=1e-8, atol=1e-10)
    with pytest.raises(lcpsolve.LcpError, match="equilibrate must be a bool"):
        lcpsolve.solve_lcp(m, q, equilibrate="yes")


def test_a_right_warm_start_saves_block_pivoting_its_iterations():
    m, q, z = random_p_problem(200, 2)
    cold = lcpsolve.solve_lcp(m, q, method="bpp")
    warm = lcpsolve.solve_lcp(m, q, method="bpp", warm_start=z > 0)
    wrong = lcpsolve.solve_lcp(m, q, method="bpp", warm_start=z == 0)
    for r in (cold, warm, wrong):
        assert r.status is lcpsolve.Status.SOLVED
        assert np.allclose(r.z, z, rtol=1e-9, atol=1e-12)
    assert warm.pivots < cold.pivots, (warm.pivots, cold.pivots)
    with pytest.raises(lcpsolve.LcpError, match="warm_start"):
        lcpsolve.solve_lcp(m, q, warm_start=[True] * 3)
    with pytest.raises(lcpsolve.LcpError, match="warm_start must be a 1-D sequence of bool"):
        lcpsolve.solve_lcp(m, q, warm_start=np.ones(200))


def test_pgs_solves_or_says_it_ran_out_of_sweeps():
    m, q, z = random_p_problem(40, 3)
    r = lcpsolve.solve_lcp(m, q, method="pgs")
    assert r.method == "pgs"
    assert r.status is lcpsolve.Status.SOLVED and r.residual <= 1e-12
    assert np.allclose(r.z, z, rtol=1e-8, atol=1e-10)
    over = lcpsolve.solve_lcp(m, q, method="pgs", relaxation=1.3)
    assert over.status is lcpsolve.Status.SOLVED
    short = lcpsolve.solve_lcp(m, q, method="pgs", max_pivots=1)
    assert short.status is lcpsolve.Status.MAX_PIVOTS and short.residual > 1e-12
    with pytest.raises(lcpsolve.LcpError, match="relaxation"):
        lcpsolve.solve_lcp(m, q, method="pgs", relaxation=2.5)
    with pytest.raises(lcpsolve.LcpError, match="pgs takes no warm start"):
        lcpsolve.solve_lcp(m, q, method="pgs", warm_start=z > 0)


def test_an_unknown_method_is_named_as_the_keyword():
    m, q, _ = random_p_problem(3, 4)
    with pytest.raises(lcpsolve.LcpError) as e:
        lcpsolve.solve_lcp(m, q, method="simplex")
    assert "`method`" in str(e.value) and "solver" not in str(e.value), str(e.value)

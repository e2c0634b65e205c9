"""lcpsolve against Siconos numerics' lcp_lexicolemke, side by side, from Python.

usage: python compare_siconos.py [--reps K] [--random N,N,...] [--seed S] [FILE ...]

For each problem (the Siconos files given, by default every file of
lcp/tests/data/siconos, then random SPD problems of the sizes given with
--random) it times, alternating within each repetition so that both see the
same machine load:

  lcpsolve.solve_lcp(M, q)                  (method "auto": the whole call)
  lcpsolve.solve_lcp(M, q, method="lemke")  (Lemke only, as Siconos)
  sn.LCP(M, q) + sn.lcp_lexicolemke(...)    (building the problem and the call)

and prints the median of K repetitions (ms; for Lemke also the time the
Rust side measured itself, `LcpResult.seconds`, the rest being the Python
call and conversions) and, for each answer, the
residual r = ||min(z, M z + q)||_inf / ||q||_inf recomputed here in numpy
from the returned z, besides our status and Siconos' info code (0 = success).
The problems are read by lcpsolve.read_siconos for both, so both solve the
same data.

Needs the extension and Debian's python3-siconos in one interpreter:

  apt-get install -y python3-siconos python3-venv
  /usr/bin/python3 -m venv --system-site-packages target/py-siconos-venv
  target/py-siconos-venv/bin/python -m pip install --no-deps ./lcp-py   (or a wheel)
  target/py-siconos-venv/bin/python lcp-py/bench/compare_siconos.py --random 100,500,1000
"""

import argparse
import pathlib
import statistics
import time

import numpy as np
import siconos.numerics as sn

import lcpsolve

REPO = pathlib.Path(__file__).resolve().parents[2]


def residual(M, q, z):
    w = M @ z + q
    qn = np.abs(q).max()
    return float(np.abs(np.minimum(z, w)).max() / (qn if qn > 0 else 1.0))


def siconos_solve(M, q):
    n = len(q)
    prob = sn.LCP(M, q)
    z, w = np.zeros(n), np.zeros(n)
    opts = sn.SolverOptions(sn.SICONOS_LCP_LEMKE)
    opts.iparam[sn.SICONOS_IPARAM_MAX_ITER] = 10**7
    info = sn.lcp_lexicolemke(prob, z, w, opts)
    return z, info, opts.iparam[sn.SICONOS_IPARAM_ITER_DONE]


def random_spd(n, seed):
    rng = np.random.default_rng(seed)
    A = rng.standard_normal((n, n))
    M = A.T @ A / n + np.eye(n)
    # A planted solution with half the constraints active.
    z = np.where(rng.random(n) < 0.5, rng.uniform(0.5, 1.5, n), 0.0)
    w = np.where(z > 0, 0.0, rng.uniform(0.5, 1.5, n))
    return M, w - M @ z


def bench(name, M, q, reps):
    times = {"auto": [], "lemke": [], "siconos": [], "lemke_rust": []}
    for _ in range(reps):
        t0 = time.perf_counter()
        ra = lcpsolve.solve_lcp(M, q)
        t1 = time.perf_counter()
        rl = lcpsolve.solve_lcp(M, q, method="lemke")
        t2 = time.perf_counter()
        zs, info, piv = siconos_solve(M, q)
        t3 = time.perf_counter()
        times["auto"].append(t1 - t0)
        times["lemke"].append(t2 - t1)
        times["siconos"].append(t3 - t2)
        times["lemke_rust"].append(rl.seconds)
    med = {k: statistics.median(v) * 1e3 for k, v in times.items()}
    return (
        f"| {name} | {len(q)} "
        f"| {med['auto']:.3g} | {ra.method} {ra.status.value} | {residual(M, q, ra.z):.1e} "
        f"| {med['lemke']:.3g} | {med['lemke_rust']:.3g} | {rl.status.value} | {residual(M, q, rl.z):.1e} "
        f"| {med['siconos']:.3g} | {info} | {residual(M, q, zs):.1e} "
        f"| {med['lemke'] / med['siconos']:.2f} | {med['auto'] / med['siconos']:.2f} |"
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=11)
    ap.add_argument("--random", default="", help="sizes of random SPD problems, e.g. 100,500")
    ap.add_argument("--seed", type=int, default=20261216)
    ap.add_argument("files", nargs="*", type=pathlib.Path)
    args = ap.parse_args()
    files = args.files or sorted((REPO / "lcp" / "tests" / "data" / "siconos").glob("*.dat"))
    print(f"lcpsolve {lcpsolve.__version__}, median of {args.reps}, times in ms, "
          "r = ||min(z, Mz+q)||_inf / ||q||_inf recomputed in numpy; "
          f"load average (1, 5, 15 min) before: {load_average()}")
    print()
    print("| problem | n | auto ms | auto: method, status | auto r "
          "| lemke ms | lemke in Rust ms | lemke status | lemke r | Siconos ms | Siconos info | Siconos r "
          "| lemke/Siconos | auto/Siconos |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for path in files:
        M, q = lcpsolve.read_siconos(path)
        print(bench(path.stem, M, q, args.reps), flush=True)
    for n in [int(s) for s in args.random.split(",") if s]:
        M, q = random_spd(n, args.seed + n)
        print(bench(f"random SPD (seed {args.seed + n})", M, q, args.reps), flush=True)
    print()
    print(f"Load average after: {load_average()}")


def load_average():
    """The 1, 5 and 15 minute load averages ("unknown" off Linux)."""
    try:
        return " ".join(open("/proc/loadavg").read().split()[:3])
    except OSError:
        return "unknown"


if __name__ == "__main__":
    main()

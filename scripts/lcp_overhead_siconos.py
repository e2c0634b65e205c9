#!/usr/bin/python3
"""The reference side of lcp/benches/overhead.rs: on one LCP file (Siconos dense
format) time one LAPACK LU of M (numpy.linalg.solve: dgetrf + dgetrs, the LU
dominates) and Siconos 4.4's lcp_lexicolemke, lcp_pgs and lcp_psor (default
relaxation) at the given tolerances; print one line per timing,

    method<TAB>tolerance<TAB>median_s<TAB>r<TAB>info<TAB>iterations<TAB>reps

with r = ||min(z, Mz+q)||_inf / ||q||_inf (the lcp crate's residual, computed
here with numpy in double precision). The solve call alone is timed; a method
whose first run takes over --max-secs runs once. Needs Debian's python3-siconos
(apt-get install -y python3-siconos) under /usr/bin/python3.

usage: lcp_overhead_siconos.py [--reps K] [--max-secs S] [--tols 1e-10,1e-12]
                               [--sweeps N] FILE"""
import os, sys, time, statistics
import numpy as np
import siconos.numerics as sn

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from siconos_time import read as read_dense  # noqa: E402  the Siconos dense reader


def read(path):
    M, q = read_dense(path)
    return np.asfortranarray(M), q


def residual(M, q, z):
    return np.abs(np.minimum(z, M @ z + q)).max() / max(np.abs(q).max(), np.finfo(float).tiny)


def siconos(M, q, method, tol, sweeps):
    n = len(q)
    prob = sn.LCP(M, q)
    z, w = np.zeros(n), np.zeros(n)
    if method == "lemke":
        opts = sn.SolverOptions(sn.SICONOS_LCP_LEMKE)
        opts.iparam[sn.SICONOS_IPARAM_MAX_ITER] = 10**7
        call = sn.lcp_lexicolemke
    else:
        opts = sn.SolverOptions(sn.SICONOS_LCP_PGS if method == "pgs" else sn.SICONOS_LCP_PSOR)
        opts.iparam[sn.SICONOS_IPARAM_MAX_ITER] = sweeps
        opts.dparam[sn.SICONOS_DPARAM_TOL] = tol
        call = sn.lcp_pgs if method == "pgs" else sn.lcp_psor
    t0 = time.perf_counter()
    info = call(prob, z, w, opts)
    dt = time.perf_counter() - t0
    return dt, residual(M, q, z), info, opts.iparam[sn.SICONOS_IPARAM_ITER_DONE]


def lu(M, q):
    # A singular M (frictional contact LCPs) still costs the whole dgetrf;
    # numpy raises after it: timed all the same, info 1.
    t0 = time.perf_counter()
    try:
        z = np.linalg.solve(M, q)
        info = 0 if np.all(np.isfinite(z)) else 1
    except np.linalg.LinAlgError:
        info = 1
    dt = time.perf_counter() - t0
    return dt, float("nan"), info, 1


def main():
    args = sys.argv[1:]
    reps, max_secs, sweeps, tols = 5, 3.0, 1000, [1e-10, 1e-12]
    while args and args[0].startswith("--"):
        a = args.pop(0)
        if a == "--reps":
            reps = int(args.pop(0))
        elif a == "--max-secs":
            max_secs = float(args.pop(0))
        elif a == "--sweeps":
            sweeps = int(args.pop(0))
        elif a == "--tols":
            tols = [float(t) for t in args.pop(0).split(",")]
        else:
            raise SystemExit(f"unknown option {a}")
    if len(args) != 1:
        raise SystemExit(__doc__)
    M, q = read(args[0])
    runs = [("numpy_lu", None, lambda: lu(M, q)), ("lemke", None, lambda: siconos(M, q, "lemke", 0.0, sweeps))]
    for m in ("pgs", "psor"):
        for t in tols:
            runs.append((m, t, lambda m=m, t=t: siconos(M, q, m, t, sweeps)))
    for name, tol, run in runs:
        ts = []
        for _ in range(reps):
            dt, r, info, iters = run()
            ts.append(dt)
            if dt > max_secs:
                break
        print(f"{name}\t{'' if tol is None else f'{tol:g}'}\t{statistics.median(ts):e}\t{r:e}\t{info}\t{iters}\t{len(ts)}",
              flush=True)


if __name__ == "__main__":
    main()

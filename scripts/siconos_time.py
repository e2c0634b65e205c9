#!/usr/bin/python3
"""Time Siconos numerics' lcp_lexicolemke or lcp_pgs on LCP files in the Siconos
dense format and print CSV rows in the format of lcp/benches/accuracy_cost.rs
(source,family,n,method,tolerance,median_s,residual,forward_error,status,pivots,reps),
so that the bench's merge step puts them in one table and plot with ours.

A copy of /work/shared/bench/siconos_lemke_time.py (same reader, same timing of the
solve call alone) with a PGS variant and CSV output. Needs Debian's python3-siconos
(apt-get install -y python3-siconos) and runs under /usr/bin/python3.

usage: siconos_time.py [--reps K] [--max-secs S] [--method lexicolemke|pgs]
                       [--tols 1e-4,1e-6,...] [--sweeps N] [--header] FILE...

residual = ||min(z, Mz+q)||_inf / ||q||_inf (the lcp crate's r); forward_error =
|z - z*|_inf / |z*|_inf when FILE's planted solution FILE.zstar exists (the bench
writes it). status: solved (Siconos info = 0 and r <= the tolerance; 1e-12 for
lexicolemke), claims_solved (info = 0 but r above it), info=K otherwise.
family: <stem> for the bench's spd/pdskew/pnotpd_n<n>.dat, else <parent dir>/<stem>."""
import os, re, sys, time, statistics
import numpy as np
import siconos.numerics as sn

FAMILY = {"spd": "spd", "pdskew": "pd+skew", "pnotpd": "p-not-pd"}

def read(path):
    tok = open(path).read().split()
    n, st = int(tok[0]), int(tok[1])
    if st != 0:
        raise SystemExit(f"{path}: only dense storage is supported here")
    vals = np.array(tok[6:6 + n * n + n], dtype=float)
    if len(vals) != n * n + n:
        raise SystemExit(f"{path}: expected {n * n + n} values, found {len(vals)}")
    return vals[:n * n].reshape(n, n, order="F"), vals[n * n:]

def family_of(path):
    stem = os.path.splitext(os.path.basename(path))[0]
    m = re.fullmatch(r"(spd|pdskew|pnotpd)_n(\d+)", stem)
    if m:
        return FAMILY[m.group(1)]
    return f"{os.path.basename(os.path.dirname(os.path.abspath(path)))}/{stem}"

def solve(M, q, method, tol, sweeps):
    n = len(q)
    prob = sn.LCP(M, q)
    z, w = np.zeros(n), np.zeros(n)
    if method == "lexicolemke":
        opts = sn.SolverOptions(sn.SICONOS_LCP_LEMKE)
        opts.iparam[sn.SICONOS_IPARAM_MAX_ITER] = 10**7
        t0 = time.perf_counter()
        info = sn.lcp_lexicolemke(prob, z, w, opts)
    else:
        opts = sn.SolverOptions(sn.SICONOS_LCP_PGS)
        opts.iparam[sn.SICONOS_IPARAM_MAX_ITER] = sweeps
        opts.dparam[sn.SICONOS_DPARAM_TOL] = tol
        t0 = time.perf_counter()
        info = sn.lcp_pgs(prob, z, w, opts)
    dt = time.perf_counter() - t0
    return dt, z, info, opts.iparam[sn.SICONOS_IPARAM_ITER_DONE]

def main():
    args = sys.argv[1:]
    reps, max_secs, method, sweeps = 3, 5.0, "lexicolemke", 1000
    tols = [1e-4, 1e-6, 1e-8, 1e-10, 1e-12]
    header = False
    while args and args[0].startswith("--"):
        a = args.pop(0)
        if a == "--reps":
            reps = int(args.pop(0))
        elif a == "--max-secs":
            max_secs = float(args.pop(0))
        elif a == "--method":
            method = args.pop(0)
        elif a == "--tols":
            tols = [float(t) for t in args.pop(0).split(",")]
        elif a == "--sweeps":
            sweeps = int(args.pop(0))
        elif a == "--header":
            header = True
        else:
            raise SystemExit(f"unknown option {a}")
    if method not in ("lexicolemke", "pgs"):
        raise SystemExit(f"--method: lexicolemke or pgs, not {method}")
    if header:
        print("source,family,n,method,tolerance,median_s,residual,forward_error,status,pivots,reps")
    for path in args:
        M, q = read(path)
        n = len(q)
        zpath = os.path.splitext(path)[0] + ".zstar"
        zstar = np.loadtxt(zpath) if os.path.exists(zpath) else None
        for tol in ([None] if method == "lexicolemke" else tols):
            ts = []
            for k in range(reps):
                dt, z, info, iters = solve(M, q, method, tol if tol else 0.0, sweeps)
                ts.append(dt)
                if dt > max_secs:
                    break
            r = np.abs(np.minimum(z, M @ z + q)).max() / max(np.abs(q).max(), np.finfo(float).tiny)
            bar = tol if tol else 1e-12
            status = ("solved" if r <= bar else "claims_solved") if info == 0 else f"info={info}"
            fwd = "" if zstar is None else f"{np.abs(z - zstar).max() / np.abs(zstar).max():e}"
            print(f"siconos,{family_of(path)},{n},{method},{'' if tol is None else f'{tol:e}'},"
                  f"{statistics.median(ts):e},{r:e},{fwd},{status},{iters},{len(ts)}", flush=True)

if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Time our mixed and boxed LCP solvers (`solve_mlcp` / `solve_boxed`, through
`lcp/examples/mlcp_time.rs`, in one process, warm) and
Siconos numerics' MLCP solvers on the same Siconos files, in one run, and
print one CSV row per (file, solver):

    file,kind,n,m,solver,median_s,reps,status,residual,residual_siconos

median_s: the median over --reps runs of the solve alone (ours: the solve
call on a problem read beforehand, in one process after a first warm-up run
of the same call; Siconos:
mlcp_driver_init + mlcp_driver + mlcp_driver_reset on a problem read
beforehand). residual: ours is MlcpResidual::natural / BoxedResidual::natural
(relative, 1e-12 is "solved"); for Siconos it is the same normwise measure
recomputed here in numpy from its z (max of ||A u + C v + a||_inf over its
terms and ||min(v, w)||_inf / max(||b||_inf, ||D||_inf ||u||_inf)).
residual_siconos: Siconos' own error (dparam[SICONOS_DPARAM_RESIDU]) for its
solvers, our `residual_siconos` field for ours. status: ours as reported;
Siconos: info=K (0 = it claims success).

Relay files: Debian's python3-siconos (4.4) exposes relay_driver but no
RelayProblem constructor or reader, so only our solver is timed there.

Needs python3-siconos (apt-get install -y python3-siconos), runs under
/usr/bin/python3, and the built example (cargo build --release -p lcpsolve
--example mlcp_time).

usage: mlcp_siconos_time.py [--reps K] [--ours PATH] [--ours-only] FILE...
    (a FILE under a directory named `relay` is read as a relay problem;
    --ours-only: no Siconos rows, and no need for Siconos or numpy)

scripts/accuracy_cost.sh runs it on the shared files after the LCP
benchmark, in the same run, and scripts/accuracy_cost_tables.py makes its
table.
"""
import os
import statistics
import subprocess
import sys
import time

# Siconos and numpy are imported only when Siconos is timed (not with
# --ours-only), so that the accuracy-cost run works without them.
np = sn = None
SICONOS_MLCP = [
    ("siconos_enum", "SICONOS_MLCP_ENUM"),
    ("siconos_direct_enum", "SICONOS_MLCP_DIRECT_ENUM"),
    ("siconos_lcp_lemke", "SICONOS_MLCP_LCP_LEMKE"),
    ("siconos_pgs", "SICONOS_MLCP_PGS"),
]


def import_siconos():
    global np, sn
    import numpy
    import siconos.numerics
    np, sn = numpy, siconos.numerics


def natural(n, m, M, q, z):
    """The normwise MLCP residual of `lcpsolve::MlcpResidual::natural`."""
    u, v = z[:n], z[n:]
    y = M @ z + q
    e, w = y[:n], y[n:]
    amax = lambda x: float(np.max(np.abs(x))) if len(x) else 0.0
    norm = lambda B: float(np.max(np.sum(np.abs(B), axis=1))) if B.size else 0.0
    eq_scale = amax(q[:n]) + norm(M[:n, :n]) * amax(u) + norm(M[:n, n:]) * amax(v)
    eq = amax(e) / eq_scale if amax(e) > 0 else 0.0
    c_scale = max(amax(q[n:]), norm(M[n:, :n]) * amax(u))
    if not c_scale > 0:
        c_scale = norm(M[n:, n:]) * amax(v) or 1.0
    comp = amax(np.minimum(v, w)) / c_scale if m else 0.0
    return max(eq, comp)


def dense_mq(p):
    """M = [A C; D B] and q = [a; b] of a Siconos MLCP read from a file (the
    (M, q) storage, which Siconos' solvers use; blocks [0, n, n + m])."""
    if not p.isStorageType1:
        raise SystemExit("only files with the (M, q) storage are compared here")
    return np.array(p.M, dtype=float), np.array(p.q, dtype=float).ravel()


def siconos_rows(path, reps):
    probe = sn.MLCP()
    sn.mixedLinearComplementarity_newFromFilename(probe, path)
    n, m = probe.n, probe.m
    M, q = dense_mq(probe)
    rows = []
    for name, constant in SICONOS_MLCP:
        sid = getattr(sn, constant)
        times, info, err, z = [], None, float("nan"), None
        for _ in range(reps):
            p = sn.MLCP()
            sn.mixedLinearComplementarity_newFromFilename(p, path)
            z = np.zeros(n + m)
            w = np.zeros(n + m)
            o = sn.SolverOptions(sid)
            t0 = time.perf_counter()
            sn.mlcp_driver_init(p, o)
            info = sn.mlcp_driver(p, z, w, o)
            sn.mlcp_driver_reset(p, o)
            times.append(time.perf_counter() - t0)
            err = o.dparam[sn.SICONOS_DPARAM_RESIDU]
        r = natural(n, m, M, q, z) if np.all(np.isfinite(z)) else float("nan")
        rows.append((n, m, name, statistics.median(times), reps, f"info={info}", r, err))
    return rows


def ours(binary, path, reps):
    """Our row for `path` (the example's CSV line; it runs once untimed first)."""
    out = subprocess.run([binary, "--reps", str(reps), path],
                         capture_output=True, text=True, check=True)
    return out.stdout.strip()


def main(argv):
    reps, binary, files, siconos = 11, None, [], True
    i = 0
    while i < len(argv):
        if argv[i] == "--ours-only":
            siconos = False
            i += 1
        elif argv[i] == "--reps":
            reps = int(argv[i + 1])
            i += 2
        elif argv[i] == "--ours":
            binary = argv[i + 1]
            i += 2
        else:
            files.append(argv[i])
            i += 1
    if binary is None:
        root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        target = os.environ.get("CARGO_TARGET_DIR", os.path.join(root, "target"))
        binary = os.path.join(target, "release", "examples", "mlcp_time")
    if siconos:
        import_siconos()
    print("file,kind,n,m,solver,median_s,reps,status,residual,residual_siconos")
    for path in files:
        mine = ours(binary, path, reps)
        print(mine)
        relay = os.path.basename(os.path.dirname(os.path.abspath(path))) == "relay"
        if "refused" in mine:
            # Rectangular_mlcp.dat: Siconos' own suite leaves it out (its
            # storages disagree in size) and its reader crashes on it here.
            print(f"{os.path.basename(path)},mlcp,,,siconos,,{reps},not run,,")
        elif siconos and not relay:
            sys.stdout.flush()
            # Siconos prints its diagnostics on the C stdout: keep the CSV clean.
            saved = os.dup(1)
            null = os.open(os.devnull, os.O_WRONLY)
            os.dup2(null, 1)
            try:
                rows = siconos_rows(path, reps)
            finally:
                os.dup2(saved, 1)
                os.close(null)
                os.close(saved)
            for n, m, solver, med, k, status, r, err in rows:
                print(f"{os.path.basename(path)},mlcp,{n},{m},{solver},{med:.3e},{k},"
                      f"{status},{r:.2e},{err:.2e}")
        sys.stdout.flush()


if __name__ == "__main__":
    main(sys.argv[1:])

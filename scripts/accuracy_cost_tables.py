#!/usr/bin/env python3
"""The two accuracy-cost tables of docs/lcp-benchmarks.md from OUT/accuracy_cost.csv.

    python3 scripts/accuracy_cost_tables.py docs/accuracy-cost.csv

Times are the CSV's medians in milliseconds; the ratios are taken within
the file (one run, ours and Siconos side by side).
"""
import csv
import sys


def fmt(v):
    if v is None:
        return "-"
    return f"{v:.3g}"


def main(path):
    rows = list(csv.DictReader(open(path)))
    get = {}
    for r in rows:
        get[(r["source"], r["family"], int(r["n"]), r["method"], r["tolerance"])] = r
    ms = lambda r: float(r["median_s"]) * 1e3 if r else None

    def one(source, fam, n, method, tol=""):
        return get.get((source, fam, n, method, tol))

    def auto(fam, n):
        for (s, f, m, meth, t), r in get.items():
            if s == "ours" and f == fam and m == n and meth.startswith("auto:"):
                return r, meth.split(":", 1)[1]
        return None, "-"

    print("| family | n | Lemke ms | Dantzig ms | bpp ms | auto ms (method) | Siconos lexicolemke ms"
          " | auto/Siconos | Lemke/Siconos | PGS 1e-8 ms (ours / Siconos, its status) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    sizes = sorted({int(r["n"]) for r in rows if r["family"] in ("spd", "pd+skew", "p-not-pd")})
    for fam in ("spd", "pd+skew", "p-not-pd"):
        for n in sizes:
            le, da, bp = (ms(one("ours", fam, n, m)) for m in ("lemke", "dantzig", "bpp"))
            a, how = auto(fam, n)
            si = ms(one("siconos", fam, n, "lexicolemke"))
            po, ps = one("ours", fam, n, "pgs", "1e-8"), one("siconos", fam, n, "pgs", "1e-8")
            ratio = lambda x: fmt(x / si) if x is not None and si else "-"
            print(f"| {fam} | {n} | {fmt(le)} | {fmt(da)} | {fmt(bp)} | {fmt(ms(a))} ({how}) | {fmt(si)}"
                  f" | {ratio(ms(a))} | {ratio(le)} | {fmt(ms(po))} / {fmt(ms(ps))}"
                  f" ({ps['status'] if ps else '-'}) |")
    print()
    print("| file | n | Lemke ms | Dantzig ms | bpp ms (status) | auto ms (method) | Siconos lexicolemke ms"
          " | PGS 1e-8 ms, sweeps (ours / Siconos; r ours / Siconos) |")
    print("|---|---|---|---|---|---|---|---|")
    files = []
    for r in rows:
        if "/" in r["family"] and (r["family"], int(r["n"])) not in files:
            files.append((r["family"], int(r["n"])))
    for fam, n in sorted(files, key=lambda f: f[1]):
        le, da, bp = (one("ours", fam, n, m) for m in ("lemke", "dantzig", "bpp"))
        a, how = auto(fam, n)
        si = one("siconos", fam, n, "lexicolemke")
        po, ps = one("ours", fam, n, "pgs", "1e-8"), one("siconos", fam, n, "pgs", "1e-8")
        st = lambda r: "" if not r or r["status"] == "solved" else f" ({r['status']})"
        pgs = "-"
        if po and ps:
            pgs = (f"{fmt(ms(po))}, {po['pivots']} / {fmt(ms(ps))}, {ps['pivots']}"
                   f" ({float(po['residual']):.1e} / {float(ps['residual']):.1e}{st(ps).replace(' (', ', ').rstrip(')')})")
        print(f"| {fam} | {n} | {fmt(ms(le))}{st(le)} | {fmt(ms(da))}{st(da)} | {fmt(ms(bp))}"
              f" ({bp['status'] if bp else '-'}) | {fmt(ms(a))} ({how}) | {fmt(ms(si))}{st(si)} | {pgs} |")


if __name__ == "__main__":
    main(sys.argv[1])

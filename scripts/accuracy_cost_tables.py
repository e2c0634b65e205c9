#!/usr/bin/env python3
"""The tables of one accuracy-cost run (scripts/accuracy_cost.sh writes them
to OUT/tables.md): the two LCP tables of docs/lcp-benchmarks.md from
OUT/accuracy_cost.csv, the MLCP and relay table of docs/mlcp-siconos.md from
OUT/mlcp_siconos.csv (scripts/mlcp_siconos_time.py), and the load average
over the run from OUT/loadavg.csv.

    python3 scripts/accuracy_cost_tables.py ACCURACY_COST_CSV [MLCP_CSV [LOADAVG_CSV]]

LCP times are the CSV's medians in milliseconds, MLCP times in
microseconds; the ratios are taken within the file (one run, ours and
Siconos side by side).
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


SICONOS_MLCP = ("siconos_enum", "siconos_direct_enum", "siconos_lcp_lemke", "siconos_pgs")


def mlcp_table(path):
    """One row per file: ours (its method, time, status, residual) and each
    Siconos MLCP solver (time, info, the same residual recomputed)."""
    rows = list(csv.DictReader(open(path)))
    files = []
    for r in rows:
        if r["file"] not in files:
            files.append(r["file"])
    us = lambda r: f"{float(r['median_s']) * 1e6:.3g}" if r["median_s"] else "-"
    res = lambda r: f"{float(r['residual']):.1e}" if r["residual"] else "-"
    print("| file | kind | n, m | ours: method, us (status, r) | "
          + " | ".join(f"{s[len('siconos_'):]} us (info, r)" for s in SICONOS_MLCP) + " |")
    print("|---|---|---|---|" + "---|" * len(SICONOS_MLCP))
    for f in files:
        mine = [r for r in rows if r["file"] == f and r["solver"].startswith("ours")]
        theirs = {r["solver"]: r for r in rows if r["file"] == f and r["solver"].startswith("siconos")}
        o = mine[0] if mine else None
        if not o:
            ours = "-"
        elif not o["median_s"]:
            ours = o["status"]
        else:
            ours = f"{o['solver'][len('ours_'):]}, {us(o)} ({o['status']}, {res(o)})"
        cells = []
        for s in SICONOS_MLCP:
            t = theirs.get(s)
            if t:
                cells.append(f"{us(t)} ({t['status'].replace('info=', '')}, {res(t)})")
            elif "siconos" in theirs:
                cells.append(theirs["siconos"]["status"])
            else:
                cells.append("not timed" if (o and o["kind"] == "boxed") else "-")
        kind = (o["kind"] if o else "") or next((t["kind"] for t in theirs.values()), "-")
        nm = (o["n"] + (f", {o['m']}" if o["m"] else "")) if o and o["n"] else "-"
        print(f"| {f} | {kind} | {nm} | {ours} | " + " | ".join(cells) + " |")


def load_line(path):
    rows = list(csv.DictReader(open(path)))
    loads = [float(r["load1"]) for r in rows]
    print(f"Load average (1 minute) over the run: {min(loads):.2f} to {max(loads):.2f} "
          f"({len(rows)} samples, {rows[0]['time_utc']} to {rows[-1]['time_utc']} UTC: "
          + ", ".join(f"{r['stage']} {float(r['load1']):.2f}" for r in rows) + ").")


if __name__ == "__main__":
    if len(sys.argv) > 3:
        load_line(sys.argv[3])
        print()
    main(sys.argv[1])
    # "-": without the MLCP table.
    if len(sys.argv) > 2 and sys.argv[2] != "-":
        print()
        mlcp_table(sys.argv[2])

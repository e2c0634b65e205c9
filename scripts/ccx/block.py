#!/usr/bin/env python3
"""CalculiX 2.20 reference for the block on a rigid foundation (paper Sec. 5.1).

Writes the input deck of the model that `shared/reference/ccx/README.md`
describes (right half, body 4 x 4 on y = 1 .. 5, foundation 5 x 1 with every
node fixed, E = 100, nu = 0.35 plane stress through plane-strain-equivalent
constants, 1 MPa on top, u_x = 0 on x = 0, matching interface nodes,
surface-to-surface penalty contact 1e8, stick slope 1e7, 10 increments),
runs `ccx` and writes `block_n<N>_mu<MU>.csv` (x, pressure, shear, slip,
status per slave node, tractions per undeformed length) and a `.json` of
scalars, in the layout of the shared references.

    python3 scripts/ccx/block.py --n 20 --mu 0.2 --out scenes/paper/reference

Needs `ccx` (Debian: apt-get install calculix-ccx).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

E, NU = 100.0, 0.35
E_STAR = E * (1 + 2 * NU) / (1 + NU) ** 2
NU_STAR = NU / (1 + NU)
K_NORMAL, K_STICK = 1e8, 1e7


def deck(n, mu, k_stick=K_STICK, direct=True):
    h = 4.0 / n
    nodes, elems = {}, {}
    body = {}  # (i, j) -> node id, x = i h, y = 1 + j h
    nid = 0
    for j in range(n + 1):
        for i in range(n + 1):
            nid += 1
            body[i, j] = nid
            nodes[nid] = (i * h, 1.0 + j * h)
    nf = round(5.0 / h)
    ny_f = max(2, round(1.0 / (2.5 * h)))
    hy = 1.0 / ny_f
    found = {}
    for j in range(ny_f + 1):
        for i in range(nf + 1):
            nid += 1
            found[i, j] = nid
            nodes[nid] = (i * h, j * hy)
    eid = 0
    body_el, found_el = [], []
    bottom, top, ftop = [], [], []
    for j in range(n):
        for i in range(n):
            eid += 1
            elems[eid] = (body[i, j], body[i + 1, j], body[i + 1, j + 1], body[i, j + 1])
            body_el.append(eid)
            if j == 0:
                bottom.append(eid)
            if j == n - 1:
                top.append(eid)
    for j in range(ny_f):
        for i in range(nf):
            eid += 1
            elems[eid] = (found[i, j], found[i + 1, j], found[i + 1, j + 1], found[i, j + 1])
            found_el.append(eid)
            if j == ny_f - 1:
                ftop.append(eid)
    slave_nodes = [body[i, 0] for i in range(n + 1)]
    lines = ["*HEADING", f"block n{n} mu {mu}", "*NODE"]
    lines += [f"{k}, {x:.12g}, {y:.12g}" for k, (x, y) in nodes.items()]
    for elset, ids in (("EBODY", body_el), ("EFOUND", found_el)):
        lines.append(f"*ELEMENT, TYPE=CPE4, ELSET={elset}")
        lines += [f"{e}, {a}, {b}, {c}, {d}" for e in ids for (a, b, c, d) in [elems[e]]]

    def nset(name, ids):
        out = [f"*NSET, NSET={name}"]
        ids = list(ids)
        for k in range(0, len(ids), 8):
            out.append(", ".join(str(v) for v in ids[k:k + 8]))
        return out

    lines += nset("NSYM", [body[0, j] for j in range(n + 1)])
    lines += nset("NFOUND", list(found.values()))
    lines += nset("NSLAVE", slave_nodes)
    lines += ["*SURFACE, NAME=SSLAVE, TYPE=ELEMENT"] + [f"{e}, S1" for e in bottom]
    lines += ["*SURFACE, NAME=SMASTER, TYPE=ELEMENT"] + [f"{e}, S3" for e in ftop]
    lines += [
        "*MATERIAL, NAME=BODY", "*ELASTIC", f"{E_STAR:.10g}, {NU_STAR:.10g}",
        "*MATERIAL, NAME=FOUND", "*ELASTIC", f"{E_STAR:.10g}, {NU_STAR:.10g}",
        "*SOLID SECTION, ELSET=EBODY, MATERIAL=BODY", "1.",
        "*SOLID SECTION, ELSET=EFOUND, MATERIAL=FOUND", "1.",
        "*SURFACE INTERACTION, NAME=SI",
        "*SURFACE BEHAVIOR, PRESSURE-OVERCLOSURE=LINEAR", f"{K_NORMAL:g}",
    ]
    if mu > 0:
        lines += ["*FRICTION", f"{mu:g}, {k_stick:g}"]
    lines += [
        "*CONTACT PAIR, INTERACTION=SI, TYPE=SURFACE TO SURFACE", "SSLAVE, SMASTER",
        "*BOUNDARY", "NFOUND, 1, 2", "NSYM, 1, 1",
        # Fixed increments of 0.1 where nothing slips (the shared runs);
        # with slip, automatic increments from 0.01 (cutbacks allowed).
        "*STEP, INC=1000",
        *(["*STATIC, DIRECT", "0.1, 1.0"] if direct else ["*STATIC", "0.01, 1.0, 1e-6, 0.05"]),
        "*DLOAD",
    ]
    lines += [f"{e}, P3, 1.0" for e in top]
    lines += [
        "*NODE FILE", "U",
        "*CONTACT FILE", "CSTR, CDIS",
        "*NODE PRINT, NSET=NSLAVE", "U",
        "*NODE PRINT, NSET=NFOUND, TOTALS=ONLY", "RF",
        "*CONTACT PRINT", "CSTR, CDIS",
        "*END STEP",
    ]
    return "\n".join(lines) + "\n", slave_nodes, nodes, len(body), len(body_el), len(nodes), len(elems)


def frd_blocks(path, name):
    """The last nodal result block `name` of a `.frd` file: {node: [values]}."""
    out, cur = None, None
    with open(path) as f:
        for line in f:
            if line.startswith(" -4"):
                cur = {} if line.split()[1] == name else None
                if cur is not None:
                    out = cur
            elif cur is not None and line.startswith(" -1"):
                node = int(line[3:13])
                vals = line[13:].rstrip("\n")
                cur[node] = [float(vals[k:k + 12]) for k in range(0, len(vals), 12) if vals[k:k + 12].strip()]
            elif line.startswith(" -3"):
                cur = None
    return out or {}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, required=True, help="elements along each side of the body")
    ap.add_argument("--mu", type=float, required=True)
    ap.add_argument("--out", required=True, help="directory for the CSV and JSON")
    ap.add_argument("--keep", help="directory to keep the deck and ccx's files in")
    ap.add_argument("--stick-slope", type=float, default=K_STICK,
                    help="friction stick slope (MPa/m); default 1e7 as the shared runs")
    ap.add_argument("--auto-increments", action="store_true",
                    help="automatic increments with cutbacks (needed when pairs slip)")
    a = ap.parse_args()
    text, slaves, nodes, n_body_nodes, n_body_el, n_nodes, n_el = deck(
        a.n, a.mu, a.stick_slope, not a.auto_increments)
    work = a.keep or tempfile.mkdtemp(prefix="ccx-block-")
    os.makedirs(work, exist_ok=True)
    with open(os.path.join(work, "block.inp"), "w") as f:
        f.write(text)
    t0 = time.time()
    run = subprocess.run(["ccx", "-i", "block"], cwd=work, capture_output=True, text=True,
                         env={**os.environ, "OMP_NUM_THREADS": "1"})
    wall = time.time() - t0
    if run.returncode != 0 or "*ERROR" in run.stdout:
        sys.exit(f"ccx failed (see {work}):\n{run.stdout[-3000:]}")
    frd = os.path.join(work, "block.frd")
    contact = frd_blocks(frd, "CONTACT")
    disp = frd_blocks(frd, "DISP")
    if not contact or not disp:
        sys.exit(f"no CONTACT or DISP results in {frd}")
    xs = [nodes[k][0] for k in slaves]
    xd = [nodes[k][0] + disp[k][0] for k in slaves]
    rows = []
    for idx, k in enumerate(slaves):
        lo, hi = max(idx - 1, 0), min(idx + 1, len(slaves) - 1)
        stretch = (xd[hi] - xd[lo]) / (xs[hi] - xs[lo])
        copen, cslip1, _, cpress, cshear1, _ = contact[k]
        pressure = cpress * stretch
        shear = -cshear1 * stretch
        slipping = a.mu > 0 and cpress > 0 and abs(cshear1) >= a.mu * cpress * (1 - 1e-4)
        rows.append({
            "x": xs[idx], "x_def": xd[idx], "pressure": pressure, "shear": shear,
            "slip": disp[k][0], "pressure_pen": -K_NORMAL * disp[k][1],
            "cpress_ccx": cpress, "cshear1_ccx": cshear1, "cslip1_ccx": cslip1,
            "copen_ccx": copen, "stretch": stretch,
            # mu = 0: every closed pair slides (as in the shared files).
            "status": "open" if cpress <= 0 else ("slip" if a.mu == 0 or slipping else "stick"),
        })
    name = f"block_n{a.n}_mu{str(a.mu).replace('.', '')}"
    if a.mu == 0:
        name = f"block_n{a.n}_mu0"
    os.makedirs(a.out, exist_ok=True)
    cols = list(rows[0].keys())
    with open(os.path.join(a.out, name + ".csv"), "w") as f:
        f.write(",".join(cols) + "\n")
        for r in rows:
            f.write(",".join(r[c] if isinstance(r[c], str) else f"{r[c]:.7g}" for c in cols) + "\n")
    slip_x = [r["x"] for r in rows if r["status"] == "slip"]
    h = 4.0 / a.n
    integral = sum(0.5 * (rows[i]["pressure"] + rows[i + 1]["pressure"]) * h for i in range(len(rows) - 1))
    summary = {
        "case": name, "problem": "block", "mu": a.mu, "K": K_NORMAL, "K_stick": a.stick_slope,
        "n_slave_nodes": len(rows), "p_at_x0": rows[0]["pressure"], "p_edge": rows[-1]["pressure"],
        "shear_edge": rows[-1]["shear"],
        "slip_zone": [min(slip_x), max(slip_x)] if slip_x else None,
        "n_slip_nodes": len(slip_x), "load_applied": 4.0, "int_pressure_ref": integral,
        "ccx": {"version": "2.20", "wall_s": round(wall, 2), "threads": 1},
        "mesh": {"nodes_total": n_nodes, "elements_total": n_el, "body_nodes": n_body_nodes,
                 "body_elements": n_body_el},
        "made_by": "python3 " + " ".join(sys.argv),
    }
    with open(os.path.join(a.out, name + ".json"), "w") as f:
        json.dump(summary, f, indent=1)
    print(f"{name}: {len(slip_x)} slipping nodes, slip zone {summary['slip_zone']}, "
          f"p(0) = {rows[0]['pressure']:.4f}, p(4) = {rows[-1]['pressure']:.4f}, "
          f"integral {integral:.5f}, ccx {wall:.1f} s")


if __name__ == "__main__":
    main()

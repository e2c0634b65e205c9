#!/usr/bin/env python3
"""Cattaneo-Mindlin under refinement: runs scenes/cattaneo-mindlin.toml at
three gradings and prints, per loading step (2 to 4), Q/(mu P), the stick zone's half-width
c (fitted to the slip deficit of the stuck pairs, as tests/cattaneo_mindlin.rs
does) against a sqrt(1 - Q/(mu P)), and the largest shear error against the
Cattaneo-Mindlin profile over mu p0 in the slip zones and the stick zone
below 0.9 c, and at the stick-slip transition (the theory's kink).

usage: scripts/cattaneo_mindlin.py [path/to/lcrpim]   (default target/release/lcrpim)
"""
import csv, json, math, os, subprocess, sys, tempfile

MU, E, NU, R = 0.3, 20.0, 0.3, 1.0
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "target/release/lcrpim")
GRIDS = [("0.002", "0.08"), ("0.0015", "0.05"), ("0.001", "0.03")]


def analyse(out):
    summary = json.load(open(os.path.join(out, "summary.json")))
    # The loading steps 2 to 4 (step 5 takes the load back: its
    # Mindlin-Deresiewicz profile is checked in tests/cattaneo_mindlin.rs).
    for st in summary["steps"][1:4]:
        k, p, q = st["step"], st["normal_force"][0], st["tangential_force"][0]
        rows = [(float(r["x"]), float(r["pressure"]), float(r["shear"]), r["state"])
                for r in csv.DictReader(open(os.path.join(out, f"contact_contact_step{k}.csv")))]
        e_star = E / (2 * (1 - NU * NU))
        a = math.sqrt(4 * p * (R / 2) / (math.pi * e_star))
        p0 = 2 * p / (math.pi * a)
        ratio = abs(q) / (MU * p)
        c_th = a * math.sqrt(1 - ratio)
        pts = [(x * x, (MU * pr - abs(t)) ** 2) for (x, pr, t, s) in rows if s == "stick" and x >= 0]
        n = len(pts)
        sx, sy = sum(v[0] for v in pts), sum(v[1] for v in pts)
        sxx, sxy = sum(v[0] ** 2 for v in pts), sum(v[0] * v[1] for v in pts)
        slope = (n * sxy - sx * sy) / (n * sxx - sx * sx)
        c = math.sqrt(-(sy - slope * sx) / n / slope)
        err, kink = 0.0, 0.0
        for (x, pr, t, s) in rows:
            if abs(x) >= a:
                continue
            stick = c_th / a * math.sqrt(1 - x * x / c_th ** 2) if abs(x) < c_th else 0.0
            e = abs(abs(t) - MU * p0 * (math.sqrt(1 - x * x / a / a) - stick)) / (MU * p0)
            if s == "slip" or abs(x) < 0.9 * c_th:
                err = max(err, e)
            else:
                kink = max(kink, e)
        yield k, ratio, c, c_th, err, kink


def main():
    text = open(os.path.join(ROOT, "scenes/cattaneo-mindlin.toml")).read()
    print("| focus spacing | growth | nodes | step | Q/(mu P) | c / c_theory - 1 "
          "| shear error / (mu p0), slip zones and stick zone below 0.9 c | at the stick-slip transition |")
    print("|---|---|---|---|---|---|---|---|")
    for spacing, growth in GRIDS:
        scene = text.replace("spacing = 0.0015, growth = 0.05", f"spacing = {spacing}, growth = {growth}")
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "cm.toml")
            open(path, "w").write(scene)
            out = os.path.join(d, "out")
            subprocess.run([BIN, "run", path, "--out", out], check=True, capture_output=True)
            nodes = sum(b["nodes"] for b in json.load(open(os.path.join(out, "summary.json")))["bodies"])
            for k, ratio, c, c_th, err, kink in analyse(out):
                print(f"| {spacing} | {growth} | {nodes} | {k} | {ratio:.3f} "
                      f"| {100 * (c / c_th - 1):+.2f} % | {err:.4f} | {kink:.4f} |")


if __name__ == "__main__":
    main()

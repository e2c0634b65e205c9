#!/usr/bin/env python3
"""Figures of a flat punch's contact CSV (`lcrpim run` output), for
scripts/punch_edge_study.sh.

  punch_profile.py profile CSV      oscillation and error vs CalculiX n160
  punch_profile.py edge CSV         the edge pair, open pairs between closed
  punch_profile.py schemes T.csv D.csv   tributary against dual pressures
"""
import bisect
import csv
import math
import os
import sys

ROOT = os.path.join(os.path.dirname(__file__), "..")


def pairs(path, closed_only=True):
    rows = list(csv.DictReader(open(path)))
    return sorted((float(r["x"]), float(r["pressure"]), r["state"]) for r in rows
                  if not closed_only or r["state"] != "open")


def interpolant(points):
    xs = [p[0] for p in points]

    def at(x):
        k = min(max(bisect.bisect_left(xs, x), 1), len(points) - 1)
        (xa, pa), (xb, pb) = points[k - 1][:2], points[k][:2]
        return pa + (pb - pa) * (x - xa) / (xb - xa)
    return at


def second_difference(p, lo, hi):
    """RMS and largest |p_i - interpolated neighbours| over the mean."""
    inside = [i for i in range(1, len(p) - 1) if lo - 1e-9 <= p[i][0] <= hi + 1e-9]
    mean = sum(p[i][1] for i in inside) / len(inside)
    d2 = []
    for i in inside:
        (xa, pa), (x, pi), (xb, pb) = p[i - 1][:2], p[i][:2], p[i + 1][:2]
        wb = (x - xa) / (xb - xa)
        d2.append((pi - ((1 - wb) * pa + wb * pb)) / mean)
    return math.sqrt(sum(d * d for d in d2) / len(d2)), max(abs(d) for d in d2)


def profile(path):
    ref_path = os.path.join(ROOT, "tests/data/oscillation/punch_n160_mu0.csv")
    ref = [(float(r[0]), float(r[1])) for r in list(csv.reader(open(ref_path)))[1:]]
    p_ref = interpolant(ref)
    p = pairs(path)
    for lo, hi in [(0.2, 0.5), (0.2, 0.8)]:
        rms, worst = second_difference(p, lo, hi)
        floor, _ = second_difference([(x, p_ref(x)) for x, _, _ in p], lo, hi)
        err = max(abs(q / p_ref(x) - 1) for x, q, _ in p if lo - 1e-9 <= x <= hi + 1e-9)
        print(f"x in [{lo}, {hi}]: oscillation {100 * rms:.2f} % (largest {100 * worst:.2f} %, "
              f"reference floor {100 * floor:.2f} %), error {100 * err:.2f} %")


def edge(path):
    p = pairs(path, closed_only=False)
    closed = [i for i, q in enumerate(p) if q[2] != "open"]
    between = [round(p[i][0], 4) for i in range(closed[0], closed[-1]) if p[i][2] == "open"]
    x, peak, _ = max(p, key=lambda q: q[1])
    print(f"peak {peak:.3f} at x = {x:.4f}, last closed at {p[closed[-1]][0]:.4f}, "
          f"open between closed: {between}")


def schemes(tributary, dual):
    t, d = pairs(tributary), pairs(dual)
    p_d = interpolant(d)
    out = []
    for hi in (0.5, 0.8, 0.9):
        worst = max(abs(q / p_d(x) - 1) for x, q, _ in t if x <= hi)
        out.append(f"x <= {hi} {100 * worst:.2f} %")
    print("tributary against dual: " + ", ".join(out))


if __name__ == "__main__":
    {"profile": profile, "edge": edge, "schemes": schemes}[sys.argv[1]](*sys.argv[2:])

#!/usr/bin/env python3
"""Compares every numeric field of the CSV files (and summary.json numbers
outside timings and memory) of two `lcrpim run` output directories.

Usage: scripts/compare_outputs.py OLD_DIR NEW_DIR [RTOL]

The difference of a CSV field is relative to the largest magnitude of its
column (norm-wise: round-off on a value that should vanish, a shear near a
symmetry line, is not a relative difference of order one); a summary.json
number is compared to itself, except the round-off measures (residuals and
the checks, whose values are round-off) and timings and memory, which are
skipped. Prints the largest relative difference per file and exits 1 if one
exceeds RTOL (default 1e-10)."""
import csv, json, math, os, sys

old, new = sys.argv[1], sys.argv[2]
rtol = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-10
SKIP = ("seconds", "time", "memory", "bytes", "estimate", "limit", "peak",
        "condensation_path", "linear_solver", "schema_version", "version",
        "residual", "checks")


def num(x):
    try:
        v = float(x)
        return v if math.isfinite(v) else None
    except (TypeError, ValueError):
        return None


def compare_columns(cols_a, cols_b):
    worst = 0.0
    for ca, cb in zip(cols_a, cols_b):
        vals = [abs(v) for v in ca + cb if v is not None]
        floor = max(vals, default=0.0)
        for a, b in zip(ca, cb):
            if a is None or b is None:
                continue
            d = abs(a - b) / max(abs(a), abs(b), floor, 1e-300)
            worst = max(worst, d if abs(a - b) > 0 else 0.0)
    return worst


def csv_columns(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    if not rows:
        return []
    width = max(len(r) for r in rows)
    return [[num(r[i]) if i < len(r) else None for r in rows] for i in range(width)]


def flat(obj, prefix=""):
    if isinstance(obj, dict):
        for k, v in obj.items():
            if any(s in k for s in SKIP):
                continue
            yield from flat(v, f"{prefix}.{k}")
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from flat(v, f"{prefix}[{i}]")
    elif isinstance(obj, (int, float)) and not isinstance(obj, bool):
        yield prefix, float(obj)


bad = False
files = []
for root, _, names in os.walk(old):
    for n in names:
        files.append(os.path.relpath(os.path.join(root, n), old))
for rel in sorted(files):
    a, b = os.path.join(old, rel), os.path.join(new, rel)
    if not os.path.exists(b):
        print(f"{rel}: missing in {new}")
        bad = True
        continue
    if rel.endswith(".csv"):
        worst = compare_columns(csv_columns(a), csv_columns(b))
    elif rel.endswith("summary.json"):
        fa = dict(flat(json.load(open(a))))
        fb = dict(flat(json.load(open(b))))
        keys = sorted(set(fa) & set(fb))
        worst = compare_columns([[fa[k]] for k in keys], [[fb[k]] for k in keys])
    else:
        continue
    flag = "" if worst <= rtol else "  <-- exceeds"
    bad |= worst > rtol
    print(f"{rel}: max rel diff {worst:.2e}{flag}")
sys.exit(1 if bad else 0)

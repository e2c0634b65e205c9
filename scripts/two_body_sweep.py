#!/usr/bin/env python3
"""Random elastic blocks on an elastic foundation, run by `lcrpim run`, and
the outcome of each: passed (with the geometric check's worst ratio) or the
error. A sweep for hostile two-body contact (dual pairs, the default
between two deformable bodies): spacings of the two edges within about a
factor 2 of each other either way, the block anywhere over the foundation,
friction 0 / 0.2 / 0.5, pressed by a displacement (optionally slid) or a
pressure, small or finite sliding, the block 0.5 to 4 times as stiff.

Usage: scripts/two_body_sweep.py LCRPIM SEED COUNT [OUTDIR]

Prints one line per scene (`ok ... overlap r` or `FAIL ... error`) and a
count; the scenes and outputs go to OUTDIR (default a fresh temporary
directory). The figures in `docs/contact.md` ("Which side is the slave")
are `SEED` 1 to 4, `COUNT` 30 each."""

import json
import os
import random
import subprocess
import sys
import tempfile


def scene(rng):
    fnx = rng.choice([21, 31, 41, 61])
    bnx = rng.choice([6, 9, 11, 15, 21])
    w = rng.uniform(0.4, 1.6)
    x0 = rng.uniform(-0.5, 1.5)
    mu = rng.choice([0.0, 0.2, 0.5])
    load = rng.choice(["disp", "pressure"])
    bh = rng.uniform(0.3, 1.0)
    sliding = rng.choice(["small", "finite"])
    ux = rng.choice([0.0, 0.0, 0.002, 0.05]) if load == "disp" else 0.0
    if sliding == "small" and ux > 0.01:
        ux = 0.002
    e2 = rng.choice([50.0, 100.0, 400.0])
    text = f"""[analysis]
plane = "plane_strain"
[[body]]
name = "foundation"
material = {{ E = 100.0, nu = 0.3 }}
geometry = {{ shape = "rectangle", origin = [-1.0, 0.0], width = 4.0, height = 1.0, nx = {fnx}, ny = {(fnx - 1) // 4 + 1} }}
[[body.bc]]
edge = "bottom"
ux = 0.0
uy = 0.0
[[body]]
name = "block"
material = {{ E = {e2}, nu = 0.3 }}
geometry = {{ shape = "rectangle", origin = [{x0:.4f}, 1.0], width = {w:.4f}, height = {bh:.4f}, nx = {bnx}, ny = {max(3, int(bnx * bh / w) + 1)} }}
"""
    if load == "disp":
        text += f'[[body.bc]]\nedge = "top"\nux = {ux}\nuy = -0.005\n'
    else:
        text += '[[body.bc]]\nedge = "top"\nux = 0.0\n[[body.load]]\nedge = "top"\npressure = 0.5\n'
    text += f"""[[interface]]
name = "c"
body1 = "foundation"
edge1 = "top"
body2 = "block"
edge2 = "bottom"
mu = {mu}
sliding = "{sliding}"
"""
    desc = (f"fnx={fnx} bnx={bnx} w={w:.3f} x0={x0:.3f} mu={mu} {load} "
            f"ux={ux} {sliding} E2={e2}")
    return text, desc


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    binary, seed, count = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    out = sys.argv[4] if len(sys.argv) > 4 else tempfile.mkdtemp(prefix="sweep-")
    os.makedirs(out, exist_ok=True)
    rng = random.Random(seed)
    failed = 0
    for k in range(count):
        text, desc = scene(rng)
        path = os.path.join(out, f"{seed}_{k}.toml")
        with open(path, "w") as f:
            f.write(text)
        res = os.path.join(out, f"out_{seed}_{k}")
        r = subprocess.run([binary, "run", path, "--out", res, "-q", "--force"],
                           capture_output=True, text=True, timeout=600)
        if r.returncode != 0:
            failed += 1
            print("FAIL", path, desc, r.stderr.strip()[:300])
        else:
            with open(os.path.join(res, "summary.json")) as f:
                s = json.load(f)
            o = max(st["checks"]["overlap"]["value"] for st in s["steps"])
            print("ok  ", path, desc, f"overlap {o:.3f}")
        sys.stdout.flush()
    print(f"seed {seed}: {failed} of {count} failed")


if __name__ == "__main__":
    main()

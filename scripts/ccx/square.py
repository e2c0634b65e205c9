#!/usr/bin/env python3
"""CalculiX deck of the plain elastic square of benches/elastic_stages.rs.

Unit square [0,1]^2 with the regular M x M grid of nodes at (i, j) / (M - 1)
(node id j M + i + 1, as our node order plus one), CPS4 elements on its
(M-1) x (M-1) quads, E = 100, nu = 0.3, plane stress, thickness 1, the left
edge clamped (ux = uy = 0), a uniform traction t = (1, 0) on the right edge
as consistent nodal forces (*CLOAD, h at interior nodes, h / 2 at the two
corners), one linear *STATIC step and *NODE PRINT (U) of all nodes to the
.dat file, which `read_dat` parses.

    python3 scripts/ccx/square.py 101 /tmp/square.inp && (cd /tmp && ccx -i square)

Needs `ccx` only to run the deck (Debian: apt-get install calculix-ccx).
"""
import sys

E, NU, TRACTION = 100.0, 0.3, 1.0


def deck(m):
    h = 1.0 / (m - 1)
    nid = lambda i, j: j * m + i + 1
    lines = ["*HEADING", f"plain elastic square {m} x {m} nodes, CPS4", "*NODE, NSET=NALL"]
    lines += [f"{nid(i, j)}, {i * h:.15g}, {j * h:.15g}" for j in range(m) for i in range(m)]
    lines.append("*ELEMENT, TYPE=CPS4, ELSET=EALL")
    e = 0
    for j in range(m - 1):
        for i in range(m - 1):
            e += 1
            lines.append(f"{e}, {nid(i, j)}, {nid(i + 1, j)}, {nid(i + 1, j + 1)}, {nid(i, j + 1)}")
    left = [nid(0, j) for j in range(m)]
    lines.append("*NSET, NSET=NLEFT")
    lines += [", ".join(map(str, left[k:k + 8])) for k in range(0, m, 8)]
    lines += [
        "*MATERIAL, NAME=MAT", "*ELASTIC", f"{E:g}, {NU:g}",
        "*SOLID SECTION, ELSET=EALL, MATERIAL=MAT", "1.",
        "*BOUNDARY", "NLEFT, 1, 2",
        "*STEP", "*STATIC", "*CLOAD",
    ]
    for j in range(m):
        w = 0.5 if j in (0, m - 1) else 1.0
        lines.append(f"{nid(m - 1, j)}, 1, {w * h * TRACTION:.15g}")
    lines += ["*NODE PRINT, NSET=NALL", "U", "*END STEP"]
    return "\n".join(lines) + "\n"


def read_dat(path):
    """The last `displacements` block of a ccx .dat file: {node: (ux, uy)}."""
    out, cur = {}, None
    with open(path) as f:
        for line in f:
            w = line.split()
            if line.lstrip().startswith("displacements"):
                cur = out = {}
            elif cur is not None and len(w) == 4:
                try:
                    cur[int(w[0])] = (float(w[1]), float(w[2]))
                except ValueError:
                    cur = None
            elif cur is not None and w:
                cur = None
    return out


if __name__ == "__main__":
    if len(sys.argv) != 3 or not sys.argv[1].isdigit() or int(sys.argv[1]) < 2:
        sys.exit("usage: square.py M OUT.inp   (M >= 2 nodes per side)")
    with open(sys.argv[2], "w") as f:
        f.write(deck(int(sys.argv[1])))

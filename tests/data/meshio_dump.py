"""Reads every data set of a ParaView collection (.pvd) written by
`lcrpim run` with meshio and prints them as one JSON list: per data set its
timestep, part, name, file, points, cell counts per meshio cell type, point
data (one row per point) and field data.

Used by tests/paraview_reader.rs; also a quick check by hand:
    python3 tests/data/meshio_dump.py out/hertz/results.pvd | head -c 600
"""

import json
import os
import sys
import xml.etree.ElementTree as ET

import meshio


def main(pvd):
    base = os.path.dirname(pvd)
    out = []
    for ds in ET.parse(pvd).getroot().iter("DataSet"):
        m = meshio.read(os.path.join(base, ds.get("file")))
        cells = {}
        for block in m.cells:
            cells[block.type] = cells.get(block.type, 0) + len(block.data)
        n = len(m.points)
        out.append(
            {
                "timestep": int(ds.get("timestep")),
                "part": int(ds.get("part")),
                "name": ds.get("name"),
                "file": ds.get("file"),
                "points": m.points.tolist(),
                "cells": cells,
                "point_data": {
                    k: v.reshape(n, -1).tolist() for k, v in m.point_data.items()
                },
                "field_data": {
                    k: v.ravel().tolist() for k, v in m.field_data.items()
                },
            }
        )
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main(sys.argv[1])

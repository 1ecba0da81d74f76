"""Robustness sweep: ours on every bench part at eight sizes around its small size, in tet10.

The bench proper meshes each part at two sizes; a user picks any size, and the coarse ones (a
few elements across a fillet) are where a mesher breaks. This meshes each part built in memory
(not read back from BREP: a slightly different tessellation is part of the test) at
h_small x 3, 2.2, 1.6, 1.3, 1.15, 1, 0.85, 0.7 with the defaults a FreeCAD user gets
(element_order "2nd"), and records per run the vertices, the smallest dihedral angle before and
after snapping, the tets under 15 degrees, the boundary caps, the tet10 edge removals, or the
error.

    /usr/bin/python3 bench/robustness.py [--parts long_box,torus] [--factors 3,1] [--out DIR]

Writes DIR/robustness.json (one record per run, written as it goes) and DIR/robustness.md;
DIR defaults to bench/results-robustness.
"""
import argparse
import json
import os
import sys
import time

import common

common.add_freecad_to_path()
common.add_ours_to_path()
import FreeCAD  # noqa: E402,F401  (before Part)
import parts  # noqa: E402
from freecad_mesher.app.pipeline import mesh_shape  # noqa: E402
from freecad_mesher.core.parameters import MeshParameters  # noqa: E402

FACTORS = (3, 2.2, 1.6, 1.3, 1.15, 1.0, 0.85, 0.7)


def sweep_part(name, small_size, factors):
    solid = parts.check(name, parts.PARTS[name][0]())
    for factor in factors:
        h = round(small_size * factor, 4)
        record = {"part": name, "factor": factor, "max_size": h}
        start = time.monotonic()
        try:
            mesh = mesh_shape(solid, MeshParameters(max_size=h, element_order="2nd"))
            stats = mesh.native_stats
            record.update(vertices=int(stats["vertices"]), native_min_dihedral=stats["min_dihedral"],
                          min_dihedral=mesh.quality.min_dihedral, tets_under_15=mesh.quality.tets_under_15,
                          boundary_caps=int(stats.get("boundary_caps", 0)),
                          tet10_edge_removals=int(stats.get("tet10_edge_removals", 0)))
        except Exception as error:  # a failed run is a result: recorded, and the sweep goes on
            record["error"] = f"{type(error).__name__}: {error}"
        record["wall_s"] = round(time.monotonic() - start, 2)
        yield record


def markdown(records):
    failed = [r for r in records if "error" in r]
    under_20 = [r for r in records if "error" not in r and r["min_dihedral"] < 20.0]
    with_caps = [r for r in records if r.get("boundary_caps")]
    lines = [
        "# Robustness sweep (`/usr/bin/python3 bench/robustness.py`)", "",
        f"{len(records)} runs: {len(failed)} failed, {len(under_20)} under 20 degrees after snapping, "
        f"{len(with_caps)} with boundary caps, "
        f"{sum(r.get('tet10_edge_removals', 0) > 0 for r in records)} needing tet10 edge removals.", "",
        "| part | h (mm) | x small | vertices | min dihedral native / snapped | tets < 15 | caps | tet10 edge removals | s | error |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in records:
        if "error" in r:
            cells = ["", "", "", "", "", "", r["wall_s"], r["error"]]
        else:
            cells = [r["vertices"], f"{r['native_min_dihedral']:.2f} / {r['min_dihedral']:.2f}", r["tets_under_15"],
                     r["boundary_caps"], r["tet10_edge_removals"], r["wall_s"], ""]
        lines.append("| " + " | ".join(str(c) for c in [r["part"], r["max_size"], r["factor"]] + cells) + " |")
    return "\n".join(lines) + "\n"


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--parts", default=",".join(parts.PARTS))
    parser.add_argument("--factors", default=",".join(str(f) for f in FACTORS))
    parser.add_argument("--out", default=os.path.join(common.BENCH, "results-robustness"))
    options = parser.parse_args(argv)
    with open(os.path.join(common.BENCH, "sizes.json")) as sizes_file:
        sizes = json.load(sizes_file)
    os.makedirs(options.out, exist_ok=True)
    records = []
    with open(os.path.join(options.out, "robustness.json"), "w") as out:
        for name in options.parts.split(","):
            for record in sweep_part(name, sizes[name]["small"], [float(f) for f in options.factors.split(",")]):
                records.append(record)
                out.write(json.dumps(record) + "\n")
                out.flush()
                print(json.dumps(record), flush=True)
    with open(os.path.join(options.out, "robustness.md"), "w") as report:
        report.write(markdown(records))


if __name__ == "__main__":
    main(sys.argv[1:])

#!/usr/bin/env python3
"""Runs fcm-aniso on a PSC and checks what its output must satisfy (stdlib only, like
native/tests/check_mesh.py): exit code, STATS bounds, positive tets, a closed outward boundary
whose triangles carry patch ids, and the enclosed volume of the PSC."""
import argparse
import json
import operator
import os
import re
import subprocess
import sys

# The reader and volume helpers of fcm-tet's checker (same MEDIT exchange).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests"))
from check_mesh import det, read_medit, surface_volume  # noqa: E402


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--fcm-aniso", required=True)
    parser.add_argument("--input", required=True)
    parser.add_argument("--output", required=True)
    parser.add_argument("--args", default="")
    parser.add_argument("--expect-exit", type=int, default=0)
    parser.add_argument("--expect-message", default=None)
    parser.add_argument("--expect-stat", action="append", default=[], help="name=value, name>=value, name<=value")
    a = parser.parse_args()
    run = subprocess.run([a.fcm_aniso, a.input, a.output, *a.args.split()], capture_output=True, text=True)
    failures = []
    if run.returncode != a.expect_exit:
        failures.append(f"exit {run.returncode}, expected {a.expect_exit}: {run.stderr.strip()}")
    if a.expect_message and a.expect_message not in run.stderr:
        failures.append(f"stderr lacks {a.expect_message!r}: {run.stderr.strip()}")
    if a.expect_exit == 0 and run.returncode == 0:
        stats = next(json.loads(l[6:]) for l in run.stdout.splitlines() if l.startswith("STATS "))
        for expectation in ["inconsistent_stars=0", "boundary_triangles_off_surface=0", *a.expect_stat]:
            name, op, value = re.match(r"(\w+)(>=|<=|=)(.+)", expectation).groups()
            compare = {">=": operator.ge, "<=": operator.le, "=": operator.eq}[op]
            if not compare(stats[name], float(value)):
                failures.append(f"{name} = {stats[name]}, expected {op} {value}")
        points, out = read_medit(a.output)
        tets = [tuple(v - 1 for v in row[:4]) for row in out["Tetrahedra"]]
        triangles = [tuple(v - 1 for v in row[:3]) for row in out["Triangles"]]
        if any(det(*(points[v] for v in t)) <= 0 for t in tets):
            failures.append("a tetrahedron is not positively oriented")
        if any(row[3] <= 0 for row in out["Triangles"]):
            failures.append("a boundary triangle has no patch id")
        edges = {}
        for t in triangles:
            for i in range(3):
                e = (t[i], t[(i + 1) % 3])
                edges[e] = edges.get(e, 0) + 1
        if any(edges.get((b, a_), 0) != 1 for (a_, b) in edges):
            failures.append("the boundary is not closed and consistently oriented")
        psc_points, psc = read_medit(a.input)
        expected = surface_volume(psc_points, psc["Triangles"])
        volume = sum(det(*(points[v] for v in t)) for t in tets) / 6.0
        if abs(volume - expected) > 0.02 * expected:
            failures.append(f"mesh volume {volume:g}, PSC encloses {expected:g}")
        print({k: stats[k] for k in ("vertices", "tets", "inconsistent_stars", "metric_edge_share_in_range",
                                      "metric_quality_min", "time_total")})
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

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


def graded_metric_files(stem):
    """Background grid (2 x 2 x 41 vertices over [0, 10]^3) and its .sol: sizes 2.5, 2.5 and
    h_z = 0.25 + 0.2 |z - 5| mm, cube-linear's 5:1 grading in z (distortion about 1.2 between
    neighbours, so the stars disagree at unit size and the merge must close the cavities)."""
    points = [(x, y, 10.0 * k / 40) for k in range(41) for y in (0.0, 10.0) for x in (0.0, 10.0)]
    with open(stem + ".metric.mesh", "w") as f:
        f.write(f"MeshVersionFormatted 2\nDimension 3\nVertices\n{len(points)}\n")
        f.writelines(f"{x} {y} {z} 0\n" for x, y, z in points)
        f.write("End\n")
    with open(stem + ".metric.sol", "w") as f:
        f.write(f"MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n{len(points)}\n1 3\n")
        for _, _, z in points:  # m11 m12 m22 m13 m23 m33
            f.write(f"{1 / 2.5 ** 2} 0 {1 / 2.5 ** 2} 0 0 {1 / (0.25 + 0.2 * abs(z - 5)) ** 2}\n")
        f.write("End\n")
    return stem + ".metric.mesh", stem + ".metric.sol"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--fcm-aniso", required=True)
    parser.add_argument("--input", required=True)
    parser.add_argument("--output", required=True)
    parser.add_argument("--args", default="")
    parser.add_argument("--expect-exit", type=int, default=0)
    parser.add_argument("--expect-message", default=None)
    parser.add_argument("--expect-stat", action="append", default=[], help="name=value, name>=value, name<=value")
    parser.add_argument("--graded-metric", action="store_true",
                        help="mesh with the graded field of graded_metric_files (cube-linear on the 10 mm cube)")
    parser.add_argument("--allow-inconsistent-stars", action="store_true",
                        help="stars may disagree at the end; the merged mesh must still be closed and conforming")
    a = parser.parse_args()
    arguments = a.args.split()
    if a.graded_metric:
        arguments += ["--metric-sol", *graded_metric_files(os.path.splitext(a.output)[0])]
    run = subprocess.run([a.fcm_aniso, a.input, a.output, *arguments], capture_output=True, text=True)
    failures = []
    if run.returncode != a.expect_exit:
        failures.append(f"exit {run.returncode}, expected {a.expect_exit}: {run.stderr.strip()}")
    if a.expect_message and a.expect_message not in run.stderr:
        failures.append(f"stderr lacks {a.expect_message!r}: {run.stderr.strip()}")
    if a.expect_exit == 0 and run.returncode == 0:
        stats = next(json.loads(l[6:]) for l in run.stdout.splitlines() if l.startswith("STATS "))
        defaults = ["boundary_triangles_off_surface=0"] + ([] if a.allow_inconsistent_stars else ["inconsistent_stars=0"])
        for expectation in [*defaults, *a.expect_stat]:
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
        # A cap (three or four faces on boundary triangles of one patch) holds only the sliver
        # under a chord of that patch, and its tet10 turns over when curved onto it.
        patch_of_triangle = {tuple(sorted(t)): row[3] for t, row in zip(triangles, out["Triangles"])}
        for t in tets:
            patches = [patch_of_triangle.get(tuple(sorted(t[:i] + t[i + 1:]))) for i in range(4)]
            on_boundary = [p for p in patches if p is not None]
            if len(on_boundary) >= 3 and len(set(on_boundary)) == 1:
                failures.append(f"tetrahedron {t} is a cap on patch {on_boundary[0]}")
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

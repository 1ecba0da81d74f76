#!/usr/bin/env python3
"""Runs fcm-tet on one input and checks the outcome (stdlib only).

Valid input: exit 0, STATS present, tets positively oriented, volume within --tolerance of the
input surface's enclosed volume, boundary closed and outward (its signed volume matches),
boundary refs = the input patch ids (each patch present), crease refs = input crease ids,
topology_violations == 0, no orphan vertex.
Multi-solid input (PatchSubdomains): per solid, the volume of its tets (ref = solid) matches its
shell, the facets bounding its tets are exactly the output triangles of its patches (so the
interfaces are conforming: one triangle, two solids, shared vertices), and no vertex is repeated.
Invalid input: --expect-exit N and --expect-message TEXT (found on the ERROR line).
"""
import argparse
import json
import math
import subprocess
import sys
from collections import Counter


def read_medit(path):
    tokens = open(path).read().split()
    sections, i = {}, 0
    widths = {"Vertices": 4, "Triangles": 4, "Edges": 3, "Tetrahedra": 5, "Corners": 1, "PatchSubdomains": 3}
    while i < len(tokens):
        key = tokens[i]
        i += 1
        if key in ("MeshVersionFormatted", "Dimension"):
            i += 1
        elif key in widths:
            n, w = int(tokens[i]), widths[key]
            rows = tokens[i + 1:i + 1 + n * w]
            sections[key] = [rows[k * w:(k + 1) * w] for k in range(n)]
            i += 1 + n * w
        elif key == "End":
            break
        else:
            raise ValueError("unknown section " + key)
    points = [tuple(map(float, r[:3])) for r in sections.get("Vertices", [])]
    ints = {k: [tuple(map(int, r)) for r in v] for k, v in sections.items() if k != "Vertices"}
    return points, ints


def det(a, b, c, d):
    u = [b[k] - a[k] for k in range(3)]
    v = [c[k] - a[k] for k in range(3)]
    w = [d[k] - a[k] for k in range(3)]
    return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0])
            + u[2] * (v[0] * w[1] - v[1] * w[0]))


def surface_volume(points, triangles):
    o = (0.0, 0.0, 0.0)
    return sum(det(o, points[a - 1], points[b - 1], points[c - 1]) for a, b, c, _ in triangles) / 6


def check_subdomains(in_points, in_ints, points, tets, triangles, tolerance):
    """Per-solid volumes and conforming interfaces; returns the number of interface triangles."""
    sides = {p: (inner, outer) for p, inner, outer in in_ints["PatchSubdomains"]}
    solids = sorted({s for pair in sides.values() for s in pair if s})
    if sorted({t[4] for t in tets}) != solids:
        fail("tet refs %s, expected the solids %s" % (sorted({t[4] for t in tets}), solids))
    if len(set(points)) != len(points):
        fail("%d duplicate vertices" % (len(points) - len(set(points))))
    facet_owners = Counter()
    for s in solids:
        shell = [(a, b, c) if sides[r][0] == s else (a, c, b) for a, b, c, r in in_ints["Triangles"] if s in sides[r]]
        expected = surface_volume(in_points, [t + (0,) for t in shell])
        own = [t for t in tets if t[4] == s]
        volume = sum(det(*(points[i - 1] for i in t[:4])) for t in own) / 6
        if abs(volume - expected) > tolerance * expected:
            fail("Solid%d: volume %.6g, expected %.6g" % (s, volume, expected))
        faces = Counter()
        for t in own:
            for k in range(4):
                faces[frozenset(t[:4]) - {t[k]}] += 1
        bounding = {f for f, n in faces.items() if n == 1}
        facet_owners.update(bounding)
        written = {frozenset(t[:3]) for t in triangles if s in sides[t[3]]}
        if bounding != written:
            fail("Solid%d: %d bounding facets are not output triangles of its patches, %d triangles bound nothing"
                 % (s, len(bounding - written), len(written - bounding)))
    if any(n > 2 for n in facet_owners.values()):
        fail("a facet bounds more than two solids")
    return sum(1 for t in triangles if all(sides[t[3]]))


def check_local_size(points, tets, solid, size, _other_size):
    def lengths(t):
        return [math.dist(points[t[a] - 1], points[t[b] - 1]) for a in range(4) for b in range(a + 1, 4)]
    solid, size = int(solid), float(size)
    inside = [e for t in tets if t[4] == solid for e in lengths(t)]
    others = [e for t in tets if t[4] != solid for e in lengths(t)]
    if max(inside) > size * (1 + 1e-9):
        fail("Solid%d: longest edge %.4g above its local size %g" % (solid, max(inside), size))
    if sum(others) / len(others) <= size:
        fail("the other solids' mean edge %.4g is not above Solid%d's size %g" % (sum(others) / len(others), solid, size))
    print("local size: Solid%d longest edge %.4g <= %g, others' mean edge %.4g"
          % (solid, max(inside), size, sum(others) / len(others)))


def check_max_edge(points, tets, x_max, size):
    """Every tet edge whose midpoint has x <= x_max is at most `size` long."""
    x_max, size = float(x_max), float(size)
    edges = {tuple(sorted((t[a], t[b]))) for t in tets for a in range(4) for b in range(a + 1, 4)}
    near = [math.dist(points[a - 1], points[b - 1]) for a, b in edges if (points[a - 1][0] + points[b - 1][0]) / 2 <= x_max]
    if not near:
        fail("no edge with its midpoint at x <= %g" % x_max)
    if max(near) > size:
        fail("%d edges at x <= %g: longest %.4g above %g" % (len(near), x_max, max(near), size))
    print("max edge: %d edges at x <= %g, longest %.6g <= %g" % (len(near), x_max, max(near), size))


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fcm-tet", required=True)
    ap.add_argument("--input", required=True)
    ap.add_argument("--output")
    ap.add_argument("--args", default="", help="extra fcm-tet options, space separated")
    ap.add_argument("--tolerance", type=float, default=0.02)
    ap.add_argument("--expect-exit", type=int, default=0)
    ap.add_argument("--expect-message", default="")
    ap.add_argument("--validate", action="store_true")
    ap.add_argument("--expect-stat", action="append", default=[],
                    help="KEY>=VALUE or KEY<=VALUE or KEY=VALUE on the STATS line, e.g. min_dihedral>=14")
    ap.add_argument("--expect-local-size", default="",
                    help="S,H,H_OTHER: every tet edge of solid S at most H, the other solids' mean edge above H")
    ap.add_argument("--expect-max-edge", default="",
                    help="X,H: every tet edge whose midpoint has x <= X is at most H long")
    o = ap.parse_args()

    command = [o.fcm_tet] + (["--validate", o.input] if o.validate else [o.input, o.output]) + o.args.split()
    run = subprocess.run(command, capture_output=True, text=True, timeout=120)
    if run.returncode != o.expect_exit:
        fail("exit %d, expected %d\nstdout tail: %s\nstderr: %s"
             % (run.returncode, o.expect_exit, run.stdout[-500:], run.stderr))
    if o.expect_exit != 0:
        error = [l for l in run.stderr.splitlines() if l.startswith("ERROR ")]
        if len(error) != 1 or o.expect_message not in error[0]:
            fail("expected one ERROR line containing %r, got %r" % (o.expect_message, run.stderr))
        print("ok:", error[0])
        return
    if o.validate:
        print("ok: valid")
        return

    stats_lines = [l for l in run.stdout.splitlines() if l.startswith("STATS ")]
    if len(stats_lines) != 1:
        fail("expected one STATS line")
    stats = json.loads(stats_lines[0][6:])
    if stats["topology_violations"] != 0:
        fail("topology_violations = %d" % stats["topology_violations"])
    for condition in o.expect_stat:
        for op in (">=", "<=", "="):
            if op in condition:
                key, value = condition.split(op)
                break
        actual, value = stats.get(key), float(value)
        ok = actual is not None and {">=": actual >= value, "<=": actual <= value, "=": actual == value}[op]
        if not ok:
            fail("STATS %s = %r, expected %s%s" % (key, actual, op, value))

    in_points, in_ints = read_medit(o.input)
    points, ints = read_medit(o.output)
    tets, triangles = ints.get("Tetrahedra", []), ints.get("Triangles", [])
    if not tets:
        fail("no tetrahedra")
    volumes = [det(*(points[i - 1] for i in t[:4])) / 6 for t in tets]
    if min(volumes) <= 0:
        fail("%d tetrahedra are not positively oriented" % sum(v <= 0 for v in volumes))
    if "PatchSubdomains" in in_ints:
        interfaces = check_subdomains(in_points, in_ints, points, tets, triangles, o.tolerance)
        if o.expect_local_size:
            check_local_size(points, tets, *o.expect_local_size.split(","))
        print("ok: %d tets in %d solids, %d interface triangles, min dihedral %.2f, %.3f s"
              % (len(tets), len({t[4] for t in tets}), interfaces, stats["min_dihedral"], stats["time_total"]))
        return
    if o.expect_max_edge:
        check_max_edge(points, tets, *o.expect_max_edge.split(","))
    expected = surface_volume(in_points, in_ints["Triangles"])
    volume = sum(volumes)
    if abs(volume - expected) > o.tolerance * expected:
        fail("volume %.6g, expected %.6g" % (volume, expected))
    boundary_volume = surface_volume(points, triangles)
    if abs(boundary_volume - volume) > 1e-6 * volume:
        fail("boundary is not the outward boundary of the tets (%.6g vs %.6g)" % (boundary_volume, volume))
    edge_use = Counter()
    for a, b, c, _ in triangles:
        for e in ((a, b), (b, c), (c, a)):
            edge_use[tuple(sorted(e))] += 1
    if any(n != 2 for n in edge_use.values()):
        fail("boundary is not a closed 2-manifold")
    patches = {t[3] for t in in_ints["Triangles"]}
    if {t[3] for t in triangles} != patches:
        fail("boundary patch ids %s, input has %s" % (sorted({t[3] for t in triangles}), sorted(patches)))
    creases = {e[2] for e in in_ints["Edges"]}
    if {e[2] for e in ints.get("Edges", [])} != creases:
        fail("crease ids %s, input has %s" % (sorted({e[2] for e in ints.get("Edges", [])}), sorted(creases)))
    used = {i for t in tets for i in t[:4]}
    if len(used) != len(points):
        fail("%d orphan vertices" % (len(points) - len(used)))
    print("ok: %d tets, volume %.6g (expected %.6g), min dihedral %.2f, %.3f s"
          % (len(tets), volume, expected, stats["min_dihedral"], stats["time_total"]))


if __name__ == "__main__":
    main()

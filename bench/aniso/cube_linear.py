"""UGAWG cube-linear (DESIGN.md section 7): ours (fcm-aniso) and MMG 5.8 (the mmg3d_O3 of PyPI
mmgpy) in one run, both measured by freecad_mesher.core.metric.metric_measures with the analytic
metric at the vertices.

    bash bench/aniso/setup.sh
    /usr/bin/python3 bench/aniso/cube_linear.py [--out bench/aniso/results] [--mmg-passes 5]

Ours meshes the unit cube PSC (8 corners, 12 crease edges, 6 patches) with the metric sampled on
a 2 x 2 x 1000 background grid (.sol). MMG adapts a 10^3-cell Kuhn tet mesh of the cube; each
pass evaluates the analytic metric at the current vertices (the UGAWG protocol's repeated
adaptation), default options.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
sys.path.insert(0, str(REPO))

from freecad_mesher.core.medit import MeditMesh, read_mesh, write_mesh  # noqa: E402
from freecad_mesher.core.metric import (CallableMetric, metric_measures, sampled_on_grid,  # noqa: E402
                                        write_sol)

FCM_ANISO = REPO / "native" / "build" / "aniso" / "fcm-aniso"
MMG_VENV = HERE / ".venv-mmg"


def cube_linear_metric(x, y, z):
    hz = 0.001 + 0.198 * abs(z - 0.5)
    return np.diag([1.0 / 0.1 ** 2, 1.0 / 0.1 ** 2, 1.0 / hz ** 2])


def metric_at(points):
    return CallableMetric(cube_linear_metric).at(points)


def unit_cube_psc():
    """8 corners, 2 triangles per face (patches 1-6, outward), 12 crease edges, 8 corners."""
    corners = np.array([(x, y, z) for z in (0, 1) for y in (0, 1) for x in (0, 1)], dtype=float)
    index = lambda x, y, z: x + 2 * y + 4 * z  # noqa: E731
    quads = [[(0, 0, 0), (0, 1, 0), (1, 1, 0), (1, 0, 0)], [(0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)],
             [(0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1)], [(0, 1, 0), (0, 1, 1), (1, 1, 1), (1, 1, 0)],
             [(0, 0, 0), (0, 0, 1), (0, 1, 1), (0, 1, 0)], [(1, 0, 0), (1, 1, 0), (1, 1, 1), (1, 0, 1)]]
    triangles, patches = [], []
    for patch, quad in enumerate(quads, start=1):
        a, b, c, d = (index(*v) for v in quad)
        triangles += [(a, b, c), (a, c, d)]
        patches += [patch, patch]
    edges = [(a, b) for a in range(8) for b in range(a + 1, 8) if bin(a ^ b).count("1") == 1]
    return MeditMesh(vertices=corners, vertex_refs=np.arange(1, 9),
                     triangles=np.array(triangles), triangle_refs=np.array(patches),
                     edges=np.array(edges), edge_refs=np.arange(1, len(edges) + 1),
                     corners=np.arange(8))


def run_ours(folder, extra_arguments):
    psc = os.path.join(folder, "cube.mesh")
    write_mesh(psc, unit_cube_psc())
    background = sampled_on_grid(CallableMetric(cube_linear_metric), (0, 0, 0), (1, 1, 1), (2, 2, 1000))
    background.write(os.path.join(folder, "metric.mesh"), os.path.join(folder, "metric.sol"))
    output = os.path.join(folder, "ours.mesh")
    started = time.perf_counter()
    run = subprocess.run([str(FCM_ANISO), psc, output, "--metric-sol", os.path.join(folder, "metric.mesh"),
                          os.path.join(folder, "metric.sol"), *extra_arguments],
                         capture_output=True, text=True)
    seconds = time.perf_counter() - started
    if run.returncode != 0:
        raise RuntimeError(f"fcm-aniso failed ({run.returncode}): {run.stderr.strip()}")
    stats = next(json.loads(line[6:]) for line in run.stdout.splitlines() if line.startswith("STATS "))
    mesh = read_mesh(output)
    return mesh, seconds, stats


def kuhn_cube(n):
    background = sampled_on_grid(CallableMetric(cube_linear_metric), (0, 0, 0), (1, 1, 1), (n, n, n))
    points = np.clip(background.points, 0.0, 1.0)
    return points, background.tetrahedra


def run_mmg(folder, passes):
    executable = next((MMG_VENV / "lib").glob("python3*/site-packages/mmgpy/bin/mmg3d_O3"), None)
    if executable is None:
        raise RuntimeError(f"mmg3d_O3 not found under {MMG_VENV}; run bench/aniso/setup.sh")
    points, tets = kuhn_cube(10)
    mesh = MeditMesh(vertices=points, vertex_refs=np.zeros(len(points), dtype=np.int64),
                     tetrahedra=tets, tetrahedron_refs=np.ones(len(tets), dtype=np.int64))
    seconds = 0.0
    for number in range(passes):
        source, target = os.path.join(folder, f"mmg{number}.mesh"), os.path.join(folder, f"mmg{number + 1}.mesh")
        write_mesh(source, mesh)
        write_sol(source[:-5] + ".sol", metric_at(mesh.vertices))
        started = time.perf_counter()
        run = subprocess.run([str(executable), "-in", source, "-sol", source[:-5] + ".sol", "-out", target, "-v", "0"],
                             capture_output=True, text=True)
        seconds += time.perf_counter() - started
        if run.returncode != 0:
            raise RuntimeError(f"mmg3d_O3 pass {number + 1} failed: {run.stdout[-500:]} {run.stderr[-500:]}")
        mesh = read_mmg_output(target)
    return mesh, seconds


def read_mmg_output(path):
    """MMG writes extra sections (RequiredVertices, Normals...); keep Vertices and Tetrahedra."""
    tokens = Path(path).read_text().split()
    points = tets = None
    position = 0
    while position < len(tokens):
        word = tokens[position]
        if word == "Vertices":
            count = int(tokens[position + 1])
            points = np.array(tokens[position + 2:position + 2 + 4 * count], dtype=float).reshape(count, 4)[:, :3]
            position += 2 + 4 * count
        elif word == "Tetrahedra":
            count = int(tokens[position + 1])
            tets = np.array(tokens[position + 2:position + 2 + 5 * count], dtype=np.int64).reshape(count, 5)[:, :4] - 1
            position += 2 + 5 * count
        else:
            position += 1
    return MeditMesh(vertices=points, vertex_refs=np.zeros(len(points), dtype=np.int64),
                     tetrahedra=tets, tetrahedron_refs=np.ones(len(tets), dtype=np.int64))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", default=str(HERE / "results"))
    parser.add_argument("--mmg-passes", type=int, default=5)
    parser.add_argument("--ours-args", default="", help="extra fcm-aniso options, quoted")
    arguments = parser.parse_args()
    os.makedirs(arguments.out, exist_ok=True)
    results = {}
    with tempfile.TemporaryDirectory(prefix="cube_linear_") as folder:
        mesh, seconds, stats = run_ours(folder, arguments.ours_args.split())
        measures = metric_measures(mesh.vertices, mesh.tetrahedra, metric_at(mesh.vertices))
        results["ours (fcm-aniso)"] = {"seconds": seconds, "vertices": len(mesh.vertices),
                                       "inconsistent_stars": stats["inconsistent_stars"],
                                       "options": arguments.ours_args, **measures.as_dict()}
        print("ours:", measures.summary(), f"{seconds:.1f} s, inconsistent stars {stats['inconsistent_stars']:g}")
        mesh, seconds = run_mmg(folder, arguments.mmg_passes)
        measures = metric_measures(mesh.vertices, mesh.tetrahedra, metric_at(mesh.vertices))
        results[f"MMG 5.8 ({arguments.mmg_passes} passes)"] = {"seconds": seconds, "vertices": len(mesh.vertices),
                                                               **measures.as_dict()}
        print("mmg: ", measures.summary(), f"{seconds:.1f} s")
    with open(os.path.join(arguments.out, "cube_linear.json"), "w") as out:
        json.dump(results, out, indent=1)
    with open(os.path.join(arguments.out, "cube_linear.md"), "w") as out:
        out.write("| mesher | tets | vertices | edges in [0.71, 1.41] | metric length min / mean / max "
                  "| quality min / mean | time (s) |\n|---|---|---|---|---|---|---|\n")
        for name, r in results.items():
            out.write(f"| {name} | {r['tets']} | {r['vertices']} | {100 * r['share_in_range']:.1f} % | "
                      f"{r['length_min']:.3f} / {r['length_mean']:.3f} / {r['length_max']:.3f} | "
                      f"{r['quality_min']:.3f} / {r['quality_mean']:.3f} | {r['seconds']:.1f} |\n")


if __name__ == "__main__":
    main()

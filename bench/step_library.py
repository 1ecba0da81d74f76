"""FreeCAD's own STEP library (Mod/Idf/Idflibs) meshed by ours, Gmsh and Netgen at one size.

    bench/.venv/bin/python bench/step_library.py [--parts 1210,RLF] [--divisor 15]
                                                 [--meshers ours,gmsh,netgen] [--timeout 300]

Each part at h = its bounding-box diagonal / divisor: ours through make_mesh (tet10, defaults,
so every self-check applies), Gmsh (2nd order, MeshSizeFromCurvature 12, no high-order
optimization, as FreeCAD's Gmsh objects) and Netgen (OCC input, then SecondOrder(), which puts
the mid-nodes on the CAD). The peers' tet10 elements go through our Jacobian check
(tet10_validity.py: CalculiX stops on an element with a Jacobian <= 0); our node-on-face check is
not applied to them. Each run is its own process with a time limit, so a peer that hangs or
crashes costs one row. Prints one row per part and mesher: tets and seconds (and the peers'
inverted tet10), or the failure.
"""
import argparse
import glob
import os
import subprocess
import sys
from pathlib import Path

REPOSITORY = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPOSITORY / "tests"))
import conftest  # noqa: E402,F401  (FreeCAD paths, the checkout first)

LIBRARY = f"{conftest.FREECAD_SHARE}/Mod/Idf/Idflibs"

# One run of one mesher: argv = [path, h]; prints "OK <tets> <seconds>" or "FAILED <reason>".
RUNS = {
    "ours": """
import json, sys, time
sys.path.insert(0, {tests!r})
import conftest, FreeCAD, Part, freecad_mesher
doc = FreeCAD.newDocument("Part")
part = doc.addObject("Part::Feature", "Part")
part.Shape = Part.read(sys.argv[1])
doc.recompute()
start = time.perf_counter()
try:
    mesh = freecad_mesher.make_mesh(doc, part, max_size=float(sys.argv[2]))
    quality = freecad_mesher.quality_of(mesh)
    native = json.loads(mesh.MeshStatistics)["native"]
    retries = (f" after {{native['local_refinement_retries']}} retries ({{native['defects_per_run']}})"
               if "local_refinement_retries" in native else "")
    print(f"OK {{mesh.FemMesh.VolumeCount}} {{time.perf_counter() - start:.1f}} min dihedral {{quality.min_dihedral:.2f}}{{retries}}")
except Exception as error:
    print(f"FAILED {{type(error).__name__}}: {{error}}"[:1500])
""",
    "gmsh": """
import sys, time
import gmsh
import numpy as np
sys.path[:0] = [sys.argv[3], sys.argv[3] + "/bench"]
from tet10_validity import inverted_tet10
gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.model.occ.importShapes(sys.argv[1])
gmsh.model.occ.synchronize()
gmsh.option.setNumber("Mesh.CharacteristicLengthMax", float(sys.argv[2]))
gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 12)
gmsh.option.setNumber("Mesh.ElementOrder", 2)
start = time.perf_counter()
try:
    gmsh.model.mesh.generate(3)
    seconds = time.perf_counter() - start
    types, element_tags, element_nodes = gmsh.model.mesh.getElements(3)
    tags, coordinates, _ = gmsh.model.mesh.getNodes()
    row_of = np.zeros(int(tags.max()) + 1, dtype=int)
    row_of[tags.astype(int)] = np.arange(len(tags))
    tet10 = np.concatenate([nodes for kind, nodes in zip(types, element_nodes) if kind == 11]).astype(int)
    points = coordinates.reshape(-1, 3)[row_of[tet10.reshape(-1, 10)]]
    print(f"OK {sum(len(t) for t in element_tags)} {seconds:.1f} tet10 with a Jacobian <= 0: {inverted_tet10(points)}")
except Exception as error:
    print(f"FAILED {error}"[:400])
""",
    # 2nd order as FreeCAD's Netgen objects make it: mid-nodes put on the CAD by SecondOrder().
    "netgen": """
import sys, time
import numpy as np
sys.path[:0] = [sys.argv[3], sys.argv[3] + "/bench"]
from tet10_validity import inverted_tet10
from netgen.occ import OCCGeometry
start = time.perf_counter()
try:
    mesh = OCCGeometry(sys.argv[1]).GenerateMesh(maxh=float(sys.argv[2]))
    mesh.SecondOrder()
    seconds = time.perf_counter() - start
    coordinates = np.array([point.p for point in mesh.Points()])
    elements = np.array([[point.nr - 1 for point in element.points] for element in mesh.Elements3D()])
    print(f"OK {len(elements)} {seconds:.1f} tet10 with a Jacobian <= 0: {inverted_tet10(coordinates[elements])}")
except Exception as error:
    print(f"FAILED {error}"[:400])
""",
}


def diagonal(path):
    import Part
    return Part.read(path).BoundBox.DiagonalLength


def run(mesher, path, size, timeout):
    script = RUNS[mesher].format(tests=str(REPOSITORY / "tests")) if mesher == "ours" else RUNS[mesher]
    try:
        done = subprocess.run([sys.executable, "-c", script, path, repr(size), str(REPOSITORY)], capture_output=True,
                              text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return f"no answer within {timeout} s"
    answer = [line for line in done.stdout.splitlines() if line.startswith(("OK", "FAILED"))]
    return answer[-1] if answer else f"died (exit {done.returncode}): {done.stderr.strip()[-200:]}"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--parts", default="", help="comma-separated name fragments; all if empty")
    parser.add_argument("--divisor", type=float, default=15.0)
    parser.add_argument("--meshers", default="ours,gmsh,netgen")
    parser.add_argument("--timeout", type=float, default=300.0, help="seconds per run")
    options = parser.parse_args()
    paths = sorted(glob.glob(f"{LIBRARY}/*.stp"))
    if options.parts:
        paths = [p for p in paths if any(k in os.path.basename(p) for k in options.parts.split(","))]
    for path in paths:
        size = diagonal(path) / options.divisor
        for mesher in options.meshers.split(","):
            print(f"{os.path.basename(path):30s} h {size:8.4g} {mesher:6s} {run(mesher, path, size, options.timeout)}",
                  flush=True)


if __name__ == "__main__":
    main()

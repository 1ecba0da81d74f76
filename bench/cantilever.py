"""Issue 3's accuracy target: FreeCAD's `ccx_cantilever_faceload` (an 8000 x 1000 x 1000 mm steel
beam, clamped at one end, a face load at the other), tet10, solved by CalculiX 2.20 on our mesh
and on Gmsh's at several sizes, so that the errors compare at equal node counts.

    /usr/bin/python3 bench/cantilever.py [--ours 1000,950,900,880,850] [--gmsh 750,650,600,550,500,450]
        [--ours-region 1300,1200,1100,1000] [--region-ratio 0.4] [--seed 0] [--out bench/results]

`--seed` is our mesher's seed (the box meshes to the same error to 4 digits with seeds 0-4).

The error is the maximum displacement against the converged 88.43 mm (DESIGN.md 4). Gmsh (PyPI
gmsh from bench/.venv, `bash bench/setup.sh`) meshes the same box from OCC with MeshSizeMax h,
its default Delaunay and optimisation, order 2 with straight edges; its mesh enters the analysis
as a plain FemMesh object, and the analysis' constraints find their nodes geometrically as they
do for FreeCAD's own Gmsh mesher. Gmsh's error at our node count is interpolated linearly between
its two nearest runs.

"ours+region" runs (--ours-region) add what a FEM user would: a mesh region of region-ratio x h on
the faces of the analysis' fixed constraint (the clamped end). The error of these coarse meshes is
made at the clamp, where the fixed face meets the free ones (a stress singularity): tets with a
face on the clamp have 6 of their 10 nodes fixed, and the volume of that first layer decides the
error more than the node count does (README.md, Results).
"""
import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPOSITORY = HERE.parent
sys.path.insert(0, str(REPOSITORY / "tests"))
import conftest  # noqa: E402,F401  (FreeCAD paths, the checkout first)

import FreeCAD  # noqa: E402
import Fem  # noqa: E402
from femexamples import ccx_cantilever_faceload  # noqa: E402

import freecad_mesher  # noqa: E402
from freecad_mesher.app.calculix import run_static_analysis  # noqa: E402

CONVERGED_MM = 88.43
BENCH_PYTHON = HERE / ".venv" / "bin" / "python"
GMSH_BOX = """
import sys, gmsh
h, out = float(sys.argv[1]), sys.argv[2]
gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.option.setNumber("General.NumThreads", 1)
gmsh.model.occ.addBox(0, 0, 0, 8000, 1000, 1000)
gmsh.model.occ.synchronize()
gmsh.option.setNumber("Mesh.MeshSizeMax", h)
gmsh.option.setNumber("Mesh.ElementOrder", 2)
gmsh.option.setNumber("Mesh.SecondOrderLinear", 1)
gmsh.model.addPhysicalGroup(3, [1])
gmsh.model.mesh.generate(3)
gmsh.write(out)
gmsh.finalize()
"""


def gmsh_femmesh(h, work):
    unv = work / f"gmsh_{h:g}.unv"
    subprocess.run([str(BENCH_PYTHON), "-c", GMSH_BOX, str(h), str(unv)], check=True)
    return Fem.read(str(unv))


def fixed_face_sizes(doc, size):
    """Local sizes (mesh regions) of `size` on every face of the analysis' fixed constraints."""
    return [("Face", int(name[len("Face"):]), size)
            for constraint in doc.Analysis.Group if constraint.isDerivedFrom("Fem::ConstraintFixed")
            for _, names in constraint.References for name in names if name.startswith("Face")]


def solve(mesher, h, work, region_ratio=None, seed=0):
    doc = ccx_cantilever_faceload.setup()
    try:
        if mesher.startswith("ours"):
            regions = fixed_face_sizes(doc, region_ratio * h) if region_ratio else []
            femmesh = freecad_mesher.make_mesh(doc, doc.Box, max_size=h, element_order="2nd",
                                               analysis=doc.Analysis, local_sizes=regions, seed=seed).FemMesh
        else:
            for shipped in [o for o in doc.Analysis.Group if o.isDerivedFrom("Fem::FemMeshObject")]:
                doc.removeObject(shipped.Name)
            mesh = doc.addObject("Fem::FemMeshObject", "GmshMesh")
            mesh.FemMesh = femmesh = gmsh_femmesh(h, work)
            doc.Analysis.addObject(mesh)
        result = run_static_analysis(doc.Analysis, str(work / f"{mesher}_{h:g}"))
        displacement = max(result.DisplacementLengths)
        return {"mesher": mesher, "h": h, "nodes": femmesh.NodeCount, "tets": femmesh.VolumeCount,
                "max_displacement_mm": displacement,
                "error_percent": 100.0 * (displacement / CONVERGED_MM - 1.0)}
    finally:
        FreeCAD.closeDocument(doc.Name)


def interpolated_error(runs, nodes):
    """The error of `runs` (sorted by nodes) at `nodes`, linear between the two nearest; None
    outside their range."""
    for a, b in zip(runs, runs[1:]):
        if a["nodes"] <= nodes <= b["nodes"] and a["nodes"] < b["nodes"]:
            t = (nodes - a["nodes"]) / (b["nodes"] - a["nodes"])
            return a["error_percent"] + t * (b["error_percent"] - a["error_percent"])
    return None


def report(runs, region_ratio):
    ours = sorted((r for r in runs if r["mesher"].startswith("ours")), key=lambda r: (r["mesher"], r["nodes"]))
    gmsh = sorted((r for r in runs if r["mesher"] == "gmsh"), key=lambda r: r["nodes"])
    lines = ["# ccx_cantilever_faceload: max displacement error against 88.43 mm, tet10, CalculiX 2.20", "",
             "Reproduce: `/usr/bin/python3 bench/cantilever.py` (needs `bash bench/setup.sh` for Gmsh).", "",
             f"ours+region: ours with a mesh region of {region_ratio:g} h on the faces of the fixed constraint.", "",
             "| mesher | h (mm) | nodes | tet10 | max displacement (mm) | error | Gmsh's error at these nodes |",
             "|---|---|---|---|---|---|---|"]
    for r in ours + gmsh:
        at = interpolated_error(gmsh, r["nodes"]) if r["mesher"] != "gmsh" else None
        lines.append(f"| {r['mesher']} | {r['h']:g} | {r['nodes']} | {r['tets']} | {r['max_displacement_mm']:.3f} "
                     f"| {r['error_percent']:+.3f} % | {'' if at is None else f'{at:+.3f} %'} |")
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--ours", default="1000,950,900,880,850")
    parser.add_argument("--gmsh", default="750,650,600,550,500,450")
    parser.add_argument("--ours-region", default="1300,1200,1100,1000")
    parser.add_argument("--region-ratio", type=float, default=0.4)
    parser.add_argument("--seed", type=int, default=0, help="our mesher's seed")
    parser.add_argument("--out", default=str(HERE / "results"))
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    runs = []
    with tempfile.TemporaryDirectory(prefix="cantilever-") as work:
        for mesher, sizes, ratio in (("ours", args.ours, None), ("ours+region", args.ours_region, args.region_ratio),
                                     ("gmsh", args.gmsh, None)):
            for h in (float(s) for s in sizes.split(",") if s):
                runs.append(solve(mesher, h, Path(work), ratio, args.seed))
                print(json.dumps(runs[-1]), flush=True)
    (out / "cantilever.json").write_text(json.dumps(runs, indent=1) + "\n")
    (out / "cantilever.md").write_text(report(runs, args.region_ratio))
    print(report(runs, args.region_ratio))


if __name__ == "__main__":
    main()

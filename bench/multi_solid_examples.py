"""FreeCAD's multi-material examples solved by CalculiX on our mesh and on Gmsh's.

    /usr/bin/python3 bench/multi_solid_examples.py [--gmsh-binary PATH] [--ours 4,3] [--gmsh 1.0] [--shipped]

For material_multiple_bendingbeam_fiveboxes and thermomech_bimetall: the example's document is
built (ex.setup()), its shipped mesh replaced by ours (make_mesh, tet10, each size of --ours) or
by FreeCAD's own Gmsh tool (FemMeshGmsh, CharacteristicLengthMax = each size of --gmsh, 2nd
order, with the binary of PyPI gmsh in bench/.venv), then FemToolsCcx writes, runs and loads;
prints nodes, elements and the maximum displacement. The fine Gmsh run is the reference of
tests/test_multi_solid_examples.py.
"""
import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

REPOSITORY = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPOSITORY / "tests"))
import conftest  # noqa: E402,F401  (FreeCAD paths, the checkout first)

import FreeCAD  # noqa: E402
sys.path.append(f"{conftest.FREECAD_SHARE}/Mod/Part")  # BOPTools, which the examples import

import freecad_mesher  # noqa: E402
from freecad_mesher.app.calculix import run_static_analysis  # noqa: E402

EXAMPLES = ("material_multiple_bendingbeam_fiveboxes", "thermomech_bimetall")


def example_document(name):
    module = __import__(f"femexamples.{name}", fromlist=["setup"])
    doc = module.setup()
    analysis = doc.Analysis
    part = next(o for o in doc.Objects if o.Name in ("CompSolid", "BooleanFragments"))
    return doc, analysis, part


def gmsh_mesh(doc, analysis, part, size, binary):
    import ObjectsFem
    from femmesh.gmshtools import GmshTools
    preferences = FreeCAD.ParamGet("User parameter:BaseApp/Preferences/Mod/Fem/Gmsh")
    preferences.SetBool("UseStandardGmshLocation", False)
    preferences.SetString("gmshBinaryPath", binary)
    mesh = ObjectsFem.makeMeshGmsh(doc, "GmshReference")
    mesh.Part = part
    mesh.CharacteristicLengthMax = size
    mesh.ElementOrder = "2nd"
    error = GmshTools(mesh).create_mesh()
    if error:
        raise RuntimeError(f"Gmsh failed: {error}")
    freecad_mesher.add_to_analysis(analysis, mesh)
    return mesh


def solve(name, mesher, size, binary=None):
    doc, analysis, part = example_document(name)
    try:
        start = time.perf_counter()
        if mesher == "ours":
            mesh = freecad_mesher.make_mesh(doc, part, max_size=size, element_order="2nd", analysis=analysis)
        elif mesher == "shipped":
            mesh = next(m for m in analysis.Group if m.isDerivedFrom("Fem::FemMeshObject"))
        else:
            mesh = gmsh_mesh(doc, analysis, part, size, binary)
        meshing = time.perf_counter() - start
        start = time.perf_counter()
        with tempfile.TemporaryDirectory() as folder:
            result = run_static_analysis(analysis, folder)
        return {"example": name, "mesher": mesher, "size": size, "nodes": mesh.FemMesh.NodeCount,
                "volumes": mesh.FemMesh.VolumeCount, "max_displacement": max(result.DisplacementLengths),
                "mesh_s": meshing, "solve_s": time.perf_counter() - start}
    finally:
        FreeCAD.closeDocument(doc.Name)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--gmsh-binary", default=os.environ.get("GMSH_BINARY", str(REPOSITORY / "bench/.venv/bin/gmsh")))
    parser.add_argument("--ours", default="4,3")
    parser.add_argument("--gmsh", default="1.0")
    parser.add_argument("--examples", default=",".join(EXAMPLES))
    parser.add_argument("--shipped", action="store_true", help="also solve on the example's own mesh")
    options = parser.parse_args()
    for name in options.examples.split(","):
        runs = [("ours", float(s)) for s in options.ours.split(",") if s]
        runs += [("gmsh", float(s)) for s in options.gmsh.split(",") if s]
        runs += [("shipped", 0.0)] if options.shipped else []
        for mesher, size in runs:
            r = solve(name, mesher, size, options.gmsh_binary)
            print(f"{r['example']:42s} {r['mesher']:5s} size {r['size']:5g}: {r['nodes']:7d} nodes "
                  f"{r['volumes']:7d} tet10  max displacement {r['max_displacement']:.6g} mm  "
                  f"(mesh {r['mesh_s']:.1f} s, ccx {r['solve_s']:.1f} s)", flush=True)


if __name__ == "__main__":
    main()

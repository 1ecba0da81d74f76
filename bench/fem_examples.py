"""FreeCAD's CalculiX examples on solids, solved on our mesh, on Gmsh's and on the shipped one.

    /usr/bin/python3 bench/fem_examples.py [--examples a,b] [--ours 1,0.6] [--gmsh 0.4]
                                           [--shipped] [--gmsh-binary PATH] [--json FILE]

Each example's document is built (its setup()), then its mesh is replaced by ours (make_mesh,
the example's element order) or by FreeCAD's own Gmsh tool (FemMeshGmsh,
CharacteristicLengthMax, the example's element order, the binary of PyPI gmsh in bench/.venv),
and FemToolsCcx writes, runs and loads the results. Sizes are given as factors of the example's
own size: the edge of a regular tetrahedron of the shipped mesh's mean volume, so that factor 1
is about the shipped mesh's element size. Prints, per run, the nodes and the example's measure:
the maximum displacement (static, thermomech) or the lowest eigenfrequency (frequency).
"""
import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

REPOSITORY = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPOSITORY / "tests"))
import conftest  # noqa: E402,F401  (FreeCAD paths, the checkout first)

import FreeCAD  # noqa: E402
sys.path += [f"{conftest.FREECAD_SHARE}/Mod/Part", f"{conftest.FREECAD_SHARE}/Mod/Draft"]  # the examples import them

import freecad_mesher  # noqa: E402
from freecad_mesher.app.calculix import run_analysis  # noqa: E402

# The examples of FreeCAD 0.20 that CalculiX solves on a solid tetrahedral mesh, with the measure
# compared. Left out: shells, beams and 2D (no solid), Elmer and Mystran (other solvers), and the
# buckling examples (FreeCAD 0.20 loads no buckling factor to compare).
EXAMPLES = {
    "boxanalysis_static": "max_displacement",
    "boxanalysis_frequency": "lowest_frequency",
    "ccx_cantilever_faceload": "max_displacement",
    "ccx_cantilever_nodeload": "max_displacement",
    "ccx_cantilever_prescribeddisplacement": "max_displacement",
    "constraint_centrif": "max_displacement",
    "constraint_contact_solid_solid": "max_displacement",
    "constraint_section_print": "max_displacement",
    "constraint_selfweight_cantilever": "max_displacement",
    "constraint_tie": "max_displacement",
    "constraint_transform_beam_hinged": "max_displacement",
    "constraint_transform_torque": "max_displacement",
    "frequency_beamsimple": "lowest_frequency",
    "material_multiple_bendingbeam_fiveboxes": "max_displacement",
    "material_multiple_tensionrod_twoboxes": "max_displacement",
    "material_nl_platewithhole": "max_displacement",
    "thermomech_bimetall": "max_displacement",
    "thermomech_spine": "max_displacement",
}


def example_document(name):
    """(doc, analysis, shipped mesh object, part) of a freshly built example."""
    module = __import__(f"femexamples.{name}", fromlist=["setup"])
    doc = module.setup()
    analysis = doc.Analysis
    shipped = next(m for m in analysis.Group if m.isDerivedFrom("Fem::FemMeshObject"))
    return doc, analysis, shipped, shipped.Part


def element_order(shipped):
    femmesh = shipped.FemMesh
    if femmesh.VolumeCount:
        return "2nd" if len(femmesh.getElementNodes(femmesh.Volumes[0])) == 10 else "1st"
    return shipped.ElementOrder  # an example that meshes at setup (none on 0.20) ships no nodes


def example_size(shipped, part):
    """The edge of a regular tetrahedron of the shipped mesh's mean element volume, in mm."""
    return (part.Shape.Volume * 6 * 2 ** 0.5 / shipped.FemMesh.VolumeCount) ** (1 / 3)


def gmsh_mesh(doc, analysis, part, size, order, binary):
    import ObjectsFem
    from femmesh.gmshtools import GmshTools
    preferences = FreeCAD.ParamGet("User parameter:BaseApp/Preferences/Mod/Fem/Gmsh")
    preferences.SetBool("UseStandardGmshLocation", False)
    preferences.SetString("gmshBinaryPath", binary)
    mesh = ObjectsFem.makeMeshGmsh(doc, "GmshReference")
    mesh.Part = part
    mesh.CharacteristicLengthMax = size
    mesh.ElementOrder = order
    error = GmshTools(mesh).create_mesh()
    if error or not mesh.FemMesh.VolumeCount:
        raise RuntimeError(f"Gmsh failed: {error or 'no volume elements'}")
    freecad_mesher.add_to_analysis(analysis, mesh)
    return mesh


def measure(kind, results):
    if kind == "lowest_frequency":
        return min(r.EigenmodeFrequency for r in results)
    return max(results[-1].DisplacementLengths)  # the last increment's


def solve(name, mesher, factor, binary=None):
    doc, analysis, shipped, part = example_document(name)
    order = element_order(shipped)
    size = factor * example_size(shipped, part) if mesher != "shipped" else 0.0
    row = {"example": name, "mesher": mesher, "factor": factor, "size": size, "order": order}
    try:
        start = time.perf_counter()
        if mesher == "ours":
            mesh = freecad_mesher.make_mesh(doc, part, max_size=size, element_order=order, analysis=analysis)
        elif mesher == "gmsh":
            mesh = gmsh_mesh(doc, analysis, part, size, order, binary)
        else:
            mesh = shipped
        row.update(nodes=mesh.FemMesh.NodeCount, volumes=mesh.FemMesh.VolumeCount,
                   mesh_s=time.perf_counter() - start)
        start = time.perf_counter()
        with tempfile.TemporaryDirectory() as folder:
            row["value"] = measure(EXAMPLES[name], run_analysis(analysis, folder))
        row["solve_s"] = time.perf_counter() - start
    except Exception as error:  # a failure is a result of the benchmark, named in its row
        row["error"] = f"{type(error).__name__}: {error}"
    finally:
        FreeCAD.closeDocument(doc.Name)
    return row


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--gmsh-binary", default=os.environ.get("GMSH_BINARY", str(REPOSITORY / "bench/.venv/bin/gmsh")))
    parser.add_argument("--examples", default=",".join(EXAMPLES))
    parser.add_argument("--ours", default="1,0.6", help="size factors of our runs")
    parser.add_argument("--gmsh", default="0.4", help="size factors of the Gmsh runs (the reference)")
    parser.add_argument("--shipped", action="store_true", help="also solve on the example's own mesh")
    parser.add_argument("--json", help="write the rows here")
    options = parser.parse_args()
    # PyPI's gmsh "binary" is a script run by `env python`: the venv's python must come first.
    os.environ["PATH"] = f"{Path(options.gmsh_binary).parent}{os.pathsep}{os.environ['PATH']}"
    rows = []
    for name in options.examples.split(","):
        runs = [("ours", float(f)) for f in options.ours.split(",") if f]
        runs += [("gmsh", float(f)) for f in options.gmsh.split(",") if f]
        runs += [("shipped", 1.0)] if options.shipped else []
        for mesher, factor in runs:
            row = solve(name, mesher, factor, options.gmsh_binary)
            rows.append(row)
            if "error" in row:
                print(f"{name:40s} {mesher:7s} x{factor:<4g} FAILED {row['error']}", flush=True)
            else:
                print(f"{name:40s} {mesher:7s} x{factor:<4g} size {row['size']:8.4g}: {row['nodes']:7d} nodes "
                      f"{row['volumes']:7d} volumes  {EXAMPLES[name]} {row['value']:.6g}  "
                      f"(mesh {row['mesh_s']:.1f} s, ccx {row['solve_s']:.1f} s)", flush=True)
    if options.json:
        Path(options.json).write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()

"""Issue 4's CAD case: a thin plate with a hole under tension, the stress concentration at the hole
computed on isotropic meshes of ours (the interleaved mesher, tet10) and on anisotropic meshes
adapted from a CalculiX result (app/adaptation_loop.adapt_to_result), all solved by CalculiX 2.20.

    /usr/bin/python3 bench/aniso/plate_adapt.py [--iso 8,6,5,4,3,2.5,2] [--reference 1.5] [--adapt 8]
        [--error 0.1,0.05] [--seeds 0] [--cycles 2] [--graded 1.5,1,0.75] [--growth 0.3]
        [--out bench/aniso/results] [--reference-from FILE.json]

The plate is 100 x 40 x 3 mm with a hole of radius 8 at its centre, steel (E 210 GPa, nu 0.3).
The face x = 0 is held in x only and two of its corners in y and z (no rigid motion, no clamping
singularity); the face x = 100 is pulled by 100 MPa. The peak is the largest nodal von Mises
stress within 1 mm of the hole (the concentration); its error is against the isotropic mesh at
`--reference`, the finest. For each mesh: nodes, tets, peak, error, meshing and solving time, and
for each adapted mesh the isotropic mesh it is measured against: the one with the fewest nodes
whose error is no larger (the nodal peak does not converge monotonically, so no interpolation
between isotropic sizes), with the node ratio. An adaptation that fails is a row with its error.

An adaptation starts from the isotropic mesh at `--adapt` and its metric's sizes reach up to it:
away from the hole the stress is uniform and the adapted mesh is as coarse as that start, so
`--adapt` must be coarser than the isotropic meshes it is to beat (at 4, the adapted mesh could
never have half the nodes of the isotropic mesh at 4). Each error runs once per `--seeds` seed,
which shows how often the anisotropic mesher meshes the part. An adaptation is compared by its
last cycle's mesh; it counts as meshed when every cycle meshed.

"isotropic graded" rows (--graded) are what a size field gives without anisotropy: the
interleaved mesher with max_size `--adapt` and a size field (core/size_field.py) of the given
size at the hole, growing by `--growth` mm per mm away from it; they are measured against the
uniform isotropic meshes as the adapted ones are.
"""
import argparse
import json
import os
import shlex
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPOSITORY = HERE.parents[1]
sys.path.insert(0, str(REPOSITORY / "tests"))
import conftest  # noqa: E402,F401  (FreeCAD paths, the checkout first)

import FreeCAD  # noqa: E402
import ObjectsFem  # noqa: E402
import Part  # noqa: E402

import freecad_mesher  # noqa: E402
from freecad_mesher.app.adaptation_loop import adapt_to_result  # noqa: E402
from freecad_mesher.app.calculix import new_static_analysis, run_static_analysis  # noqa: E402
from freecad_mesher.app.fem_compat import set_quantity  # noqa: E402

LENGTH, WIDTH, THICKNESS, HOLE_RADIUS = 100.0, 40.0, 3.0, 8.0
TENSION_MPA = 100.0
NEAR_HOLE_MM = 1.0
# CalculiX's files, kept for inspection; one folder per run so that concurrent runs do not mix.
SCRATCH = f"/tmp/plate_adapt_{os.getpid()}"


def plate_document():
    doc = FreeCAD.newDocument("PlateWithHole")
    plate = doc.addObject("Part::Feature", "Plate")
    hole = Part.makeCylinder(HOLE_RADIUS, THICKNESS, FreeCAD.Vector(LENGTH / 2, WIDTH / 2, 0))
    plate.Shape = Part.makeBox(LENGTH, WIDTH, THICKNESS).cut(hole)
    analysis = new_static_analysis(doc)
    shape = plate.Shape
    held = _face_at(shape, lambda c: abs(c.x) < 1e-6)
    pulled = _face_at(shape, lambda c: abs(c.x - LENGTH) < 1e-6)
    _displacement(doc, analysis, "HeldInX", [(plate, held)], x=True)
    _displacement(doc, analysis, "HeldInYZ", [(plate, _vertex_at(shape, 0.0, 0.0, 0.0))], y=True, z=True)
    _displacement(doc, analysis, "HeldInZ", [(plate, _vertex_at(shape, 0.0, WIDTH, 0.0))], z=True)
    pressure = ObjectsFem.makeConstraintPressure(doc, "Tension")
    pressure.References = [(plate, pulled)]
    set_quantity(pressure, "Pressure", TENSION_MPA, "MPa")
    pressure.Reversed = True  # a pull, not a push
    analysis.addObject(pressure)
    doc.recompute()
    return doc, analysis, plate


def _face_at(shape, where):
    return next(f"Face{i}" for i, face in enumerate(shape.Faces, start=1) if where(face.CenterOfMass))


def _vertex_at(shape, x, y, z):
    return next(f"Vertex{i}" for i, vertex in enumerate(shape.Vertexes, start=1)
                if (vertex.Point - FreeCAD.Vector(x, y, z)).Length < 1e-6)


def _displacement(doc, analysis, name, references, x=False, y=False, z=False):
    constraint = ObjectsFem.makeConstraintDisplacement(doc, name)
    constraint.References = references
    for axis, held in (("x", x), ("y", y), ("z", z)):
        setattr(constraint, f"{axis}Free", not held)
        setattr(constraint, f"{axis}Fix", held)
    analysis.addObject(constraint)


def peak_near_hole(result):
    """Largest nodal von Mises stress within NEAR_HOLE_MM of the hole's surface."""
    nodes = result.Mesh.FemMesh.Nodes
    centre = FreeCAD.Vector(LENGTH / 2, WIDTH / 2, 0)
    peak = 0.0
    for node, stress in zip(result.NodeNumbers, result.vonMises):
        p = nodes[node]
        if ((p.x - centre.x) ** 2 + (p.y - centre.y) ** 2) ** 0.5 <= HOLE_RADIUS + NEAR_HOLE_MM:
            peak = max(peak, stress)
    return peak


def row(kind, size, mesh, result, mesh_s, solve_s):
    statistics = json.loads(mesh.MeshStatistics or "{}")
    return {"mesh": kind, "size": size, "nodes": mesh.FemMesh.NodeCount, "tets": mesh.FemMesh.VolumeCount,
            "peak_mpa": peak_near_hole(result), "mesh_s": round(mesh_s, 2), "solve_s": round(solve_s, 2),
            "inconsistent_stars": (statistics.get("native") or {}).get("inconsistent_stars")}


def isotropic_run(size):
    doc, analysis, plate = plate_document()
    started = time.monotonic()
    mesh = freecad_mesher.make_mesh(doc, plate, max_size=size, analysis=analysis)
    meshed = time.monotonic()
    result = run_static_analysis(analysis, f"{SCRATCH}/iso_{size:g}")
    entry = row("isotropic", size, mesh, result, meshed - started, time.monotonic() - meshed)
    FreeCAD.closeDocument(doc.Name)
    return entry


def graded_run(size, hole_size, growth):
    """The isotropic mesh at max_size `size` refined toward the hole by a size field."""
    doc, analysis, plate = plate_document()
    centre = (LENGTH / 2, WIDTH / 2)

    def size_at(x, y, z):
        distance = max(0.0, ((x - centre[0]) ** 2 + (y - centre[1]) ** 2) ** 0.5 - HOLE_RADIUS)
        return min(size, hole_size + growth * distance)

    os.makedirs(SCRATCH, exist_ok=True)
    started = time.monotonic()
    sol = freecad_mesher.write_size_field(size_at, plate, f"{SCRATCH}/graded_{hole_size:g}.sol")
    mesh = freecad_mesher.make_mesh(doc, plate, max_size=size, analysis=analysis, size_field=sol)
    meshed = time.monotonic()
    result = run_static_analysis(analysis, f"{SCRATCH}/graded_{hole_size:g}")
    entry = row(f"isotropic graded, {hole_size:g} at the hole, growth {growth:g}", size, mesh, result,
                meshed - started, time.monotonic() - meshed)
    FreeCAD.closeDocument(doc.Name)
    return entry


def adapted_runs(size, relative_error, seed, cycles):
    """The anisotropic rows of one adaptation. Its isotropic start is the mesh at `size` (with the
    seed given), which is the --iso row of that size when --iso lists it (the defaults do: 8)."""
    name = f"anisotropic, error {relative_error:g}, seed {seed}"
    doc, analysis, plate = plate_document()
    try:
        steps = adapt_to_result(doc, analysis, plate, size, cycles=cycles, relative_error=relative_error,
                                seed=seed, working_dir=f"{SCRATCH}/adapt_{size:g}_{relative_error:g}_{seed}")
        entries = [row(f"{name}, cycle {i}", size, step.mesh, step.result, step.mesh_seconds, step.solve_seconds)
                   for i, step in enumerate(steps) if i > 0]
        entries[-1]["last_cycle"] = True
    except Exception as error:  # noqa: BLE001  (a failed adaptation is a result of this benchmark)
        entries = [{"mesh": name, "size": size, "failed": str(error), "last_cycle": True}]
    FreeCAD.closeDocument(doc.Name)
    return entries


def isotropic_match(entry, isotropic_rows):
    """The isotropic row with the fewest nodes whose |error| is at most this row's, or None."""
    as_good = [iso for iso in isotropic_rows if abs(iso["error_pct"]) <= abs(entry["error_pct"])]
    return min(as_good, key=lambda iso: iso["nodes"], default=None)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--iso", default="8,6,5,4,3,2.5,2", help="isotropic max sizes (mm)")
    parser.add_argument("--reference", type=float, default=1.5, help="finest isotropic max size (mm)")
    parser.add_argument("--reference-from", help="a plate_adapt.json whose reference to reuse (skips its run)")
    parser.add_argument("--adapt", type=float, default=8.0,
                        help="start and largest size of the adaptation (mm); 0: none")
    parser.add_argument("--error", default="0.1,0.05", help="relative interpolation errors, one adaptation each")
    parser.add_argument("--seeds", default="0", help="mesher seeds, one adaptation each per error")
    parser.add_argument("--cycles", type=int, default=2,
                        help="anisotropic remeshings per adaptation, each from the last result")
    parser.add_argument("--graded", default="", help="hole sizes (mm) of isotropic meshes graded by a size field")
    parser.add_argument("--growth", type=float, default=0.3, help="size growth (mm per mm) of the graded meshes")
    parser.add_argument("--out", default=str(HERE / "results"))
    arguments = parser.parse_args()

    rows = [isotropic_run(float(size)) for size in arguments.iso.split(",") if size]
    if arguments.reference_from:
        reference = json.loads(Path(arguments.reference_from).read_text())["reference"]
    else:
        reference = isotropic_run(arguments.reference)
    for entry in rows + [reference]:
        entry["error_pct"] = _error_pct(entry, reference)
    isotropic_rows = list(rows)  # not the reference: its error is 0 by definition
    adaptations = [(float(e), int(seed)) for e in arguments.error.split(",") if e
                   for seed in arguments.seeds.split(",") if seed] if arguments.adapt > 0 else []
    compared = [graded_run(arguments.adapt, float(h), arguments.growth) for h in arguments.graded.split(",") if h]
    for relative_error, seed in adaptations:
        compared += adapted_runs(arguments.adapt, relative_error, seed, arguments.cycles)
    for entry in compared:
        if "failed" not in entry:
            entry["error_pct"] = _error_pct(entry, reference)
            match = isotropic_match(entry, isotropic_rows)
            entry["isotropic_match"] = match and {"size": match["size"], "nodes": match["nodes"]}
        rows.append(entry)
    table = _table(rows, reference)
    print(table)
    out = Path(arguments.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "plate_adapt.json").write_text(json.dumps({"rows": rows, "reference": reference}, indent=1))
    (out / "plate_adapt.md").write_text(
        f"`/usr/bin/python3 bench/aniso/plate_adapt.py {shlex.join(sys.argv[1:])}`\n\n{table}\n")


def _error_pct(entry, reference):
    return 100.0 * (entry["peak_mpa"] - reference["peak_mpa"]) / reference["peak_mpa"]


def _compared_cells(entry):
    """The last two cells: the isotropic mesh as accurate and the node ratio (adapted rows only)."""
    if "isotropic_match" not in entry:
        return " | "
    match = entry["isotropic_match"]
    if match is None:
        return "none as accurate | "
    return f"max size {match['size']:g} ({match['nodes']}) | {entry['nodes'] / match['nodes']:.2f}"


def _table(rows, reference):
    lines = ["| mesh | max size | nodes | tets | peak von Mises at the hole (MPa) | error vs reference | "
             "mesh s | solve s | inconsistent stars | isotropic mesh as accurate (nodes) | nodes / its |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for entry in rows + [dict(reference, mesh="isotropic reference")]:
        if "failed" in entry:
            lines.append(f"| {entry['mesh']} | {entry['size']:g} | failed: {entry['failed']} |||||||||")
            continue
        compared = _compared_cells(entry)
        stars = entry.get("inconsistent_stars")
        lines.append(f"| {entry['mesh']} | {entry['size']:g} | {entry['nodes']} | {entry['tets']} | "
                     f"{entry['peak_mpa']:.2f} | {entry['error_pct']:+.2f} % | {entry['mesh_s']} | "
                     f"{entry['solve_s']} | {'' if stars is None else stars} | {compared} |")
    return "\n".join(lines + ["", _summary(rows)])


def _summary(rows):
    """How many adaptations meshed, and how many of those met the target (at most half the nodes
    of the isotropic mesh as accurate), each by its last cycle."""
    adapted = [entry for entry in rows if entry.get("last_cycle")]
    meshed = [entry for entry in adapted if "failed" not in entry]
    halved = [entry for entry in meshed if entry["isotropic_match"] is None
              or entry["nodes"] <= 0.5 * entry["isotropic_match"]["nodes"]]
    return (f"Adaptations meshed: {len(meshed)} of {len(adapted)}. Of those, with at most half the nodes of the "
            f"fewest-node isotropic mesh as accurate (or more accurate than every isotropic mesh): "
            f"{len(halved)} of {len(meshed)}.")


if __name__ == "__main__":
    main()

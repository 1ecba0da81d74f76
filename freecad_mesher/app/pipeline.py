"""The whole data path for one shape, independent of any document (so a failure touches none):

inventory -> tagged tessellation -> fcm-tet subprocess -> snapping and curving -> VolumeMesh
"""
import os
import tempfile

from ..core.errors import InvalidParameterError, MesherCrashedError, MeshingError
from ..core.medit import read_mesh, write_mesh
from ..core.native_runner import run_mesher
from .inventory import take_inventory
from .self_check import check_volume_mesh, small_feature_hint
from .tessellation import tessellate
from .volume_mesh import build_volume_mesh


def mesh_shape(shape, parameters, progress=None, should_cancel=None, executable=None, work_dir=None):
    """Mesh `shape` with `parameters` (MeshParameters); returns a VolumeMesh or raises MeshingError.

    work_dir keeps the exchange files (input.mesh, output.mesh, local_sizes.txt) for inspection;
    by default they go to a temporary folder that is removed afterwards.
    """
    report = progress or (lambda *args: None)
    report("inventory", 0, 1, "reading the B-rep")
    inventory = take_inventory(shape, parameters.fragment_overlaps)
    local_sizes = meshed_local_sizes(inventory, parameters.local_sizes)
    parameters.check_size_for(sum(solid.Volume for solid in inventory.solids), _finer_solids(inventory, local_sizes))
    report("tessellation", 0, 1, "tessellating faces and edges")
    surface = tessellate(inventory, parameters.max_size)
    if work_dir is not None:
        os.makedirs(work_dir, exist_ok=True)
        return _mesh_in(work_dir, inventory, surface, local_sizes, parameters, report, should_cancel, executable)
    with tempfile.TemporaryDirectory(prefix="freecad_mesher_") as folder:
        return _mesh_in(folder, inventory, surface, local_sizes, parameters, report, should_cancel, executable)


def meshed_local_sizes(inventory, local_sizes):
    """The user's (kind, index, size) regions on the entities of the shape meshed; an index the
    part does not have is an InvalidParameterError naming it."""
    counts = {"Solid": len(inventory.source.Solids), "Face": len(inventory.source.Faces),
              "Edge": len(inventory.source.Edges), "Vertex": len(inventory.source.Vertexes)}
    meshed = []
    for kind, index, size in local_sizes:
        if index > counts[kind]:
            raise InvalidParameterError(
                f"local size for {kind}{index}: the part has {counts[kind]} {kind.lower()}(s)")
        meshed += [(kind, number, size) for number in inventory.meshed_numbers(kind, index)]
    return meshed


def _finer_solids(inventory, local_sizes):
    """(name, volume, size) of each meshed solid with a local size below max_size."""
    sizes = {}
    for kind, number, size in local_sizes:
        if kind == "Solid":
            sizes[number] = min(size, sizes.get(number, size))
    return [(f"Solid{n}", inventory.solids[n - 1].Volume, size) for n, size in sorted(sizes.items())]


def _mesh_in(folder, inventory, surface, local_sizes, parameters, report, should_cancel, executable):
    input_path = os.path.join(folder, "input.mesh")
    output_path = os.path.join(folder, "output.mesh")
    arguments = [input_path, output_path, *parameters.native_arguments()]
    try:
        write_mesh(input_path, surface.to_medit())
        if local_sizes:
            sizes_path = os.path.join(folder, "local_sizes.txt")
            with open(sizes_path, "w", encoding="ascii") as out:
                out.writelines(f"{kind} {number} {size!r}\n" for kind, number, size in local_sizes)
            arguments += ["--local-sizes", sizes_path]
    except OSError as error:
        raise MeshingError(
            f"cannot write the mesher input in {folder}: {error}; free disk space there or "
            f"point TMPDIR elsewhere") from None
    stats = run_mesher(
        arguments,
        executable=executable,
        progress=report,
        should_cancel=should_cancel,
        time_limit_s=parameters.time_limit_s,
        memory_limit_mb=parameters.memory_limit_mb,
    )
    native_mesh = read_mesh(output_path)
    if len(native_mesh.tetrahedra) == 0:
        raise MesherCrashedError("the mesher returned no tetrahedra")
    report("snapping", 0, 1, "snapping boundary nodes onto the CAD")
    stats["tessellation_deflection"] = surface.deflection
    stats["psc_triangles"] = len(surface.triangles)
    try:
        volume_mesh = build_volume_mesh(native_mesh, inventory, parameters.element_order, stats)
        per_solid = check_volume_mesh(volume_mesh, inventory)
    except MeshingError as error:
        raise type(error)(f"{error}{small_feature_hint(inventory.edges, parameters.min_size)}") from None
    stats["mesh_volume"] = sum(per_solid.values())
    stats["cad_volume"] = sum(solid.Volume for solid in inventory.solids)
    if len(inventory.solids) > 1:
        stats["mesh_volume_per_solid"] = per_solid
        stats["cad_volume_per_solid"] = {n: s.Volume for n, s in enumerate(inventory.solids, start=1)}
        stats["interface_faces"] = [f"Face{k}" for k in sorted(
            {k for n in inventory.interface_faces for k in inventory.source_names("Face", n)})]
    volume_mesh.inventory = inventory
    return volume_mesh

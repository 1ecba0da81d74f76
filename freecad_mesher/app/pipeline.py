"""The whole data path for one shape, independent of any document (so a failure touches none):

inventory -> tagged tessellation -> fcm-tet subprocess -> snapping and curving -> VolumeMesh
"""
import os
import tempfile

from ..core.errors import MesherCrashedError, MeshingError
from ..core.medit import read_mesh, write_mesh
from ..core.native_runner import run_mesher
from .inventory import take_inventory
from .self_check import check_volume_mesh, small_feature_hint
from .shape_checks import check_shape
from .tessellation import tessellate
from .volume_mesh import build_volume_mesh


def mesh_shape(shape, parameters, progress=None, should_cancel=None, executable=None, work_dir=None):
    """Mesh `shape` with `parameters` (MeshParameters); returns a VolumeMesh or raises MeshingError.

    work_dir keeps the exchange files (input.mesh, output.mesh) for inspection; by default they
    go to a temporary folder that is removed afterwards.
    """
    report = progress or (lambda *args: None)
    report("inventory", 0, 1, "reading the B-rep")
    inventory = take_inventory(shape)
    check_shape(inventory, parameters)
    parameters.check_size_for(inventory.solids[0].Volume)
    report("tessellation", 0, 1, "tessellating faces and edges")
    surface = tessellate(inventory, parameters.max_size)
    if work_dir is not None:
        os.makedirs(work_dir, exist_ok=True)
        return _mesh_in(work_dir, inventory, surface, parameters, report, should_cancel, executable)
    with tempfile.TemporaryDirectory(prefix="freecad_mesher_") as folder:
        return _mesh_in(folder, inventory, surface, parameters, report, should_cancel, executable)


def _mesh_in(folder, inventory, surface, parameters, report, should_cancel, executable):
    input_path = os.path.join(folder, "input.mesh")
    output_path = os.path.join(folder, "output.mesh")
    try:
        write_mesh(input_path, surface.to_medit())
    except OSError as error:
        raise MeshingError(
            f"cannot write the mesher input in {folder}: {error}; free disk space there or "
            f"point TMPDIR elsewhere") from None
    stats = run_mesher(
        [input_path, output_path, *parameters.native_arguments()],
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
        stats["mesh_volume"] = check_volume_mesh(volume_mesh, inventory.solids[0].Volume,
                                                 inventory.diagonal)
    except MeshingError as error:
        raise type(error)(f"{error}{small_feature_hint(inventory.edges, parameters.min_size)}") from None
    stats["cad_volume"] = inventory.solids[0].Volume
    return volume_mesh


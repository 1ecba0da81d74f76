"""The anisotropic data path for one shape (the isotropic one is pipeline.mesh_shape):

inventory -> tagged tessellation -> metric field files -> fcm-aniso subprocess (star sets,
native/aniso) -> snapping and curving -> VolumeMesh, touching no document.

`metric` is any form core/metric.py accepts: a 3x3 SPD tensor in mm^-2 (nested list or numpy
array), a path to a MEDIT .sol file next to its background .mesh, a callable f(x, y, z) -> 3x3
(sampled on a background grid over the part), or a MetricField (for example the one
app/adaptation.py derives from a CalculiX result).
"""
import os
import tempfile
from pathlib import Path

from ..core.errors import MesherCrashedError, MeshingError
from ..core.medit import read_mesh, write_mesh
from ..core.metric import metric_field_from
from ..core.native_runner import run_mesher
from .inventory import take_inventory
from .self_check import check_volume_mesh, small_feature_hint
from .tessellation import tessellate
from .volume_mesh import build_volume_mesh

ANISO_EXECUTABLE = Path(__file__).resolve().parents[2] / "native" / "build" / "aniso" / "fcm-aniso"


def mesh_shape_anisotropic(shape, parameters, metric, progress=None, should_cancel=None, executable=None,
                           work_dir=None):
    """Mesh `shape` so that its edges have unit length in `metric`; returns a VolumeMesh.

    `parameters` (MeshParameters) gives the element order, seed, limits, and the tessellation
    size of the CAD surface (max_size); sizes inside come from the metric alone.
    """
    report = progress or (lambda *args: None)
    field = metric_field_from(metric)
    report("inventory", 0, 1, "reading the B-rep")
    inventory = take_inventory(shape)
    report("tessellation", 0, 1, "tessellating faces and edges")
    surface = tessellate(inventory, parameters.max_size)
    if work_dir is not None:
        os.makedirs(work_dir, exist_ok=True)
        return _mesh_in(work_dir, inventory, surface, field, parameters, report, should_cancel, executable)
    with tempfile.TemporaryDirectory(prefix="freecad_mesher_aniso_") as folder:
        return _mesh_in(folder, inventory, surface, field, parameters, report, should_cancel, executable)


def _mesh_in(folder, inventory, surface, field, parameters, report, should_cancel, executable):
    input_path = os.path.join(folder, "input.mesh")
    output_path = os.path.join(folder, "output.mesh")
    box = inventory.shape.BoundBox
    try:
        write_mesh(input_path, surface.to_medit())
        metric_arguments = field.native_arguments(folder, (box.XMin, box.YMin, box.ZMin),
                                                  (box.XMax, box.YMax, box.ZMax))
    except OSError as error:
        raise MeshingError(
            f"cannot write the mesher input in {folder}: {error}; free disk space there or "
            f"point TMPDIR elsewhere") from None
    stats = run_mesher(
        [input_path, output_path, *metric_arguments, "--seed", str(parameters.seed),
         "--max-vertices", str(max(1000, parameters.max_tets // 3))],
        executable=executable or ANISO_EXECUTABLE,
        progress=report,
        should_cancel=should_cancel,
        time_limit_s=parameters.time_limit_s,
        memory_limit_mb=parameters.memory_limit_mb,
    )
    native_mesh = read_mesh(output_path)
    if len(native_mesh.tetrahedra) == 0:
        raise MesherCrashedError("the anisotropic mesher returned no tetrahedra")
    report("snapping", 0, 1, "snapping boundary nodes onto the CAD")
    stats["psc_triangles"] = len(surface.triangles)
    try:
        volume_mesh = build_volume_mesh(native_mesh, inventory, parameters.element_order, stats)
        stats["mesh_volume"] = check_volume_mesh(volume_mesh, inventory.solids[0].Volume, inventory.diagonal)
    except MeshingError as error:
        raise type(error)(f"{error}{small_feature_hint(inventory.edges, parameters.min_size)}") from None
    stats["cad_volume"] = inventory.solids[0].Volume
    return volume_mesh

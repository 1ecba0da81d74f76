"""The scripting API: the calls a macro, a FEM set-up script and the GUI commands all use."""
import json
from dataclasses import dataclass

import FreeCAD

from ..core.errors import InvalidGeometryError, InvalidParameterError, MeshingError
from ..core.mesh_warnings import mesh_warnings
from ..core.parameters import MeshParameters
from .adaptation import ResultMetric, result_metric
from .femmesh_quality import femmesh_quality
from .femmesh_writer import build_femmesh
from .mesh_object import (create_mesh_object, interleaved_size_field, is_interleaved_mesh, metric_argument,
                          store_algorithm)
from .mesh_regions import add_edge_and_vertex_groups, group_plan, local_sizes_of, named_groups_of
from . import preferences
from .pipeline import mesh_shape


def make_mesh(doc, part_obj, max_size, element_order="2nd", analysis=None, progress=None,
              should_cancel=None, algorithm="interleaved", metric=None, **criteria):
    """Create a mesh object for `part_obj`, mesh it, put it in `analysis` (replacing that
    analysis's mesh) and return it.

    max_size is a length in mm, or a string or Quantity with units ("5 mm"). Further criteria:
    min_size, facet_distance, facet_radius_edge, radius_edge_ratio, seed, size_from_curvature
    (elements per 2 pi radians on curved faces, default 12, 0 = off), max_tets,
    time_limit_s, memory_limit_mb, local_sizes=[("Solid", 2, 1.5), ("Face", 3, "0.5 mm")],
    size_field (a MEDIT .sol file of sizes, see core/size_field.py), fragment_overlaps (see README). algorithm="anisotropic" meshes with the star-set mesher,
    whose sizes come from `metric` (a 3x3 tensor in mm^-2, a MEDIT .sol file, see
    core/metric.py; or a FEM result object or app/adaptation.ResultMetric, whose field the
    metric follows, with sizes in [min_size, max_size]). On failure MeshingError is raised and the document is left as it was.
    """
    parameters = MeshParameters.from_kwargs(
        _millimetres("max_size", max_size), element_order, **_lengths_in_mm(criteria))
    _size_field_file(parameters.size_field)  # one the document cannot keep fails before meshing
    shape = _shape_of(part_obj)
    metric = _checked_metric(algorithm, metric)
    volume_mesh = MeshRequest(shape, parameters, preferences.executable_path() or None,
                              _mesher_metric(metric, parameters)).run(progress, should_cancel)
    femmesh = _femmesh(volume_mesh, group_plan(volume_mesh, analysis, part_obj), {})
    obj = _new_mesh_object(doc, part_obj, parameters, algorithm, metric)
    try:
        _store_result(obj, femmesh, volume_mesh)
        if analysis is not None:
            add_to_analysis(analysis, obj)
    except Exception:
        doc.removeObject(obj.Name)
        raise
    return obj


def make_mesh_object(doc, part_obj, max_size, element_order="2nd", algorithm="interleaved",
                     metric=None, **criteria):
    """Create the mesh object with validated parameters, without meshing (remesh meshes it)."""
    parameters = MeshParameters.from_kwargs(
        _millimetres("max_size", max_size), element_order, **_lengths_in_mm(criteria))
    _size_field_file(parameters.size_field)
    _shape_of(part_obj)
    return _new_mesh_object(doc, part_obj, parameters, algorithm, _checked_metric(algorithm, metric))


def add_to_analysis(analysis, mesh_obj):
    """Make mesh_obj the analysis's only mesh (the others stay in the document)."""
    group = [member for member in analysis.Group if not member.isDerivedFrom("Fem::FemMeshObject")]
    analysis.Group = group + [mesh_obj]


def quality_of(mesh_obj):
    """QualityReport of any FEM mesh object's tetrahedra (ours, Gmsh's, Netgen's); None if it has none."""
    return femmesh_quality(mesh_obj.FemMesh)


def remesh(mesh_obj, progress=None, should_cancel=None):
    """Mesh again from the object's properties; on failure the previous mesh is kept.

    The two halves are public for callers that mesh in a worker thread (the task panel):
    compute_mesh touches no document, store_mesh must run in FreeCAD's main thread.
    """
    store_mesh(mesh_obj, compute_mesh(mesh_obj, progress, should_cancel))
    return mesh_obj


@dataclass
class MeshRequest:
    """What one meshing run needs, detached from the document: safe to run in a worker thread."""
    shape: object  # a copy of the part's shape
    parameters: MeshParameters
    executable: str = None  # None: $FREECAD_MESHER_EXECUTABLE or the build tree
    metric: object = None  # None: the interleaved mesher; else the anisotropic one's metric

    def run(self, progress=None, should_cancel=None):
        """The VolumeMesh, its face nodes checked against FreeCAD's own search (here, in the
        worker thread of a GUI run: seconds on a part of a few thousand boundary nodes)."""
        return mesh_shape(self.shape, self.parameters, progress=progress, should_cancel=should_cancel,
                          executable=self.executable, metric=self.metric, check_face_nodes=True)


def prepare_mesh(mesh_obj):
    """Read the object's parameters and copy its shape (main thread); run the result anywhere."""
    parameters = parameters_of(mesh_obj)
    if mesh_obj.Shape is None:
        raise InvalidGeometryError(f"{mesh_obj.Label} has no Shape to mesh")
    metric = None
    if mesh_obj.Algorithm == "Anisotropic":
        metric = _mesher_metric(metric_argument(mesh_obj), parameters)
    return MeshRequest(_shape_of(mesh_obj.Shape).copy(), parameters,
                       preferences.executable_path() or None, metric)


def parameters_of(mesh_obj):
    """The MeshParameters the object's properties describe (validated)."""
    if not is_interleaved_mesh(mesh_obj):
        raise MeshingError(f"{mesh_obj.Label} is not a mesh object of this mesher")
    return MeshParameters(
        max_size=mesh_obj.MaxSize.getValueAs("mm").Value,
        element_order=mesh_obj.ElementOrder,
        min_size=_auto(mesh_obj.MinSize),
        facet_distance=_auto(mesh_obj.FacetDistance),
        facet_radius_edge=mesh_obj.FacetRadiusEdge,
        radius_edge_ratio=mesh_obj.RadiusEdgeRatio,
        seed=mesh_obj.Seed,
        size_from_curvature=mesh_obj.SizeFromCurvature,
        local_refinement_retries=mesh_obj.LocalRefinementRetries,
        local_sizes=local_sizes_of(mesh_obj),
        size_field=interleaved_size_field(mesh_obj.Algorithm, mesh_obj.SizeFieldFile),
    )


def compute_mesh(mesh_obj, progress=None, should_cancel=None):
    """Run the whole meshing path for the object's Shape and properties; returns a VolumeMesh."""
    return prepare_mesh(mesh_obj).run(progress, should_cancel)


def store_mesh(mesh_obj, volume_mesh):
    """Write a computed VolumeMesh into the object (FemMesh, groups, statistics)."""
    named_groups = named_groups_of(mesh_obj)
    plan = group_plan(volume_mesh, _analysis_of(mesh_obj), mesh_obj.Shape, named_groups)
    _store_result(mesh_obj, _femmesh(volume_mesh, plan, named_groups), volume_mesh)


def _femmesh(volume_mesh, plan, named_groups):
    femmesh = build_femmesh(volume_mesh, plan)
    add_edge_and_vertex_groups(femmesh, volume_mesh, named_groups)
    return femmesh


def _new_mesh_object(doc, part_obj, parameters, algorithm, metric):
    obj = create_mesh_object(doc)
    try:
        store_algorithm(obj, algorithm, metric)
    except MeshingError:
        doc.removeObject(obj.Name)
        raise
    obj.Shape = part_obj
    _store_parameters(obj, parameters)
    return obj


def _store_parameters(obj, parameters):
    # A default that follows max_size is stored as 0 ("auto"), so it keeps following MaxSize.
    defaults = MeshParameters(max_size=parameters.max_size, local_sizes=parameters.local_sizes,
                              size_field=parameters.size_field)
    obj.MaxSize = parameters.max_size
    obj.SizeFieldFile = _size_field_file(parameters.size_field)
    obj.MinSize = 0.0 if parameters.min_size == defaults.min_size else parameters.min_size
    obj.FacetDistance = (0.0 if parameters.facet_distance == defaults.facet_distance
                         else parameters.facet_distance)
    obj.FacetRadiusEdge = parameters.facet_radius_edge
    obj.RadiusEdgeRatio = parameters.radius_edge_ratio
    obj.Seed = parameters.seed
    obj.SizeFromCurvature = parameters.size_from_curvature
    obj.LocalRefinementRetries = parameters.local_refinement_retries
    obj.ElementOrder = parameters.element_order


def _store_result(obj, femmesh, volume_mesh):
    obj.FemMesh = femmesh
    warnings = mesh_warnings(volume_mesh.native_stats)
    statistics = {"quality": volume_mesh.quality.as_dict(), "native": volume_mesh.native_stats,
                  "nodes": len(volume_mesh.nodes), "volumes": len(volume_mesh.volumes),
                  "warnings": warnings}
    obj.MeshStatistics = json.dumps(statistics)
    FreeCAD.Console.PrintMessage(
        f"{obj.Label}: {len(volume_mesh.nodes)} nodes, {volume_mesh.quality.summary()}\n")
    for warning in warnings:
        FreeCAD.Console.PrintWarning(f"{obj.Label}: {warning}\n")


def _analysis_of(obj):
    for parent in obj.InList:
        if parent.isDerivedFrom("Fem::FemAnalysis"):
            return parent
    return None


def _checked_metric(algorithm, metric):
    """The metric the anisotropic mesher gets (None for the interleaved one), checked early."""
    if str(algorithm).lower() != "anisotropic":
        if metric is not None:
            raise InvalidParameterError("metric= applies to algorithm='anisotropic' only")
        return None
    return result_metric(metric) or metric


def _mesher_metric(metric, parameters):
    """A metric fcm-aniso can read: one from a FEM result is derived here, in the main thread
    (it reads the result object), for sizes in [min_size, max_size]."""
    if isinstance(metric, ResultMetric):
        return metric.metric_field(parameters.max_size, parameters.min_size)
    return metric


def _size_field_file(size_field):
    """The .sol path the mesh object keeps for `size_field` ("" for none); a field that is no
    file is refused by name, since the document could not mesh it again."""
    if size_field is None:
        return ""
    if getattr(size_field, "path", None) is None:
        raise InvalidParameterError(
            "a size field that was not read from a file (a function, or a field built in memory) "
            "cannot be kept in the document: write it into a MEDIT .sol file (a function with "
            "freecad_mesher.write_size_field(function, part, path)) and pass the path "
            "(pipeline.mesh_shape takes the field itself)")
    return size_field.path


def _shape_of(part_obj):
    shape = getattr(part_obj, "Shape", None)
    if shape is None:
        raise InvalidGeometryError(
            f"{getattr(part_obj, 'Label', part_obj)!r} has no Shape: pass a Part object (e.g. doc.Box)")
    return shape


def _auto(length):
    value = length.getValueAs("mm").Value
    return value if value > 0 else None


def _millimetres(name, value):
    if isinstance(value, (str, FreeCAD.Units.Quantity)):
        try:
            return FreeCAD.Units.Quantity(value).getValueAs("mm").Value
        except (ValueError, ArithmeticError) as error:
            raise InvalidParameterError(f"{name} must be a length, got {value!r}: {error}") from None
    return value


_LENGTH_CRITERIA = ("min_size", "facet_distance")


def _lengths_in_mm(criteria):
    converted = {key: _millimetres(key, value) if key in _LENGTH_CRITERIA else value
                 for key, value in criteria.items()}
    if "local_sizes" in converted:
        converted["local_sizes"] = [_local_size_in_mm(entry) for entry in converted["local_sizes"]]
    return converted


def _local_size_in_mm(entry):
    if isinstance(entry, (tuple, list)) and len(entry) == 3:
        kind, index, size = entry
        return (kind, index, _millimetres(f"local size of {kind}{index}", size))
    return entry  # MeshParameters names what is wrong with it

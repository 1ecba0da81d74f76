"""The mesh document object: a Fem::FemMeshObjectPython that CalculiX analyses use directly.

It re-meshes only when asked (make_mesh, remesh, the task panel's Apply), as FreeCAD's own mesh
objects do; a recompute never starts the mesher.

Besides the interleaved mesher's parameters it carries what FreeCAD FEM's Gmsh object carries and
users know from it: `MeshRegionList` (ObjectsFem.makeMeshRegion objects: a local size on faces,
edges, vertices or solids) and `MeshGroupList` (ObjectsFem.makeMeshGroup objects: named sets of
faces or solids). Both makeMeshRegion and makeMeshGroup, in 0.20 as in 1.0 and 1.1, append to
exactly these App::PropertyLinkList properties of the base mesh, so they accept our object.

The interleaved mesher also reads `SizeFieldFile`: an optional MEDIT .sol of sizes (core/size_field.py).

The anisotropic mesher reads `Algorithm` and the metric: `MetricSource` chooses one of
- "Constant sizes": `MetricSizes` (h_x, h_y, h_z in mm along the part's X, Y, Z axes), the metric
  M = diag(1/h_x^2, 1/h_y^2, 1/h_z^2) in mm^-2; a rotated constant metric is given as a .sol file;
- "MEDIT .sol file": `MetricFile`, a .sol with its background .mesh beside it (same stem);
- "CalculiX result": `MetricResult`, a FEM result object of the analysis; the metric bounds the
  interpolation error of its `MetricResultField` (von Mises stress or displacement) to
  `MetricTargetError` times the field's peak, with sizes in [MinSize, MaxSize] growing at most by
  `MetricGradation` (app/adaptation.ResultMetric).
metric_argument(obj) turns them into the `metric=` argument of make_mesh/make_mesh_object and
store_algorithm(obj, algorithm, metric) writes such an argument into them.
"""
import json
import os

import FreeCAD

from ..core.errors import InvalidParameterError
from ..core.metric import ConstantMetric, MetricField
from .adaptation import (DEFAULT_GRADATION, DEFAULT_RELATIVE_ERROR, DEFAULT_RESULT_FIELD, RESULT_FIELDS,
                         ResultMetric, result_metric)

MESH_OBJECT_TYPE = "FemMesher::InterleavedMesh"
# FreeCAD 1.0 has a mesh base type with a built-in `Shape` link; 0.20 gets our own property.
_SHAPE_BASE_TYPE = "Fem::FemMeshShapeBaseObjectPython"
_PLAIN_MESH_TYPE = "Fem::FemMeshObjectPython"

ALGORITHMS = ("Interleaved", "Anisotropic")
METRIC_SOURCES = ("Constant sizes", "MEDIT .sol file", "CalculiX result")

# The GUI layer registers its view provider here (app never imports the GUI).
_view_provider_factory = None


def register_view_provider(factory):
    global _view_provider_factory
    _view_provider_factory = factory


class StatelessProxy:
    """A document or view proxy whose state lives entirely in properties: nothing to pickle.
    Both protocols: FreeCAD 0.20 calls __getstate__/__setstate__, 1.x calls dumps/loads."""

    def __getstate__(self):
        return None

    def __setstate__(self, state):
        return None

    def dumps(self):
        return None

    def loads(self, state):
        return None


class InterleavedMeshProxy(StatelessProxy):
    """Python proxy: the meshing parameters live in document properties, persisted in the FCStd."""

    Type = MESH_OBJECT_TYPE

    def __init__(self, obj):
        obj.Proxy = self
        self.attach_properties(obj)

    @staticmethod
    def attach_properties(obj):
        def add(type_name, name, group, tooltip, value):
            if name not in obj.PropertiesList:
                obj.addProperty(type_name, name, group, tooltip)
                setattr(obj, name, value)

        if "Shape" not in obj.PropertiesList:
            obj.addProperty("App::PropertyLinkGlobal", "Shape", "Base", "The part (solid) to mesh")
        add("App::PropertyLength", "MaxSize", "Mesher", "Maximum element edge length", 0.0)
        add("App::PropertyLength", "MinSize", "Mesher",
            "No refinement below this edge length (0 = MaxSize / 50)", 0.0)
        add("App::PropertyLength", "FacetDistance", "Mesher",
            "Maximum distance between boundary facets and the CAD surface (0 = MaxSize / 10)", 0.0)
        add("App::PropertyFloat", "FacetRadiusEdge", "Mesher",
            "Boundary facet circumradius over shortest edge, at least 1", 2.0)
        add("App::PropertyFloat", "RadiusEdgeRatio", "Mesher",
            "Tetrahedron circumradius over shortest edge, at least 1", 2.0)
        add("App::PropertyInteger", "Seed", "Mesher", "Seed of every random choice (same seed, same mesh)", 0)
        add("App::PropertyFloat", "SizeFromCurvature", "Mesher",
            "Elements per 2 pi radians on curved faces: a hole of radius R gets edges of at most "
            "2 pi R / this, not below MaxSize / 10 (Gmsh's MeshSizeFromCurvature; 0 = off)", 12.0)
        add("App::PropertyInteger", "LocalRefinementRetries", "Mesher",
            "Times the part is meshed again, refined where elements turned inside out on the CAD or "
            "nodes missed their face (0 = report such a defect as an error at once)", 2)
        add("App::PropertyFile", "SizeFieldFile", "Mesher",
            "Optional MEDIT .sol file of sizes (mm) at the vertices of the .mesh file of the same name "
            "beside it: the interleaved mesher keeps edges below it too (freecad_mesher.write_size_field)", "")

        def add_choice(name, group, tooltip, choices, value=None):
            if name not in obj.PropertiesList:
                obj.addProperty("App::PropertyEnumeration", name, group, tooltip)
                setattr(obj, name, list(choices))
                setattr(obj, name, value or choices[0])

        add_choice("ElementOrder", "Mesher", "1st: tet4, 2nd: tet10 with mid-nodes on the CAD",
                   ("1st", "2nd"), "2nd")
        add("App::PropertyString", "MeshStatistics", "Mesher", "Quality of the last mesh (JSON)", "")
        obj.setEditorMode("MeshStatistics", 1)
        add("App::PropertyLinkList", "MeshRegionList", "Base",
            "Mesh regions of the mesh (local element sizes; ObjectsFem.makeMeshRegion)", [])
        add("App::PropertyLinkList", "MeshGroupList", "Base",
            "Mesh groups of the mesh (named sets written into the FemMesh; ObjectsFem.makeMeshGroup)", [])
        add_choice("Algorithm", "Mesher",
                   "Interleaved: isotropic Delaunay refinement + optimisation. Anisotropic: star sets "
                   "in the metric below", ALGORITHMS)
        add_choice("MetricSource", "Anisotropic metric", "Where the anisotropic mesher's metric comes from",
                   METRIC_SOURCES)
        add("App::PropertyVector", "MetricSizes", "Anisotropic metric",
            "Constant metric: wanted edge lengths (mm) along X, Y and Z", FreeCAD.Vector(0, 0, 0))
        add("App::PropertyFile", "MetricFile", "Anisotropic metric",
            "MEDIT .sol metric file; its background mesh is the .mesh file of the same name beside it", "")
        add("App::PropertyLink", "MetricResult", "Anisotropic metric",
            "FEM result object (CalculiX) the metric is derived from", None)
        add_choice("MetricResultField", "Anisotropic metric",
                   "Nodal field of MetricResult whose interpolation error the metric bounds",
                   tuple(RESULT_FIELDS))
        add("App::PropertyFloat", "MetricTargetError", "Anisotropic metric",
            "Interpolation error the metric from MetricResult aims at, as a fraction of the "
            "field's peak (sizes between MinSize and MaxSize)", DEFAULT_RELATIVE_ERROR)
        add("App::PropertyFloat", "MetricGradation", "Anisotropic metric",
            "Largest ratio between the sizes from MetricResult at two points one unit of metric "
            "length apart (above 1)", DEFAULT_GRADATION)

    def execute(self, obj):
        pass  # meshing runs on explicit request only

    def onDocumentRestored(self, obj):
        self.attach_properties(obj)


def create_mesh_object(doc, name="FEMMeshInterleaved"):
    type_name = _SHAPE_BASE_TYPE if _SHAPE_BASE_TYPE in doc.supportedTypes() else _PLAIN_MESH_TYPE
    obj = doc.addObject(type_name, name)
    InterleavedMeshProxy(obj)
    if FreeCAD.GuiUp and _view_provider_factory is not None:
        _view_provider_factory(obj.ViewObject)
    return obj


def is_interleaved_mesh(obj):
    return getattr(getattr(obj, "Proxy", None), "Type", None) == MESH_OBJECT_TYPE


def metric_argument(obj):
    """The `metric=` argument the object's metric properties describe (see metric_from)."""
    return metric_from(obj.Label, obj.MetricSource, tuple(obj.MetricSizes), obj.MetricFile, obj.MetricResult,
                       obj.MetricTargetError, obj.MetricResultField, obj.MetricGradation)


def metric_from(label, source, sizes, path, result, relative_error=DEFAULT_RELATIVE_ERROR,
                field=DEFAULT_RESULT_FIELD, gradation=DEFAULT_GRADATION):
    """The `metric=` argument of one of METRIC_SOURCES, checked: a 3x3 tensor (nested lists,
    mm^-2) from three sizes in mm, the path of a .sol file, or a ResultMetric of the FEM result."""
    if source == "Constant sizes":
        if not all(size > 0 for size in sizes):
            raise InvalidParameterError(
                f"{label}: MetricSizes must be three positive lengths (mm along X, Y, Z), got "
                f"({', '.join(f'{size:g}' for size in sizes)})")
        return sizes_to_tensor(sizes)
    if source == "MEDIT .sol file":
        if not path or not os.path.isfile(path):
            raise InvalidParameterError(f"{label}: MetricFile {path!r} is not a file: choose a MEDIT .sol file")
        return path
    if result is None:
        raise InvalidParameterError(f"{label}: MetricResult is empty: choose the CalculiX result "
                                    f"the metric is derived from")
    try:
        return ResultMetric(result, relative_error, field, gradation)
    except InvalidParameterError as error:
        raise InvalidParameterError(f"{label}: {error}") from None


def sizes_to_tensor(sizes):
    """Metric tensor (mm^-2) whose unit edges are `sizes` (mm) long along X, Y and Z."""
    return [[1.0 / sizes[row] ** 2 if row == column else 0.0 for column in range(3)] for row in range(3)]


def interleaved_size_field(algorithm, size_field_file):
    """The size field argument of an object's `SizeFieldFile`: None for none, and for the
    anisotropic mesher, whose sizes come from the metric (the file stays for a switch back)."""
    return (size_field_file or None) if algorithm != "Anisotropic" else None


def store_algorithm(obj, algorithm, metric=None):
    """Write make_mesh_object's `algorithm=` ("interleaved", "anisotropic") and `metric=` into the
    object's properties, so that remesh and the panel find them; metric_argument reads them back.
    A metric the document cannot hold is refused by name."""
    chosen = {name.lower(): name for name in ALGORITHMS}.get(str(algorithm).lower())
    if chosen is None:
        raise InvalidParameterError(f"algorithm must be one of {', '.join(n.lower() for n in ALGORITHMS)}, "
                                    f"got {algorithm!r}")
    if chosen == "Anisotropic" and metric is None:
        raise InvalidParameterError("algorithm='anisotropic' needs metric=: a 3x3 tensor (mm^-2), "
                                    "a .sol file or a CalculiX result object")
    if metric is not None:
        _store_metric(obj, metric)
    obj.Algorithm = chosen


def _store_metric(obj, metric):
    if isinstance(metric, (str, os.PathLike)):
        obj.MetricSource, obj.MetricFile = "MEDIT .sol file", os.fspath(metric)
    elif (from_result := result_metric(metric)) is not None:
        obj.MetricSource, obj.MetricResult = "CalculiX result", from_result.result
        obj.MetricTargetError, obj.MetricResultField = from_result.relative_error, from_result.field
        obj.MetricGradation = from_result.gradation
    elif isinstance(metric, MetricField) and not isinstance(metric, ConstantMetric):
        raise InvalidParameterError(
            f"a {type(metric).__name__} cannot be kept in the document: write it as a MEDIT .sol "
            f"file (BackgroundMetric.write, core/metric.py) and pass the file's path, or pass the "
            f"FEM result object it comes from")
    elif callable(metric):
        raise InvalidParameterError(
            "a metric given as a function cannot be kept in the document: sample it into a MEDIT "
            ".sol file (freecad_mesher.core.metric) and pass the file's path")
    else:
        tensor = metric.tensor if isinstance(metric, ConstantMetric) else metric
        obj.MetricSource, obj.MetricSizes = "Constant sizes", FreeCAD.Vector(*_diagonal_sizes(tensor))


def _diagonal_sizes(tensor):
    """Edge lengths along X, Y, Z of a diagonal metric tensor (mm^-2)."""
    try:
        rows = [[float(value) for value in row] for row in tensor]
    except (TypeError, ValueError):
        rows = []
    if len(rows) != 3 or any(len(row) != 3 for row in rows):
        raise InvalidParameterError(f"a constant metric must be a 3x3 tensor (mm^-2), got {tensor!r}")
    if any(rows[i][j] != 0.0 for i in range(3) for j in range(3) if i != j):
        raise InvalidParameterError(
            "the mesh object keeps a constant metric as sizes along X, Y and Z, so its tensor must "
            f"be diagonal, got {rows}; give a rotated metric as a MEDIT .sol file")
    if not all(rows[i][i] > 0.0 for i in range(3)):
        raise InvalidParameterError(f"a metric tensor must be positive definite, got diagonal "
                                    f"{[rows[i][i] for i in range(3)]}")
    return [rows[i][i] ** -0.5 for i in range(3)]


# The anisotropic mesher's STATS keys that have a better name for users than their own.
_METRIC_LABELS = {
    "metric_edge_share_in_range": "Edges of metric length in [0.71, 1.41]",
    "metric_quality_min": "Quality in the metric, smallest",
    "metric_quality_mean": "Quality in the metric, mean",
    "inconsistent_stars": "Inconsistent stars at the end",
}


def metric_measures(obj):
    """(label, value) rows of the measures in the metric that the object's MeshStatistics holds:
    its "metric" entry and the mesher's STATS keys about the metric (fcm-aniso's metric_*, e.g.
    the edge-length share in [0.71, 1.41] and the quality in the metric, and inconsistent_stars);
    [] for an isotropic mesh or another mesher's object."""
    try:
        statistics = json.loads(getattr(obj, "MeshStatistics", "") or "{}")
    except ValueError:
        return []
    measures = dict(statistics.get("metric") or {})
    measures.update({key: value for key, value in (statistics.get("native") or {}).items()
                     if ("metric" in key or key in _METRIC_LABELS) and key not in measures})
    return [(_METRIC_LABELS.get(key) or _sentence_case(key.replace("_", " ")), _measure_text(key, value))
            for key, value in sorted(measures.items())]


def _measure_text(key, value):
    if key.endswith("_share_in_range"):
        return f"{100.0 * value:.1f} %"
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def _sentence_case(text):
    return text[:1].upper() + text[1:]

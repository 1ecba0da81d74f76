"""Tetrahedral meshing for FreeCAD FEM: CAD part -> CalculiX-ready FemMesh.

    import freecad_mesher
    mesh = freecad_mesher.make_mesh(doc, doc.Box, max_size=5, analysis=doc.Analysis)

`make_mesh` and `remesh` need FreeCAD; the errors and `core` import in any Python.
"""
from .core.errors import (  # noqa: F401  (the public error types)
    InvalidGeometryError,
    InvalidParameterError,
    InvertedElementsError,
    MesherCrashedError,
    MesherExecutableError,
    MeshingCancelledError,
    MeshingError,
    MeshingLimitError,
    NodesOffFaceError,
)

from .core.size_field import write_size_field  # noqa: F401  (samples a size function into a file)

__version__ = "0.1.0"
_APP_API = ("make_mesh", "make_mesh_object", "remesh", "add_to_analysis", "quality_of", "prepare_mesh",
            "compute_mesh", "store_mesh", "parameters_of")


def __getattr__(name):
    # Loaded on first use so that `freecad_mesher.core` stays importable without FreeCAD.
    if name in _APP_API:
        from .app import api
        return getattr(api, name)
    raise AttributeError(f"module 'freecad_mesher' has no attribute {name!r}")

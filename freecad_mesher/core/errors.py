"""The exceptions the mesher raises: every failure a user can meet is a MeshingError.

Subclasses say which side is at fault, so scripts can react (fix the geometry, change a
parameter, install the executable) and the GUI can word its message.
"""


class MeshingError(RuntimeError):
    """Meshing failed; the message says what is wrong and what to do. The document is unchanged."""

    def reworded(self, message):
        """The same error (type and attributes) with `message`: a stage adds what it knows."""
        error = type(self)(message)
        error.__dict__.update(self.__dict__)
        return error


class InvalidParameterError(MeshingError, ValueError):
    """A meshing parameter is out of range (the message names the parameter and its value)."""


class InvalidGeometryError(MeshingError):
    """The shape cannot be meshed as given (the message names the face, edge or vertex)."""


class MesherExecutableError(MeshingError):
    """The native mesher executable is missing, not runnable or of an incompatible version."""


class MesherCrashedError(MeshingError):
    """The native mesher process died or returned no usable output."""


class MeshingCancelledError(MeshingError):
    """The user cancelled; the mesher process was stopped."""


class MeshingLimitError(MeshingError):
    """A time, memory or size limit was reached before the mesh was finished."""


class LocalDefectError(MeshingError):
    """A defect at known places that a finer mesh there may cure: `spots` ((n, 3), mm) and the size
    wanted at each (`sizes`, mm). The pipeline meshes the part again refined there
    (core/local_refinement.py) before it lets the error through."""

    def __init__(self, message, spots=(), sizes=()):
        super().__init__(message)
        self.spots, self.sizes = spots, sizes


class InvertedElementsError(LocalDefectError):
    """Elements turned inside out when their nodes were snapped or curved onto the CAD (spots at
    their centroids)."""
    defect = "elements turned inside out on the CAD"


class NodesOffFaceError(LocalDefectError):
    """Mesh nodes of a face farther from it than its tolerance, which constraints on the face
    would miss (spots at the nodes)."""
    defect = "nodes off their face"

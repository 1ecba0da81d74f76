"""The exceptions the mesher raises: every failure a user can meet is a MeshingError.

Subclasses say which side is at fault, so scripts can react (fix the geometry, change a
parameter, install the executable) and the GUI can word its message.
"""


class MeshingError(RuntimeError):
    """Meshing failed; the message says what is wrong and what to do. The document is unchanged."""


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

"""The GUI side of the anisotropic mesher: is it available in this build.

The anisotropic path is reached through the same scripting calls as the interleaved one,
`make_mesh_object(..., algorithm="anisotropic", metric=...)` and `remesh`; until api.py takes
that `algorithm=` argument, the commands and the panel say so and mesh nothing (an isotropic
mesh passed off as an anisotropic one would be worse than none).
"""
import inspect

from ..app import api

UNAVAILABLE_MESSAGE = (
    "The anisotropic mesher is not available in this build: freecad_mesher.make_mesh_object takes "
    "no algorithm= argument yet (app/anisotropic.py is not wired into app/api.py). Nothing was "
    "meshed and the document is unchanged.")


def anisotropic_mesher_available():
    return "algorithm" in inspect.signature(api.make_mesh_object).parameters

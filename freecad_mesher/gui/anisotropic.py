"""The GUI side of the anisotropic mesher: is it available in this build, and the metric measures
of an anisotropic mesh for the panel and the quality report.

The anisotropic path is reached through the same scripting calls as the interleaved one,
`make_mesh_object(..., algorithm="anisotropic", metric=...)` and `remesh`; until api.py takes
that `algorithm=` argument, the commands and the panel say so and mesh nothing (an isotropic
mesh passed off as an anisotropic one would be worse than none).
"""
import inspect
import json

from ..app import api

UNAVAILABLE_MESSAGE = (
    "The anisotropic mesher is not available in this build: freecad_mesher.make_mesh_object takes "
    "no algorithm= argument yet (app/anisotropic.py is not wired into app/api.py). Nothing was "
    "meshed and the document is unchanged.")


def anisotropic_mesher_available():
    return "algorithm" in inspect.signature(api.make_mesh_object).parameters


def metric_measures(mesh_obj):
    """(label, value) rows of the metric measures in the object's MeshStatistics: the "metric"
    entry and the mesher's STATS keys naming the metric (edge-length share in [0.71, 1.41],
    quality in the metric, ...); [] for an isotropic mesh or another mesher's object."""
    try:
        statistics = json.loads(getattr(mesh_obj, "MeshStatistics", "") or "{}")
    except ValueError:
        return []
    measures = dict(statistics.get("metric") or {})
    measures.update({key: value for key, value in (statistics.get("native") or {}).items()
                     if "metric" in key and key not in measures})
    return [(_label(key), _text(value)) for key, value in sorted(measures.items())]


def _label(key):
    text = key.replace("_", " ")
    return text[:1].upper() + text[1:]


def _text(value):
    return f"{value:.4g}" if isinstance(value, float) else str(value)

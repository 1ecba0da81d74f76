"""The scripted adaptation loop: mesh, solve with CalculiX, derive the metric from the result,
remesh anisotropically, solve again (`adapt_to_result`).

    from freecad_mesher.app.adaptation_loop import adapt_to_result
    steps = adapt_to_result(doc, doc.Analysis, doc.Plate, max_size=4, cycles=2)
    for step in steps:
        print(step.mesh.Label, step.nodes, step.peak_von_mises)

Every step's mesh object and result stay in the document (the analysis holds the last mesh), so
the steps can be compared; each anisotropic mesh object keeps its result as `MetricResult`, so
`remesh` re-derives the same metric.
"""
import os
import tempfile
import time
from dataclasses import dataclass

from ..core.errors import InvalidParameterError
from .adaptation import DEFAULT_GRADATION, DEFAULT_RELATIVE_ERROR, DEFAULT_RESULT_FIELD, ResultMetric
from .api import make_mesh
from .calculix import run_static_analysis


@dataclass
class AdaptationStep:
    mesh: object  # the mesh object this step solved on
    result: object  # CalculiX's result object on it
    nodes: int
    peak_von_mises: float  # MPa
    peak_displacement: float  # mm
    mesh_seconds: float
    solve_seconds: float


def adapt_to_result(doc, analysis, part_obj, max_size, cycles=2, relative_error=DEFAULT_RELATIVE_ERROR,
                    field=DEFAULT_RESULT_FIELD, gradation=DEFAULT_GRADATION, element_order="2nd", working_dir=None,
                    progress=None, **criteria):
    """Mesh `part_obj` with the interleaved mesher at `max_size` and solve `analysis`; then, `cycles`
    times, mesh it anisotropically with the metric of the last result's `field` (sizes in
    [min_size, max_size], interpolation error `relative_error` times the field's peak) and solve
    again. Returns the AdaptationStep of every solve, the isotropic one first.

    Two cycles by default: the first metric comes from the coarse isotropic result, which
    underestimates the field's curvature where it varies fastest; the second from the adapted
    result (issue 4's plate with a hole from max_size 8, relative errors 0.07 and 0.04, seeds
    0-2: peak errors -0.50 to +1.55 % after one cycle at about 5.2k nodes, -0.10 to +0.27 %
    after two at about 7.3k).

    `criteria` go to both meshings (min_size, seed, max_tets, ...); `working_dir` keeps CalculiX's
    files (a temporary folder by default). A failed meshing or solve raises, and the steps done so
    far stay in the document."""
    if not (isinstance(cycles, int) and cycles >= 1):  # 0 or None would skip adaptation silently
        raise InvalidParameterError(f"cycles must be a positive integer, got {cycles!r}")
    report = progress or (lambda text: None)
    with tempfile.TemporaryDirectory(prefix="freecad_mesher_adapt_") as scratch:
        folder = working_dir or scratch
        report(f"isotropic mesh at max_size {max_size}")
        steps = [_meshed_and_solved(lambda: make_mesh(doc, part_obj, max_size, element_order, analysis=analysis,
                                                      **criteria), analysis, os.path.join(folder, "step0"))]
        for cycle in range(1, cycles + 1):
            report(f"cycle {cycle}: anisotropic mesh from {steps[-1].result.Label}")
            metric = ResultMetric(steps[-1].result, relative_error, field, gradation)
            steps.append(_meshed_and_solved(
                lambda: make_mesh(doc, part_obj, max_size, element_order, analysis=analysis,
                                  algorithm="anisotropic", metric=metric, **criteria),
                analysis, os.path.join(folder, f"step{cycle}")))
    return steps


def _meshed_and_solved(meshing, analysis, folder):
    started = time.monotonic()
    mesh = meshing()
    meshed = time.monotonic()
    result = run_static_analysis(analysis, folder)
    return AdaptationStep(mesh, result, mesh.FemMesh.NodeCount, max(result.vonMises, default=0.0),
                          max(result.DisplacementLengths, default=0.0), meshed - started,
                          time.monotonic() - meshed)

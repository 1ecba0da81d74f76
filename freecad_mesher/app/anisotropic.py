"""The anisotropic star-set mesher's native call (native/aniso, fcm-aniso).

The data path is pipeline.mesh_shape's, with `metric=`: inventory -> tagged tessellation ->
metric field files -> fcm-aniso -> snapping and curving -> VolumeMesh. `metric` is any form
core/metric.metric_field_from accepts: a 3x3 SPD tensor in mm^-2 (nested list or numpy array), a
path to a MEDIT .sol file next to its background .mesh, a callable f(x, y, z) -> 3x3 (sampled on
a background grid over the part before the native call), or a MetricField (for example one that
app/adaptation.py derives from a nodal FE field).
"""
from ..core.native_runner import ANISOTROPIC_PROGRAM, NativeCall


def anisotropic_call(folder, field, inventory, parameters):
    """fcm-aniso's options for `field`; the field may write its background files into `folder`.

    From `parameters` only the seed and the element budget apply: sizes come from the metric.
    """
    box = inventory.shape.BoundBox
    metric_arguments = field.native_arguments(folder, (box.XMin, box.YMin, box.ZMin),
                                              (box.XMax, box.YMax, box.ZMax))
    return NativeCall(ANISOTROPIC_PROGRAM, [
        *metric_arguments, "--seed", str(parameters.seed),
        "--max-vertices", str(max(1000, parameters.max_tets // 3))])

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


def merge_failure_hint(stats):
    """A sentence saying what fcm-aniso's STATS show went wrong when its mesh fails a check, or ""
    for fcm-tet's STATS: the isotropic advice (a smaller max_size) does not apply to the
    anisotropic mesher. Either its merge left the boundary off the CAD surface (its stars
    disagreed), or the boundary is on the surface and its elements are too thin there for the
    curvature of the faces (snapping or curving mid-nodes onto them turns such an element over)."""
    if "inconsistent_stars" not in stats:
        return ""
    stars = f"{stats['inconsistent_stars']:.0f} of its {stats.get('sites', 0):.0f} stars stayed inconsistent"
    unfilled, off_surface = stats.get("cavities_unfilled", 0), stats.get("boundary_triangles_off_surface", 0)
    if unfilled == 0 and off_surface == 0:
        return (f". For this anisotropic mesh max_size is not the cause: its boundary lies on the CAD faces "
                f"({stars}), but its elements there are too thin across those faces for their curvature; "
                f"relax the metric (a larger relative_error or min_size) or use element_order='1st'")
    return (f". For this anisotropic mesh max_size is not the cause: {stars}, "
            f"{unfilled:.0f} cavities unfilled and {off_surface:.0f} boundary triangles off the CAD surface "
            f"(its merge does not yet follow a part's faces under a strongly graded metric); relax the "
            f"metric (a larger relative_error or a smaller gradation) or use the interleaved mesher")

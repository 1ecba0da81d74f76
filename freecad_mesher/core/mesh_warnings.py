"""Warnings about a finished mesh that the user can act on, read from the mesher's statistics.

The mesh is still returned (it is valid for CalculiX): these name what is poor and what to change.
"""


def mesh_warnings(native_stats):
    """Messages for the defects fcm-tet reports but could not remove (empty when there are none)."""
    warnings = []
    # The caps left after the Python side swapped some out (core/boundary_caps.py), if it ran.
    caps = int(native_stats.get("boundary_caps_left", native_stats.get("boundary_caps", 0)) or 0)
    if caps > 0:
        worst = native_stats.get("min_radius_ratio")
        worst_text = f", radius ratio down to {worst:.3f}" if isinstance(worst, (int, float)) else ""
        # What still leaves caps: faces meeting at a near-zero angle (the bench's STEP capacitor,
        # where a cylinder is tangent to flat sides), or refinement stopped by min_size.
        warnings.append(
            f"{caps} boundary cap{'s' if caps > 1 else ''} (flat tetrahedra with two faces on one "
            f"curved face{worst_text}) left where faces meet at a very small angle or refinement "
            f"reached min_size; a mesh region with a smaller size on the faces there, or min_size "
            f"halved (default max_size / 50), may remove them")
    return warnings

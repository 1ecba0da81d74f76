"""Warnings about a finished mesh that the user can act on, read from the mesher's statistics.

The mesh is still returned (it is valid for CalculiX): these name what is poor and what to change.
"""


def mesh_warnings(native_stats):
    """Messages for the defects fcm-tet reports but could not remove (empty when there are none)."""
    warnings = []
    caps = int(native_stats.get("boundary_caps", 0) or 0)
    if caps > 0:
        worst = native_stats.get("min_radius_ratio")
        worst_text = f", radius ratio down to {worst:.3f}" if isinstance(worst, (int, float)) else ""
        # Seen on an R2 fillet at max_size 5.9: the caps' Steiner points lay within min_size of a
        # vertex, and halving or doubling min_size both meshed it without caps.
        warnings.append(
            f"{caps} boundary cap{'s' if caps > 1 else ''} (flat tetrahedra with two faces on one "
            f"curved face{worst_text}) left where refinement reached min_size; remeshing with "
            f"min_size halved or doubled (default max_size / 50) may remove them")
    return warnings

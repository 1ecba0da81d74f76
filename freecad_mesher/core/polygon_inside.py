"""Which points lie inside a region bounded by closed polylines, and clear of its border.

A point counts only when it is farther than `band` from every segment: the polylines stand for
curves they deviate from by less than that, so such a point is on the same side of the true
border as of the polylines. Points are handled in strips of y, each against the segments that
reach it, so the work grows with the points times the segments near them, not all segments.
"""
import numpy as np

# Point-segment pairs compared at once: bounds the temporary arrays (8 bytes and a few arrays
# each) to some tens of MB.
_PAIRS_PER_BLOCK = 2_000_000


def inside_clear_of_border(points, segments, band):
    """points (n, 2); segments (m, 2, 2), together closed loops (each end of a segment is the
    other end of another, bit for bit); band >= 0. True where the point is inside an odd number
    of loops (crossing parity of a ray towards +x) and farther than band from every segment."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    segments = np.asarray(segments, dtype=float).reshape(-1, 2, 2)
    result = np.zeros(len(points), dtype=bool)
    if not len(points) or not len(segments):
        return result
    low = np.minimum(segments[:, 0, 1], segments[:, 1, 1]) - band
    high = np.maximum(segments[:, 0, 1], segments[:, 1, 1]) + band
    order = np.argsort(points[:, 1], kind="stable")
    strip_count = max(1, int(np.sqrt(len(segments))))
    for strip in np.array_split(order, strip_count):
        if not len(strip):
            continue
        y_min, y_max = points[strip[0], 1], points[strip[-1], 1]
        near = segments[(low <= y_max) & (high >= y_min)]
        block = max(1, _PAIRS_PER_BLOCK // max(1, len(near)))
        for start in range(0, len(strip), block):
            chosen = strip[start:start + block]
            result[chosen] = _inside_clear(points[chosen], near, band)
    return result


def _inside_clear(points, segments, band):
    """The test for a few points against the segments that can reach them (all that cross
    their y are among them)."""
    if not len(segments):
        return np.zeros(len(points), dtype=bool)
    px, py = points[:, 0:1], points[:, 1:2]
    ax, ay = segments[None, :, 0, 0], segments[None, :, 0, 1]
    bx, by = segments[None, :, 1, 0], segments[None, :, 1, 1]
    straddles = (ay > py) != (by > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        crossing_x = ax + (py - ay) * (bx - ax) / (by - ay)
    crossings = np.count_nonzero(straddles & (px < crossing_x), axis=1)
    dx, dy = bx - ax, by - ay
    length_squared = dx * dx + dy * dy
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(length_squared > 0, ((px - ax) * dx + (py - ay) * dy) / length_squared, 0.0)
    t = np.clip(t, 0.0, 1.0)
    gap_x, gap_y = px - ax - t * dx, py - ay - t * dy
    clear = (gap_x * gap_x + gap_y * gap_y).min(axis=1) > band * band
    return (crossings % 2 == 1) & clear

"""Points against polylines that stand for curves: which lie inside the region closed polylines
bound, clear of them, and which lie near one polyline.

Work is kept to the points times the segments near them: for the region, points go in strips of
y, each against the segments that reach it; near a polyline, only the points in its box grown
by the reach are measured.
"""
import numpy as np

# Point-segment pairs compared at once: bounds the temporary arrays (a few arrays of up to 3
# doubles a pair) to about 50 MB.
_PAIRS_PER_BLOCK = 500_000


def inside_clear_of_border(points, segments, band):
    """points (n, 2); segments (m, 2, 2), together closed loops (each end of a segment is the
    other end of another, bit for bit); band >= 0. True where the point is inside an odd number
    of loops (crossing parity of a ray towards +x) and farther than band from every segment.
    When the polylines deviate from the curves they stand for by less than band, such a point
    is on the same side of the curves as of the polylines."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    segments = np.asarray(segments, dtype=float).reshape(-1, 2, 2)
    result = np.zeros(len(points), dtype=bool)
    if not len(points) or not len(segments):
        return result
    low = np.minimum(segments[:, 0, 1], segments[:, 1, 1]) - band
    high = np.maximum(segments[:, 0, 1], segments[:, 1, 1]) + band
    order = np.argsort(points[:, 1], kind="stable")
    for strip in np.array_split(order, max(1, int(np.sqrt(len(segments))))):
        if not len(strip):
            continue
        near = segments[(low <= points[strip[-1], 1]) & (high >= points[strip[0], 1])]
        for chosen in _blocks(strip, len(near)):
            result[chosen] = _inside_clear(points[chosen], near, band)
    return result


def near_polyline(points, polyline, reach):
    """points (n, d); polyline (k, d), k >= 2. True where the point lies within reach of it."""
    points = np.asarray(points, dtype=float)
    polyline = np.asarray(polyline, dtype=float)
    result = np.zeros(len(points), dtype=bool)
    boxed = np.flatnonzero(np.all((points >= polyline.min(axis=0) - reach)
                                  & (points <= polyline.max(axis=0) + reach), axis=1))
    segments = np.stack([polyline[:-1], polyline[1:]], axis=1)
    for chosen in _blocks(boxed, len(segments)):
        result[chosen] = _squared_distances(points[chosen], segments).min(axis=1) <= reach * reach
    return result


def _blocks(indices, segment_count):
    block = max(1, _PAIRS_PER_BLOCK // max(1, segment_count))
    return [indices[start:start + block] for start in range(0, len(indices), block)]


def _squared_distances(points, segments):
    """(n, m): from each point to each segment (m, 2, d)."""
    start = segments[None, :, 0, :]
    direction = segments[None, :, 1, :] - start
    offset = points[:, None, :] - start
    length_squared = np.einsum("...i,...i", direction, direction)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(length_squared > 0, np.einsum("...i,...i", offset, direction) / length_squared, 0.0)
    gap = offset - np.clip(t, 0.0, 1.0)[..., None] * direction
    return np.einsum("...i,...i", gap, gap)


def _inside_clear(points, segments, band):
    """The region test for a few points against the segments that can reach them (all that
    cross their y are among them)."""
    if not len(segments):
        return np.zeros(len(points), dtype=bool)
    px, py = points[:, 0:1], points[:, 1:2]
    ax, ay = segments[None, :, 0, 0], segments[None, :, 0, 1]
    bx, by = segments[None, :, 1, 0], segments[None, :, 1, 1]
    straddles = (ay > py) != (by > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        crossing_x = ax + (py - ay) * (bx - ax) / (by - ay)
    crossings = np.count_nonzero(straddles & (px < crossing_x), axis=1)
    clear = _squared_distances(points, segments).min(axis=1) > band * band
    return (crossings % 2 == 1) & clear

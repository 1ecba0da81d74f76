"""Meshing parameters: names, units, defaults and validation, in one place.

Lengths are in the model's units (mm in FreeCAD). Every check names the parameter and the value
it refused, so a macro author sees at once what to change.
"""
import math
from dataclasses import dataclass, fields
from typing import Optional

from .errors import InvalidParameterError
from .size_field import BackgroundSizes, size_field_from

ELEMENT_ORDERS = ("1st", "2nd")
LOCAL_SIZE_KINDS = ("Solid", "Face", "Edge", "Vertex")

# The default min_size is the finest size over this: the native guard against endless refinement
# at small input angles.
MIN_SIZE_FRACTION = 1 / 50

# Volume of the regular tetrahedron of edge h is h^3 / (6 sqrt 2); Delaunay refinement with a
# radius-edge bound of 2 lands at roughly 1.5 times the regular count (measured on boxes).
_TETS_PER_REGULAR_TET = 1.5


@dataclass
class MeshParameters:
    max_size: float
    element_order: str = "2nd"
    min_size: Optional[float] = None  # default: finest_size / 50
    facet_distance: Optional[float] = None  # default: max_size / 10
    facet_radius_edge: float = 2.0
    radius_edge_ratio: float = 2.0
    seed: int = 0
    max_tets: int = 5_000_000
    time_limit_s: Optional[float] = None
    memory_limit_mb: Optional[int] = None
    # Mesh regions: (kind, index, size_mm), kind in LOCAL_SIZE_KINDS, FreeCAD's 1-based index of
    # the part's entity (("Solid", 2, 1.5): at most 1.5 mm in Solid2, its faces, edges, vertices).
    local_sizes: tuple = ()
    # Mesh overlapping solids as the fragments of their general fuse instead of refusing them.
    fragment_overlaps: bool = False
    # A size that varies in space (core/size_field.py): a .sol file of sizes, f(x, y, z) -> mm or
    # a SizeField; the smaller of it and max_size / the regions applies at every point.
    size_field: object = None
    # Elements per 2 pi radians on curved faces (app/curvature_sizes.py), as Gmsh's
    # Mesh.MeshSizeFromCurvature with FreeCAD's default; 0 turns it off.
    size_from_curvature: float = 12
    # Times the part is meshed again, refined where the mesh failed a check at known places:
    # elements inside out once snapped or curved onto the CAD, nodes off their face
    # (core/local_refinement.py); 0 reports the defect at once.
    local_refinement_retries: int = 2

    def __post_init__(self):
        self.max_size = _positive_length("max_size", self.max_size)
        self.local_sizes = tuple(_local_size(entry) for entry in self.local_sizes)
        if self.size_field is not None:
            self.size_field = size_field_from(self.size_field)
        if not isinstance(self.fragment_overlaps, bool):
            raise InvalidParameterError(
                f"fragment_overlaps must be True or False, got {self.fragment_overlaps!r}")
        if self.element_order not in ELEMENT_ORDERS:
            raise InvalidParameterError(
                f"element_order must be one of {ELEMENT_ORDERS}, got {self.element_order!r}"
            )
        self.size_from_curvature = _finite("size_from_curvature", self.size_from_curvature)
        if self.size_from_curvature != 0 and self.size_from_curvature < 3:
            raise InvalidParameterError(
                f"size_from_curvature is elements per 2 pi radians of a curved face: 0 (off) or at "
                f"least 3, got {self.size_from_curvature:g}")
        if self.min_size is None:
            self.min_size = self.finest_size * MIN_SIZE_FRACTION
        self.min_size = _positive_length("min_size", self.min_size)
        if self.min_size > self.max_size:
            raise InvalidParameterError(
                f"min_size ({self.min_size:g}) must not exceed max_size ({self.max_size:g})"
            )
        if self.facet_distance is None:
            self.facet_distance = self.max_size / 10.0
        self.facet_distance = _positive_length("facet_distance", self.facet_distance)
        # Below 1 the bounds cannot be met by any triangulation and refinement would not end.
        for name in ("facet_radius_edge", "radius_edge_ratio"):
            value = _finite(name, getattr(self, name))
            if value < 1.0:
                raise InvalidParameterError(f"{name} must be at least 1.0, got {value:g}")
            setattr(self, name, value)
        for name, least in (("seed", 0), ("max_tets", 1), ("local_refinement_retries", 0)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < least:
                kind = "a non-negative" if least == 0 else "a positive"
                raise InvalidParameterError(f"{name} must be {kind} integer, got {value!r}")
        if self.time_limit_s is not None:
            self.time_limit_s = _positive_length("time_limit_s", self.time_limit_s)
        if self.memory_limit_mb is not None and (
            not isinstance(self.memory_limit_mb, int) or self.memory_limit_mb < 64
        ):
            raise InvalidParameterError(
                f"memory_limit_mb must be an integer of at least 64, got {self.memory_limit_mb!r}"
            )

    @classmethod
    def from_kwargs(cls, max_size, element_order="2nd", **criteria):
        """Build from make_mesh keyword arguments, naming any argument we do not know."""
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(criteria) - known)
        if unknown:
            raise InvalidParameterError(
                f"unknown meshing parameter(s) {', '.join(unknown)}; known: {', '.join(sorted(known))}"
            )
        return cls(max_size=max_size, element_order=element_order, **criteria)

    @property
    def finest_size(self):
        """The smallest size asked for anywhere: max_size, a smaller local size or the size
        field's smallest (once sampled: a function's is known only over the part)."""
        field = self.sampled_size_field
        return min([self._finest_size_without_field] + ([field.smallest] if field is not None else []))

    @property
    def _finest_size_without_field(self):
        return min([self.max_size] + [size for _, _, size in self.local_sizes])

    @property
    def min_size_is_default(self):
        """Whether min_size is its default, MIN_SIZE_FRACTION of finest_size (given as None or as that value)."""
        return self.min_size == self.finest_size * MIN_SIZE_FRACTION

    @property
    def sampled_size_field(self):
        """The size field once its sizes are known (a file's, or a function's after the pipeline
        sampled it over the part); None before that or without one."""
        return self.size_field if isinstance(self.size_field, BackgroundSizes) else None

    def estimated_tets(self, volume, size=None, box=None):
        """Tets of `volume` meshed at `size` (max_size), or finer where the size field asks, over
        the part's `box` ((min, max) corners) when given."""
        size = size or self.max_size
        field = self.sampled_size_field
        inverse_cube = field.mean_inverse_cube(size, box) if field is not None else size ** -3.0
        return _TETS_PER_REGULAR_TET * volume * 6.0 * math.sqrt(2.0) * inverse_cube

    def check_size_for(self, volume, regions=(), box=None):
        """Refuse, before any work, a size that would ask for more tets than max_tets.
        regions: (name, volume, size) of parts of `volume` meshed finer (Solid local sizes);
        box: the part's bounding box, over which a size field is averaged."""
        coarse = volume - sum(part for _, part, _ in regions)
        estimate = self.estimated_tets(coarse, box=box) + sum(self.estimated_tets(part, size, box)
                                                              for _, part, size in regions)
        if estimate > self.max_tets:
            finer = "".join(f", {name} at {size:g}" for name, _, size in regions)
            larger = "a larger max_size"
            if self.sampled_size_field is not None:
                finer += f", the size field (down to {self.sampled_size_field.smallest:g})"
                larger = "larger sizes"
            raise InvalidParameterError(
                f"max_size {self.max_size:g}{finer} on a volume of {volume:g} would give about "
                f"{estimate:.3g} tetrahedra, more than max_tets = {self.max_tets}; "
                f"choose {larger} or raise max_tets"
            )

    def native_arguments(self):
        """Command-line options of the fcm-tet executable (native/README.md)."""
        return [
            "--max-size", repr(self.max_size),
            *self._min_size_arguments(),
            "--facet-distance", repr(self.facet_distance),
            "--facet-radius-edge", repr(self.facet_radius_edge),
            "--radius-edge-ratio", repr(self.radius_edge_ratio),
            "--seed", str(self.seed),
            # Vertices are about a sixth of the tets in a Delaunay tet mesh; keep a margin.
            "--max-vertices", str(max(1000, self.max_tets // 3)),
        ]

    def _min_size_arguments(self):
        """A default min_size with a size field follows the field where it is finer than the
        other sizes: native's guard is then the smaller of the fraction of those sizes and of the
        field at the element, so a field fine at a few places lowers it there only (unless the
        field asks for its smallest size / 50 everywhere, as local refinement's does)."""
        field = self.sampled_size_field
        if field is None or not field.local_min_size_guard or not self.min_size_is_default:
            return ["--min-size", repr(self.min_size)]
        return ["--min-size", repr(self._finest_size_without_field * MIN_SIZE_FRACTION),
                "--min-size-field-fraction", repr(MIN_SIZE_FRACTION)]


def _local_size(entry):
    try:
        kind, index, size = entry
    except (TypeError, ValueError):
        raise InvalidParameterError(
            f"each local size must be (kind, index, size_mm), e.g. (\"Solid\", 2, 1.5); got {entry!r}") from None
    if kind not in LOCAL_SIZE_KINDS:
        raise InvalidParameterError(f"local size kind must be one of {LOCAL_SIZE_KINDS}, got {kind!r}")
    if isinstance(index, bool) or not isinstance(index, int) or index < 1:
        raise InvalidParameterError(f"local size index of {kind} must be a 1-based integer, got {index!r}")
    return (kind, index, _positive_length(f"local size of {kind}{index}", size))


def _finite(name, value):
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(number):
        raise InvalidParameterError(f"{name} must be finite, got {value!r}")
    return number


def _positive_length(name, value):
    number = _finite(name, value)
    if number <= 0.0:
        raise InvalidParameterError(f"{name} must be positive, got {value!r}")
    return number

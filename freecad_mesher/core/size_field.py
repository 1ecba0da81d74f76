"""Size fields for the interleaved mesher (fcm-tet): the longest edge wanted at each point, in mm.

The mesher takes, at every point, the smallest of max_size, the mesh regions there and the field
(paper 2.2's sizing criterion as a function). `size_field` as `pipeline.mesh_shape(size_field=...)`
and `make_mesh(..., size_field=...)` accept it:

- a path (str or Path) to a MEDIT `.sol` file with one scalar per vertex (SolAtVertices "1 1", the
  isotropic size Mmg and Gmsh read and write) next to its background `.mesh` (same stem); fcm-tet
  interpolates it linearly in the Delaunay cells of the background vertices;
- a callable f(x, y, z) -> size in mm, sampled on a grid over the part's bounding box before the
  native call (never called from C++): refine where f is small, as finely as the grid resolves it;
- a SizeField object (CallableSizes, BackgroundSizes).

A document keeps only a file (the mesh object's SizeFieldFile): write a function into one with
`write_size_field`. Every size is checked: finite and positive; a failure is an
InvalidParameterError naming the point or vertex.
"""
import os
from pathlib import Path

import numpy as np

from . import background
from .errors import InvalidParameterError
from .quality import signed_volumes

# Grid vertices a function is sampled at, about 32 cells along each axis of a cube-like part;
# the cells are near-cubes, so a long part gets more along its length.
DEFAULT_GRID_CELLS = 32 ** 3


class SizeField:
    """A size over space; `sampled(box_min, box_max)` gives the BackgroundSizes fcm-tet reads."""

    def sampled(self, box_min, box_max):
        raise NotImplementedError


class CallableSizes(SizeField):
    """f(x, y, z) -> size in mm, sampled on a box grid: `divisions` (nx, ny, nz) cells, or near-cubic
    cells of DEFAULT_GRID_CELLS in all."""

    def __init__(self, function, divisions=None):
        if not callable(function):
            raise InvalidParameterError(f"the size function must be callable, got {function!r}")
        self.function = function
        self.divisions = divisions

    def at(self, points):
        def length(value, at):
            try:
                size = float(value)
            except (TypeError, ValueError):
                size = None
            if size is None or not (np.isfinite(size) and size > 0):
                raise InvalidParameterError(
                    f"the size function must return a positive length in mm, got {value!r} at {at}")
            return size

        return np.array(background.values_of_function(self.function, points, "size function", length))

    def sampled(self, box_min, box_max):
        divisions = self.divisions if self.divisions is not None else cubic_divisions(box_min, box_max)
        points, tets = background.box_grid(box_min, box_max, divisions)
        # A regular grid is all cospherical octets: fcm-tet's Delaunay of it falls back to exact
        # arithmetic (1.4 s for 36,000 samples). Moving each sample by a thousandth of a cell,
        # the same way every time, leaves the grid's tets positive and costs nothing.
        cell = (np.asarray(box_max, dtype=float) - np.asarray(box_min, dtype=float)) / np.asarray(divisions)
        points = points + (np.random.default_rng(0).random(points.shape) - 0.5) * 1e-3 * cell
        return BackgroundSizes(points, tets, self.at(points))


class BackgroundSizes(SizeField):
    """Sizes (mm) at the vertices of a background tet mesh.

    local_min_size_guard: whether a default min_size guards each element at a fiftieth of this
    field there (where it is finer than the other sizes), or at a fiftieth of its smallest size
    everywhere (MeshParameters._min_size_arguments)."""

    def __init__(self, points, tetrahedra, sizes, source="size field", path=None, local_min_size_guard=True):
        self.path = path  # the .sol file it was read from, which a document can keep
        self.local_min_size_guard = local_min_size_guard
        self.points = np.asarray(points, dtype=float).reshape(-1, 3)
        self.tetrahedra = np.asarray(tetrahedra, dtype=np.int64).reshape(-1, 4)
        self.sizes = np.asarray(sizes, dtype=float).reshape(-1)
        if len(self.sizes) != len(self.points):
            raise InvalidParameterError(
                f"the {source} has {len(self.sizes)} sizes for {len(self.points)} vertices")
        bad = np.flatnonzero(~(np.isfinite(self.sizes) & (self.sizes > 0)))
        if len(bad):
            i = int(bad[0])
            raise InvalidParameterError(
                f"the {source} asks for size {self.sizes[i]!r} at vertex {i + 1} "
                f"({', '.join(f'{c:g}' for c in self.points[i])}): sizes must be positive lengths in mm")

    @property
    def smallest(self):
        return float(self.sizes.min())

    def sampled(self, box_min, box_max):
        return self

    def native_arguments(self, folder):
        """fcm-tet's option for this field; writes the background files into `folder` (the
        vertices only: fcm-tet triangulates them itself, and a grid's tets are most of the bytes)."""
        mesh_path = os.path.join(folder, "size_field.mesh")
        sol_path = os.path.join(folder, "size_field.sol")
        self.write(sol_path, mesh_path, with_tetrahedra=False)
        return ["--size-field", mesh_path, sol_path]

    def mean_inverse_cube(self, cap, box=None):
        """Mean of min(size, cap)^-3 over the part's `box` ((min, max) corners; None: everywhere):
        how many tets per volume the field asks for (the max_tets guard's estimate). Weighted by
        the background's tet volumes when it has tets, since an adapted background is densest
        where its sizes are small; over its vertices otherwise."""
        inverse_cubes = np.minimum(self.sizes, cap) ** -3.0
        low, high = (np.full(3, -np.inf), np.full(3, np.inf)) if box is None else map(np.asarray, box)
        if len(self.tetrahedra):
            centroids = self.points[self.tetrahedra].mean(axis=1)
            inside = np.all((centroids >= low) & (centroids <= high), axis=1)
            volumes = np.abs(signed_volumes(self.points, self.tetrahedra[inside]))
            if volumes.sum() > 0:
                return float(np.dot(volumes, inverse_cubes[self.tetrahedra[inside]].mean(axis=1)) / volumes.sum())
        inside = np.all((self.points >= low) & (self.points <= high), axis=1)
        return float(np.mean(inverse_cubes[inside] if inside.any() else inverse_cubes))

    def write(self, sol_path, mesh_path=None, with_tetrahedra=True):
        background.write_background_mesh(mesh_path or Path(sol_path).with_suffix(".mesh"), self.points,
                                         self.tetrahedra if with_tetrahedra else ())
        background.write_sol(sol_path, self.sizes, background.SCALAR)

    @classmethod
    def read(cls, sol_path):
        points, tets = background.read_background_mesh(background.background_mesh_path(sol_path, "size field"),
                                                       "size field")
        rows = background.read_sol(sol_path, background.SCALAR, len(points), "size field")
        # Kept absolute: a remesh may run from another working directory.
        return cls(points, tets, rows[:, 0], f"size field file {sol_path}", str(Path(sol_path).resolve()))


def cubic_divisions(box_min, box_max, cells=DEFAULT_GRID_CELLS):
    """(nx, ny, nz) near-cubic cells, about `cells` in all, over the box."""
    extent = np.maximum(np.asarray(box_max, dtype=float) - np.asarray(box_min, dtype=float), 1e-12)
    edge = (np.prod(extent) / cells) ** (1.0 / 3.0)
    return tuple(int(max(1, round(e / edge))) for e in extent)


def size_field_from(value):
    """Accept the forms listed in the module docstring; InvalidParameterError otherwise."""
    if isinstance(value, SizeField):
        return value
    if isinstance(value, (str, os.PathLike)):
        return BackgroundSizes.read(background.existing_sol_path(value, "size field"))
    if callable(value):
        return CallableSizes(value)
    raise InvalidParameterError(
        f"size_field must be a MEDIT .sol file of sizes, a function f(x, y, z) -> mm or a "
        f"SizeField, got {value!r} (for one size everywhere, use max_size)")


def write_size_field(function, shape, sol_path, divisions=None):
    """Sample f(x, y, z) -> mm over the bounding box of `shape` (a Part shape, or an object with
    one) into `sol_path` and its background .mesh beside it; returns the .sol path, which
    make_mesh(..., size_field=...) and the mesh object's SizeFieldFile take."""
    if Path(sol_path).suffix != ".sol":
        raise InvalidParameterError(f"a size field file must be a MEDIT .sol file, got {sol_path}")
    box = getattr(shape, "Shape", shape).BoundBox
    field = CallableSizes(function, divisions).sampled((box.XMin, box.YMin, box.ZMin), (box.XMax, box.YMax, box.ZMax))
    field.write(str(sol_path))
    return str(Path(sol_path).resolve())

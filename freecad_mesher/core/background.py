"""Fields known at the vertices of a background tet mesh, the form Mmg and Gmsh exchange them in:
the box grid a Python function is sampled on before a native call, and MEDIT `.sol` files
(SolAtVertices: kind 1 a scalar per vertex, as an isotropic size; kind 3 a symmetric tensor, as
a metric, six values per vertex in the file order m11 m12 m22 m13 m23 m33).

The metric fields (core/metric.py) and the size fields (core/size_field.py) both build on it.
"""
from pathlib import Path

import numpy as np

from .errors import InvalidParameterError
from .medit import MeditMesh, write_mesh
from .quality import signed_volumes

SCALAR, SYMMETRIC_TENSOR = 1, 3
_VALUES_PER_VERTEX = {SCALAR: 1, SYMMETRIC_TENSOR: 6}
_KIND_NAMES = {SCALAR: "scalar", SYMMETRIC_TENSOR: "symmetric tensor"}

# Corner (i, j, k) of a grid cell is 4i + 2j + k; the six Kuhn tets share its main diagonal 0-7.
_KUHN_TETS = ((0, 4, 6, 7), (0, 4, 5, 7), (0, 2, 6, 7), (0, 2, 3, 7), (0, 1, 5, 7), (0, 1, 3, 7))


def box_grid(box_min, box_max, divisions):
    """(points, tets) of a grid of divisions (nx, ny, nz) cells, six positive Kuhn tets each,
    over a box a little larger than [box_min, box_max] (so that the box's own faces lie inside)."""
    box_min, box_max = np.asarray(box_min, dtype=float), np.asarray(box_max, dtype=float)
    margin = 1e-6 * np.linalg.norm(box_max - box_min)
    low, high = box_min - margin, box_max + margin
    n = np.array(divisions, dtype=np.int64)
    if n.shape != (3,) or np.any(n < 1):
        raise InvalidParameterError(f"grid divisions must be three positive integers, got {divisions!r}")
    axes = [np.linspace(low[i], high[i], n[i] + 1) for i in range(3)]
    points = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    index = np.arange(len(points)).reshape(n[0] + 1, n[1] + 1, n[2] + 1)
    corners = [index[i:n[0] + i, j:n[1] + j, k:n[2] + k].ravel() for i in (0, 1) for j in (0, 1) for k in (0, 1)]
    tets = np.concatenate([np.stack([corners[a], corners[b], corners[c], corners[d]], axis=1)
                           for a, b, c, d in _KUHN_TETS])
    volumes = signed_volumes(points, tets)
    tets[volumes < 0] = tets[volumes < 0][:, [0, 2, 1, 3]]
    return points, tets


def values_of_function(function, points, what, checked):
    """checked(function(x, y, z), at) for each point, `at` the point as text for messages; the
    user's function failing is an InvalidParameterError naming `what` and the point."""
    values = []
    for x, y, z in np.asarray(points, dtype=float):
        at = f"({x:g}, {y:g}, {z:g})"
        try:
            value = function(float(x), float(y), float(z))
        except Exception as error:  # the user's function: report where it failed
            raise InvalidParameterError(f"the {what} failed at {at}: {error}") from None
        values.append(checked(value, at))
    return values


def write_background_mesh(path, points, tets):
    """A MEDIT background mesh: the points (ref 0) and their tets (ref 1), which may be none."""
    tets = np.asarray(tets, dtype=np.int64).reshape(-1, 4)
    write_mesh(str(path), MeditMesh(vertices=points, vertex_refs=np.zeros(len(points), dtype=np.int64),
                                    tetrahedra=tets, tetrahedron_refs=np.ones(len(tets), dtype=np.int64)))


def write_sol(path, rows, kind):
    """Write SolAtVertices of `kind` (SCALAR or SYMMETRIC_TENSOR): `rows` holds one value (or six,
    in file order) per vertex."""
    rows = np.asarray(rows, dtype=float).reshape(-1, _VALUES_PER_VERTEX[kind])
    with open(path, "w", encoding="ascii") as out:
        out.write(f"MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n{len(rows)}\n1 {kind}\n")
        np.savetxt(out, rows, fmt="%.17g")
        out.write("End\n")


def read_sol(path, kind, vertex_count=None, what="field"):
    """The (count, values per vertex) rows of a SolAtVertices file of `kind`; InvalidParameterError
    naming the file and what is wrong with it. `what` names the field in the messages."""
    per_vertex = _VALUES_PER_VERTEX[kind]
    try:
        tokens = Path(path).read_text(encoding="ascii").split()
    except (OSError, UnicodeDecodeError) as error:
        raise InvalidParameterError(f"cannot read the {what} file {path}: {error}") from None
    if "SolAtVertices" not in tokens:
        raise InvalidParameterError(f"the {what} file {path} has no SolAtVertices section")
    at = tokens.index("SolAtVertices")
    try:
        count, fields, found = (int(t) for t in tokens[at + 1:at + 4])
        values = np.array(tokens[at + 4:at + 4 + per_vertex * count], dtype=float)
    except ValueError:
        raise InvalidParameterError(f"the {what} file {path} has a malformed SolAtVertices section") from None
    if (fields, found) != (1, kind):
        raise InvalidParameterError(
            f"the {what} file {path} must hold one {_KIND_NAMES[kind]} per vertex (\"1 {kind}\"), "
            f"got \"{fields} {found}\"")
    if len(values) != per_vertex * count:
        raise InvalidParameterError(
            f"the {what} file {path} is truncated ({len(values) // per_vertex} of {count} values)")
    if vertex_count is not None and count != vertex_count:
        noun = "tensors" if kind == SYMMETRIC_TENSOR else "values"
        raise InvalidParameterError(
            f"the {what} file {path} holds {count} {noun} but its background mesh has {vertex_count} vertices")
    return values.reshape(count, per_vertex)


def existing_sol_path(value, what="field"):
    """`value` (str or PathLike) as the Path of an existing .sol file; InvalidParameterError saying
    which of the two it is not."""
    path = Path(value)
    if path.suffix != ".sol":
        raise InvalidParameterError(f"a {what} file must be a MEDIT .sol file, got {path}")
    if not path.is_file():
        raise InvalidParameterError(f"the {what} file {path} does not exist")
    return path


def read_background_mesh(path, what="field"):
    """(points, tets) of a MEDIT background mesh: its Vertices and, if it has them, its Tetrahedra
    (0-based); every other section is skipped, so Mmg's and Gmsh's files (RequiredVertices,
    Ridges, Hexahedra, ...) are read as fcm-tet and fcm-aniso read them. InvalidParameterError
    names the file and what is wrong."""
    try:
        tokens = Path(path).read_text(encoding="ascii").split()
    except (OSError, UnicodeDecodeError) as error:
        raise InvalidParameterError(f"cannot read the {what} background mesh {path}: {error}") from None
    if "Dimension" in tokens and tokens[tokens.index("Dimension") + 1:][:1] != ["3"]:
        raise InvalidParameterError(f"the {what} background mesh {path} is not 3D")

    def section(keyword, columns):
        if keyword not in tokens:
            return None
        at = tokens.index(keyword)
        try:
            count = int(tokens[at + 1])
            rows = np.array(tokens[at + 2:at + 2 + count * columns], dtype=float)
        except (IndexError, ValueError):
            raise InvalidParameterError(f"the {what} background mesh {path} has a malformed {keyword} section") from None
        if count < 0 or len(rows) != count * columns:
            raise InvalidParameterError(f"the {what} background mesh {path} has a truncated {keyword} section")
        return rows.reshape(count, columns)

    vertices = section("Vertices", 4)
    if vertices is None or not len(vertices):
        raise InvalidParameterError(f"the {what} background mesh {path} has no Vertices")
    if not np.all(np.isfinite(vertices[:, :3])):
        raise InvalidParameterError(f"the {what} background mesh {path} has non-finite coordinates")
    tets = section("Tetrahedra", 5)
    tets = np.zeros((0, 4), dtype=np.int64) if tets is None else tets[:, :4].astype(np.int64) - 1
    if tets.size and (tets.min() < 0 or tets.max() >= len(vertices)):
        raise InvalidParameterError(f"the {what} background mesh {path} has tetrahedra with invalid vertex indices")
    return vertices[:, :3], tets


def background_mesh_path(sol_path, what="field"):
    """The background .mesh beside a .sol (same stem); InvalidParameterError if it is missing."""
    mesh_path = Path(sol_path).with_suffix(".mesh")
    if not mesh_path.is_file():
        raise InvalidParameterError(
            f"the {what} file {sol_path} needs its background mesh {mesh_path}, which does not exist")
    return mesh_path

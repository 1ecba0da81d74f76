"""ASCII MEDIT .mesh files: the exchange format with the native mesher (native/README.md).

Indices are 1-based in the file and 0-based in the arrays. Each element row carries an integer
ref, the B-rep tag (patch, crease, solid or corner index).
"""
from dataclasses import dataclass, field

import numpy as np

from .errors import MesherCrashedError

# element keyword -> (vertex indices per element, MeditMesh attribute, its refs attribute)
_ELEMENTS = {
    "Edges": (2, "edges", "edge_refs"),
    "Triangles": (3, "triangles", "triangle_refs"),
    "Tetrahedra": (4, "tetrahedra", "tetrahedron_refs"),
}


@dataclass
class MeditMesh:
    vertices: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    vertex_refs: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    edges: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), dtype=np.int64))
    edge_refs: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    triangles: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), dtype=np.int64))
    triangle_refs: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    tetrahedra: np.ndarray = field(default_factory=lambda: np.zeros((0, 4), dtype=np.int64))
    tetrahedron_refs: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    corners: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    # (patch, inner, outer) rows: multi-solid input (native/README.md, PatchSubdomains)
    patch_subdomains: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), dtype=np.int64))


def write_mesh(path, mesh):
    with open(path, "w", encoding="ascii") as out:
        out.write("MeshVersionFormatted 2\nDimension 3\n")
        _write_block(out, "Vertices", mesh.vertices, mesh.vertex_refs, "%.17g")
        for keyword, (_, attribute, refs_attribute) in _ELEMENTS.items():
            rows = getattr(mesh, attribute)
            if len(rows):
                _write_block(out, keyword, np.asarray(rows) + 1, getattr(mesh, refs_attribute), "%d")
        if len(mesh.corners):
            out.write(f"Corners\n{len(mesh.corners)}\n")
            np.savetxt(out, np.asarray(mesh.corners).reshape(-1, 1) + 1, fmt="%d")
        if len(mesh.patch_subdomains):
            out.write(f"PatchSubdomains\n{len(mesh.patch_subdomains)}\n")
            np.savetxt(out, np.asarray(mesh.patch_subdomains), fmt="%d")
        out.write("End\n")


def _write_block(out, keyword, rows, refs, number_format):
    out.write(f"{keyword}\n{len(rows)}\n")
    if len(rows):
        table = np.column_stack([np.asarray(rows, dtype=float), np.asarray(refs, dtype=float)])
        formats = [number_format] * (table.shape[1] - 1) + ["%d"]
        np.savetxt(out, table, fmt=formats)


def read_mesh(path):
    """Read a MEDIT file written by fcm-tet; a malformed file raises MesherCrashedError."""
    try:
        with open(path, encoding="ascii") as stream:
            tokens = stream.read().split()
    except (OSError, UnicodeDecodeError) as error:
        raise MesherCrashedError(f"cannot read the mesher output {path}: {error}") from None
    mesh = MeditMesh()
    position = 0

    def take(count):
        nonlocal position
        if position + count > len(tokens):
            raise MesherCrashedError(f"the mesher output {path} is truncated")
        chunk = tokens[position:position + count]
        position += count
        return chunk

    while position < len(tokens):
        keyword = take(1)[0]
        if keyword == "End":
            break
        if keyword in ("MeshVersionFormatted", "Dimension"):
            take(1)
            continue
        count = _count(take(1)[0], keyword, path)
        if keyword == "Vertices":
            table = _table(take(count * 4), count, 4, path)
            mesh.vertices, mesh.vertex_refs = table[:, :3], table[:, 3].astype(np.int64)
        elif keyword in ("Corners", "Ridges"):
            indices = _table(take(count), count, 1, path)[:, 0].astype(np.int64) - 1
            if keyword == "Corners":
                mesh.corners = indices
        elif keyword == "PatchSubdomains":
            mesh.patch_subdomains = _table(take(count * 3), count, 3, path).astype(np.int64)
        elif keyword in _ELEMENTS:
            width, attribute, refs_attribute = _ELEMENTS[keyword]
            table = _table(take(count * (width + 1)), count, width + 1, path).astype(np.int64)
            setattr(mesh, attribute, table[:, :width] - 1)
            setattr(mesh, refs_attribute, table[:, width])
        else:
            raise MesherCrashedError(f"unknown section {keyword!r} in the mesher output {path}")
    _check_indices(mesh, path)
    return mesh


def _count(token, keyword, path):
    try:
        count = int(token)
    except ValueError:
        count = -1
    if count < 0:
        raise MesherCrashedError(f"bad {keyword} count {token!r} in the mesher output {path}")
    return count


def _table(chunk, rows, columns, path):
    try:
        return np.array(chunk, dtype=float).reshape(rows, columns)
    except ValueError:
        raise MesherCrashedError(f"the mesher output {path} holds a non-numeric entry") from None


def _check_indices(mesh, path):
    vertex_count = len(mesh.vertices)
    if not np.all(np.isfinite(mesh.vertices)):
        raise MesherCrashedError(f"the mesher output {path} has non-finite coordinates")
    for name in ("edges", "triangles", "tetrahedra", "corners"):
        indices = getattr(mesh, name)
        if indices.size and (indices.min() < 0 or indices.max() >= vertex_count):
            raise MesherCrashedError(f"the mesher output {path} has {name} with invalid vertex indices")

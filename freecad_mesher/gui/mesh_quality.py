"""Quality of any FEM mesh object's tetrahedra (ours, Gmsh's or Netgen's), and the worst of them
highlighted in the 3D view.

The measures are those of core.quality on the corner nodes (tet10 mid-nodes ignored), so the
numbers of our mesh equal the ones make_mesh prints, and a Gmsh mesh of the same part can be
compared with them.
"""
from dataclasses import dataclass

import numpy as np

from ..app.femmesh_quality import femmesh_tets
from ..core.quality import dihedral_angles, quality_report

HIGHLIGHT_COLOR = (1.0, 0.0, 0.0)
DEFAULT_THRESHOLD_DEG = 15.0


@dataclass
class TetQuality:
    report: object  # core.quality.QualityReport
    points: np.ndarray  # (n, 3) node coordinates
    tets: np.ndarray  # (t, 4) corner rows into points
    element_ids: np.ndarray  # FemMesh ids of the tetrahedra, in row order
    smallest_dihedral: np.ndarray  # per tetrahedron, degrees

    def worst(self, threshold_deg=DEFAULT_THRESHOLD_DEG):
        """Row indices of the tetrahedra whose smallest dihedral angle is under the threshold."""
        return np.flatnonzero(self.smallest_dihedral < threshold_deg)


def tet_quality(femmesh):
    """TetQuality of the FemMesh's tetrahedra; None when it holds none."""
    tets = femmesh_tets(femmesh)
    if tets is None:
        return None
    points, corners, element_ids = tets
    return TetQuality(
        report=quality_report(points, corners),
        points=points,
        tets=corners,
        element_ids=element_ids,
        smallest_dihedral=dihedral_angles(points, corners).min(axis=1),
    )


def highlight_worst(view_object, quality, threshold_deg=DEFAULT_THRESHOLD_DEG):
    """Show the tetrahedra under the threshold as solid red tets inside the mesh, which turns
    see-through meanwhile; returns how many are shown.

    FreeCAD's own ViewProviderFemMesh offers ElementColor and HighlightedNodes, but the first
    colours only faces on the outside (and paints every element left out of the map green) and
    the second draws loose points: the slivers inside a part would stay hidden. So the worst
    tets are drawn by a Coin node of our own under the view provider's root, which nothing
    saves and clear_highlight removes.
    """
    clear_highlight(view_object)
    rows = quality.worst(threshold_deg)
    count = len(rows)
    if count == 0:
        return 0
    from pivy import coin

    corners = quality.points[quality.tets[rows]]  # (n, 4, 3)
    overlay = coin.SoSeparator()
    overlay.setName(_OVERLAY_NAME)
    coordinates = coin.SoCoordinate3()
    coordinates.point.setValues(0, 4 * count, corners.reshape(-1, 3).tolist())
    overlay.addChild(coordinates)
    hints = coin.SoShapeHints()  # both sides lit: the tets' faces are not consistently wound
    hints.vertexOrdering = coin.SoShapeHints.UNKNOWN_ORDERING
    overlay.addChild(hints)
    overlay.addChild(_material(HIGHLIGHT_COLOR, glow=0.35))
    overlay.addChild(_indexed(coin.SoIndexedFaceSet(), _tet_indices(count, _TET_FACES)))
    overlay.addChild(_material((0.0, 0.0, 0.0)))
    overlay.addChild(_indexed(coin.SoIndexedLineSet(), _tet_indices(count, _TET_EDGES)))
    view_object.RootNode.addChild(overlay)
    _saved_transparency[_key(view_object)] = view_object.Transparency
    view_object.Transparency = max(view_object.Transparency, _SEE_THROUGH)
    return count


def clear_highlight(view_object):
    root = view_object.RootNode
    for index in reversed(range(root.getNumChildren())):
        if root.getChild(index).getName() == _OVERLAY_NAME:
            root.removeChild(index)
    saved = _saved_transparency.pop(_key(view_object), None)
    if saved is not None:
        view_object.Transparency = saved


_OVERLAY_NAME = "FemMesherWorstTets"
_SEE_THROUGH = 75  # percent, while the worst tets are shown inside the mesh
_saved_transparency = {}
_TET_FACES = ((0, 1, 2), (0, 3, 1), (1, 3, 2), (0, 2, 3))
_TET_EDGES = ((0, 1), (1, 2), (2, 0), (0, 3), (1, 3), (2, 3))


def _key(view_object):
    obj = view_object.Object
    return obj.Document.Name, obj.Name


def _material(color, glow=0.0):
    from pivy import coin

    material = coin.SoMaterial()
    material.diffuseColor = color
    material.emissiveColor = tuple(glow * c for c in color)
    return material


def _indexed(shape, indices):
    shape.coordIndex.setValues(0, len(indices), indices)
    return shape


def _tet_indices(count, cells):
    """Coin index list for `count` tets of 4 consecutive points: every cell, -1 terminated."""
    pattern = np.array([i for cell in cells for i in (*cell, -1)], dtype=np.int64)
    base = (4 * np.arange(count, dtype=np.int64))[:, None]
    indices = np.where(pattern < 0, -1, pattern + base)
    return indices.reshape(-1).tolist()


def report_lines(report):
    """The numbers of a QualityReport as (label, value) rows, for the dialog and the console."""
    share = (lambda count: f"{count}  ({100.0 * count / report.tets:.2f} %)") if report.tets else str
    return [
        ("Tetrahedra", f"{report.tets}"),
        ("Corner nodes", f"{report.vertices}"),
        ("Smallest dihedral angle", f"{report.min_dihedral:.2f}°"),
        ("Largest dihedral angle", f"{report.max_dihedral:.2f}°"),
        ("Tets with an angle under 5°", share(report.tets_under_5)),
        ("Tets with an angle under 10°", share(report.tets_under_10)),
        ("Tets with an angle under 15°", share(report.tets_under_15)),
        ("Radius ratio, smallest", f"{report.min_radius_ratio:.3f}"),
        ("Radius ratio, mean", f"{report.mean_radius_ratio:.3f}"),
    ]

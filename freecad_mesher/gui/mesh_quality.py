"""Quality of any FEM mesh object's tetrahedra (ours, Gmsh's or Netgen's), and the worst of them
highlighted in the 3D view through FreeCAD's own FEM mesh view provider.

The measures are those of core.quality on the corner nodes (tet10 mid-nodes ignored), so the
numbers of our mesh equal the ones make_mesh prints, and a Gmsh mesh of the same part can be
compared with them.
"""
from dataclasses import dataclass

import numpy as np

from ..core.quality import dihedral_angles, quality_report

HIGHLIGHT_COLOR = (1.0, 0.0, 0.0)
DEFAULT_THRESHOLD_DEG = 15.0


@dataclass
class TetQuality:
    report: object  # core.quality.QualityReport
    element_ids: np.ndarray  # FemMesh ids of the tetrahedra, in row order
    element_nodes: list  # FemMesh node ids of each tetrahedron (4 or 10)
    smallest_dihedral: np.ndarray  # per tetrahedron, degrees

    def worst(self, threshold_deg=DEFAULT_THRESHOLD_DEG):
        """Row indices of the tetrahedra whose smallest dihedral angle is under the threshold."""
        return np.flatnonzero(self.smallest_dihedral < threshold_deg)


def tet_quality(femmesh):
    """TetQuality of the FemMesh's tetrahedra; None when it holds none."""
    element_ids, element_nodes = [], []
    for volume in femmesh.Volumes:
        nodes = femmesh.getElementNodes(volume)
        if len(nodes) in (4, 10):
            element_ids.append(volume)
            element_nodes.append(nodes)
    if not element_ids:
        return None
    coordinates = femmesh.Nodes
    position = {node_id: row for row, node_id in enumerate(coordinates)}
    points = np.array([tuple(vector) for vector in coordinates.values()], dtype=float)
    tets = np.array([[position[n] for n in nodes[:4]] for nodes in element_nodes], dtype=np.int64)
    return TetQuality(
        report=quality_report(points, tets),
        element_ids=np.array(element_ids, dtype=np.int64),
        element_nodes=element_nodes,
        smallest_dihedral=dihedral_angles(points, tets).min(axis=1),
    )


def highlight_worst(view_object, quality, threshold_deg=DEFAULT_THRESHOLD_DEG):
    """Colour the faces of the tetrahedra under the threshold and mark all their nodes (also of
    those inside the part); returns how many tetrahedra are highlighted."""
    rows = quality.worst(threshold_deg)
    clear_highlight(view_object)
    if len(rows) == 0:
        return 0
    nodes = sorted({n for row in rows for n in quality.element_nodes[row]})
    view_object.HighlightedNodes = nodes
    # FreeCAD paints every face of an element missing from the map green, so list them all.
    base = tuple(view_object.ShapeColor[:3])
    colors = dict.fromkeys(quality.element_ids.tolist(), base)
    colors.update(dict.fromkeys(quality.element_ids[rows].tolist(), HIGHLIGHT_COLOR))
    view_object.ElementColor = colors
    return len(rows)


def clear_highlight(view_object):
    view_object.resetHighlightedNodes()
    view_object.ElementColor = {}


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

"""Checks on the B-rep before any meshing work starts.

Geometry the mesher cannot mesh at the requested sizes is refused at once, naming the faces,
edges or vertices at fault and what would resolve it, instead of after minutes of refinement
ending in a failed volume check (a 1e-3 mm wall in a 10 mm part at max_size 2 took 200 s).
"""
import dataclasses
from itertools import combinations

import Part

from ..core.errors import InvalidGeometryError

# Two faces are "opposite" (the two sides of a wall or of a slit) when their outward normals at
# the closest points make more than 120 degrees. Faces that meet at a step or at a narrow
# chamfer or fillet are closer to parallel or perpendicular and are not refused here.
_OPPOSITE_NORMALS_COSINE = -0.5


def check_shape(inventory, parameters):
    """Raise InvalidGeometryError for geometry that cannot be meshed with `parameters`."""
    _check_nothing_outside_the_solids(inventory)
    _check_no_feature_thinner_than_min_size(inventory, parameters)


def _check_nothing_outside_the_solids(inventory):
    """A compound of a solid and loose faces, edges or vertices: only the solid can be meshed."""
    loose = []
    for kind, entities, owners, children_of in (
            ("Face", inventory.faces, inventory.solids, lambda solid: solid.Faces),
            ("Edge", inventory.edges, inventory.faces, lambda face: face.Edges),
            ("Vertex", inventory.vertices, inventory.edges, lambda edge: edge.Vertexes)):
        owned = {child.hashCode() for owner in owners for child in children_of(owner)}
        loose += [f"{kind}{number}" for number, entity in enumerate(entities, start=1)
                  if entity.hashCode() not in owned]
    if loose:
        listed = ", ".join(loose[:8]) + (f" and {len(loose) - 8} more" if len(loose) > 8 else "")
        raise InvalidGeometryError(
            f"the shape holds {listed} outside its solid(s): loose geometry cannot be meshed as a "
            f"volume; mesh the solid alone or remove them (Part > Compound > Explode compound)"
        )


@dataclasses.dataclass
class _ThinFeature:
    faces: tuple  # inventory face numbers
    gap: float
    kind: str  # "wall" (material between the faces), "slit" (air between them) or "gap" (between solids)
    area: float  # of the smaller face
    solids: tuple  # the solid numbers of the two faces


def _check_no_feature_thinner_than_min_size(inventory, parameters):
    """Two faces that share no edge or vertex yet face each other closer than min_size, in one
    solid or in two of one solid group: the restricted Delaunay refinement cannot separate them, so
    it refines to min_size everywhere near them and then leaves part of the solid unmeshed (or,
    between two solids, refines on for as long as it is let: FreeCAD's Idflibs inductor RLF_12545,
    when its solids were meshed together, made 80k vertices in 7 minutes and went on)."""
    found = _thin_features(inventory, parameters.min_size)
    if not found:
        return
    thinnest = min(found, key=lambda feature: feature.gap)
    first, second = thinnest.faces
    more = f" ({len(found) - 1} more face pair(s) like it)" if len(found) > 1 else ""
    needed = dataclasses.replace(parameters, max_size=thinnest.gap, min_size=None, facet_distance=None)
    estimate = needed.estimated_tets(thinnest.area * thinnest.gap)
    between = " between Solid{} and Solid{}".format(*thinnest.solids) if thinnest.kind == "gap" else ""
    remedy = ("make the solids touch or move them apart" if thinnest.kind == "gap"
              else f"thicken or remove the {thinnest.kind} (e.g. Part > Defeaturing)")
    raise InvalidGeometryError(
        f"Face{first} and Face{second} face each other {thinnest.gap:.3g} mm apart (a {thinnest.kind} "
        f"{thinnest.gap:.3g} mm thick{between}){more}, less than min_size = {parameters.min_size:g} mm, "
        f"so the mesher cannot separate them. Meshing it needs min_size below {thinnest.gap:.3g} mm (with "
        f"the default min_size, max_size below {50 * thinnest.gap:.3g} mm) and elements that small "
        f"across the {thinnest.kind}: about {estimate:.2g} tetrahedra there "
        f"(max_tets = {parameters.max_tets}); otherwise {remedy}"
    )


def _thin_features(inventory, min_size):
    number_of = {face.hashCode(): number for number, face in enumerate(inventory.faces, start=1)}
    solids = [[_FaceToCompare(number_of[face.hashCode()], face, solid_number, min_size) for face in solid.Faces]
              for solid_number, solid in enumerate(inventory.solids, start=1)]
    pairs = [pair for faces in solids for pair in combinations(faces, 2)]
    # Between solids only within a solid group: other groups are meshed apart (solid_groups.py).
    pairs += [(a, b) for group in inventory.solid_groups for one, other in combinations(group, 2)
              for a in solids[one - 1] for b in solids[other - 1]]
    features = []
    for a, b in pairs:
        if a.vertices & b.vertices or not a.reach.intersect(b.box):
            continue
        try:
            gap, points, _ = a.face.distToShape(b.face)
            # gap 0: the faces intersect, which the native PSC validation names.
            if not 0.0 < gap < min_size:
                continue
            point_a, point_b = points[0]
            normal_a, normal_b = _outward_normal(a.face, point_a), _outward_normal(b.face, point_b)
        except Part.OCCError:
            continue  # OCC cannot measure this pair; the mesher's own checks still apply
        if normal_a.dot(normal_b) > _OPPOSITE_NORMALS_COSINE:
            continue
        if a.solid != b.solid:
            kind = "gap"
        else:  # seen from face a, a wall's other side lies behind its outward normal
            kind = "wall" if (point_b - point_a).dot(normal_a) <= 0.0 else "slit"
        features.append(_ThinFeature(
            faces=(a.number, b.number), gap=gap, kind=kind, area=min(a.face.Area, b.face.Area),
            solids=(a.solid, b.solid)))
    return features


class _FaceToCompare:
    """What the pair loop needs of a face, computed once (BoundBox is rebuilt on every access)."""

    def __init__(self, number, face, solid, min_size):
        self.number = number
        self.face = face
        self.solid = solid
        self.vertices = {vertex.hashCode() for vertex in face.Vertexes}
        self.box = face.BoundBox
        self.reach = face.BoundBox
        self.reach.enlarge(min_size)


def _outward_normal(face, point):
    # Face.normalAt follows the face's orientation in the solid, so it points out of the material.
    u, v = face.Surface.parameter(point)
    return face.normalAt(u, v)

"""CAD parts for the tests, built with FreeCAD's Part API (no files, no licence question)."""
import FreeCAD
import Part


def box(length=20.0, width=10.0, height=5.0):
    return Part.makeBox(length, width, height)


def cylinder(radius=3.0, height=10.0):
    return Part.makeCylinder(radius, height)


def plate_with_fillets_and_holes():
    """20 x 10 x 5 plate, one through hole of R2, four vertical edges filleted R1."""
    plate = Part.makeBox(20, 10, 5).cut(Part.makeCylinder(2, 5, FreeCAD.Vector(10, 5, 0)))
    box_corner_edges = [e for e in plate.Edges
                        if all(v.X in (0, 20) and v.Y in (0, 10) for v in e.Vertexes)
                        and abs(e.Vertexes[0].Z - e.Vertexes[1].Z) > 1]
    return plate.makeFillet(1, box_corner_edges)


def bracket():
    """The bundled example part (resources/examples/bracket.step)."""
    from conftest import REPOSITORY
    return Part.read(str(REPOSITORY / "resources" / "examples" / "bracket.step"))

"""Builds the bundled example part, a bracket, and writes bracket.step beside this file.

A 100 x 40 x 10 mm plate, corners filleted (R6), two bolt holes (R4) that are fixed in the
example analysis and a central bore (R8) loaded by pressure: curved faces under both kinds of
constraint. Run with: freecadcmd resources/examples/make_bracket.py
"""
import os

import FreeCAD
import Part

HERE = os.path.dirname(os.path.abspath(__file__))


def make_bracket():
    plate = Part.makeBox(100, 40, 10)
    vertical_edges = [e for e in plate.Edges if abs(e.Vertexes[0].Z - e.Vertexes[1].Z) > 1]
    plate = plate.makeFillet(6, vertical_edges)
    for x, radius in ((12, 4), (88, 4), (50, 8)):
        plate = plate.cut(Part.makeCylinder(radius, 10, FreeCAD.Vector(x, 20, 0)))
    return plate.removeSplitter()


make_bracket().exportStep(os.path.join(HERE, "bracket.step"))

"""FreeCAD FEM calls that differ between 0.20 and 1.x, each branched in one place.

0.20: Force and Pressure are plain floats in N and MPa, the solver factory is
makeSolverCalculixCcxTools. 1.x: they are quantities (strings with units are accepted) and the
factory is makeSolverCalculiXCcxTools.
"""
import ObjectsFem


def make_ccx_solver(doc, name="CalculiXccxTools"):
    factory = getattr(ObjectsFem, "makeSolverCalculiXCcxTools", None) or getattr(
        ObjectsFem, "makeSolverCalculixCcxTools")
    return factory(doc, name)


def set_quantity(obj, property_name, value, unit):
    """Set a Force/Pressure-like property to `value` given in `unit` (N, MPa) on either version."""
    if obj.getTypeIdOfProperty(property_name) == "App::PropertyFloat":
        setattr(obj, property_name, float(value))
    else:
        setattr(obj, property_name, f"{value} {unit}")

"""The FreeCAD 0.20 / 1.x branches of fem_compat both work (the 1.x property types exist in 0.20)."""
import FreeCAD
import ObjectsFem

from freecad_mesher.app import fem_compat


def test_pressure_as_a_float_on_0_20_and_as_a_quantity_on_1_x(doc):
    pressure = ObjectsFem.makeConstraintPressure(doc, "Pressure")
    fem_compat.set_quantity(pressure, "Pressure", 10.0, "MPa")
    assert pressure.Pressure == 10.0  # 0.20: App::PropertyFloat in MPa
    quantity_like = doc.addObject("App::FeaturePython", "QuantityPressure")
    quantity_like.addProperty("App::PropertyPressure", "Pressure")  # the 1.x type
    fem_compat.set_quantity(quantity_like, "Pressure", 10.0, "MPa")
    assert quantity_like.Pressure.getValueAs("MPa").Value == 10.0


def test_solver_factory_is_found_under_either_spelling(doc, monkeypatch):
    solver = fem_compat.make_ccx_solver(doc, "Solver0")
    assert solver.Proxy.Type == "Fem::SolverCcxTools"
    # FreeCAD 1.x renamed the factory: offer only the new spelling and it must be used.
    monkeypatch.setattr(ObjectsFem, "makeSolverCalculiXCcxTools",
                        ObjectsFem.makeSolverCalculixCcxTools, raising=False)
    monkeypatch.delattr(ObjectsFem, "makeSolverCalculixCcxTools")
    assert fem_compat.make_ccx_solver(doc, "Solver1").Proxy.Type == "Fem::SolverCcxTools"


def test_mesh_object_type_follows_the_version(doc):
    from freecad_mesher.app.mesh_object import create_mesh_object
    mesh = create_mesh_object(doc)
    expected = ("Fem::FemMeshShapeBaseObjectPython" if "Fem::FemMeshShapeBaseObjectPython"
                in doc.supportedTypes() else "Fem::FemMeshObjectPython")
    assert mesh.TypeId == expected and "Shape" in mesh.PropertiesList
    assert FreeCAD.Version()[:2] != ["0", "20"] or expected == "Fem::FemMeshObjectPython"

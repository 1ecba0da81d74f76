"""The mesh object's GUI-facing properties without a GUI: FreeCAD FEM's own mesh regions and
groups attach to it, everything persists in the FCStd, the metric properties give make_mesh's
`metric=` argument; and InitGui.py's two ways into the FEM workbench (0.20 and 1.0+)."""
import os

import FreeCAD
import ObjectsFem
import Part
import pytest

from conftest import REPOSITORY, add_part
from freecad_mesher.app.adaptation import ResultMetric
from freecad_mesher.app import mesh_object
from freecad_mesher.core.errors import InvalidParameterError


def test_fem_regions_and_groups_attach_and_persist(tmp_path):
    doc = FreeCAD.newDocument("Regions")
    part = add_part(doc, Part.makeBox(20, 10, 5), "Block")
    mesh = mesh_object.create_mesh_object(doc)
    mesh.Shape = part
    region = ObjectsFem.makeMeshRegion(doc, mesh, 0.8)
    region.References = [(part, ("Face6", "Edge1"))]
    group = ObjectsFem.makeMeshGroup(doc, mesh, True)
    group.References = [(part, ("Face1",))]
    group.Label = "Clamped"
    mesh.Algorithm = "Anisotropic"
    mesh.MetricSizes = FreeCAD.Vector(2, 2, 0.5)
    mesh.MetricFile = str(tmp_path / "field.sol")
    assert mesh.MeshRegionList == [region] and mesh.MeshGroupList == [group]
    sol_path = str(tmp_path / "field.sol")

    reopened = _saved_and_reopened(doc, tmp_path / "regions.FCStd")
    try:
        again = reopened.getObject("FEMMeshInterleaved")
        region_again, = again.MeshRegionList
        group_again, = again.MeshGroupList
        assert region_again.Proxy.Type == "Fem::MeshRegion"
        assert region_again.CharacteristicLength.getValueAs("mm").Value == pytest.approx(0.8)
        assert [(o.Name, names) for o, names in region_again.References] == [("Block", ("Face6", "Edge1"))]
        assert group_again.UseLabel and group_again.Label == "Clamped"
        assert [(o.Name, names) for o, names in group_again.References] == [("Block", ("Face1",))]
        assert again.Algorithm == "Anisotropic" and tuple(again.MetricSizes) == (2, 2, 0.5)
        assert again.MetricFile == sol_path
        assert again.getEnumerationsOfProperty("MetricSource") == list(mesh_object.METRIC_SOURCES)
    finally:
        FreeCAD.closeDocument(reopened.Name)


def test_a_document_from_before_these_properties_gets_them_on_restore(tmp_path):
    doc = FreeCAD.newDocument("Old")
    mesh = mesh_object.create_mesh_object(doc)
    for name in ("MeshRegionList", "MeshGroupList", "Algorithm", "MetricSource", "MetricSizes",
                 "MetricFile", "MetricResult", "MetricResultField", "MetricTargetError", "MetricGradation"):
        mesh.removeProperty(name)
    reopened = _saved_and_reopened(doc, tmp_path / "old.FCStd")
    try:
        again = reopened.getObject("FEMMeshInterleaved")
        assert again.MeshRegionList == [] and again.Algorithm == "Interleaved"
        assert (again.MetricResultField, again.MetricTargetError) == ("von Mises stress", 0.05)
        ObjectsFem.makeMeshRegion(reopened, again, 1.0)  # FEM's factory accepts the restored object
        assert len(again.MeshRegionList) == 1
    finally:
        FreeCAD.closeDocument(reopened.Name)


def _saved_and_reopened(document, path):
    document.saveAs(str(path))
    FreeCAD.closeDocument(document.Name)
    return FreeCAD.openDocument(str(path))


def test_metric_argument_of_each_source(doc, tmp_path):
    mesh = mesh_object.create_mesh_object(doc)
    mesh.MetricSizes = FreeCAD.Vector(2, 4, 0.5)
    assert mesh_object.metric_argument(mesh) == [[0.25, 0, 0], [0, 0.0625, 0], [0, 0, 4.0]]
    mesh.MetricSource = "MEDIT .sol file"
    sol = tmp_path / "field.sol"
    sol.write_text("MeshVersionFormatted 2\nDimension 3\nEnd\n")
    mesh.MetricFile = str(sol)
    assert mesh_object.metric_argument(mesh) == str(sol)
    mesh.MetricSource = "CalculiX result"
    result = ObjectsFem.makeResultMechanical(doc, "Result")
    mesh.MetricResult = result
    mesh.MetricTargetError, mesh.MetricResultField = 0.02, "displacement"
    assert mesh_object.metric_argument(mesh) == ResultMetric(result, 0.02, "displacement")


@pytest.mark.parametrize("source, setting, named", [
    ("Constant sizes", ("MetricSizes", FreeCAD.Vector(2, 0, 1)), "MetricSizes must be three positive lengths"),
    ("MEDIT .sol file", ("MetricFile", "/nonexistent/field.sol"), "MetricFile '/nonexistent/field.sol' is not a file"),
    ("CalculiX result", ("MetricResult", None), "MetricResult is empty"),
])
def test_a_metric_that_cannot_be_used_is_refused_by_name(doc, source, setting, named):
    mesh = mesh_object.create_mesh_object(doc)
    mesh.MetricSource = source
    setattr(mesh, *setting)
    with pytest.raises(InvalidParameterError, match=named):
        mesh_object.metric_argument(mesh)


# -- InitGui.py: the FEM workbench on 0.20 (no manipulators) and on 1.0+ ----------------------
class _FakeGui:
    """Stands in for FreeCAD's Gui module, which exists only in a running GUI (the FreeCAD of
    these tests is 0.20 without one, so the 1.0 branch cannot run for real here)."""

    def __init__(self, with_manipulators):
        self.workbenches, self.preference_pages, self.manipulators = [], [], []
        if with_manipulators:
            self.addWorkbenchManipulator = self.manipulators.append

    def addWorkbench(self, workbench):
        self.workbenches.append(workbench)

    def addPreferencePage(self, path, group):
        self.preference_pages.append((path, group))


@pytest.fixture
def fem_toolbars():
    toolbars = FreeCAD.ParamGet("User parameter:BaseApp/Workbench/FemWorkbench/Toolbar")
    yield toolbars
    toolbars.RemGroup("Custom_FemMesher")


@pytest.mark.parametrize("with_manipulators", [False, True], ids=["0.20", "1.0+"])
def test_initgui_puts_our_commands_into_the_fem_workbench(with_manipulators, fem_toolbars):
    gui = _FakeGui(with_manipulators)
    namespace = {"Gui": gui, "Workbench": object, "__name__": "InitGui"}
    exec(compile((REPOSITORY / "InitGui.py").read_text(), "InitGui.py", "exec"), namespace)
    manipulator_class = namespace["FemMesherFemManipulator"]

    # Both versions: our toolbar among the FEM workbench's user toolbars, every command in order.
    toolbar = fem_toolbars.GetGroup("Custom_FemMesher")
    assert toolbar.GetString("Name") == "FEM Mesher" and toolbar.GetBool("Active")
    assert [name for name in toolbar.GetStrings() if name.startswith("FemMesher_")] == list(
        manipulator_class.COMMANDS)
    assert all(toolbar.GetString(name) == "freecad_mesher.gui.register" for name in manipulator_class.COMMANDS)
    assert os.path.basename(gui.preference_pages[0][0]) == "preferences.ui"

    if with_manipulators:  # 1.0+: a "FEM Mesher" submenu after Gmsh's entry of FEM's Mesh menu
        manipulator, = gui.manipulators
        assert manipulator.menu_entries() == [
            {"insert": "FemMesher_Commands", "menuItem": "FEM_MeshGmshFromShape", "after": ""}]
    else:
        assert gui.manipulators == [] and not hasattr(gui, "addWorkbenchManipulator")


def test_store_algorithm_keeps_what_metric_argument_gives_back(doc, tmp_path):
    mesh = mesh_object.create_mesh_object(doc)
    tensor = [[0.25, 0, 0], [0, 0.0625, 0], [0, 0, 4.0]]
    mesh_object.store_algorithm(mesh, "anisotropic", tensor)
    assert mesh.Algorithm == "Anisotropic" and tuple(mesh.MetricSizes) == (2, 4, 0.5)
    assert mesh_object.metric_argument(mesh) == tensor
    sol = tmp_path / "field.sol"
    sol.write_text("MeshVersionFormatted 2\nDimension 3\nEnd\n")
    mesh_object.store_algorithm(mesh, "anisotropic", sol)
    assert mesh.MetricSource == "MEDIT .sol file" and mesh_object.metric_argument(mesh) == str(sol)
    result = ObjectsFem.makeResultMechanical(doc, "Result")
    mesh_object.store_algorithm(mesh, "anisotropic", result)
    assert mesh.MetricSource == "CalculiX result"
    assert mesh_object.metric_argument(mesh) == ResultMetric(result)
    mesh_object.store_algorithm(mesh, "anisotropic", ResultMetric(result, 0.01, "displacement", 1.5))
    assert mesh_object.metric_argument(mesh) == ResultMetric(result, 0.01, "displacement", 1.5)
    mesh_object.store_algorithm(mesh, "interleaved")
    assert mesh.Algorithm == "Interleaved"


@pytest.mark.parametrize("algorithm, metric, named", [
    ("delaunay", None, "algorithm must be one of interleaved, anisotropic"),
    ("anisotropic", None, "needs metric="),
    ("anisotropic", [[1, 0.5, 0], [0.5, 1, 0], [0, 0, 1]], "must be diagonal"),
    ("anisotropic", [[1, 0, 0], [0, -1, 0], [0, 0, 1]], "positive definite"),
    ("anisotropic", [[1, 0], [0, 1]], "3x3 tensor"),
    ("anisotropic", lambda x, y, z: [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "sample it into a MEDIT .sol"),
])
def test_store_algorithm_refuses_what_the_document_cannot_hold(doc, algorithm, metric, named):
    mesh = mesh_object.create_mesh_object(doc)
    with pytest.raises(InvalidParameterError, match=named):
        mesh_object.store_algorithm(mesh, algorithm, metric)
    assert mesh.Algorithm == "Interleaved" and tuple(mesh.MetricSizes) == (0, 0, 0)


def test_metric_measures_come_from_the_statistics_of_an_anisotropic_mesh(doc):
    mesh = mesh_object.create_mesh_object(doc)
    assert mesh_object.metric_measures(mesh) == []
    # fcm-aniso's STATS keys (native/aniso), as api.py stores them under "native".
    mesh.MeshStatistics = ('{"quality": {}, "native": {"vertices": 120, "inconsistent_stars": 0,'
                           ' "metric_edge_share_in_range": 0.9534, "metric_quality_min": 0.41,'
                           ' "metric_edge_length_max": 1.62}}')
    assert mesh_object.metric_measures(mesh) == [("Inconsistent stars at the end", "0"),
                                                 ("Metric edge length max", "1.62"),
                                                 ("Edges of metric length in [0.71, 1.41]", "95.3 %"),
                                                 ("Quality in the metric, smallest", "0.41")]

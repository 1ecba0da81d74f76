"""GUI commands. Each emits the doCommand lines a macro would contain, so the Python console
shows how to script what the user just did (FreeCAD FEM's own pattern)."""
import FreeCAD
import FreeCADGui

from ..app import mesh_object, preferences
from . import view_provider
from .resources import icon


class MeshInterleavedCommand:
    """New mesh object for the selected solid, then its task panel (meshing starts on Apply)."""

    def GetResources(self):
        return {
            "Pixmap": icon("mesh_interleaved.svg"),
            "MenuText": "Mesh with the interleaved Delaunay mesher",
            "ToolTip": ("Tetrahedral FEM mesh of the selected solid (tet10 by default), added to the "
                        "active analysis; opens the mesh panel. With a mesh of ours selected, opens "
                        "its panel."),
        }

    def IsActive(self):
        selected = _single_selection()
        if selected is None or FreeCADGui.Control.activeDialog():
            return False
        return mesh_object.is_interleaved_mesh(selected) or _has_solid(selected)

    def Activated(self):
        selected = _single_selection()
        if mesh_object.is_interleaved_mesh(selected):
            FreeCADGui.doCommand(f"Gui.ActiveDocument.setEdit({selected.Name!r})")
            return
        document = selected.Document
        analysis = _active_analysis(document)
        FreeCADGui.addModule("freecad_mesher")
        FreeCADGui.doCommand(
            f"mesh = freecad_mesher.make_mesh_object(App.ActiveDocument, App.ActiveDocument.{selected.Name}, "
            f"max_size='{preferences.default_max_size(selected.Shape):g} mm', "
            f"element_order={preferences.default_element_order()!r})")
        if analysis is not None:
            _emit_analysis_membership(analysis)
        FreeCADGui.doCommand("App.ActiveDocument.recompute()")
        created = document.ActiveObject
        if created is not None and isinstance(getattr(created.ViewObject, "Proxy", None),
                                              view_provider.ViewProviderInterleavedMesh):
            created.ViewObject.Proxy.created_by_command = True
        FreeCADGui.doCommand("Gui.ActiveDocument.setEdit(mesh.Name)")


class QualityReportCommand:
    def GetResources(self):
        return {
            "Pixmap": icon("quality_report.svg"),
            "MenuText": "Mesh quality report",
            "ToolTip": ("Dihedral angles, radius ratios and a histogram of the selected FEM mesh "
                        "(any mesher's); highlights the worst tetrahedra in the 3D view"),
        }

    def IsActive(self):
        selected = _single_selection()
        return (selected is not None and selected.isDerivedFrom("Fem::FemMeshObject")
                and selected.FemMesh.VolumeCount > 0)

    def Activated(self):
        selected = _single_selection()
        FreeCADGui.addModule("freecad_mesher.gui.quality_dialog")
        FreeCADGui.addModule("freecad_mesher")
        FreeCADGui.doCommand(f"print(freecad_mesher.quality_of(App.ActiveDocument.{selected.Name}).summary())")
        FreeCADGui.doCommand("freecad_mesher.gui.quality_dialog.show_quality_report("
                             f"App.ActiveDocument.{selected.Name})")


class ClearMeshCommand:
    def GetResources(self):
        return {
            "Pixmap": icon("clear_mesh.svg"),
            "MenuText": "Clear mesh",
            "ToolTip": ("Empty the selected interleaved mesh object (nodes, elements, groups and "
                        "statistics); its parameters stay, Apply in its panel meshes again"),
        }

    def IsActive(self):
        selected = _single_selection()
        return (selected is not None and mesh_object.is_interleaved_mesh(selected)
                and selected.FemMesh.NodeCount > 0 and not FreeCADGui.Control.activeDialog())

    def Activated(self):
        target = f"App.ActiveDocument.{_single_selection().Name}"
        FreeCADGui.addModule("Fem")
        FreeCADGui.doCommand(f"{target}.FemMesh = Fem.FemMesh()")
        FreeCADGui.doCommand(f"{target}.MeshStatistics = ''")
        FreeCADGui.doCommand("App.ActiveDocument.recompute()")


def _single_selection():
    selection = FreeCADGui.Selection.getSelection()
    return selection[0] if len(selection) == 1 else None


def _has_solid(obj):
    shape = getattr(obj, "Shape", None)
    return hasattr(shape, "Solids") and bool(shape.Solids)


def _active_analysis(document):
    try:
        import FemGui
        analysis = FemGui.getActiveAnalysis()
    except (ImportError, AttributeError):
        return None
    return analysis if analysis is not None and analysis.Document == document else None


def _emit_analysis_membership(analysis):
    """One mesh per analysis (as make_mesh does): a mesh already there leaves the analysis group
    but stays in the document."""
    others = [m for m in analysis.Group if m.isDerivedFrom("Fem::FemMeshObject")]
    FreeCADGui.doCommand(f"freecad_mesher.add_to_analysis(App.ActiveDocument.{analysis.Name}, mesh)")
    if others:
        FreeCAD.Console.PrintMessage(
            f"{', '.join(m.Label for m in others)} left {analysis.Label} (one mesh per analysis) "
            f"and stay in the document\n")


COMMANDS = ["FemMesher_MeshInterleaved", "FemMesher_QualityReport", "FemMesher_ClearMesh"]
_COMMAND_CLASSES = {
    "FemMesher_MeshInterleaved": MeshInterleavedCommand,
    "FemMesher_QualityReport": QualityReportCommand,
    "FemMesher_ClearMesh": ClearMeshCommand,
}


def register_commands():
    """Add our commands to FreeCAD (once: the workbench and the FEM toolbar may both ask)."""
    known = set(FreeCADGui.listCommands())
    for name in COMMANDS:
        if name not in known:
            FreeCADGui.addCommand(name, _COMMAND_CLASSES[name]())

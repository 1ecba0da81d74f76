"""GUI commands. Each emits the doCommand lines a macro would contain, so the Python console
shows how to script what the user just did (FreeCAD FEM's own pattern)."""
import FreeCAD
import FreeCADGui

from ..app import mesh_object, preferences
from . import view_provider
from .region_commands import MeshGroupCommand, MeshRegionCommand
from .resources import icon
from .selection import active_analysis, single_selection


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
        selected = single_selection()
        if selected is None or FreeCADGui.Control.activeDialog():
            return False
        return mesh_object.is_interleaved_mesh(selected) or _has_solid(selected)

    def Activated(self):
        selected = single_selection()
        if mesh_object.is_interleaved_mesh(selected):
            FreeCADGui.doCommand(f"Gui.ActiveDocument.setEdit({selected.Name!r})")
            return
        _emit_new_mesh(selected)


class MeshAnisotropicCommand(MeshInterleavedCommand):
    """New mesh object meshed by the anisotropic star-set mesher; its panel shows the metric."""

    def GetResources(self):
        return {
            "Pixmap": icon("mesh_anisotropic.svg"),
            "MenuText": "Mesh anisotropically",
            "ToolTip": ("Tetrahedra stretched along a metric (constant sizes along X, Y, Z, a MEDIT "
                        ".sol file, or from the analysis's CalculiX result) for the selected solid; "
                        "opens the mesh panel in its anisotropic mode"),
        }

    def Activated(self):
        selected = single_selection()
        if mesh_object.is_interleaved_mesh(selected):  # its panel, switched over (kept on Apply only)
            FreeCADGui.doCommand(f"Gui.ActiveDocument.setEdit({selected.Name!r})")
            panel = getattr(selected.ViewObject.Proxy, "panel", None)
            if panel is not None:
                panel.choose_algorithm("Anisotropic")
            return
        # A first metric: isotropic at the default size; the panel then stretches it.
        size = preferences.default_max_size(selected.Shape)
        _emit_new_mesh(selected, f", algorithm='anisotropic', "
                                 f"metric={mesh_object.sizes_to_tensor((size, size, size))!r}")


def _emit_new_mesh(selected, extra_arguments=""):
    """The lines that make a mesh object of `selected`, put it in the active analysis and open its
    panel (with Cancel removing it again while it holds no mesh)."""
    document = selected.Document
    analysis = active_analysis(document)
    FreeCADGui.addModule("freecad_mesher")
    FreeCADGui.doCommand(
        f"mesh = freecad_mesher.make_mesh_object(App.ActiveDocument, App.ActiveDocument.{selected.Name}, "
        f"max_size='{preferences.default_max_size(selected.Shape):g} mm', "
        f"element_order={preferences.default_element_order()!r}{extra_arguments})")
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
        selected = single_selection()
        return (selected is not None and selected.isDerivedFrom("Fem::FemMeshObject")
                and selected.FemMesh.VolumeCount > 0)

    def Activated(self):
        selected = single_selection()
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
        selected = single_selection()
        return (selected is not None and mesh_object.is_interleaved_mesh(selected)
                and selected.FemMesh.NodeCount > 0 and not FreeCADGui.Control.activeDialog())

    def Activated(self):
        target = f"App.ActiveDocument.{single_selection().Name}"
        FreeCADGui.addModule("Fem")
        FreeCADGui.doCommand(f"{target}.FemMesh = Fem.FemMesh()")
        FreeCADGui.doCommand(f"{target}.MeshStatistics = ''")
        FreeCADGui.doCommand("App.ActiveDocument.recompute()")


def _has_solid(obj):
    shape = getattr(obj, "Shape", None)
    return hasattr(shape, "Solids") and bool(shape.Solids)


def _emit_analysis_membership(analysis):
    """One mesh per analysis (as make_mesh does): a mesh already there leaves the analysis group
    but stays in the document."""
    others = [m for m in analysis.Group if m.isDerivedFrom("Fem::FemMeshObject")]
    FreeCADGui.doCommand(f"freecad_mesher.add_to_analysis(App.ActiveDocument.{analysis.Name}, mesh)")
    if others:
        FreeCAD.Console.PrintMessage(
            f"{', '.join(m.Label for m in others)} left {analysis.Label} (one mesh per analysis) "
            f"and stay in the document\n")


COMMANDS = ["FemMesher_MeshInterleaved", "FemMesher_MeshAnisotropic", "FemMesher_MeshRegion",
            "FemMesher_MeshGroup", "FemMesher_QualityReport", "FemMesher_ClearMesh"]
_COMMAND_CLASSES = {
    "FemMesher_MeshInterleaved": MeshInterleavedCommand,
    "FemMesher_MeshAnisotropic": MeshAnisotropicCommand,
    "FemMesher_MeshRegion": MeshRegionCommand,
    "FemMesher_MeshGroup": MeshGroupCommand,
    "FemMesher_QualityReport": QualityReportCommand,
    "FemMesher_ClearMesh": ClearMeshCommand,
}
# One entry standing for all of them: a submenu in FEM's Mesh menu, a drop-down in its toolbar.
COMMAND_GROUP = "FemMesher_Commands"


class CommandGroup:
    def GetCommands(self):
        return tuple(COMMANDS)

    def GetDefaultCommand(self):
        return 0

    def GetResources(self):
        return {"Pixmap": icon("workbench.svg"), "MenuText": "FEM Mesher",
                "ToolTip": "Tetrahedral meshes of the FEM Mesher add-on", "DropDownMenu": True}

    def IsActive(self):
        return FreeCAD.ActiveDocument is not None


def register_commands():
    """Add our commands to FreeCAD (once: the workbench and the FEM toolbar may both ask)."""
    known = set(FreeCADGui.listCommands())
    for name in COMMANDS:
        if name not in known:
            FreeCADGui.addCommand(name, _COMMAND_CLASSES[name]())
    if COMMAND_GROUP not in known:
        FreeCADGui.addCommand(COMMAND_GROUP, CommandGroup())

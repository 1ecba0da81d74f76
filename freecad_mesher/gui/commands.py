"""GUI commands. Each emits the doCommand lines a macro would contain, so the Python console
shows how to script what the user just did (FreeCAD FEM's own pattern)."""
import FreeCAD
import FreeCADGui

from . import view_provider  # noqa: F401  (registers the view provider for new mesh objects)
from .resources import icon

# A first mesh at about 1/20 of the part's diagonal: coarse enough to be quick, fine enough to look at.
_DEFAULT_SIZE_FRACTION = 1.0 / 20.0


class MeshInterleavedCommand:
    def GetResources(self):
        return {
            "Pixmap": icon("mesh_interleaved.svg"),
            "MenuText": "Mesh with the interleaved Delaunay mesher",
            "ToolTip": "Tetrahedral FEM mesh (2nd order) of the selected solid, added to the active analysis",
        }

    def IsActive(self):
        selection = FreeCADGui.Selection.getSelection()
        return len(selection) == 1 and hasattr(selection[0], "Shape") and bool(selection[0].Shape.Solids)

    def Activated(self):
        part = FreeCADGui.Selection.getSelection()[0]
        size = round(part.Shape.BoundBox.DiagonalLength * _DEFAULT_SIZE_FRACTION, 3)
        analysis = _active_analysis()
        FreeCADGui.addModule("freecad_mesher")
        target = f"App.ActiveDocument.{analysis.Name}" if analysis else "None"
        FreeCADGui.doCommand(
            f"mesh = freecad_mesher.make_mesh(App.ActiveDocument, App.ActiveDocument.{part.Name}, "
            f"max_size={size}, element_order='2nd', analysis={target})"
        )
        FreeCAD.ActiveDocument.recompute()


def _active_analysis():
    try:
        import FemGui
        return FemGui.getActiveAnalysis()
    except (ImportError, AttributeError):
        return None


COMMANDS = ["FemMesher_MeshInterleaved"]
_COMMAND_CLASSES = {"FemMesher_MeshInterleaved": MeshInterleavedCommand}


def register_commands():
    for name in COMMANDS:
        FreeCADGui.addCommand(name, _COMMAND_CLASSES[name]())

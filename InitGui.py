# FreeCAD executes this file (it is not imported, so there is no __file__ here) when the GUI
# starts. It registers the workbench; the package itself is imported only in Initialize(), so a
# broken install cannot stop FreeCAD from starting.
import importlib.util
import os


def _icon_path(name):
    spec = importlib.util.find_spec("freecad_mesher")
    package_folder = os.path.dirname(spec.origin) if spec and spec.origin else ""
    return os.path.join(os.path.dirname(package_folder), "resources", "icons", name)


class FemMesherWorkbench(Workbench):  # noqa: F821  (Workbench is provided by FreeCAD)
    MenuText = "FEM Mesher"
    ToolTip = "Tetrahedral meshes for FEM: interleaved Delaunay refinement and optimization"
    Icon = _icon_path("workbench.svg")

    def Initialize(self):
        import freecad_mesher.gui

        freecad_mesher.gui.register_commands()
        self.appendToolbar("FEM Mesher", freecad_mesher.gui.COMMANDS)
        self.appendMenu("&FEM Mesher", freecad_mesher.gui.COMMANDS)

    def GetClassName(self):
        return "Gui::PythonWorkbench"


Gui.addWorkbench(FemMesherWorkbench())  # noqa: F821  (Gui is provided by FreeCAD)

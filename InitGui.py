# FreeCAD executes this file when the GUI starts: exec() inside a function, so names defined here
# are not globals, and neither functions nor class bodies below can see them (nor is there a
# __file__). Hence the methods import what they need and carry their constants as class attributes.
#
# It registers the workbench, the preferences page and our place in the FEM workbench. The package
# itself is imported only when a workbench needs the commands (Initialize() here, the FEM
# toolbar's module lookup, the 1.0 manipulator), so a broken install cannot stop FreeCAD.
import importlib.util
import os

import FreeCAD


class FemMesherWorkbench(Workbench):  # noqa: F821  (Workbench is provided by FreeCAD)
    MenuText = "FEM Mesher"
    ToolTip = "Tetrahedral meshes for FEM: interleaved Delaunay refinement and optimization"
    Icon = ""  # set below, once the resources folder is known

    def Initialize(self):
        import freecad_mesher.gui.register

        commands = list(freecad_mesher.gui.register.COMMANDS)
        self.appendToolbar("FEM Mesher", commands)
        self.appendMenu("&FEM Mesher", commands)

    def ContextMenu(self, recipient):
        import freecad_mesher.gui.register

        if recipient == "Tree":
            self.appendContextMenu("", list(freecad_mesher.gui.register.COMMANDS[1:]))

    def GetClassName(self):
        return "Gui::PythonWorkbench"


class FemMesherFemManipulator:
    """FreeCAD 1.0+: our commands in the FEM workbench's Mesh menu and toolbar, next to Gmsh's
    and Netgen's. Entries naming FEM's commands change nothing in other workbenches."""

    # Mirrors freecad_mesher.gui.COMMANDS (the GUI test checks it): naming them here spares
    # importing the package at startup.
    COMMANDS = ("FemMesher_MeshInterleaved", "FemMesher_QualityReport", "FemMesher_ClearMesh")
    ANCHOR = "FEM_MeshGmshFromShape"

    def modifyMenuBar(self):
        if not self.commands_ready():
            return []
        first, *others = self.COMMANDS
        return [{"insert": first, "menuItem": self.ANCHOR, "after": ""}] + [
            {"append": name, "menuItem": self.ANCHOR} for name in others]

    def modifyToolBars(self):
        if not self.commands_ready():
            return []
        first, *others = self.COMMANDS
        return [{"insert": first, "toolItem": self.ANCHOR}] + [
            {"append": name, "toolBar": "Mesh"} for name in others]

    @staticmethod
    def commands_ready():
        """True when the FEM workbench is being set up and our commands are registered."""
        import FreeCAD
        import FreeCADGui

        try:
            if FreeCADGui.activeWorkbench().name() != "FemWorkbench":
                return False
            import freecad_mesher.gui.register  # noqa: F401
            return True
        except Exception as error:  # a broken add-on must not break FEM's menus
            FreeCAD.Console.PrintWarning(f"FEM Mesher: not added to the FEM workbench: {error}\n")
            return False


_spec = importlib.util.find_spec("freecad_mesher")
_resources = os.path.join(os.path.dirname(os.path.dirname(_spec.origin)), "resources")
FemMesherWorkbench.Icon = os.path.join(_resources, "icons", "workbench.svg")
Gui.addWorkbench(FemMesherWorkbench())  # noqa: F821  (Gui is provided by FreeCAD)
Gui.addPreferencePage(os.path.join(_resources, "ui", "preferences.ui"), "FEM")  # noqa: F821

# Our commands in the FEM workbench too, unless the preference (freecad_mesher.app.preferences,
# AddToFemWorkbench) says no. 1.0+ has workbench manipulators. 0.20 only has a workbench's user
# toolbars (what Tools > Customize > Toolbars stores), each naming the module to import for its
# commands; a menu entry is not possible there.
_wanted = FreeCAD.ParamGet("User parameter:BaseApp/Preferences/Mod/FemMesher").GetBool(
    "AddToFemWorkbench", True)
_fem_toolbars = FreeCAD.ParamGet("User parameter:BaseApp/Workbench/FemWorkbench/Toolbar")
if hasattr(Gui, "addWorkbenchManipulator"):  # noqa: F821  (FreeCAD 1.0+)
    _fem_toolbars.RemGroup("Custom_FemMesher")  # left by 0.20 in a shared user.cfg
    if _wanted:
        Gui.addWorkbenchManipulator(FemMesherFemManipulator())  # noqa: F821
elif _wanted:
    _toolbar = _fem_toolbars.GetGroup("Custom_FemMesher")
    _toolbar.SetString("Name", "FEM Mesher")
    _toolbar.SetBool("Active", True)
    for _command in FemMesherFemManipulator.COMMANDS:
        _toolbar.SetString(_command, "freecad_mesher.gui.register")
else:
    _fem_toolbars.RemGroup("Custom_FemMesher")

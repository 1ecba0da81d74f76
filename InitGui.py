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
    """FreeCAD 1.0+: a "FEM Mesher" submenu in the FEM workbench's Mesh menu, after Gmsh's entry
    (the command group FemMesher_Commands, a drop-down of all our commands). Entries naming FEM's
    commands change nothing in other workbenches."""

    # Mirrors freecad_mesher.gui.COMMANDS (the GUI test checks it): naming them here spares
    # importing the package at startup.
    COMMANDS = ("FemMesher_MeshInterleaved", "FemMesher_MeshAnisotropic", "FemMesher_MeshRegion",
                "FemMesher_MeshGroup", "FemMesher_QualityReport", "FemMesher_ClearMesh")
    COMMAND_GROUP = "FemMesher_Commands"
    ANCHOR = "FEM_MeshGmshFromShape"
    TOOLBAR = "Custom_FemMesher"

    def modifyMenuBar(self):
        return self.menu_entries() if self.commands_ready() else []

    @classmethod
    def menu_entries(cls):
        return [{"insert": cls.COMMAND_GROUP, "menuItem": cls.ANCHOR, "after": ""}]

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

    @classmethod
    def add_fem_toolbar(cls, fem_toolbars):
        """Our toolbar in the FEM workbench, in 0.20 and 1.x: a workbench's user toolbar (what
        Tools > Customize > Toolbars stores) names, for each command, the module to import for it.
        Made afresh, so that it lists the commands of this version in their order."""
        fem_toolbars.RemGroup(cls.TOOLBAR)
        toolbar = fem_toolbars.GetGroup(cls.TOOLBAR)
        toolbar.SetString("Name", "FEM Mesher")
        toolbar.SetBool("Active", True)
        for command in cls.COMMANDS:
            toolbar.SetString(command, "freecad_mesher.gui.register")


_spec = importlib.util.find_spec("freecad_mesher")
_resources = os.path.join(os.path.dirname(os.path.dirname(_spec.origin)), "resources")
FemMesherWorkbench.Icon = os.path.join(_resources, "icons", "workbench.svg")
Gui.addWorkbench(FemMesherWorkbench())  # noqa: F821  (Gui is provided by FreeCAD)
Gui.addPreferencePage(os.path.join(_resources, "ui", "preferences.ui"), "FEM")  # noqa: F821

# Our commands in the FEM workbench too, unless the preference (freecad_mesher.app.preferences,
# AddToFemWorkbench) says no: our toolbar there in every version; the submenu under FEM's Mesh
# menu where workbench manipulators exist (1.0+); 0.20 cannot add to another workbench's menus,
# so there our own workbench's menu is the place.
_wanted = FreeCAD.ParamGet("User parameter:BaseApp/Preferences/Mod/FemMesher").GetBool(
    "AddToFemWorkbench", True)
_fem_toolbars = FreeCAD.ParamGet("User parameter:BaseApp/Workbench/FemWorkbench/Toolbar")
if not _wanted:
    _fem_toolbars.RemGroup(FemMesherFemManipulator.TOOLBAR)
else:
    FemMesherFemManipulator.add_fem_toolbar(_fem_toolbars)
    if hasattr(Gui, "addWorkbenchManipulator"):  # noqa: F821  (FreeCAD 1.0+)
        Gui.addWorkbenchManipulator(FemMesherFemManipulator())  # noqa: F821

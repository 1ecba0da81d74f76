"""The "Mesh region" and "Mesh group" commands: FreeCAD FEM's own MeshRegion and MeshGroup
objects, attached to our mesh object's MeshRegionList / MeshGroupList as they are to a Gmsh mesh.

Select faces, edges or vertices of the meshed part in the 3D view (or the part itself for its
solids, or the mesh object for an empty region), run the command: it emits the
ObjectsFem.makeMeshRegion / makeMeshGroup lines a macro would contain, sets References from the
selection and opens FreeCAD's own edit panel of the new object. The mesh changes on its panel's
Apply only, as FreeCAD's meshes do.
"""
import FreeCAD
import FreeCADGui

from ..app import mesh_object
from .resources import icon
from .selection import active_analysis

REGION_KINDS = ("Solid", "Face", "Edge", "Vertex")
GROUP_KINDS = ("Solid", "Face")


class _MeshSetupCommand:
    """A command that adds one FEM mesh setup object (region or group) to our mesh."""

    kinds = ()  # sub-element kinds the object may reference

    def GetResources(self):
        return {"Pixmap": icon(self.pixmap), "MenuText": self.noun, "ToolTip": self.tooltip}

    def IsActive(self):
        return not FreeCADGui.Control.activeDialog() and selected_target() is not None

    def Activated(self):
        mesh, part, names = selected_target()
        kept = [name for name in names if name.rstrip("0123456789") in self.kinds]
        refused = [name for name in names if name not in kept]
        if refused:
            FreeCAD.Console.PrintWarning(
                f"{self.noun} references {' or '.join(k.lower() + 's' for k in self.kinds)} only; "
                f"left out: {', '.join(refused)}\n")
        document = mesh.Document
        document.openTransaction(f"Add {self.noun.lower()} to {mesh.Label}")
        FreeCADGui.addModule("ObjectsFem")
        FreeCADGui.doCommand(f"{self.variable} = {self.factory_call(mesh)}")
        if kept:
            FreeCADGui.doCommand(f"{self.variable}.References = "
                                 f"[(App.ActiveDocument.{part.Name}, {tuple(kept)!r})]")
        FreeCADGui.doCommand("App.ActiveDocument.recompute()")
        document.commitTransaction()
        if not kept and part.ViewObject is not None:
            part.ViewObject.Visibility = True  # FEM's panel picks on the part, which the mesh hid
        FreeCADGui.doCommand(f"Gui.ActiveDocument.setEdit({self.variable}.Name)")


class MeshRegionCommand(_MeshSetupCommand):
    noun = "Mesh region"
    variable = "region"
    kinds = REGION_KINDS
    pixmap = "mesh_region.svg"
    tooltip = ("A local element size on the selected faces, edges, vertices (or, with the part "
               "selected, its solids) of the mesh's part: FreeCAD FEM's mesh region object, applied "
               "at the mesh's next Apply")

    @staticmethod
    def factory_call(mesh):
        length = float(f"{mesh.MaxSize.getValueAs('mm').Value / 2:.3g}")  # a first guess: half the size
        return f"ObjectsFem.makeMeshRegion(App.ActiveDocument, App.ActiveDocument.{mesh.Name}, {length:g})"


class MeshGroupCommand(_MeshSetupCommand):
    noun = "Mesh group"
    variable = "group"
    kinds = GROUP_KINDS
    pixmap = "mesh_group.svg"
    tooltip = ("A named set of the selected faces (or, with the part selected, its solids) written "
               "into the FEM mesh as node, face or volume groups: FreeCAD FEM's mesh group object")

    @staticmethod
    def factory_call(mesh):
        return f"ObjectsFem.makeMeshGroup(App.ActiveDocument, App.ActiveDocument.{mesh.Name}, False)"


def selected_target():
    """(mesh object, part, sub-element names) the selection points at, or None.

    The mesh is a selected mesh object of ours, else the one mesh of ours made of the selected
    part (the active analysis's one when there are several). Sub-elements are the part's
    selected faces, edges and vertices; the part selected as a whole stands for its solids.
    """
    selection = FreeCADGui.Selection.getSelectionEx()
    meshes = [s.Object for s in selection if mesh_object.is_interleaved_mesh(s.Object)]
    parts = [s for s in selection if not mesh_object.is_interleaved_mesh(s.Object)]
    if len(meshes) > 1 or len(parts) > 1 or not (meshes or parts):
        return None
    part = parts[0].Object if parts else meshes[0].Shape
    if part is None:
        return None
    mesh = meshes[0] if meshes else _mesh_of(part)
    if mesh is None or mesh.Shape != part:
        return None
    if not parts:
        return mesh, part, []
    names = list(parts[0].SubElementNames)
    if not names:
        names = [f"Solid{index}" for index in range(1, len(part.Shape.Solids) + 1)]
    return mesh, part, names


def _mesh_of(part):
    meshes = [o for o in part.InList if mesh_object.is_interleaved_mesh(o) and o.Shape == part]
    if len(meshes) == 1:
        return meshes[0]
    analysis = active_analysis(part.Document)
    in_analysis = [m for m in meshes if analysis is not None and m in analysis.Group]
    return in_analysis[0] if len(in_analysis) == 1 else None

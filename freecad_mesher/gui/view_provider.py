"""View provider of the mesh object: FreeCAD's FEM mesh display with our icon; double-click (or
Edit in the context menu) opens the task panel, as FreeCAD's own mesh objects do."""
import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

from ..app import mesh_object
from . import mesh_quality
from .resources import icon


class ViewProviderInterleavedMesh(mesh_object.StatelessProxy):
    def __init__(self, view_object):
        view_object.Proxy = self

    def attach(self, view_object):
        self.ViewObject = view_object
        self.Object = view_object.Object
        self.panel = None
        # Set by the command that made the object, so that Cancel before any mesh removes it.
        self.created_by_command = False

    def getIcon(self):
        return icon("mesh_interleaved.svg")

    def claimChildren(self):
        """FreeCAD FEM's mesh regions and groups of this mesh, under it in the tree as under a
        Gmsh mesh."""
        obj = self.Object
        return list(getattr(obj, "MeshRegionList", [])) + list(getattr(obj, "MeshGroupList", []))

    def updateData(self, obj, prop):
        if prop == "FemMesh" and getattr(self, "ViewObject", None) is not None:
            mesh_quality.clear_highlight(self.ViewObject)  # it showed tets of the old mesh

    def setEdit(self, view_object, mode=0):
        if mode != 0:
            return None  # other edit modes (Transform, ...) stay FreeCAD's
        from .task_panel import MeshTaskPanel

        created, self.created_by_command = getattr(self, "created_by_command", False), False
        self.panel = MeshTaskPanel(view_object.Object, created=created)
        view_object.show()
        self.hidden_part = _hide(getattr(view_object.Object, "Shape", None))  # it would cover the mesh
        FreeCADGui.Control.showDialog(self.panel)
        return True

    def unsetEdit(self, view_object, mode=0):
        if mode != 0:
            return None
        panel, self.panel = getattr(self, "panel", None), None
        if panel is not None and panel.running:
            panel.stop()  # the dialog is closed from outside (document closed, another edit)
        FreeCADGui.Control.closeDialog()
        part, self.hidden_part = getattr(self, "hidden_part", None), None
        obj = view_object.Object
        try:
            if part is not None and not obj.FemMesh.VolumeCount:
                part.ViewObject.Visibility = True  # no mesh to look at: show the part again
        except ReferenceError:
            pass  # the part or the mesh was deleted meanwhile
        return True

    def doubleClicked(self, view_object):
        document = FreeCADGui.getDocument(view_object.Object.Document.Name)
        if document.getInEdit() is not None or FreeCADGui.Control.activeDialog():
            FreeCAD.Console.PrintError("Close the open task dialog first, then double-click the mesh again\n")
            return True
        document.setEdit(view_object.Object.Name)
        return True

    def setupContextMenu(self, view_object, menu):
        edit = QtGui.QAction(QtGui.QIcon(icon("mesh_interleaved.svg")), "Edit mesh parameters", menu)
        edit.triggered.connect(lambda: self.doubleClicked(view_object))
        menu.addAction(edit)
        if view_object.Object.FemMesh.VolumeCount:
            report = QtGui.QAction(QtGui.QIcon(icon("quality_report.svg")), "Mesh quality report", menu)
            report.triggered.connect(lambda: _show_report(view_object.Object))
            menu.addAction(report)


def _hide(part):
    """Hide `part` if it is shown; returns it then, else None."""
    view_object = getattr(part, "ViewObject", None)
    if view_object is None or not view_object.Visibility:
        return None
    view_object.Visibility = False
    return part


def _show_report(obj):
    from .quality_dialog import show_quality_report
    show_quality_report(obj)


def adopt_view_providers(document):
    """Give our view provider to the mesh objects of a document saved without one (made in
    FreeCADCmd, where there is no GUI) or restored without attach(): icon, double-click, panel
    and the regions and groups under the mesh then work as for the rest."""
    for obj in document.Objects:
        view_object = getattr(obj, "ViewObject", None)
        if mesh_object.is_interleaved_mesh(obj) and view_object is not None and not _attached(view_object):
            ViewProviderInterleavedMesh(view_object)


def _attached(view_object):
    """True for our view provider once FreeCAD has called its attach(). 0.20 restores the proxy of
    a FemMeshObjectPython from the FCStd without calling attach(), which leaves the proxy not
    knowing its object (no children in the tree, no highlight reset); a new one is attached."""
    proxy = getattr(view_object, "Proxy", None)
    return isinstance(proxy, ViewProviderInterleavedMesh) and hasattr(proxy, "Object")


class DocumentObserver:
    """FreeCAD.addDocumentObserver target: adopts mesh objects of every document opened.

    0.20 signals only the document's creation, before its objects are read; the GUI restores the
    view providers' state (GuiDocument.xml) after the App side in both versions. So adoption
    waits until the event loop runs again and the document is no longer restoring.
    """

    def slotCreatedDocument(self, document):
        name = document.Name
        QtCore.QTimer.singleShot(0, lambda: _adopt_by_name(name))


def _adopt_by_name(document_name):
    document = FreeCAD.listDocuments().get(document_name)
    if document is None:
        return
    if document.Restoring:  # opening spun the event loop (progress bar): come back when it is over
        QtCore.QTimer.singleShot(_RESTORE_POLL_MS, lambda: _adopt_by_name(document_name))
        return
    adopt_view_providers(document)


_RESTORE_POLL_MS = 50


mesh_object.register_view_provider(ViewProviderInterleavedMesh)

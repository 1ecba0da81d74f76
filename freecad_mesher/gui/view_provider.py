"""View provider of the mesh object: FreeCAD's FEM mesh display with our icon."""
from ..app import mesh_object
from .resources import icon


class ViewProviderInterleavedMesh:
    def __init__(self, view_object):
        view_object.Proxy = self

    def attach(self, view_object):
        self.ViewObject = view_object
        self.Object = view_object.Object

    def getIcon(self):
        return icon("mesh_interleaved.svg")

    def __getstate__(self):
        return None

    def __setstate__(self, state):
        return None

    def dumps(self):
        return None

    def loads(self, state):
        return None


mesh_object.register_view_provider(ViewProviderInterleavedMesh)

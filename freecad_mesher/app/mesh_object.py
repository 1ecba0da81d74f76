"""The mesh document object: a Fem::FemMeshObjectPython that CalculiX analyses use directly.

It re-meshes only when asked (make_mesh, remesh, the task panel's Apply), as FreeCAD's own mesh
objects do; a recompute never starts the mesher.
"""
import FreeCAD

MESH_OBJECT_TYPE = "FemMesher::InterleavedMesh"
# FreeCAD 1.0 has a mesh base type with a built-in `Shape` link; 0.20 gets our own property.
_SHAPE_BASE_TYPE = "Fem::FemMeshShapeBaseObjectPython"
_PLAIN_MESH_TYPE = "Fem::FemMeshObjectPython"

# The GUI layer registers its view provider here (app never imports the GUI).
_view_provider_factory = None


def register_view_provider(factory):
    global _view_provider_factory
    _view_provider_factory = factory


class StatelessProxy:
    """A document or view proxy whose state lives entirely in properties: nothing to pickle.
    Both protocols: FreeCAD 0.20 calls __getstate__/__setstate__, 1.x calls dumps/loads."""

    def __getstate__(self):
        return None

    def __setstate__(self, state):
        return None

    def dumps(self):
        return None

    def loads(self, state):
        return None


class InterleavedMeshProxy(StatelessProxy):
    """Python proxy: the meshing parameters live in document properties, persisted in the FCStd."""

    Type = MESH_OBJECT_TYPE

    def __init__(self, obj):
        obj.Proxy = self
        self.attach_properties(obj)

    @staticmethod
    def attach_properties(obj):
        def add(type_name, name, group, tooltip, value):
            if name not in obj.PropertiesList:
                obj.addProperty(type_name, name, group, tooltip)
                setattr(obj, name, value)

        if "Shape" not in obj.PropertiesList:
            obj.addProperty("App::PropertyLinkGlobal", "Shape", "Base", "The part (solid) to mesh")
        add("App::PropertyLength", "MaxSize", "Mesher", "Maximum element edge length", 0.0)
        add("App::PropertyLength", "MinSize", "Mesher",
            "No refinement below this edge length (0 = MaxSize / 50)", 0.0)
        add("App::PropertyLength", "FacetDistance", "Mesher",
            "Maximum distance between boundary facets and the CAD surface (0 = MaxSize / 10)", 0.0)
        add("App::PropertyFloat", "FacetRadiusEdge", "Mesher",
            "Boundary facet circumradius over shortest edge, at least 1", 2.0)
        add("App::PropertyFloat", "RadiusEdgeRatio", "Mesher",
            "Tetrahedron circumradius over shortest edge, at least 1", 2.0)
        add("App::PropertyInteger", "Seed", "Mesher", "Seed of every random choice (same seed, same mesh)", 0)
        if "ElementOrder" not in obj.PropertiesList:
            obj.addProperty("App::PropertyEnumeration", "ElementOrder", "Mesher",
                            "1st: tet4, 2nd: tet10 with mid-nodes on the CAD")
            obj.ElementOrder = ["1st", "2nd"]
            obj.ElementOrder = "2nd"
        add("App::PropertyString", "MeshStatistics", "Mesher", "Quality of the last mesh (JSON)", "")
        obj.setEditorMode("MeshStatistics", 1)

    def execute(self, obj):
        pass  # meshing runs on explicit request only

    def onDocumentRestored(self, obj):
        self.attach_properties(obj)


def create_mesh_object(doc, name="FEMMeshInterleaved"):
    type_name = _SHAPE_BASE_TYPE if _SHAPE_BASE_TYPE in doc.supportedTypes() else _PLAIN_MESH_TYPE
    obj = doc.addObject(type_name, name)
    InterleavedMeshProxy(obj)
    if FreeCAD.GuiUp and _view_provider_factory is not None:
        _view_provider_factory(obj.ViewObject)
    return obj


def is_interleaved_mesh(obj):
    return getattr(getattr(obj, "Proxy", None), "Type", None) == MESH_OBJECT_TYPE

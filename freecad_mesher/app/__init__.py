"""FreeCAD application layer: B-rep inventory, tessellation, snapping, FemMesh writer, mesh object.

Imports FreeCAD, Part and Fem, never FreeCADGui or PySide, so everything runs in FreeCADCmd.
"""

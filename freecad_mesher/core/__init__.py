"""FreeCAD-free core: parameters, errors, quality measures, MEDIT files, the native runner.

Nothing here imports FreeCAD, so it runs (and is tested) in any Python with numpy.
"""

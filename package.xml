<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>FEM Mesher</name>
  <description>Tetrahedral meshes for FreeCAD FEM from a Part's B-rep: interleaved Delaunay refinement and optimization on CGAL, boundary nodes on the CAD, tet4/tet10 FemMesh ready for CalculiX.</description>
  <version>0.1.0</version>
  <date>2026-12-14</date>
  <maintainer email="dev@freecad-mesher.local">FreeCAD mesher developers</maintainer>
  <license file="LICENSE">LGPL-2.1-or-later</license>
  <freecadmin>0.20.0</freecadmin>
  <icon>resources/icons/workbench.svg</icon>
  <depend>fem</depend>
  <depend>part</depend>
  <content>
    <workbench>
      <classname>FemMesherWorkbench</classname>
      <subdirectory>./</subdirectory>
      <icon>resources/icons/workbench.svg</icon>
    </workbench>
  </content>
</package>

"""Drives FreeCAD's GUI through the FEM Mesher workbench as a user would; run by
tests/test_gui_workbench.py as `xvfb-run -a freecad tests/gui/drive_mesh_panel.py`.

Environment: FCM_GUI_RESULT (JSON result file), FCM_GUI_SCREENSHOTS (folder), FCM_GUI_SAVE
(a .FCStd path to save and reopen), FCM_GUI_LONG_SIZE (a max size that meshes for several
seconds, for the cancel checks). The process exits 0 when every check passed.
"""
import importlib.util
import json
import os
import sys
import time

import FreeCAD
import FreeCADGui
import freecad_mesher
from PySide import QtCore, QtGui

sys.path.insert(0, os.path.dirname(os.path.abspath(os.environ["FCM_GUI_DRIVER"])))
from driver_support import (Driver, child, child_processes, dead_wrapper_holders, dead_wrappers,  # noqa: E402
                            descendants, double_click_tree_item, find_widget, task_button)

Buttons = QtGui.QDialogButtonBox
PANEL = "MeshInterleavedPanel"
MESH_SIZE_MM = 2.5
MESH_SIZE = f"{MESH_SIZE_MM:g} mm"
REGION_SIZE = "0.8 mm"
TOOLBAR_TEXTS = ["Mesh with the interleaved Delaunay mesher", "Mesh anisotropically", "Mesh region",
                 "Mesh group", "Mesh quality report", "Clear mesh"]
FINISHED = ("Meshed", "Failed", "Stopped")  # how the panel's status starts once a run is over


def main(driver):
    window = FreeCADGui.getMainWindow()
    window.resize(1500, 940)
    # Echo doCommand lines in the Python console (what a user sees with that option on).
    FreeCAD.ParamGet("User parameter:BaseApp/Preferences/Macro").SetBool("ScriptToPyConsole", True)
    document, box, analysis = make_document()
    combo = child(window, QtGui.QDockWidget, "Combo View")
    window.resizeDocks([combo], [440], QtCore.Qt.Horizontal)
    FreeCADGui.activateWorkbench("FemMesherWorkbench")
    driver.spin(0.5)
    check_toolbar(driver, window, "FEM Mesher", "our workbench")

    driver.step("mesh command on the selected box")
    panel, mesh = run_mesh_command(driver, window, document, box, "Mesh with the interleaved Delaunay mesher")
    driver.check("command created an interleaved mesh object",
                 getattr(mesh.Proxy, "Type", "") == "FemMesher::InterleavedMesh", mesh.Name)
    driver.check("new mesh is in the active analysis", mesh in analysis.Group)
    driver.check("panel shows the part", box.Label in child(panel, QtGui.QLabel, "part_label").text())

    driver.step("set the size, Apply, wait")
    type_quantity(panel, "max_size", MESH_SIZE)
    element_order = child(panel, QtGui.QComboBox, "element_order")
    element_order.setCurrentIndex(element_order.findText("2nd"))
    task_button(window, Buttons.Apply).click()
    seconds = driver.wait_until(lambda: status(panel).startswith(FINISHED), 120, "the first mesh")
    driver.check("first mesh finished", status(panel).startswith("Meshed"), status(panel))
    driver.result["first_mesh_s"] = round(seconds, 2)
    driver.check("MaxSize written from the panel",
                 has_size(mesh, MESH_SIZE_MM), str(mesh.MaxSize))
    femmesh = mesh.FemMesh
    counts = {"nodes": femmesh.NodeCount, "volumes": femmesh.VolumeCount, "faces": femmesh.FaceCount}
    driver.result["counts"] = counts
    statistics = json.loads(mesh.MeshStatistics)
    driver.check("mesh has tetrahedra", counts["volumes"] > 50, counts)
    driver.check("tet10 elements", len(femmesh.getElementNodes(femmesh.Volumes[0])) == 10)
    driver.check("statistics agree with the FemMesh",
                 statistics["volumes"] == counts["volumes"] and statistics["nodes"] == counts["nodes"],
                 {k: statistics[k] for k in ("nodes", "volumes")})
    driver.check("panel summary names the counts",
                 f"{counts['volumes']} tetrahedra" in child(panel, QtGui.QLabel, "summary_label").text())
    driver.check("histogram is shown", not child(panel, QtGui.QLabel, "histogram_label").pixmap().isNull())
    log_text = child(panel, QtGui.QPlainTextEdit, "log").toPlainText()
    driver.check("log shows the mesher's progress", "Done:" in log_text and "s " in log_text, log_text[-600:])
    console = find_widget(window, "Gui::PythonConsole", visible=False)
    console_text = console.toPlainText() if console is not None else ""
    for line in (f"mesh = freecad_mesher.make_mesh_object(App.ActiveDocument, App.ActiveDocument.{box.Name}, ",
                 f"freecad_mesher.add_to_analysis(App.ActiveDocument.{analysis.Name}, mesh)",
                 f"App.ActiveDocument.{mesh.Name}.MaxSize = '{MESH_SIZE}'"):
        driver.check(f"console shows: {line}", line in console_text, console_text[-1500:])

    driver.step("highlight in the panel")
    highlight = child(panel, QtGui.QPushButton, "highlight_button")
    under_15 = statistics["quality"]["tets_under_15"]
    driver.check("panel highlight button says how many", highlight.isEnabled() == (under_15 > 0)
                 and (str(under_15) in highlight.text() if under_15 else "No tets" in highlight.text()),
                 [under_15, highlight.text()])
    if under_15:
        highlight.click()
        driver.spin(0.3)
    driver.check("panel highlight adds the overlay", overlay_count(mesh) == (1 if under_15 else 0),
                 overlay_count(mesh))
    FreeCADGui.SendMsgToActiveView("ViewFit")
    driver.grab_screen(window, "mesh_panel_window.png")
    driver.grab(find_widget(window, "Gui::TaskView::TaskView"), "mesh_panel.png")
    if under_15:
        highlight.click()
    driver.check("panel highlight off removes it", overlay_count(mesh) == 0, overlay_count(mesh))
    check_failure_keeps_mesh(driver, window, panel, mesh, counts)

    driver.step("OK")
    task_button(window, Buttons.Ok).click()
    driver.wait_until(lambda: not FreeCADGui.Control.activeDialog(), 10, "the panel to close")
    # Qt deleted the panel's widgets; their wrappers, kept, stay registered (see descendants)
    del panel, element_order, highlight
    driver.check("OK kept the mesh", mesh.FemMesh.VolumeCount == counts["volumes"])
    driver.check("part hidden after meshing, the mesh shown", not box.ViewObject.Visibility
                 and mesh.ViewObject.Visibility)
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.ActiveDocument.ActiveView.viewIsometric()
    FreeCADGui.SendMsgToActiveView("ViewFit")
    driver.save_view(FreeCADGui.ActiveDocument.ActiveView, "mesh_3d_view.png")

    check_stop_and_cancel(driver, window, document, mesh, counts)
    counts = check_region_and_group(driver, window, document, box, mesh, counts)
    check_anisotropic(driver, window, document, analysis, mesh, counts)
    check_quality_report(driver, window, document, mesh)
    check_preferences(driver, window, document, box)
    check_fem_workbench(driver, window)
    check_save_and_reopen(driver, document, mesh, counts)
    check_document_made_in_freecadcmd(driver, window)


def check_failure_keeps_mesh(driver, window, panel, mesh, counts):
    driver.step("a failing run (executable preference pointing nowhere) keeps the mesh")
    parameters = FreeCAD.ParamGet("User parameter:BaseApp/Preferences/Mod/FemMesher")
    parameters.SetString("MesherExecutable", "/nonexistent/fcm-tet")
    type_quantity(panel, "max_size", "3 mm")
    task_button(window, Buttons.Apply).click()
    driver.wait_until(lambda: status(panel).startswith(FINISHED), 30, "the failing run")
    log_text = child(panel, QtGui.QPlainTextEdit, "log").toPlainText()
    driver.check("failure reported in the panel", status(panel).startswith("Failed (MesherExecutableError)")
                 and "/nonexistent/fcm-tet" in log_text, [status(panel), log_text[-300:]])
    driver.check("failure keeps the mesh and MaxSize", mesh.FemMesh.VolumeCount == counts["volumes"]
                 and has_size(mesh, MESH_SIZE_MM), str(mesh.MaxSize))
    parameters.RemString("MesherExecutable")
    type_quantity(panel, "max_size", MESH_SIZE)


def overlay_count(mesh):
    root = mesh.ViewObject.RootNode
    return sum(root.getChild(i).getName() == "FemMesherWorstTets" for i in range(root.getNumChildren()))


def check_stop_and_cancel(driver, window, document, mesh, counts):
    long_size = os.environ.get("FCM_GUI_LONG_SIZE", "0.3 mm")
    for how in ("Stop", "Cancel"):
        driver.step(f"double-click, long mesh, {how}")
        FreeCADGui.Selection.clearSelection()
        driver.check(f"{how}: tree double-click found the mesh", double_click_tree_item(window, mesh.Label))
        panel = wait_for_panel(driver, window)
        type_quantity(panel, "max_size", long_size)
        task_button(window, Buttons.Apply).click()
        driver.wait_until(lambda: child_processes("fcm-tet"), 30, "the mesher process to start")
        elapsed_before = child(panel, QtGui.QLabel, "elapsed_label").text()
        stall = driver.longest_stall(1.0)  # it is meshing now, well into the refinement
        driver.result[f"{how.lower()}_longest_stall_s"] = round(stall, 3)
        driver.check(f"{how}: the GUI stays responsive while meshing", stall < 0.25, stall)
        driver.check(f"{how}: the elapsed time runs", child(panel, QtGui.QLabel, "elapsed_label").text()
                     != elapsed_before, elapsed_before)
        driver.check(f"{how}: still meshing after 1 s", status(panel).startswith(("Meshing", "refine"))
                     or bool(child_processes("fcm-tet")), status(panel))
        started = time.monotonic()
        if how == "Stop":
            child(panel, QtGui.QPushButton, "stop_button").click()
            returned = time.monotonic() - started
            driver.wait_until(lambda: status(panel).startswith("Stopped"), 1.0, "the panel to say Stopped")
        else:
            task_button(window, Buttons.Cancel).click()
            returned = time.monotonic() - started
            driver.wait_until(lambda: not FreeCADGui.Control.activeDialog(), 1.0, "the panel to close")
        gone = driver.wait_until(lambda: not child_processes("fcm-tet"), 1.0, "the mesher to end")
        driver.result[f"{how.lower()}_returned_s"] = round(returned, 3)
        driver.result[f"{how.lower()}_process_gone_s"] = round(time.monotonic() - started, 3)
        driver.check(f"{how}: control back within a second", returned < 1.0, returned)
        driver.check(f"{how}: mesher process ended within a second", gone < 1.0, gone)
        driver.check(f"{how}: previous mesh kept", mesh.FemMesh.VolumeCount == counts["volumes"]
                     and mesh.FemMesh.NodeCount == counts["nodes"])
        driver.check(f"{how}: previous MaxSize kept",
                     has_size(mesh, MESH_SIZE_MM), str(mesh.MaxSize))
        if how == "Stop":
            driver.grab(find_widget(window, "Gui::TaskView::TaskView"), "mesh_panel_stopped.png")
            task_button(window, Buttons.Cancel).click()
            driver.wait_until(lambda: not FreeCADGui.Control.activeDialog(), 5, "the panel to close")
        driver.check(f"{how}: mesh object still there", document.getObject(mesh.Name) is not None)


def check_region_and_group(driver, window, document, box, mesh, counts):
    """Mesh region on the bore, mesh group on the top face, through the toolbar and FreeCAD FEM's
    own panels; then a re-mesh on Apply. Returns the counts of the new mesh."""
    bore = face_name(box, lambda face: face.Surface.__class__.__name__ == "Cylinder")
    top = face_name(box, lambda face: abs(face.CenterOfMass.z - box.Shape.BoundBox.ZMax) < 1e-9)
    bore_nodes_before = len(mesh.FemMesh.getNodesByFace(box.Shape.getElement(bore)))

    driver.step("mesh region on the bore face")
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(document.Name, box.Name, bore)
    toolbar_action(window, "FEM Mesher", "Mesh region").trigger()
    length_field = wait_for_widget(driver, "if_elelen", "FreeCAD's mesh region panel")
    region = mesh.MeshRegionList[-1] if mesh.MeshRegionList else None
    driver.check("region: made by ObjectsFem, in MeshRegionList",
                 region is not None and getattr(region.Proxy, "Type", "") == "Fem::MeshRegion",
                 [o.Name for o in mesh.MeshRegionList])
    driver.check("region: References from the selection",
                 references(region) == [(box.Name, (bore,))], references(region))
    length_field.selectAll()
    length_field.insert(REGION_SIZE)
    driver.grab(find_widget(window, "Gui::TaskView::TaskView"), "mesh_region_panel.png")
    task_button(window, Buttons.Ok).click()
    driver.wait_until(lambda: not FreeCADGui.Control.activeDialog(), 10, "the region panel to close")
    del length_field  # deleted by Qt with the panel (see descendants)
    driver.check("region: the length typed in FreeCAD's panel is stored",
                 abs(region.CharacteristicLength.getValueAs("mm").Value
                     - FreeCAD.Units.Quantity(REGION_SIZE).getValueAs("mm").Value) < 1e-9,
                 str(region.CharacteristicLength))

    driver.step("mesh group on the top face")
    dead, since = dead_wrappers(), time.monotonic()
    # One a finishing job still holds goes with it; on a loaded CI machine that took over 3 s
    # (QAbstractSpinBox wrappers, once in 4 clean-clone runs).
    while dead and time.monotonic() - since < 15:
        driver.spin(0.1)
        dead = dead_wrappers()
    driver.check("no wrapper of a deleted widget outlives the closed panels (FEM's next panel could get one)",
                 not dead, dead_wrapper_holders() if dead else dead)
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(document.Name, box.Name, top)
    toolbar_action(window, "FEM Mesher", "Mesh group").trigger()
    driver.wait_until(lambda: FreeCADGui.Control.activeDialog(), 10, "FreeCAD's mesh group panel")
    group = mesh.MeshGroupList[-1] if mesh.MeshGroupList else None
    task_button(window, Buttons.Ok).click()
    driver.wait_until(lambda: not FreeCADGui.Control.activeDialog(), 10, "the group panel to close")
    driver.check("group: made by ObjectsFem, in MeshGroupList, References from the selection",
                 group is not None and getattr(group.Proxy, "Type", "") == "Fem::MeshGroup"
                 and references(group) == [(box.Name, (top,))], references(group))
    children = mesh.ViewObject.Proxy.claimChildren()
    driver.check("region and group shown under the mesh in the tree", children == [region, group],
                 [c.Name for c in children])
    console = find_widget(window, "Gui::PythonConsole", visible=False).toPlainText()
    for line in (f"region = ObjectsFem.makeMeshRegion(App.ActiveDocument, App.ActiveDocument.{mesh.Name}, ",
                 f"region.References = [(App.ActiveDocument.{box.Name}, ('{bore}',))]",
                 f"group = ObjectsFem.makeMeshGroup(App.ActiveDocument, App.ActiveDocument.{mesh.Name}, False)"):
        driver.check(f"console shows: {line}", line in console, console[-1500:])
    driver.check("region and group: no re-mesh before Apply", mesh.FemMesh.VolumeCount == counts["volumes"])

    driver.step("re-mesh with the region and the group (Apply)")
    FreeCADGui.Selection.clearSelection()
    double_click_tree_item(window, mesh.Label)
    panel = wait_for_panel(driver, window)
    task_button(window, Buttons.Apply).click()
    driver.wait_until(lambda: status(panel).startswith(FINISHED), 120, "the re-mesh")
    driver.check("region: re-mesh on Apply finished", status(panel).startswith("Meshed"), status(panel))
    task_button(window, Buttons.Ok).click()
    driver.wait_until(lambda: not FreeCADGui.Control.activeDialog(), 10, "the panel to close")
    femmesh = mesh.FemMesh
    driver.result["region"] = {
        "mesher_applies_regions": importlib.util.find_spec("freecad_mesher.app.mesh_regions") is not None,
        "size_mm": MESH_SIZE_MM, "region_size": REGION_SIZE, "face": bore,
        "face_nodes_before": bore_nodes_before,
        "face_nodes_after": len(femmesh.getNodesByFace(box.Shape.getElement(bore))),
        "volumes_before": counts["volumes"], "volumes_after": femmesh.VolumeCount,
        "group_in_femmesh": group.Name in [femmesh.getGroupName(g) for g in femmesh.Groups],
    }
    return {"nodes": femmesh.NodeCount, "volumes": femmesh.VolumeCount, "faces": femmesh.FaceCount}


def check_anisotropic(driver, window, document, analysis, mesh, counts):
    """The command and a real anisotropic mesh on a small slab of its own (the block with its bore
    meshes anisotropically for minutes), a metric from an empty CalculiX result (no mesh) refused with the API's message,
    then the block mesh's panel switched to the anisotropic mode and cancelled. The slab, its
    mesh and the result go again and the block mesh is the analysis's mesh once more."""
    import ObjectsFem
    import Part

    driver.step("Mesh anisotropically: a slab, sizes 2, 2, 0.5 mm, Apply")
    slab = document.addObject("Part::Feature", "Slab")
    slab.Shape = Part.makeBox(10, 10, 4, FreeCAD.Vector(0, 15, 0))
    result = ObjectsFem.makeResultMechanical(document, "CcxResult")  # listed by the panel; empty: no mesh
    document.recompute()
    panel, stretched = run_mesh_command(driver, window, document, slab, "Mesh anisotropically")
    driver.check("anisotropic: the panel opens in its anisotropic mode",
                 child(panel, QtGui.QGroupBox, "metric_group").isVisible()
                 and stretched.Algorithm == "Anisotropic", stretched.Algorithm)
    for axis, size in zip("xyz", ("2 mm", "2 mm", "0.5 mm")):
        type_quantity(panel, f"metric_size_{axis}", size)
    task_button(window, Buttons.Apply).click()
    seconds = driver.wait_until(lambda: status(panel).startswith(FINISHED), 60, "the anisotropic mesh")
    driver.result["anisotropic_mesh_s"] = round(seconds, 2)
    driver.check("anisotropic: Apply meshed", status(panel).startswith("Meshed"), status(panel))
    femmesh = stretched.FemMesh
    stretched_counts = {"nodes": femmesh.NodeCount, "volumes": femmesh.VolumeCount}
    native = json.loads(stretched.MeshStatistics or "{}").get("native", {})
    driver.result["anisotropic"] = {**stretched_counts, "inconsistent_stars": native.get("inconsistent_stars"),
                                    **{k: v for k, v in native.items() if k.startswith("metric_")}}
    driver.check("anisotropic: Algorithm and metric sizes kept",
                 stretched.Algorithm == "Anisotropic" and stretched.MetricSource == "Constant sizes"
                 and tuple(stretched.MetricSizes) == (2.0, 2.0, 0.5),
                 [stretched.Algorithm, stretched.MetricSource, tuple(stretched.MetricSizes)])
    driver.check("anisotropic: the FemMesh has tetrahedra, not the interleaved counts",
                 stretched_counts["volumes"] > 0 and stretched_counts["volumes"] != counts["volumes"],
                 [stretched_counts, counts])
    # 0 in every run on this slab so far (the mesher is deterministic at Seed 0).
    driver.check("anisotropic: no inconsistent stars left", native.get("inconsistent_stars") == 0,
                 native.get("inconsistent_stars", sorted(native)))
    summary = child(panel, QtGui.QLabel, "summary_label").text()
    driver.check("anisotropic: panel summary shows the measures in the metric",
                 "Edges of metric length in [0.71, 1.41]" in summary
                 and "Inconsistent stars at the end" in summary, summary)
    driver.grab(panel, "mesh_panel_anisotropic.png")  # the whole panel, the result below the metric
    child(panel, QtGui.QPushButton, "quality_button").click()
    dialog = wait_for_widget(driver, "FemMesherQualityReport", "the quality report")
    texts = [label.text() for label in descendants(dialog, QtGui.QLabel)] if dialog else []
    driver.check("anisotropic: quality report shows the measures in the metric",
                 any(t.startswith("Edges of metric length") for t in texts), texts)
    if dialog is not None:
        dialog.close()

    driver.step("a metric from a CalculiX result that has no mesh: refused, the mesh kept")
    source = child(panel, QtGui.QComboBox, "metric_source")
    source.setCurrentIndex(source.findText("CalculiX result"))
    results = child(panel, QtGui.QComboBox, "metric_result")
    results.setCurrentIndex(results.findData(result.Name))
    driver.check("anisotropic: a result metric shows its field, target error and gradation",
                 child(panel, QtGui.QComboBox, "metric_result_field").isVisible()
                 and child(panel, QtGui.QDoubleSpinBox, "metric_target_error").isVisible()
                 and child(panel, QtGui.QDoubleSpinBox, "metric_gradation").isVisible()
                 and not child(panel, QtGui.QWidget, "metric_size_x").isVisible(),
                 [child(panel, QtGui.QComboBox, "metric_result_field").currentText()])
    task_button(window, Buttons.Apply).click()
    driver.wait_until(lambda: status(panel).startswith(FINISHED), 10, "the refusal")
    log_text = child(panel, QtGui.QPlainTextEdit, "log").toPlainText()
    driver.check("anisotropic: a metric from a result without a mesh is refused in the log with the API's message",
                 status(panel).startswith("Failed (InvalidParameterError)")
                 and f"{result.Label} has no volume mesh to derive a metric from" in log_text,
                 [status(panel), log_text[-400:]])
    driver.check("anisotropic: the refusal keeps the mesh and the metric",
                 stretched.FemMesh.VolumeCount == stretched_counts["volumes"]
                 and stretched.MetricSource == "Constant sizes" and stretched.MetricResult is None,
                 [stretched.FemMesh.VolumeCount, stretched.MetricSource])
    task_button(window, Buttons.Cancel).click()
    driver.wait_until(lambda: not FreeCADGui.Control.activeDialog(), 5, "the panel to close")
    for obj in (stretched, result, slab):
        document.removeObject(obj.Name)
    freecad_mesher.add_to_analysis(analysis, mesh)
    document.recompute()
    driver.check("anisotropic: the block mesh is the analysis's mesh again",
                 [o for o in analysis.Group if o.isDerivedFrom("Fem::FemMeshObject")] == [mesh])

    driver.step("the panel's anisotropic mode on the interleaved block mesh, Cancel")
    FreeCADGui.Selection.clearSelection()
    double_click_tree_item(window, mesh.Label)
    panel = wait_for_panel(driver, window)
    metric_group = child(panel, QtGui.QGroupBox, "metric_group")
    size_field = child(panel, QtGui.QLineEdit, "size_field_file")
    driver.check("anisotropic: metric inputs hidden, the size field shown for the interleaved mesher",
                 not metric_group.isVisible() and size_field.isVisible())
    algorithm = child(panel, QtGui.QComboBox, "algorithm")
    algorithm.setCurrentIndex(algorithm.findText("Anisotropic"))
    for axis, size in zip("xyz", ("2 mm", "2 mm", "0.5 mm")):
        type_quantity(panel, f"metric_size_{axis}", size)
    driver.spin(0.2)
    driver.check("anisotropic: metric inputs shown, sizes along X, Y, Z",
                 metric_group.isVisible()
                 and child(panel, QtGui.QAbstractSpinBox, "metric_size_z").isVisible()
                 and not child(panel, QtGui.QLineEdit, "metric_file").isVisible()
                 and not size_field.isVisible())
    task_button(window, Buttons.Cancel).click()
    driver.wait_until(lambda: not FreeCADGui.Control.activeDialog(), 5, "the panel to close")
    driver.check("anisotropic: Cancel leaves the mesh object as it was",
                 mesh.Algorithm == "Interleaved" and tuple(mesh.MetricSizes) == (0.0, 0.0, 0.0)
                 and mesh.FemMesh.VolumeCount == counts["volumes"])


def check_quality_report(driver, window, document, mesh):
    driver.step("quality report and highlight")
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(document.Name, mesh.Name)
    toolbar_action(window, "FEM Mesher", "Mesh quality report").trigger()
    dialog = wait_for_widget(driver, "FemMesherQualityReport", "the quality report")
    report = json.loads(mesh.MeshStatistics)["quality"]
    texts = [label.text() for label in descendants(dialog, QtGui.QLabel)]
    driver.check("report shows the minimum dihedral", f"{report['min_dihedral']:.2f}°" in texts, texts)
    driver.check("report shows the tets under 15°",
                 any(t.startswith(f"{report['tets_under_15']}") for t in texts), report["tets_under_15"])
    threshold = child(dialog, QtGui.QDoubleSpinBox)
    if not report["tets_under_15"]:  # a threshold that catches a few tets of any mesh
        threshold.setValue(percentile_angle(report["dihedral_histogram"], 0.01))
    [b for b in descendants(dialog, QtGui.QPushButton) if b.text() == "Highlight"][0].click()
    driver.spin(0.5)
    driver.check("report highlight adds the overlay", overlay_count(mesh) == 1, overlay_count(mesh))
    status_text = [t.text() for t in descendants(dialog, QtGui.QLabel) if "shown in red" in t.text()]
    driver.check("highlight reports a count", bool(status_text), status_text)
    driver.result["highlight"] = status_text
    driver.grab(dialog, "quality_report.png")
    FreeCADGui.Selection.clearSelection()
    driver.save_view(FreeCADGui.ActiveDocument.ActiveView, "quality_highlight_3d_view.png")
    [b for b in descendants(dialog, QtGui.QPushButton) if b.text() == "Clear"][0].click()
    driver.check("report clear removes the overlay", overlay_count(mesh) == 0, overlay_count(mesh))
    dialog.close()


def check_preferences(driver, window, document, box):
    driver.step("preferences: defaults of a new mesh, Cancel removes it")
    parameters = FreeCAD.ParamGet("User parameter:BaseApp/Preferences/Mod/FemMesher")
    parameters.SetInt("DefaultElementOrder", 0)
    parameters.SetFloat("DefaultSizeFraction", 0.1)
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(document.Name, box.Name)
    before = {o.Name for o in document.Objects}
    box.ViewObject.Visibility = True
    FreeCADGui.runCommand("FemMesher_MeshInterleaved")
    panel = wait_for_panel(driver, window)
    created = [o for o in document.Objects if o.Name not in before]
    expected = float(f"{box.Shape.BoundBox.DiagonalLength * 0.1:.3g}")
    driver.check("preference: element order of a new mesh", created and created[0].ElementOrder == "1st",
                 created and created[0].ElementOrder)
    driver.check("preference: size fraction of a new mesh",
                 created and abs(created[0].MaxSize.getValueAs("mm").Value - expected) < 1e-9,
                 created and str(created[0].MaxSize))
    created_name = created[0].Name if created else None
    task_button(window, Buttons.Cancel).click()
    driver.wait_until(lambda: not FreeCADGui.Control.activeDialog(), 5, "the panel to close")
    driver.check("Cancel on a new, unmeshed object removes it",
                 created_name and document.getObject(created_name) is None, created_name)
    driver.check("and shows the part again (hidden while the panel was open)", box.ViewObject.Visibility)
    parameters.RemInt("DefaultElementOrder")
    parameters.RemFloat("DefaultSizeFraction")
    del panel

    driver.step("preferences page")
    seen = {}

    def inspect_page():
        dialog = QtGui.QApplication.activeModalWidget()
        try:
            page = find_widget(dialog, object_name="FemMesherPreferences")
            seen["page"] = page is not None
            if page is not None:
                seen["widgets"] = sorted(w.objectName() for w in descendants(page, QtGui.QWidget)
                                         if w.metaObject().className().startswith("Gui::Pref"))
                driver.grab(dialog, "preferences_page.png")
        finally:
            dialog.reject()

    QtCore.QTimer.singleShot(1500, inspect_page)
    FreeCADGui.showPreferences("FEM", preference_page_index())
    driver.check("preferences page is registered under FEM", seen.get("page"), seen)
    driver.check("preferences page holds our four settings", seen.get("widgets") ==
                 ["add_to_fem", "element_order", "executable", "size_fraction"], seen.get("widgets"))


def preference_page_index():
    """Our page's position in the FEM group: FEM's own pages are there only once FemGui loaded."""
    return 0


def check_fem_workbench(driver, window):
    driver.step("FEM workbench")
    FreeCADGui.activateWorkbench("FemWorkbench")
    driver.spin(1.0)
    check_toolbar(driver, window, "FEM Mesher", "the FEM workbench")
    # FreeCAD 1.0+ puts this group into FEM's Mesh menu as a submenu (InitGui's manipulator);
    # 0.20 has no manipulators (nor a menu to show the group in, so no action of it to look at),
    # but the group command is registered the same way and must name every command.
    from freecad_mesher.gui import commands
    group = FreeCADGui.Command.get(commands.COMMAND_GROUP)
    listed = commands.CommandGroup().GetCommands()
    texts = [FreeCADGui.Command.get(name).getInfo()["menuText"].replace("&", "") for name in listed]
    driver.check("the FEM Mesher command group lists every command", group is not None
                 and group.getInfo()["menuText"] == "FEM Mesher" and texts == TOOLBAR_TEXTS, texts)


def check_save_and_reopen(driver, document, mesh, counts):
    driver.step("save, close, reopen")
    path = os.environ["FCM_GUI_SAVE"]
    document.saveAs(path)
    name, size = mesh.Name, mesh.MaxSize.getValueAs("mm").Value
    regions_faces = [references(obj)[0] for obj in (mesh.MeshRegionList[0], mesh.MeshGroupList[0])]
    FreeCAD.closeDocument(document.Name)
    driver.spin(0.3)
    reopened = FreeCAD.openDocument(path)
    driver.spin(0.5)
    again = reopened.getObject(name)
    driver.check("reopened: mesh counts", again.FemMesh.VolumeCount == counts["volumes"]
                 and again.FemMesh.NodeCount == counts["nodes"])
    driver.check("reopened: parameters", abs(again.MaxSize.getValueAs("mm").Value - size) < 1e-9
                 and again.ElementOrder == "2nd" and again.Shape is not None)
    driver.check("reopened: our view provider", type(again.ViewObject.Proxy).__name__
                 == "ViewProviderInterleavedMesh", type(again.ViewObject.Proxy).__name__)
    region, group = (again.MeshRegionList or [None])[0], (again.MeshGroupList or [None])[0]
    driver.check("reopened: the mesh region, its length and references",
                 region is not None and region.Proxy.Type == "Fem::MeshRegion"
                 and abs(region.CharacteristicLength.getValueAs("mm").Value
                         - FreeCAD.Units.Quantity(REGION_SIZE).getValueAs("mm").Value) < 1e-9
                 and references(region) == [regions_faces[0]],
                 region and [str(region.CharacteristicLength), references(region)])
    driver.check("reopened: the mesh group and its references", group is not None
                 and group.Proxy.Type == "Fem::MeshGroup"
                 and references(group) == [regions_faces[1]], references(group))
    driver.check("reopened: region and group under the mesh in the tree",
                 again.ViewObject.Proxy.claimChildren() == [region, group])
    driver.check("reopened: mesher and metric properties", again.Algorithm == "Interleaved"
                 and again.MetricSource == "Constant sizes" and "MetricFile" in again.PropertiesList)
    menu = QtGui.QMenu()
    again.ViewObject.Proxy.setupContextMenu(again.ViewObject, menu)
    entries = [action.text() for action in menu.actions()]
    driver.check("context menu: edit and quality report",
                 entries == ["Edit mesh parameters", "Mesh quality report"], entries)

    driver.step("clear mesh")
    FreeCADGui.activateWorkbench("FemMesherWorkbench")
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(reopened.Name, name)
    FreeCADGui.runCommand("FemMesher_ClearMesh")
    driver.spin(0.3)
    driver.check("clear mesh empties the object", again.FemMesh.NodeCount == 0 and again.MeshStatistics == "")
    FreeCAD.closeDocument(reopened.Name)


def check_document_made_in_freecadcmd(driver, window):
    driver.step("a document meshed in FreeCADCmd")
    path = os.environ.get("FCM_GUI_CMD_DOC")
    if not path:
        return
    document = FreeCAD.openDocument(path)
    driver.spin(0.3)
    meshes = [o for o in document.Objects
              if getattr(getattr(o, "Proxy", None), "Type", "") == "FemMesher::InterleavedMesh"]
    driver.check("FreeCADCmd document: mesh restored", len(meshes) == 1 and meshes[0].FemMesh.VolumeCount > 0)
    proxy = type(getattr(meshes[0].ViewObject, "Proxy", None)).__name__ if meshes else None
    driver.check("FreeCADCmd document: our view provider adopted it", proxy == "ViewProviderInterleavedMesh", proxy)
    driver.check("FreeCADCmd document: double-click opens the panel",
                 meshes and double_click_tree_item(window, meshes[0].Label)
                 and driver.wait_until(lambda: find_widget(window, object_name=PANEL) is not None, 10,
                                       "the panel") >= 0)
    task_button(window, Buttons.Cancel).click()
    driver.wait_until(lambda: not FreeCADGui.Control.activeDialog(), 5, "the panel to close")
    driver.check("FreeCADCmd document: Cancel keeps a mesh it did not create",
                 document.getObject(meshes[0].Name) is not None)
    FreeCAD.closeDocument(document.Name)


# -- helpers ------------------------------------------------------------------------------
def make_document():
    import FemGui
    import ObjectsFem

    import Part

    document = FreeCAD.newDocument("GuiTest")
    box = document.addObject("Part::Feature", "Block")  # a 20 x 10 x 5 block with a bore
    box.Shape = Part.makeBox(20, 10, 5).cut(Part.makeCylinder(2.5, 5, FreeCAD.Vector(10, 5, 0)))
    analysis = ObjectsFem.makeAnalysis(document, "Analysis")
    document.recompute()
    FemGui.setActiveAnalysis(analysis)
    FreeCADGui.ActiveDocument.ActiveView.viewIsometric()
    FreeCADGui.SendMsgToActiveView("ViewFit")
    return document, box, analysis


def toolbar_action(window, toolbar_title, text):
    for toolbar in descendants(window, QtGui.QToolBar):
        if toolbar.windowTitle() == toolbar_title:
            for action in toolbar.actions():
                if action.text().replace("&", "") == text:
                    return action
    raise LookupError(f"no action {text!r} in a toolbar {toolbar_title!r}")


def check_toolbar(driver, window, title, where):
    toolbars = [t for t in descendants(window, QtGui.QToolBar) if t.windowTitle() == title and t.isVisible()]
    texts = [a.text().replace("&", "") for t in toolbars for a in t.actions()]
    driver.check(f"toolbar in {where}", texts == TOOLBAR_TEXTS, texts)
    icons = [not a.icon().isNull() for t in toolbars for a in t.actions()]
    driver.check(f"toolbar icons in {where}", icons and all(icons), icons)


def references(obj):
    """An object's References as (object name, sub-element names): plain data for the JSON result
    (a detail holding a document object would outlive its document)."""
    return [(linked.Name, tuple(names)) for linked, names in obj.References] if obj is not None else None


def face_name(part, predicate):
    return next(f"Face{i}" for i, face in enumerate(part.Shape.Faces, start=1) if predicate(face))


def wait_for_widget(driver, object_name, what):
    """The visible widget of that name, in the main window or a window of its own (a dialog)."""
    driver.wait_until(lambda: find_widget(None, object_name=object_name) is not None, 20, what)
    return find_widget(None, object_name=object_name)


def run_mesh_command(driver, window, document, part, text):
    """Select `part`, run our toolbar command `text`; returns its panel and the mesh object made."""
    FreeCADGui.Selection.clearSelection()
    FreeCADGui.Selection.addSelection(document.Name, part.Name)
    toolbar_action(window, "FEM Mesher", text).trigger()
    return wait_for_panel(driver, window), document.ActiveObject


def wait_for_panel(driver, window):
    driver.wait_until(lambda: find_widget(window, object_name=PANEL) is not None, 20, "the mesh panel")
    return find_widget(window, object_name=PANEL)


def type_quantity(panel, name, text):
    """Type into a Gui::QuantitySpinBox as a user would: select all, type, finish editing."""
    spin_box = child(panel, QtGui.QAbstractSpinBox, name)
    line = child(spin_box, QtGui.QLineEdit)
    line.selectAll()
    line.insert(text)
    # Emitted by name, not spin_box.editingFinished.emit(): a signal attribute of a widget the
    # .ui loader made keeps its wrapper past the widget (freecad_mesher/gui/task_panel.py's
    # _connect). A real Enter would also press the task dialog's default button.
    QtCore.QMetaObject.invokeMethod(spin_box, "editingFinished")
    value = spin_box.property("value")
    if abs(value.getValueAs("mm").Value - FreeCAD.Units.Quantity(text).getValueAs("mm").Value) > 1e-9:
        raise AssertionError(f"{name} shows {value} after typing {text!r}")


def has_size(mesh, millimetres):
    return abs(mesh.MaxSize.getValueAs("mm").Value - millimetres) < 1e-9


def status(panel):
    return child(panel, QtGui.QLabel, "status_label").text()


def percentile_angle(histogram, share):
    total, running = sum(histogram), 0
    for index, count in enumerate(histogram):
        running += count
        if running >= share * total:
            return 5.0 * (index + 1)
    return 180.0


Driver(os.environ["FCM_GUI_RESULT"], os.environ["FCM_GUI_SCREENSHOTS"],
       budget_s=float(os.environ.get("FCM_GUI_BUDGET_S", "150"))).run(main)

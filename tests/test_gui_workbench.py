"""The workbench in the real FreeCAD GUI (`freecad` on an Xvfb display), driven by tests/gui/drive_mesh_panel.py:
command, task panel (size typed, Apply, wait, OK), Stop and Cancel during a long mesh, a failing
run, mesh region and mesh group (FreeCAD FEM's objects and panels) and the re-mesh with them, an
anisotropic mesh through the command and Apply (and a CalculiX-result metric refused), the panel's
anisotropic mode, the quality report and its highlight,
preferences, the FEM workbench toolbar, save and reopen, Clear mesh.

One FreeCAD session runs once for the module (about 25 s); each test reads its part of the
driver's JSON result. Screenshots go to a temporary folder, or to $FREECAD_MESHER_SCREENSHOTS
(`FREECAD_MESHER_SCREENSHOTS=docs/screenshots pytest tests/test_gui_workbench.py` refreshes the
README's pictures).
"""
import ast
import contextlib
import json
import os
import select
import shutil
import signal
import subprocess

import pytest

from conftest import REPOSITORY

DRIVER = REPOSITORY / "tests" / "gui" / "drive_mesh_panel.py"
TIMEOUT_S = 240  # the driver's own watchdog ends FreeCAD after 150 s
SCREEN = "-screen 0 1600x1000x24"


# Run by freecadcmd (the add-on linked into the fresh profile's Mod folder): a document meshed
# without any GUI, which the GUI must then show with our view provider.
_FREECADCMD_DOCUMENT = """
import FreeCAD, Part, freecad_mesher
doc = FreeCAD.newDocument("MadeInFreeCADCmd")
part = doc.addObject("Part::Feature", "Block")
part.Shape = Part.makeBox(20, 10, 5)
doc.recompute()
freecad_mesher.make_mesh(doc, part, max_size=4.0, element_order="1st")
doc.saveAs({path!r})
"""


@pytest.fixture(scope="module")
def gui_run(tmp_path_factory):
    missing = [tool for tool in ("Xvfb", "freecad", "freecadcmd") if shutil.which(tool) is None]
    if missing:
        pytest.skip(f"no display server can start here: {', '.join(missing)} not installed "
                    f"(apt-get install xvfb freecad)")
    folder = tmp_path_factory.mktemp("gui")
    mod = folder / "home" / ".local" / "share" / "FreeCAD" / "Mod"
    mod.mkdir(parents=True)
    (mod / "freecad_mesher").symlink_to(REPOSITORY)
    shots = os.environ.get("FREECAD_MESHER_SCREENSHOTS") or str(folder / "screenshots")
    os.makedirs(shots, exist_ok=True)
    result_path = folder / "result.json"
    home = {**os.environ, "HOME": str(folder / "home")}  # a fresh FreeCAD profile, not the user's
    made_in_freecadcmd = folder / "made_in_freecadcmd.FCStd"
    script = folder / "make_document.py"
    script.write_text(_FREECADCMD_DOCUMENT.format(path=str(made_in_freecadcmd)))
    subprocess.run(["freecadcmd", str(script)], cwd=folder, env=home, capture_output=True, timeout=120)
    with _virtual_display() as display:
        env = {**home, "DISPLAY": display,
               "QTWEBENGINE_DISABLE_SANDBOX": "1",  # the Start page's web view refuses root otherwise
               "FCM_GUI_DRIVER": str(DRIVER), "FCM_GUI_RESULT": str(result_path),
               "FCM_GUI_SCREENSHOTS": os.path.abspath(shots),
               "FCM_GUI_SAVE": str(folder / "saved.FCStd"),
               "FCM_GUI_CMD_DOC": str(made_in_freecadcmd)}
        process = subprocess.Popen(["freecad", str(DRIVER)], cwd=folder, env=env, stdout=subprocess.PIPE,
                                   stderr=subprocess.STDOUT, text=True, start_new_session=True)
        try:
            output, _ = process.communicate(timeout=TIMEOUT_S)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)  # FreeCAD and the mesher it may have started
            output, _ = process.communicate()
            pytest.fail(f"FreeCAD's GUI did not finish within {TIMEOUT_S} s:\n{output[-3000:]}")
    (folder / "freecad_output.txt").write_text(output)  # the whole console, for a failure's story
    assert result_path.exists(), f"the driver wrote no result (exit {process.returncode}):\n{output[-3000:]}"
    result = json.loads(result_path.read_text())
    result["exit_code"] = process.returncode
    result["output"] = output
    return result


@contextlib.contextmanager
def _virtual_display():
    """An Xvfb server on a free display number (what `xvfb-run -a` does, without its xauth need)."""
    read_end, write_end = os.pipe()
    server = subprocess.Popen(["Xvfb", "-displayfd", str(write_end), "-nolisten", "tcp", *SCREEN.split()],
                              pass_fds=(write_end,), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    os.close(write_end)
    try:
        ready, _, _ = select.select([read_end], [], [], 20)
        number = os.read(read_end, 64).decode().strip() if ready else ""
        if not number:
            server.kill()
            pytest.skip(f"no display server can start here: Xvfb said {server.communicate()[1][-500:]!r}")
        yield f":{number}"
    finally:
        os.close(read_end)
        if server.poll() is None:
            server.terminate()
            server.wait(timeout=10)


def assert_checks(result, *names):
    checks = result["checks"]
    missing = [name for name in names if name not in checks]
    failed = {name: checks[name]["detail"] for name in names if name in checks and not checks[name]["ok"]}
    assert not missing and not failed, (
        f"missing: {missing}\nfailed: {json.dumps(failed, indent=1, default=str)[:4000]}\n"
        f"driver error: {result['error']}")


def test_the_driver_ran_to_the_end_and_every_check_passed(gui_run):
    failed = {name: c["detail"] for name, c in gui_run["checks"].items() if not c["ok"]}
    assert gui_run["error"] is None, gui_run["error"] + gui_run["output"][-2000:]
    assert failed == {}
    assert gui_run["exit_code"] == 0
    assert gui_run["elapsed_s"] < 120


def test_command_opens_the_panel_and_apply_meshes_in_the_background(gui_run):
    assert_checks(gui_run, "toolbar in our workbench", "toolbar icons in our workbench",
                  "command created an interleaved mesh object", "new mesh is in the active analysis",
                  "panel shows the part", "first mesh finished", "MaxSize written from the panel",
                  "mesh has tetrahedra", "tet10 elements", "statistics agree with the FemMesh",
                  "panel summary names the counts", "histogram is shown",
                  "log shows the mesher's progress", "OK kept the mesh",
                  "part hidden after meshing, the mesh shown")
    counts = gui_run["counts"]
    assert counts["volumes"] > 1000 and counts["nodes"] > counts["volumes"]


def test_commands_emit_the_lines_a_macro_would_contain(gui_run):
    console = [name for name in gui_run["checks"] if name.startswith("console shows:")]
    assert len(console) == 6
    assert_checks(gui_run, *console)


def test_stop_and_cancel_return_within_a_second_and_keep_the_old_mesh(gui_run):
    for how in ("Stop", "Cancel"):
        assert_checks(gui_run, f"{how}: tree double-click found the mesh", f"{how}: still meshing after 1 s",
                      f"{how}: control back within a second", f"{how}: mesher process ended within a second",
                      f"{how}: the GUI stays responsive while meshing", f"{how}: the elapsed time runs",
                      f"{how}: previous mesh kept", f"{how}: previous MaxSize kept",
                      f"{how}: mesh object still there")
        assert gui_run[f"{how.lower()}_returned_s"] < 1.0


def test_a_failing_run_is_reported_and_keeps_the_old_mesh(gui_run):
    assert_checks(gui_run, "failure reported in the panel", "failure keeps the mesh and MaxSize")


def test_region_and_group_commands_make_fem_objects_from_the_selection(gui_run):
    assert_checks(gui_run, "region: made by ObjectsFem, in MeshRegionList", "region: References from the selection",
                  "region: the length typed in FreeCAD's panel is stored",
                  "group: made by ObjectsFem, in MeshGroupList, References from the selection",
                  "region and group shown under the mesh in the tree",
                  "region and group: no re-mesh before Apply", "region: re-mesh on Apply finished")


def test_a_region_refines_the_mesh_near_its_face(gui_run):
    region = gui_run["region"]
    if not region["mesher_applies_regions"]:
        pytest.skip("app/mesh_regions.py (turns MeshRegionList into local sizes) is not in this build yet; "
                    f"the re-mesh ran without it: {region['face_nodes_before']} -> "
                    f"{region['face_nodes_after']} nodes on {region['face']}")
    # A region of 0.8 mm on the bore in a 2.5 mm mesh: many more nodes on that face.
    assert region["face_nodes_after"] > 2 * region["face_nodes_before"], region
    assert region["volumes_after"] > region["volumes_before"], region
    assert region["group_in_femmesh"], region


def test_anisotropic_command_and_apply_mesh_along_the_metric(gui_run):
    assert_checks(gui_run, "anisotropic: the panel opens in its anisotropic mode", "anisotropic: Apply meshed",
                  "anisotropic: Algorithm and metric sizes kept",
                  "anisotropic: the FemMesh has tetrahedra, not the interleaved counts",
                  "anisotropic: no inconsistent stars left",
                  "anisotropic: panel summary shows the measures in the metric",
                  "anisotropic: quality report shows the measures in the metric",
                  "anisotropic: the block mesh is the analysis's mesh again",
                  "anisotropic: metric inputs hidden, the size field shown for the interleaved mesher",
                  "anisotropic: metric inputs shown, sizes along X, Y, Z",
                  "anisotropic: Cancel leaves the mesh object as it was")


def test_a_metric_from_a_result_without_a_mesh_is_refused_and_the_mesh_kept(gui_run):
    assert_checks(gui_run, "anisotropic: a result metric shows its field, target error and gradation",
                  "anisotropic: a metric from a result without a mesh is refused in the log with the API's message",
                  "anisotropic: the refusal keeps the mesh and the metric")


def test_quality_report_and_worst_elements_in_the_3d_view(gui_run):
    assert_checks(gui_run, "report shows the minimum dihedral", "report shows the tets under 15°",
                  "highlight reports a count", "report highlight adds the overlay",
                  "report clear removes the overlay", "panel highlight button says how many",
                  "panel highlight adds the overlay",
                  "panel highlight off removes it")


def test_preferences_set_the_defaults_of_a_new_mesh(gui_run):
    assert_checks(gui_run, "preference: element order of a new mesh", "preference: size fraction of a new mesh",
                  "Cancel on a new, unmeshed object removes it",
                  "and shows the part again (hidden while the panel was open)",
                  "preferences page is registered under FEM", "preferences page holds our four settings")


def test_our_toolbar_is_in_the_fem_workbench(gui_run):
    assert_checks(gui_run, "toolbar in the FEM workbench", "toolbar icons in the FEM workbench",
                  "the FEM Mesher command group lists every command")


def test_save_reopen_and_clear(gui_run):
    assert_checks(gui_run, "reopened: mesh counts", "reopened: parameters", "reopened: our view provider",
                  "reopened: the mesh region, its length and references",
                  "reopened: the mesh group and its references",
                  "reopened: region and group under the mesh in the tree",
                  "reopened: mesher and metric properties",
                  "context menu: edit and quality report", "clear mesh empties the object")


def test_a_document_meshed_in_freecadcmd_gets_our_view_provider(gui_run):
    assert_checks(gui_run, "FreeCADCmd document: mesh restored",
                  "FreeCADCmd document: our view provider adopted it",
                  "FreeCADCmd document: double-click opens the panel",
                  "FreeCADCmd document: Cancel keeps a mesh it did not create")


def test_screenshots_were_taken(gui_run):
    names = sorted(os.path.basename(path) for path in gui_run["screenshots"])
    assert names == sorted(["mesh_panel_window.png", "mesh_panel.png", "mesh_3d_view.png",
                            "mesh_panel_stopped.png", "quality_report.png",
                            "quality_highlight_3d_view.png", "preferences_page.png",
                            "mesh_region_panel.png", "mesh_panel_anisotropic.png"])
    for path in gui_run["screenshots"]:
        assert os.path.getsize(path) > 5000, path


def test_initgui_names_the_same_commands_as_the_gui_package():
    """InitGui.py lists the commands for the FEM workbench without importing the package."""
    def tuple_assigned(path, name):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Assign) and any(getattr(t, "id", None) == name for t in node.targets):
                return tuple(ast.literal_eval(node.value))
        raise AssertionError(f"{name} not found in {path}")

    assert tuple_assigned(REPOSITORY / "InitGui.py", "COMMANDS") == tuple_assigned(
        REPOSITORY / "freecad_mesher" / "gui" / "commands.py", "COMMANDS")

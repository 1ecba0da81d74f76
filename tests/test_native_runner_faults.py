"""Faults of the mesher process are MeshingErrors with a message, never a hang or a crash here.

The first faulty executables are tiny shell scripts that answer --version like fcm-tet and then
misbehave the way a real native crash or hang would; the last tests cancel and kill the real
mesher on a real part.
"""
import os
import signal
import subprocess
import sys
import time

import pytest

import Part

import freecad_mesher
from conftest import REPOSITORY, add_part
from freecad_mesher.core.errors import (
    InvalidGeometryError, MesherCrashedError, MesherExecutableError, MeshingCancelledError,
    MeshingLimitError)
from freecad_mesher.core.native_runner import find_executable, run_mesher


def fake_mesher(tmp_path, body, version="fcm-tet 9.9.9 exchange=2"):
    path = tmp_path / "fcm-tet"
    path.write_text(f'#!/bin/sh\nif [ "$1" = --version ]; then echo "{version}"; exit 0; fi\n{body}\n')
    path.chmod(0o755)
    return str(path)


def test_missing_executable_says_how_to_build_it(tmp_path):
    with pytest.raises(MesherExecutableError, match="does not exist; build it with"):
        find_executable(str(tmp_path / "nowhere"))


def test_non_executable_file_is_named(tmp_path):
    path = tmp_path / "fcm-tet"
    path.write_text("#!/bin/sh\n")
    with pytest.raises(MesherExecutableError, match="is not executable"):
        find_executable(str(path))


def test_executable_of_another_exchange_version_is_refused(tmp_path):
    with pytest.raises(MesherExecutableError, match="not a compatible mesher"):
        find_executable(fake_mesher(tmp_path, "exit 0", version="fcm-tet 0.0.1 exchange=0"))


def test_a_native_crash_is_reported_with_the_signal(tmp_path):
    with pytest.raises(MesherCrashedError, match="crashed \\(SIGSEGV\\)"):
        run_mesher([], executable=fake_mesher(tmp_path, "kill -SEGV $$"))


def test_a_hang_is_stopped_by_the_time_limit(tmp_path):
    started = time.monotonic()
    with pytest.raises(MeshingLimitError, match="time_limit_s = 0.5"):
        run_mesher([], executable=fake_mesher(tmp_path, "exec sleep 60"), time_limit_s=0.5)
    assert time.monotonic() - started < 5


def test_runs_that_share_a_time_limit_count_it_from_the_first(tmp_path):
    """The runs of several solid groups share time_limit_s: a run started 10 s into a 10.5 s
    limit is stopped after half a second."""
    started = time.monotonic()
    with pytest.raises(MeshingLimitError, match="time_limit_s = 10.5"):
        run_mesher([], executable=fake_mesher(tmp_path, "exec sleep 60"), time_limit_s=10.5,
                   started=started - 10.0)
    assert time.monotonic() - started < 5


def test_cancel_kills_the_process_at_once(tmp_path):
    seen = []
    script = "echo 'PROGRESS refine 1 10 working'; exec sleep 60"
    started = time.monotonic()
    with pytest.raises(MeshingCancelledError):
        run_mesher([], executable=fake_mesher(tmp_path, script),
                   progress=lambda *line: seen.append(line), should_cancel=lambda: bool(seen))
    assert time.monotonic() - started < 5
    assert seen[0] == ("refine", 1, 10, "working")


def test_the_mesher_dies_with_the_process_that_started_it(tmp_path):
    """A FreeCAD killed mid-run (no finally runs) must not leave the mesher running on."""
    marker = tmp_path / "mesher.pid"
    mesher = fake_mesher(tmp_path, f"echo $$ > {marker}; exec sleep 60")
    script = (f"import sys; sys.path.insert(0, {str(REPOSITORY)!r}); "
              f"from freecad_mesher.core.native_runner import run_mesher; run_mesher([], executable={mesher!r})")
    parent = subprocess.Popen([sys.executable, "-c", script])
    try:
        deadline = time.monotonic() + 30
        while not (marker.exists() and marker.read_text().strip()) and time.monotonic() < deadline:
            time.sleep(0.05)
        child = int(marker.read_text())
        parent.kill()
        parent.wait()
        deadline = time.monotonic() + 5
        while _alive(child) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not _alive(child)
    finally:
        if parent.poll() is None:
            parent.kill()


def _alive(pid):
    """Running, not only a zombie waiting for init to reap it."""
    try:
        with open(f"/proc/{pid}/stat") as stat:
            return stat.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


def test_exit_codes_map_to_the_side_at_fault(tmp_path):
    script = "echo 'ERROR invalid_input: Face3 and Face5 intersect' >&2; exit 2"
    with pytest.raises(InvalidGeometryError, match="^Face3 and Face5 intersect$"):
        run_mesher([], executable=fake_mesher(tmp_path, script))


def test_success_without_statistics_is_not_taken_for_a_mesh(tmp_path):
    with pytest.raises(MesherCrashedError, match="without reporting its statistics"):
        run_mesher([], executable=fake_mesher(tmp_path, "exit 0"))


# The same faults with the real mesher on a real part, through the scripting API: the document
# keeps what it had (no new object, or the previous mesh of a re-meshed object).

def cylinder_part(doc):
    return add_part(doc, Part.makeCylinder(3, 10), "Cylinder")


def stop_at(phase, action):
    """A progress callback that calls action() once, when the pipeline reports `phase`."""
    def progress(reported_phase, done, total, text):
        if reported_phase == phase and not progress.done:
            progress.done = True
            action()
    progress.done = False
    return progress


def mesher_children():
    """Process ids of the fcm-tet processes this test process started."""
    children = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as stat:
                    fields = stat.read().rsplit(")", 1)[1].split()
                with open(f"/proc/{entry}/comm") as comm:
                    name = comm.read().strip()
            except OSError:
                continue  # the process ended meanwhile
            if int(fields[1]) == os.getpid() and name == "fcm-tet":
                children.append(int(entry))
    return children


CANCEL_MOMENTS = [
    "inventory",  # before the native mesher starts
    "refine",  # the native mesher's Delaunay refinement
    "snapping",  # the Python stages after it
    "check",  # the node check, face by face
]


@pytest.mark.parametrize("moment", CANCEL_MOMENTS)
def test_cancel_at_any_moment_leaves_the_document_unchanged(doc, moment):
    part = cylinder_part(doc)
    before = [o.Name for o in doc.Objects]
    cancelled = []
    with pytest.raises(MeshingCancelledError, match="cancelled"):
        freecad_mesher.make_mesh(doc, part, max_size=1.0, element_order="2nd",
                                 progress=stop_at(moment, lambda: cancelled.append(True)),
                                 should_cancel=lambda: bool(cancelled))
    assert [o.Name for o in doc.Objects] == before


def test_a_cancel_during_the_node_check_stops_it_at_the_next_face(doc):
    part = cylinder_part(doc)
    checked, cancelled = [], []

    def progress(phase, done, total, text):
        if phase == "check":
            checked.append(text)
            cancelled.append(True)
    with pytest.raises(MeshingCancelledError, match="cancelled"):
        freecad_mesher.make_mesh(doc, part, max_size=1.0, element_order="1st", progress=progress,
                                 should_cancel=lambda: bool(cancelled))
    assert checked == ["nodes FreeCAD finds on Face1"]  # of the cylinder's 3 faces


def test_the_time_limit_covers_the_python_stages_after_the_mesher(doc):
    """The mesher finishes well within the limit; the progress callback then holds the snapping
    stage past it, and the next stage stops."""
    part = cylinder_part(doc)
    before = [o.Name for o in doc.Objects]
    with pytest.raises(MeshingLimitError, match="^meshing did not finish within time_limit_s = 5 s"):
        freecad_mesher.make_mesh(doc, part, max_size=1.0, element_order="2nd", time_limit_s=5,
                                 progress=stop_at("snapping", lambda: time.sleep(5)))
    assert [o.Name for o in doc.Objects] == before


def test_cancelled_remesh_keeps_the_previous_mesh(doc):
    mesh = freecad_mesher.make_mesh(doc, cylinder_part(doc), max_size=2.0, element_order="1st")
    previous = (mesh.FemMesh.NodeCount, mesh.FemMesh.VolumeCount, mesh.MeshStatistics)
    mesh.MaxSize = 0.8
    cancelled = []
    with pytest.raises(MeshingCancelledError):
        freecad_mesher.remesh(mesh, progress=stop_at("refine", lambda: cancelled.append(True)),
                              should_cancel=lambda: bool(cancelled))
    assert (mesh.FemMesh.NodeCount, mesh.FemMesh.VolumeCount, mesh.MeshStatistics) == previous


@pytest.mark.parametrize("signal_name", ["SIGKILL", "SIGSEGV"])
def test_the_real_mesher_killed_mid_run_is_a_clear_error_and_the_document_kept(doc, signal_name):
    part = cylinder_part(doc)
    before = [o.Name for o in doc.Objects]
    killed = []

    def kill_the_mesher():
        for pid in mesher_children():
            os.kill(pid, getattr(signal, signal_name))
            killed.append(pid)

    with pytest.raises(MesherCrashedError, match=rf"the mesher crashed \({signal_name}\); FreeCAD and "
                                                 r"the document are unaffected"):
        freecad_mesher.make_mesh(doc, part, max_size=1.0, element_order="1st",
                                 progress=stop_at("refine", kill_the_mesher))
    assert len(killed) == 1
    assert [o.Name for o in doc.Objects] == before


def test_the_time_limit_stops_the_real_mesher_and_the_document_is_kept(doc):
    part = cylinder_part(doc)
    before = [o.Name for o in doc.Objects]
    with pytest.raises(MeshingLimitError, match="did not finish within time_limit_s = 1 s"):
        freecad_mesher.make_mesh(doc, part, max_size=0.2, element_order="1st", time_limit_s=1)
    assert [o.Name for o in doc.Objects] == before
    assert mesher_children() == []  # killed, not left running

"""Resource faults with the real mesher: memory limit, full disk (simulated with RLIMIT_FSIZE,
which fails writes as a full disk would, and a real one: a tiny tmpfs as TMPDIR, where writes
fail with ENOSPC), each a clear MeshingLimitError or MeshingError; run in a child process so the
limits never touch the test runner."""
import os
import subprocess
import sys
import textwrap

import pytest

from conftest import REPOSITORY

CHILD = textwrap.dedent("""
    import resource, signal, sys
    sys.path[:0] = [{tests!r}]
    import conftest, FreeCAD, Part, freecad_mesher
    from conftest import add_part
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a failed write, not a killed interpreter
    if {file_size_limit}:
        resource.setrlimit(resource.RLIMIT_FSIZE, ({file_size_limit}, {file_size_limit}))
    doc = FreeCAD.newDocument("Faults")
    part = add_part(doc, Part.makeCylinder(3, 10), "Cylinder")
    try:
        freecad_mesher.make_mesh(doc, part, max_size={max_size}, element_order="1st", **{extra})
    except freecad_mesher.MeshingError as error:
        print("RAISED", type(error).__name__, error)
    print("OBJECTS", len(doc.Objects))
""")


def run_child(max_size, file_size_limit=0, environment=None, **extra):
    script = CHILD.format(tests=str(REPOSITORY / "tests"), file_size_limit=file_size_limit,
                          max_size=max_size, extra=extra)
    completed = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                               timeout=600, env={**os.environ, **(environment or {})})
    assert completed.returncode == 0, completed.stderr[-2000:]
    return completed.stdout


def test_memory_limit_stops_the_mesher_with_a_clear_message():
    out = run_child(0.25, memory_limit_mb=64)
    assert "RAISED MeshingLimitError the mesher ran out of memory under memory_limit_mb = 64" in out
    assert "OBJECTS 1" in out  # only the part: no half-made mesh object


@pytest.mark.parametrize("limit, message", [
    (5_000, "RAISED MeshingError cannot write the mesher input in"),
    (60_000, "RAISED MeshingLimitError the mesher could not write its output"),
], ids=["input file", "output file"])
def test_a_full_disk_is_reported_and_the_document_is_kept(limit, message):
    out = run_child(1.0, file_size_limit=limit)
    assert message in out and "free disk space" in out
    assert "OBJECTS 1" in out


@pytest.fixture
def tiny_disk(tmp_path, request):
    """A tmpfs of request.param bytes (root only: skipped where mounting is not allowed)."""
    mount_point = tmp_path / "disk"
    mount_point.mkdir()
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={request.param}", "tmpfs",
                              str(mount_point)], capture_output=True, text=True)
    if mounted.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {mounted.stderr.strip()}")
    yield str(mount_point)
    subprocess.run(["umount", str(mount_point)], check=True)


# The cylinder's input.mesh is about 20 kB and its output.mesh about 260 kB at max_size 1.
@pytest.mark.parametrize("tiny_disk, message", [
    (8 * 1024, "RAISED MeshingError cannot write the mesher input in"),
    (64 * 1024, "RAISED MeshingLimitError the mesher could not write its output"),
], ids=["input file", "output file"], indirect=["tiny_disk"])
def test_a_really_full_disk_is_reported_and_the_document_is_kept(tiny_disk, message):
    out = run_child(1.0, environment={"TMPDIR": tiny_disk})
    assert message in out and "free disk space" in out
    assert "OBJECTS 1" in out
    assert os.listdir(tiny_disk) == []  # the exchange folder is removed


def test_a_temporary_folder_whose_name_is_not_utf8_still_meshes(tmp_path):
    folder = os.fsencode(tmp_path) + b"/tmp\xe9"  # a Latin-1 name, as older systems make them
    os.mkdir(folder)
    out = run_child(2.0, environment={"TMPDIR": os.fsdecode(folder)})
    assert "RAISED" not in out, out
    assert "OBJECTS 2" in out

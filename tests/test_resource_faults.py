"""Resource faults with the real mesher: memory limit, full disk (simulated with RLIMIT_FSIZE,
which fails writes exactly as a full disk would), each a clear MeshingLimitError or MeshingError;
run in a child process so the limits never touch the test runner."""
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


def run_child(max_size, file_size_limit=0, **extra):
    script = CHILD.format(tests=str(REPOSITORY / "tests"), file_size_limit=file_size_limit,
                          max_size=max_size, extra=extra)
    completed = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                               timeout=600)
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

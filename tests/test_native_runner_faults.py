"""Faults of the mesher process are MeshingErrors with a message, never a hang or a crash here.

The faulty executables are tiny shell scripts that answer --version like fcm-tet and then
misbehave the way a real native crash or hang would.
"""
import time

import pytest

from freecad_mesher.core.errors import (
    MesherCrashedError, MesherExecutableError, MeshingCancelledError, MeshingLimitError)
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


def test_cancel_kills_the_process_at_once(tmp_path):
    seen = []
    script = "echo 'PROGRESS refine 1 10 working'; exec sleep 60"
    started = time.monotonic()
    with pytest.raises(MeshingCancelledError):
        run_mesher([], executable=fake_mesher(tmp_path, script),
                   progress=lambda *line: seen.append(line), should_cancel=lambda: bool(seen))
    assert time.monotonic() - started < 5
    assert seen[0] == ("refine", 1, 10, "working")


def test_exit_codes_map_to_the_side_at_fault(tmp_path):
    from freecad_mesher.core.errors import InvalidGeometryError
    script = "echo 'ERROR invalid_input: Face3 and Face5 intersect' >&2; exit 2"
    with pytest.raises(InvalidGeometryError, match="^Face3 and Face5 intersect$"):
        run_mesher([], executable=fake_mesher(tmp_path, script))


def test_success_without_statistics_is_not_taken_for_a_mesh(tmp_path):
    with pytest.raises(MesherCrashedError, match="without reporting its statistics"):
        run_mesher([], executable=fake_mesher(tmp_path, "exit 0"))

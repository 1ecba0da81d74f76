"""Runs the native mesher executable as a subprocess (crash isolation, cancel = kill).

The protocol is in native/README.md: PROGRESS lines and one STATS line on stdout, one
`ERROR <kind>: <message>` line on stderr, and an exit code saying whose fault a failure is.
"""
import ctypes
import json
import os
import queue
import resource
import signal
import subprocess
import threading
import time
from dataclasses import dataclass
from pathlib import Path

from .errors import (
    InvalidGeometryError,
    InvalidParameterError,
    MesherCrashedError,
    MesherExecutableError,
    MeshingCancelledError,
    MeshingLimitError,
)

TETRAHEDRAL_PROGRAM = "fcm-tet"  # the interleaved isotropic mesher
ANISOTROPIC_PROGRAM = "fcm-aniso"  # the anisotropic star-set mesher
EXCHANGE_VERSION = "exchange=2"
EXECUTABLE_ENVIRONMENT_VARIABLE = "FREECAD_MESHER_EXECUTABLE"
_REPOSITORY = Path(__file__).resolve().parents[2]
# Per program: the environment variable naming its executable, and where the build puts it.
_PROGRAMS = {
    TETRAHEDRAL_PROGRAM: (EXECUTABLE_ENVIRONMENT_VARIABLE, _REPOSITORY / "native" / "build" / "fcm-tet"),
    ANISOTROPIC_PROGRAM: ("FREECAD_MESHER_ANISO_EXECUTABLE",
                          _REPOSITORY / "native" / "build" / "aniso" / "fcm-aniso"),
}


@dataclass
class NativeCall:
    """One native run: which program, its options after the two file names, and an explicit
    executable path (None: the program's environment variable or the build tree)."""
    program: str
    arguments: list
    executable: str = None
_POLL_SECONDS = 0.05

_EXIT_ERRORS = {
    2: InvalidGeometryError,
    3: InvalidParameterError,
    4: MeshingLimitError,
}


def find_executable(explicit_path=None, program=TETRAHEDRAL_PROGRAM):
    """The program's executable: an explicit path, its environment variable
    ($FREECAD_MESHER_EXECUTABLE for fcm-tet), or the build tree."""
    variable, built = _PROGRAMS[program]
    candidate = explicit_path or os.environ.get(variable)
    path = Path(candidate) if candidate else built
    if not path.is_file():
        raise MesherExecutableError(
            f"the mesher executable {path} does not exist; build it with "
            f"`cmake -S native -B native/build && cmake --build native/build` in {_REPOSITORY} "
            f"or set {variable}"
        )
    if not os.access(path, os.X_OK):
        raise MesherExecutableError(f"the mesher executable {path} is not executable (chmod +x it)")
    try:
        banner = subprocess.run(
            [str(path), "--version"], capture_output=True, text=True, timeout=30
        ).stdout.strip()
    except (OSError, subprocess.TimeoutExpired) as error:
        raise MesherExecutableError(f"the mesher executable {path} does not run: {error}") from None
    if banner.split()[:1] != [program] or EXCHANGE_VERSION not in banner.split():
        raise MesherExecutableError(
            f"{path} is not a compatible mesher (its --version says {banner!r}, expected "
            f"'{program} <version> {EXCHANGE_VERSION}'); rebuild native/"
        )
    return path


# Linux's prctl, looked up here: after the fork, in the child, only async-signal-safe work is done.
_PRCTL = getattr(ctypes.CDLL(None, use_errno=True), "prctl", None)
_PR_SET_PDEATHSIG = 1


def run_mesher(arguments, executable=None, progress=None, should_cancel=None,
               time_limit_s=None, memory_limit_mb=None, program=TETRAHEDRAL_PROGRAM, started=None):
    """Run `program` (fcm-tet or fcm-aniso) with `arguments`; return its STATS dict or raise a
    MeshingError.

    progress(phase, done, total, text) is called for each progress line; should_cancel() is
    polled and, when true, the process is killed at once. time_limit_s counts from `started`
    (time.monotonic(); by default now), so that several runs can share one limit.
    """
    path = find_executable(executable, program)
    process = subprocess.Popen(
        [str(path), *map(str, arguments)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        stdin=subprocess.DEVNULL,
        text=True,
        errors="replace",  # a non-UTF-8 byte (a path, a section name) must not kill a reader
        preexec_fn=_child_setup(memory_limit_mb),
        start_new_session=True,  # a kill reaches the mesher and nothing else
    )
    lines = queue.Queue()
    stderr_lines = []
    readers = [
        threading.Thread(target=_pump, args=(process.stdout, lines.put), daemon=True),
        threading.Thread(target=_pump, args=(process.stderr, stderr_lines.append), daemon=True),
    ]
    for reader in readers:
        reader.start()
    started = time.monotonic() if started is None else started
    stats = None
    try:
        while True:
            try:
                line = lines.get(timeout=_POLL_SECONDS)
            except queue.Empty:
                line = None
            if line is not None:
                stats = _handle_line(line, progress) or stats
            elif process.poll() is not None and not readers[0].is_alive():
                if lines.empty():  # the reader may have posted STATS after the timeout
                    break
                continue
            if should_cancel is not None and should_cancel():
                _kill(process)
                raise MeshingCancelledError("meshing was cancelled; the previous mesh is kept")
            if time_limit_s is not None and time.monotonic() - started > time_limit_s:
                _kill(process)
                raise MeshingLimitError(
                    f"the mesher did not finish within time_limit_s = {time_limit_s:g} s; "
                    f"raise the limit or choose a larger max_size"
                )
    finally:
        if process.poll() is None:
            _kill(process)
        for reader in readers:
            reader.join(timeout=1.0)
    return _result(process.returncode, stats, stderr_lines, memory_limit_mb)


def _pump(stream, sink):
    for line in stream:
        sink(line.rstrip("\n"))


def _handle_line(line, progress):
    if line.startswith("STATS "):
        return json.loads(line[len("STATS "):])
    if line.startswith("PROGRESS ") and progress is not None:
        parts = line.split(maxsplit=4)
        if len(parts) >= 4:
            progress(parts[1], int(parts[2]), int(parts[3]), parts[4] if len(parts) > 4 else "")
    return None


def _result(returncode, stats, stderr_lines, memory_limit_mb):
    kind, message = _error_line(stderr_lines)
    if returncode == 0:
        if stats is None:
            raise MesherCrashedError("the mesher finished without reporting its statistics")
        return stats
    if kind == "file" and "writing" in message:
        raise MeshingLimitError(
            f"the mesher could not write its output ({message}); "
            f"free disk space in the temporary folder or point TMPDIR elsewhere"
        )
    if returncode in _EXIT_ERRORS:
        raise _EXIT_ERRORS[returncode](message or f"the mesher refused the input (exit {returncode})")
    if "out of memory" in message or "bad_alloc" in message or (
            memory_limit_mb is not None and returncode == -signal.SIGKILL):
        limit = f"under memory_limit_mb = {memory_limit_mb}" if memory_limit_mb else "of the machine"
        raise MeshingLimitError(
            f"the mesher ran out of memory {limit}; raise the limit or choose a larger max_size"
        )
    if returncode == -signal.SIGXFSZ:
        raise MeshingLimitError(
            "the mesher could not write its output (file size limit reached); "
            "free disk space in the temporary folder or point TMPDIR elsewhere"
        )
    if returncode < 0:
        name = signal.Signals(-returncode).name
        raise MesherCrashedError(
            f"the mesher crashed ({name}); FreeCAD and the document are unaffected. "
            f"Please report it with the part. {message}".strip()
        )
    raise MesherCrashedError(message or f"the mesher failed with exit code {returncode}")


def _error_line(stderr_lines):
    """(kind, text) of the last `ERROR <kind>: <text>` line; (None, the last lines) without one."""
    errors = [line for line in stderr_lines if line.startswith("ERROR ")]
    chosen = errors[-1][len("ERROR "):] if errors else "\n".join(stderr_lines[-5:])
    kind, separator, text = chosen.partition(": ")
    return (kind, text) if separator and " " not in kind else (None, chosen)


def _child_setup(memory_limit_mb):
    """What the mesher process does before it execs: die with the process that started it (a
    FreeCAD killed or closed mid-run leaves no mesher running on), then take its memory limit."""
    parent = os.getpid()
    limit = memory_limit_mb * 1024 * 1024 if memory_limit_mb is not None else None

    def setup():
        if _PRCTL is not None:
            _PRCTL(_PR_SET_PDEATHSIG, signal.SIGKILL)
            if os.getppid() != parent:  # the parent died before the line above
                os._exit(1)
        if limit is not None:
            resource.setrlimit(resource.RLIMIT_AS, (limit, limit))

    return setup


def _kill(process):
    try:
        os.killpg(process.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    process.wait()

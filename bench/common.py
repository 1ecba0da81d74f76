"""Paths and environment shared by the benchmark's processes."""
import os
import sys

BENCH = os.path.dirname(os.path.abspath(__file__))
REPOSITORY = os.path.dirname(BENCH)
BUILD = os.path.join(BENCH, "build")
CGAL_DRIVER = os.path.join(BUILD, "cgal_mesh3", "cgal-mesh3")
FREECAD_LIB = os.environ.get("FREECAD_LIB", "/usr/lib/freecad-python3/lib")
FREECAD_SHARE = os.environ.get("FREECAD_SHARE", "/usr/share/freecad")

# Every mesher single-threaded (those that thread read one of these; Gmsh and Netgen are also
# told through their own options in jobs.py).
SINGLE_THREAD_ENV = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
                     "TBB_NUM_THREADS": "1"}


def add_freecad_to_path():
    """FreeCAD 0.20 (Debian) as a library of /usr/bin/python3, as tests/conftest.py does."""
    for folder in (FREECAD_LIB, f"{FREECAD_SHARE}/Mod/Fem", f"{FREECAD_SHARE}/Ext"):
        if folder not in sys.path:
            sys.path.append(folder)


def add_ours_to_path():
    """Our freecad_mesher package: the run's snapshot (BENCH_OURS_ROOT, set by run.py) or the
    work tree."""
    folder = os.environ.get("BENCH_OURS_ROOT", REPOSITORY)
    if folder not in sys.path:
        sys.path.insert(0, folder)
    return folder


def ours_executable():
    return os.environ.get("BENCH_OURS_EXE", os.path.join(REPOSITORY, "native", "build", "fcm-tet"))

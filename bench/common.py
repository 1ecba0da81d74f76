"""Paths and environment shared by the benchmark's processes."""
import os
import sys

BENCH = os.path.dirname(os.path.abspath(__file__))
REPOSITORY = os.path.dirname(BENCH)
BUILD = os.path.join(BENCH, "build")
# run.py copies our mesher (Python package + fcm-tet) here at the start of a run, so that a
# rebuild of native/ or an edit of freecad_mesher/ during the run cannot mix two versions.
SNAPSHOT = os.path.join(BUILD, "snapshot")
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


def add_ours_to_path(use_snapshot=True):
    """Our freecad_mesher package: the run's snapshot if there is one, else the work tree."""
    folder = SNAPSHOT if use_snapshot and os.path.isdir(os.path.join(SNAPSHOT, "freecad_mesher")) \
        else REPOSITORY
    if folder not in sys.path:
        sys.path.insert(0, folder)
    return folder


def ours_executable():
    snap = os.path.join(SNAPSHOT, "fcm-tet")
    return snap if os.path.isfile(snap) else os.path.join(REPOSITORY, "native", "build", "fcm-tet")

"""Test set-up: real FreeCAD (Debian's freecad-python3) imported as a library, the real native build.

FreeCAD's Python modules are not on the default path of /usr/bin/python3; FreeCADCmd adds the
same folders when it starts.
"""
import importlib.util
import os
import sys
from pathlib import Path

import pytest

REPOSITORY = Path(__file__).resolve().parents[1]
FREECAD_LIB = os.environ.get("FREECAD_LIB", "/usr/lib/freecad-python3/lib")
FREECAD_SHARE = os.environ.get("FREECAD_SHARE", "/usr/share/freecad")

sys.path[:0] = [str(REPOSITORY)]
sys.path += [FREECAD_LIB, f"{FREECAD_SHARE}/Mod/Fem", f"{FREECAD_SHARE}/Ext"]

import FreeCAD  # noqa: E402  (must come before Part and Fem)

# FreeCAD puts the user Mod folders first on sys.path; an installed copy of the add-on there must
# not shadow the checkout under test.
sys.path.remove(str(REPOSITORY))
sys.path.insert(0, str(REPOSITORY))


@pytest.fixture
def doc():
    document = FreeCAD.newDocument("Test")
    yield document
    FreeCAD.closeDocument(document.Name)


def add_part(doc, shape, name="Part"):
    obj = doc.addObject("Part::Feature", name)
    obj.Shape = shape
    doc.recompute()
    return obj


def bench_part(name):
    """A part of bench/parts.py, built in memory (the bench itself reads it back from BREP)."""
    spec = importlib.util.spec_from_file_location("bench_parts", REPOSITORY / "bench" / "parts.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.PARTS[name][0]()

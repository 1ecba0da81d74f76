"""The add-on's user preferences (Edit > Preferences > FEM > FEM Mesher), read without any GUI.

They live under User parameter:BaseApp/Preferences/Mod/FemMesher; the preferences page
(resources/ui/preferences.ui) writes them with FreeCAD's Pref* widgets, whose entry names are
the constants below. Only settings that take effect are kept here:

- DefaultElementOrder (int, combo-box index): the element order of a new mesh object.
- DefaultSizeFraction (float): a new mesh object's MaxSize is this fraction of the part's
  bounding-box diagonal.
- MesherExecutable (string): the fcm-tet executable; empty = $FREECAD_MESHER_EXECUTABLE or the
  build tree (native/build/fcm-tet).
- AddToFemWorkbench (bool): show our commands in the FEM workbench too (read by InitGui.py).
"""
import os

import FreeCAD

from ..core.native_runner import EXECUTABLE_ENVIRONMENT_VARIABLE
from ..core.parameters import ELEMENT_ORDERS

PARAMETER_PATH = "User parameter:BaseApp/Preferences/Mod/FemMesher"
ELEMENT_ORDER_ENTRY = "DefaultElementOrder"
SIZE_FRACTION_ENTRY = "DefaultSizeFraction"
EXECUTABLE_ENTRY = "MesherExecutable"
FEM_WORKBENCH_ENTRY = "AddToFemWorkbench"

DEFAULT_ELEMENT_ORDER = "2nd"
# A first mesh at 1/20 of the part's diagonal: coarse enough to be quick, fine enough to look at.
DEFAULT_SIZE_FRACTION = 0.05
_SMALLEST_FRACTION, _LARGEST_FRACTION = 0.001, 1.0

# The environment variable as it was before a preference overrode it, to restore when cleared.
_inherited_executable = os.environ.get(EXECUTABLE_ENVIRONMENT_VARIABLE)


def parameters():
    return FreeCAD.ParamGet(PARAMETER_PATH)


def default_element_order():
    index = parameters().GetInt(ELEMENT_ORDER_ENTRY, ELEMENT_ORDERS.index(DEFAULT_ELEMENT_ORDER))
    return ELEMENT_ORDERS[index] if 0 <= index < len(ELEMENT_ORDERS) else DEFAULT_ELEMENT_ORDER


def default_size_fraction():
    fraction = parameters().GetFloat(SIZE_FRACTION_ENTRY, DEFAULT_SIZE_FRACTION)
    if not _SMALLEST_FRACTION <= fraction <= _LARGEST_FRACTION:
        return DEFAULT_SIZE_FRACTION
    return fraction


def default_max_size(shape):
    """MaxSize (mm) of a new mesh of `shape`, rounded to 3 significant digits."""
    size = shape.BoundBox.DiagonalLength * default_size_fraction()
    return float(f"{size:.3g}") if size > 0 else 1.0


def executable_path():
    """The mesher executable chosen in the preferences, or "" for the default lookup."""
    return parameters().GetString(EXECUTABLE_ENTRY, "").strip()


def apply_executable_preference():
    """Make the preference the executable every meshing run in this FreeCAD session uses.

    The native runner looks for $FREECAD_MESHER_EXECUTABLE; a path set in the preferences
    takes precedence over one inherited from the environment, and clearing it restores that.
    Returns the path in effect ("" for the build tree).
    """
    chosen = executable_path()
    if chosen:
        os.environ[EXECUTABLE_ENVIRONMENT_VARIABLE] = chosen
    elif _inherited_executable is not None:
        os.environ[EXECUTABLE_ENVIRONMENT_VARIABLE] = _inherited_executable
    else:
        os.environ.pop(EXECUTABLE_ENVIRONMENT_VARIABLE, None)
    return os.environ.get(EXECUTABLE_ENVIRONMENT_VARIABLE, "")

"""Importing this module registers our commands and applies the preferences.

FreeCAD 0.20 imports it by name when the FEM workbench builds the toolbar InitGui.py added to it
(a custom toolbar names, for each command, the module that defines it); FreeCAD 1.0's workbench
manipulator and our own workbench's Initialize() import it too.
"""
from ..app import preferences
from .commands import COMMANDS, register_commands


class _ExecutablePreferenceObserver:
    """Applies a new mesher executable path as soon as the preferences page saves it."""

    def onChange(self, group, name):
        if name == preferences.EXECUTABLE_ENTRY:
            preferences.apply_executable_preference()


def _install():
    register_commands()
    preferences.apply_executable_preference()
    observer = _ExecutablePreferenceObserver()
    preferences.parameters().Attach(observer)
    return observer


_observer = _install()  # keep a reference for as long as FreeCAD runs
__all__ = ["COMMANDS"]

"""Importing this module registers our commands, applies the preferences and gives our view
provider to mesh objects of documents saved without a GUI.

FreeCAD 0.20 imports it by name when the FEM workbench builds the toolbar InitGui.py added to it
(a custom toolbar names, for each command, the module that defines it); FreeCAD 1.0's workbench
manipulator and our own workbench's Initialize() import it too.
"""
import FreeCAD

from ..app import preferences
from . import view_provider
from .commands import COMMANDS, register_commands  # noqa: F401  (COMMANDS: read by InitGui.py)


class _ExecutablePreferenceObserver:
    """Applies a new mesher executable path as soon as the preferences page saves it."""

    def onChange(self, group, name):
        if name == preferences.EXECUTABLE_ENTRY:
            preferences.apply_executable_preference()


def _install():
    register_commands()
    preferences.apply_executable_preference()
    preference_observer = _ExecutablePreferenceObserver()
    preferences.parameters().Attach(preference_observer)
    document_observer = view_provider.DocumentObserver()
    FreeCAD.addDocumentObserver(document_observer)
    for document in FreeCAD.listDocuments().values():  # opened before this import
        view_provider.adopt_view_providers(document)
    return preference_observer, document_observer


_observers = _install()  # keep references for as long as FreeCAD runs
__all__ = ["COMMANDS"]

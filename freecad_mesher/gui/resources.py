"""Paths of the add-on's icons and Qt Designer files (resources/ in the repository folder), and
the loading of those files."""
import os

import FreeCADGui
from PySide import QtCore, QtGui

try:  # FreeCAD 1.x on Qt 6
    import shiboken6 as shiboken
except ImportError:  # FreeCAD 0.20 on Qt 5
    import shiboken2 as shiboken

RESOURCES = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                         "resources")


def icon(name):
    return os.path.join(RESOURCES, "icons", name)


def ui_file(name):
    return os.path.join(RESOURCES, "ui", name)


def load_form(name):
    """The widget of resources/ui/<name>, its named children as attributes of their own Qt class.

    Works around stale Python wrappers: a wrapper that Python still holds when Qt deletes its
    widget (findChildren on the main window makes the window's wrapper hold every one it returns,
    and taking a signal attribute of a loaded widget holds that one: a macro, another add-on, or
    once our own panel and GUI test driver) stays registered under the freed address, and a new
    widget at a reused address comes back through such a wrapper: a plain QWidget without its
    signals (`stop_button.clicked` fails), or one Shiboken believes deleted.
    The first kind is wrapped again as the class Qt says it is. For the second no address can
    be had, so the form is loaded anew while the spoilt one, never shown, is kept for good so
    that its addresses are not handed out again.
    """
    for _ in range(_LOAD_ATTEMPTS):
        form = FreeCADGui.PySideUic.loadUi(ui_file(name))
        if _children_rewrapped(form):
            return form
        _spoilt_forms.append(form)  # never shown; keeps its widgets' addresses taken
    raise RuntimeError(f"{name}: every load came back with widgets Qt for Python took for deleted")


_LOAD_ATTEMPTS = 5
_spoilt_forms = []


def _children_rewrapped(form):
    """Give the form's named children wrappers of their Qt class; False if one is unusable."""
    if not shiboken.isValid(form):
        return False
    for child in form.findChildren(QtCore.QObject):
        if not shiboken.isValid(child):
            return False
        qt_class = getattr(QtGui, child.metaObject().className(), None)
        if child.objectName() and qt_class is not None and not isinstance(child, qt_class):
            setattr(form, child.objectName(),
                    shiboken.wrapInstance(shiboken.getCppPointer(child)[0], qt_class))
    return True

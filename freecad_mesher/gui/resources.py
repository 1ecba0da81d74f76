"""Paths of the add-on's icons and Qt Designer files (resources/ in the repository folder)."""
import os

RESOURCES = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                         "resources")


def icon(name):
    return os.path.join(RESOURCES, "icons", name)


def ui_file(name):
    return os.path.join(RESOURCES, "ui", name)

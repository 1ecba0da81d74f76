"""Paths of the add-on's icons and task panel files."""
import os

RESOURCES = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                         "resources")


def icon(name):
    return os.path.join(RESOURCES, "icons", name)

"""Helpers for scripts that drive the real FreeCAD GUI (run by `freecad <script>` under Xvfb).

FreeCAD runs a script given on its command line inside its event loop, so waiting means
spinning that loop (processEvents) until a condition holds or a timeout passes. A watchdog
thread writes the result and ends the process if the whole script overstays, so a hang fails
the test instead of blocking it.
"""
import gc
import json
import os
import threading
import time
import traceback
import types

from PySide import QtCore, QtGui

try:  # FreeCAD 1.x on Qt 6
    import shiboken6 as shiboken
except ImportError:  # FreeCAD 0.20 on Qt 5
    import shiboken2 as shiboken


class Driver:
    def __init__(self, result_path, screenshot_folder, budget_s):
        self.result_path = result_path
        self.screenshot_folder = screenshot_folder
        self.result = {"steps": [], "checks": {}, "screenshots": [], "error": None}
        self._lock = threading.Lock()
        self._written = False
        self._started = time.monotonic()
        watchdog = threading.Thread(target=self._watchdog, args=(budget_s,), daemon=True)
        watchdog.start()

    # -- recording ------------------------------------------------------------------------
    def check(self, name, condition, detail=None):
        self.result["checks"][name] = {"ok": bool(condition), "detail": detail}
        return bool(condition)

    def step(self, name):
        self.result["steps"].append({"name": name, "at_s": round(time.monotonic() - self._started, 2)})

    def finish(self, error=None):
        with self._lock:
            if self._written:
                return
            self._written = True
            self.result["error"] = error
            self.result["elapsed_s"] = round(time.monotonic() - self._started, 2)
            with open(self.result_path, "w") as out:
                json.dump(self.result, out, indent=1, default=str)
        ok = error is None and all(c["ok"] for c in self.result["checks"].values())
        os._exit(0 if ok else 1)

    def run(self, main):
        try:
            main(self)
        except Exception:
            self.finish(traceback.format_exc())
        self.finish()

    def _watchdog(self, budget_s):
        time.sleep(budget_s)
        self.finish(f"watchdog: the driver did not finish within {budget_s} s "
                    f"(last step: {self.result['steps'][-1:]})")

    # -- the event loop -------------------------------------------------------------------
    @staticmethod
    def spin(seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            QtGui.QApplication.processEvents(QtCore.QEventLoop.AllEvents, 20)
            time.sleep(0.005)

    @staticmethod
    def longest_stall(seconds):
        """Spin the event loop for `seconds`; returns the longest time one round took (how long
        the GUI could not react)."""
        end = time.monotonic() + seconds
        last, longest = time.monotonic(), 0.0
        while last < end:
            QtGui.QApplication.processEvents(QtCore.QEventLoop.AllEvents, 20)
            time.sleep(0.005)
            now = time.monotonic()
            longest, last = max(longest, now - last), now
        return longest

    @staticmethod
    def wait_until(predicate, timeout_s, what=""):
        """Spin the event loop until predicate() is true; returns the seconds it took."""
        started = time.monotonic()
        while True:
            QtGui.QApplication.processEvents(QtCore.QEventLoop.AllEvents, 20)
            if predicate():
                return time.monotonic() - started
            if time.monotonic() - started > timeout_s:
                raise TimeoutError(f"waited {timeout_s} s for {what or predicate}")
            time.sleep(0.005)

    # -- screenshots ----------------------------------------------------------------------
    def grab(self, widget, name):
        self.spin(0.3)  # let the 3D view and the labels repaint
        path = os.path.join(self.screenshot_folder, name)
        widget.grab().save(path)
        self.result["screenshots"].append(path)
        return path

    def grab_screen(self, window, name):
        """The window as the screen shows it, 3D view included (QWidget.grab misses OpenGL)."""
        self.spin(0.5)
        path = os.path.join(self.screenshot_folder, name)
        QtGui.QGuiApplication.primaryScreen().grabWindow(window.winId()).save(path)
        self.result["screenshots"].append(path)
        return path

    def save_view(self, view, name, width=1000, height=700):
        self.spin(0.3)
        path = os.path.join(self.screenshot_folder, name)
        view.saveImage(path, width, height, "White")
        self.result["screenshots"].append(path)
        return path


def descendants(root, widget_class=QtGui.QWidget, object_name=None):
    """The widgets of `widget_class` (named `object_name`, if given) under `root`, in its window
    (root None: in any window).

    Not root.findChildren / findChild: Qt for Python makes root's wrapper keep a reference to
    every wrapper those return. Once Qt deletes the widgets (a task panel closes), their dead
    wrappers stay registered under the freed addresses, and a widget made later at such an
    address comes back through one: FreeCAD FEM's mesh group panel then fails in its __init__
    with "Internal C++ object (PySide2.QtWidgets.QWidget) already deleted". The main window
    lives all session, so every panel searched from it left such wrappers behind.
    QApplication.allWidgets() keeps no reference. It can still hand back a dead wrapper that
    something else keeps (a panel object not yet collected): those are skipped, not asked.
    """
    return [widget for widget in QtGui.QApplication.allWidgets()
            if shiboken.isValid(widget) and isinstance(widget, widget_class)
            and (root is None or root.isAncestorOf(widget))
            and (object_name is None or widget.objectName() == object_name)]


def dead_wrappers():
    """Class names of the Python wrappers still alive whose Qt object is gone (see descendants)."""
    return sorted(type(o).__name__ for o in _dead_wrapper_objects())


def dead_wrapper_holders():
    """What keeps each dead wrapper alive, two referrers deep: for a failing check to name the
    holder (a frame by its function and line, a dict by the type of the object owning it)."""
    def describe(o):
        if isinstance(o, types.CodeType):
            return f"code {o.co_name}"
        if isinstance(o, types.FrameType):
            return f"frame {o.f_code.co_name}:{o.f_lineno}"
        return type(o).__name__

    dead = _dead_wrapper_objects()
    holders = []
    for wrapper in dead:
        level1 = [r for r in gc.get_referrers(wrapper) if r is not dead]
        chains = []
        for r in level1:
            owners = [describe(o) for o in gc.get_referrers(r) if o is not level1 and o is not dead][:4]
            chains.append(f"{describe(r)} <- {owners}")
        holders.append(f"{type(wrapper).__name__} held by {chains}")
    return holders


def _dead_wrapper_objects():
    QtCore.QCoreApplication.sendPostedEvents(None, QtCore.QEvent.DeferredDelete)
    gc.collect()
    return [o for o in gc.get_objects() if isinstance(o, QtCore.QObject) and not shiboken.isValid(o)]


def child(root, widget_class=QtGui.QWidget, object_name=None):
    """One widget `descendants` finds, or None."""
    found = descendants(root, widget_class, object_name)
    return found[0] if found else None


def find_widget(root, class_name=None, object_name=None, visible=True):
    """A descendant of `root` (None: any widget) with that Qt class name (e.g.
    Gui::TaskView::TaskView) and/or object name."""
    for widget in descendants(root):
        try:
            if class_name and widget.metaObject().className() != class_name:
                continue
            if object_name and widget.objectName() != object_name:
                continue
            if visible and not widget.isVisible():
                continue
        except RuntimeError:  # deleted by Qt while we looked (a closing panel, a menu)
            continue
        return widget
    return None


def task_button(main_window, which):
    """A standard button (QDialogButtonBox.Apply, Ok, Cancel) of the open task dialog."""
    # Not box.button(which), nor button.parentWidget(): either makes the button's wrapper a child
    # of the box's, which Qt for Python marks deleted as soon as the box's wrapper goes.
    for box in descendants(main_window, QtGui.QDialogButtonBox):
        for button in descendants(box, QtGui.QPushButton):
            try:
                if box.standardButton(button) == which and button.isVisible():
                    return button
            except RuntimeError:  # deleted by Qt while we looked
                continue
    return None


def double_click_tree_item(main_window, label):
    """Double-click the tree view row of the object labelled `label`, as a user would."""
    for tree in descendants(main_window, QtGui.QTreeWidget):
        if not tree.isVisible():
            continue
        items = tree.findItems(label, QtCore.Qt.MatchExactly | QtCore.Qt.MatchRecursive, 0)
        if not items:
            continue
        tree.scrollToItem(items[0])
        point = tree.visualItemRect(items[0]).center()
        for kind in (QtCore.QEvent.MouseButtonPress, QtCore.QEvent.MouseButtonRelease,
                     QtCore.QEvent.MouseButtonDblClick, QtCore.QEvent.MouseButtonRelease):
            event = QtGui.QMouseEvent(kind, point, QtCore.Qt.LeftButton, QtCore.Qt.LeftButton,
                                      QtCore.Qt.NoModifier)
            QtGui.QApplication.sendEvent(tree.viewport(), event)
        return True
    return False


def child_processes(name):
    """PIDs of running processes called `name` whose parent is this process (Linux /proc)."""
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as stat:
                fields = stat.read().rsplit(")", 1)
            command = fields[0].split("(", 1)[1]
            state, parent = fields[1].split()[:2]
        except (OSError, IndexError):
            continue
        if command == name and int(parent) == os.getpid() and state != "Z":
            found.append(int(entry))
    return found

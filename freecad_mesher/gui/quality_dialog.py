"""The "Mesh quality report" window: the numbers, the dihedral-angle histogram, and a button
that highlights the worst tetrahedra in the 3D view. Works on any FEM mesh object with
tetrahedra, so a Gmsh or Netgen mesh of the same part can be compared; an anisotropic mesh adds
its measures in the metric (edge lengths in [0.71, 1.41], quality in the metric)."""
import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

from ..app import mesh_object
from . import mesh_quality
from .histogram import histogram_pixmap
from .resources import icon

_open_dialogs = {}  # (document, object name) -> dialog, so a second request raises the first


def show_quality_report(mesh_obj):
    """Open (or raise) the report window of `mesh_obj`; prints the numbers to the report view."""
    key = (mesh_obj.Document.Name, mesh_obj.Name)
    dialog = _open_dialogs.get(key)
    if dialog is not None:
        dialog.obj = mesh_obj  # the object may have been deleted and made anew under its name
        dialog.refresh()
    else:
        dialog = QualityDialog(mesh_obj, FreeCADGui.getMainWindow())
        _open_dialogs[key] = dialog
    dialog.show()
    dialog.raise_()
    return dialog


class QualityDialog(QtGui.QDialog):
    def __init__(self, mesh_obj, parent=None):
        super().__init__(parent)
        self.obj = mesh_obj
        self.quality = None
        self.setObjectName("FemMesherQualityReport")
        self.setWindowIcon(QtGui.QIcon(icon("quality_report.svg")))
        self.setAttribute(QtCore.Qt.WA_DeleteOnClose, False)
        layout = QtGui.QVBoxLayout(self)
        self.numbers = QtGui.QFormLayout()
        layout.addLayout(self.numbers)
        self.histogram = QtGui.QLabel()
        self.histogram.setAlignment(QtCore.Qt.AlignCenter)
        self.histogram.setToolTip("Dihedral angles of all tetrahedra (6 per tet); red bins are under 15°")
        layout.addWidget(self.histogram)
        row = QtGui.QHBoxLayout()
        row.addWidget(QtGui.QLabel("Highlight tets with an angle under"))
        self.threshold = QtGui.QDoubleSpinBox()
        self.threshold.setRange(0.5, 70.0)
        self.threshold.setDecimals(1)
        self.threshold.setSuffix(" °")
        self.threshold.setValue(mesh_quality.DEFAULT_THRESHOLD_DEG)
        self.threshold.setToolTip("Tetrahedra whose smallest dihedral angle is below this are "
                                  "shown in red inside the see-through mesh in the 3D view")
        row.addWidget(self.threshold)
        self.highlight_button = QtGui.QPushButton("Highlight")
        self.highlight_button.clicked.connect(self.highlight)
        row.addWidget(self.highlight_button)
        self.clear_button = QtGui.QPushButton("Clear")
        self.clear_button.setToolTip("Back to the mesh's normal colours")
        self.clear_button.clicked.connect(self.clear_highlight)
        row.addWidget(self.clear_button)
        layout.addLayout(row)
        self.highlight_status = QtGui.QLabel("")
        layout.addWidget(self.highlight_status)
        buttons = QtGui.QDialogButtonBox(QtGui.QDialogButtonBox.Close)
        buttons.rejected.connect(self.close)
        layout.addWidget(buttons)
        self.refresh()

    def refresh(self):
        """Recompute from the object's current FemMesh (it may have been re-meshed)."""
        self.setWindowTitle(f"Mesh quality: {self.obj.Label}")
        while self.numbers.rowCount():
            self.numbers.removeRow(0)
        self.quality = mesh_quality.tet_quality(self.obj.FemMesh)
        if self.quality is None:
            self.numbers.addRow(QtGui.QLabel(f"{self.obj.Label} holds no tetrahedra."))
            self.histogram.clear()
            self.highlight_button.setEnabled(False)
            return
        self.highlight_button.setEnabled(self.obj.ViewObject is not None)
        report = self.quality.report
        # Measures in the metric (an anisotropic mesh's statistics hold them) after the angles.
        lines = mesh_quality.report_lines(report) + mesh_object.metric_measures(self.obj)
        for label, value in lines:
            value_label = QtGui.QLabel(value)
            value_label.setTextInteractionFlags(QtCore.Qt.TextSelectableByMouse)
            self.numbers.addRow(label + ":", value_label)
        self.histogram.setPixmap(histogram_pixmap(report.dihedral_histogram,
                                                  title=f"Dihedral angles of {self.obj.Label}"))
        FreeCAD.Console.PrintMessage(
            f"Mesh quality of {self.obj.Label}: "
            + "; ".join(f"{label.lower()} {value}" for label, value in lines) + "\n")

    def highlight(self):
        threshold = self.threshold.value()
        count = mesh_quality.highlight_worst(self.obj.ViewObject, self.quality, threshold)
        self.highlight_status.setText(
            f"{count} tetrahedra with an angle under {threshold:g}° shown in red inside the "
            f"see-through mesh." if count else f"No tetrahedron has an angle under {threshold:g}°.")

    def clear_highlight(self):
        if self.obj.ViewObject is not None:
            mesh_quality.clear_highlight(self.obj.ViewObject)
        self.highlight_status.setText("")

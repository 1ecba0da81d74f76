"""The task panel of a mesh object: parameters with units, Apply / OK / Cancel, progress, log.

Apply writes the parameters into the object (as doCommand lines, so the console and a macro show
them), then meshes in a worker thread (MeshingJob); a QTimer polls it, feeds the progress bar,
the elapsed time and the log, and stores the mesh in the main thread when it is done. Stop (and
Cancel while meshing) kills the mesher at once and leaves the previous mesh and parameters as they
were. The object re-meshes on Apply only, never on recompute or OK, like FreeCAD's own meshes.

The same panel serves the anisotropic mesher: its "Mesher" choice shows the metric group (constant
sizes, a MEDIT .sol file or a CalculiX result), which Apply writes into the object before
`remesh` reads it; a metric the API refuses is logged and the previous mesh kept.
"""
import json

import FreeCAD
import FreeCADGui
from PySide import QtCore, QtGui

from ..app import api, mesh_object, preferences
from ..core.errors import InvalidParameterError, MeshingCancelledError, MeshingError
from ..core.parameters import MeshParameters
from ..core.quality import QualityReport
from . import mesh_quality
from .histogram import histogram_pixmap
from .meshing_job import MeshingJob
from .resources import icon, load_form

POLL_MS = 100
# Progress lines of one phase are logged at most this often (the bar shows every one).
_LOG_INTERVAL_S = 0.5
_LOG_LINES = 2000
_ERROR_COLOR = "#b00020"

# Properties the panel edits: (property, widget, kind); a "vector" has widgets <widget>_x, _y, _z.
_FIELDS = (
    ("Algorithm", "algorithm", "choice"),
    ("MaxSize", "max_size", "length"),
    ("MinSize", "min_size", "length"),
    ("FacetDistance", "facet_distance", "length"),
    ("FacetRadiusEdge", "facet_radius_edge", "float"),
    ("RadiusEdgeRatio", "radius_edge_ratio", "float"),
    ("SizeFromCurvature", "size_from_curvature", "float"),
    ("ElementOrder", "element_order", "choice"),
    ("Seed", "seed", "int"),
    ("SizeFieldFile", "size_field_file", "text"),
    ("MetricSource", "metric_source", "choice"),
    ("MetricSizes", "metric_size", "vector"),
    ("MetricFile", "metric_file", "text"),
    ("MetricResult", "metric_result", "link"),
    ("MetricResultField", "metric_result_field", "choice"),
    ("MetricTargetError", "metric_target_error", "float"),
    ("MetricGradation", "metric_gradation", "float"),
)
# The metric widgets each source needs (each <widget>_label follows its widget).
_METRIC_WIDGETS = {
    "Constant sizes": ("metric_size_x", "metric_size_y", "metric_size_z"),
    "MEDIT .sol file": ("metric_file", "metric_file_button"),
    "CalculiX result": ("metric_result", "metric_result_field", "metric_target_error", "metric_gradation"),
}
_AXES = ("x", "y", "z")


def _connect(widget, signature, slot):
    """widget's signal `signature` to slot, the way FreeCAD FEM's panels connect theirs.

    Not widget.clicked.connect(slot): on a widget the .ui loader made, taking the signal
    attribute keeps the widget's Python wrapper alive after Qt deletes the widget (PySide2 5.15),
    still registered under the freed address. FreeCAD's next panel (FEM's mesh group, say) can
    get a widget at that address, and with it a wrapper Qt for Python takes for deleted: "Internal
    C++ object already deleted" in that panel. Our panel left 7 such wrappers each time it closed.
    """
    if hasattr(QtCore, "SIGNAL"):
        QtCore.QObject.connect(widget, QtCore.SIGNAL(signature), slot)
    else:  # a Qt for Python without the string form: the attribute, leak and all
        getattr(widget, signature.split("(")[0]).connect(slot)


class MeshTaskPanel:
    def __init__(self, mesh_obj, created=False):
        self.obj = mesh_obj
        self.created = created  # a Cancel before any mesh removes the object again
        self.job = None
        self._applied_once = False
        self._saved_properties = None
        self._last_logged = {}
        self.quality = None
        self.form = load_form("mesh_interleaved.ui")
        self.form.setWindowIcon(QtGui.QIcon(icon("mesh_interleaved.svg")))
        self.form.log.setMaximumBlockCount(_LOG_LINES)
        _connect(self.form.stop_button, "clicked()", self.stop)
        _connect(self.form.quality_button, "clicked()", self.show_quality_report)
        _connect(self.form.highlight_button, "toggled(bool)", self.toggle_highlight)
        self.timer = QtCore.QTimer()
        self.timer.setInterval(POLL_MS)
        self.timer.timeout.connect(self.poll)
        shape = getattr(mesh_obj, "Shape", None)
        self.form.part_label.setText(f"Part: {shape.Label if shape is not None else '(none)'}")
        _connect(self.form.algorithm, "currentIndexChanged(int)", self.show_mode)
        _connect(self.form.metric_source, "currentIndexChanged(int)", self.show_mode)
        _connect(self.form.metric_file_button, "clicked()",
                 lambda: self.choose_sol_file(self.form.metric_file, "MEDIT metric file"))
        _connect(self.form.size_field_file_button, "clicked()",
                 lambda: self.choose_sol_file(self.form.size_field_file, "MEDIT size field file"))
        self.fill_results()
        self.load_properties()
        self.show_mode()
        self.show_result()

    # -- the task dialog protocol ---------------------------------------------------------
    def getStandardButtons(self):
        buttons = QtGui.QDialogButtonBox
        return int(buttons.Ok | buttons.Apply | buttons.Cancel)

    def clicked(self, button):
        if button == QtGui.QDialogButtonBox.Apply:
            self.apply()

    def accept(self):
        if self.running:
            self.log("Still meshing: press Stop, or wait until it is done.", _ERROR_COLOR)
            return False
        try:
            changed = self.changed_values()
        except InvalidParameterError as error:
            self.log(str(error), _ERROR_COLOR)
            return False
        if changed:
            self.obj.Document.openTransaction(f"Edit {self.obj.Label}")
            self.emit_properties(changed)
            self.obj.Document.commitTransaction()
        if not self.obj.FemMesh.VolumeCount:
            FreeCAD.Console.PrintWarning(
                f"{self.obj.Label} has no mesh yet: double-click it and press Apply\n")
        elif changed:
            FreeCAD.Console.PrintWarning(
                f"{self.obj.Label}: parameters changed but not meshed (the object re-meshes on "
                f"Apply only); run freecad_mesher.remesh(App.ActiveDocument.{self.obj.Name})\n")
        self._close()
        return True

    def reject(self):
        if self.running:
            self.stop()
        self._close()
        if self.created and not self._applied_once and self.obj.FemMesh.VolumeCount == 0:
            FreeCADGui.doCommand(f"App.ActiveDocument.removeObject({self.obj.Name!r})")
        return True

    def _close(self):
        self.timer.stop()
        document = FreeCADGui.getDocument(self.obj.Document.Name)
        if document is not None and document.getInEdit() is not None:
            document.resetEdit()

    # -- parameters ------------------------------------------------------------------------
    def load_properties(self):
        for prop, widget_name, kind in _FIELDS:
            value = getattr(self.obj, prop)
            if kind == "vector":
                for axis, component in zip(_AXES, value):
                    getattr(self.form, f"{widget_name}_{axis}").setProperty(
                        "value", FreeCAD.Units.Quantity(component, FreeCAD.Units.Length))
                continue
            widget = getattr(self.form, widget_name)
            if kind == "length":
                widget.setProperty("value", value)
            elif kind == "float":
                widget.setValue(float(value))
            elif kind == "choice":
                widget.setCurrentIndex(max(0, widget.findText(value)))
            elif kind == "text":
                widget.setText(value)
            elif kind == "link":
                widget.setCurrentIndex(max(0, widget.findData(value.Name if value is not None else "")))
            else:
                widget.setValue(int(value))

    def widget_values(self):
        """{property: value} as the widgets show them; lengths in mm, vectors as tuples, links as
        the objects."""
        values = {}
        for prop, widget_name, kind in _FIELDS:
            if kind == "vector":
                values[prop] = tuple(_millimetres(getattr(self.form, f"{widget_name}_{axis}"))
                                     for axis in _AXES)
                continue
            widget = getattr(self.form, widget_name)
            if kind == "length":
                values[prop] = _millimetres(widget)
            elif kind == "float":
                values[prop] = widget.value()
            elif kind == "choice":
                values[prop] = widget.currentText()
            elif kind == "text":
                values[prop] = widget.text().strip()
            elif kind == "link":
                values[prop] = self.obj.Document.getObject(widget.currentData()) if widget.currentData() else None
            else:
                values[prop] = widget.value()
        return values

    def validate(self, values):
        """The core's own checks, before anything touches the document."""
        MeshParameters(
            max_size=values["MaxSize"], element_order=values["ElementOrder"],
            min_size=values["MinSize"] or None, facet_distance=values["FacetDistance"] or None,
            facet_radius_edge=values["FacetRadiusEdge"], radius_edge_ratio=values["RadiusEdgeRatio"],
            seed=values["Seed"], size_from_curvature=values["SizeFromCurvature"],
            size_field=mesh_object.interleaved_size_field(values["Algorithm"], values["SizeFieldFile"]))
        if values["Algorithm"] == "Anisotropic":
            mesh_object.metric_from(self.obj.Label, values["MetricSource"], values["MetricSizes"],
                                    values["MetricFile"], values["MetricResult"], values["MetricTargetError"],
                                    values["MetricResultField"], values["MetricGradation"])

    # -- the anisotropic mode --------------------------------------------------------------
    def fill_results(self):
        """The FEM result objects of the document, for a metric derived from one of them."""
        combo = self.form.metric_result
        combo.clear()
        combo.addItem("(none)", "")
        for obj in self.obj.Document.Objects:
            if obj.isDerivedFrom("Fem::FemResultObject"):
                combo.addItem(obj.Label, obj.Name)

    def choose_algorithm(self, name):
        self.form.algorithm.setCurrentIndex(self.form.algorithm.findText(name))

    def show_mode(self, *_):
        """The metric group for the anisotropic mesher, and in it the inputs of the chosen source."""
        anisotropic_mode = self.form.algorithm.currentText() == "Anisotropic"
        self.form.setWindowTitle("Anisotropic mesh" if anisotropic_mode else "Interleaved Delaunay mesh")
        self.form.metric_group.setVisible(anisotropic_mode)
        for name in ("size_field_file", "size_field_file_button", "size_field_file_label",
                     "size_from_curvature", "size_from_curvature_label"):
            getattr(self.form, name).setVisible(not anisotropic_mode)  # the metric gives its sizes
        source = self.form.metric_source.currentText()
        for widget_source, names in _METRIC_WIDGETS.items():
            for name in names:
                for widget in (getattr(self.form, name), getattr(self.form, f"{name}_label", None)):
                    if widget is not None:
                        widget.setVisible(widget_source == source)

    def choose_sol_file(self, line_edit, title):
        path, _ = QtGui.QFileDialog.getOpenFileName(self.form, title, line_edit.text(), "MEDIT solution (*.sol)")
        if path:
            line_edit.setText(path)

    def changed_values(self):
        """{property: value} of the widgets that differ from the object, validated first."""
        values = self.widget_values()
        self.validate(values)
        current = self.property_values()
        return {prop: value for prop, value in values.items() if value != current[prop]}

    def emit_properties(self, changed):
        """Set the properties through doCommand lines, as a macro would."""
        target = f"App.ActiveDocument.{self.obj.Name}"
        kinds = {prop: kind for prop, _, kind in _FIELDS}
        for prop, value in changed.items():
            FreeCADGui.doCommand(f"{target}.{prop} = {_literal(kinds[prop], value)}")

    def property_values(self):
        return {prop: _plain(getattr(self.obj, prop)) for prop, _, _ in _FIELDS}

    def restore_properties(self, values):
        for prop, value in values.items():
            if _plain(getattr(self.obj, prop)) != value:
                setattr(self.obj, prop, value)

    # -- meshing ---------------------------------------------------------------------------
    @property
    def running(self):
        return self.job is not None

    def apply(self):
        if self.running:
            self.log("Already meshing; press Stop first to start again.")
            return
        self.form.log.clear()
        self._last_logged = {}
        try:
            changed = self.changed_values()
        except InvalidParameterError as error:
            self.set_status("Not meshed: a parameter is out of range.")
            self.log(str(error), _ERROR_COLOR)
            return
        self._saved_properties = self.property_values()
        self.obj.Document.openTransaction(f"Mesh {self.obj.Label}")
        self.emit_properties(changed)
        executable = preferences.apply_executable_preference()
        _emit_script_line(f"freecad_mesher.remesh(App.ActiveDocument.{self.obj.Name})")
        self.log(f"Meshing {self.obj.Shape.Label if self.obj.Shape else '?'} "
                 f"({', '.join(changed) or 'parameters unchanged'})"
                 + (f" with {executable}" if executable else ""))
        try:
            job = MeshingJob(self.obj)  # reads the properties: the API may refuse them (a metric)
        except MeshingError as error:
            self.keep_previous_mesh(error, 0.0)
            return
        self.job = job.start()
        self.set_busy(True)
        self.timer.start()

    def stop(self):
        """Kill the mesher and give control back at once; the worker winds down on its own and
        whatever it still returns is dropped."""
        if not self.running:
            return
        self.job.cancel()
        self.finish(MeshingCancelledError("stopped; the previous mesh is kept as it was"))

    def poll(self):
        if not self.running:
            self.timer.stop()
            return
        job = self.job
        for seconds, phase, done, total, text in job.events():
            self.show_progress(seconds, phase, done, total, text)
        self.form.elapsed_label.setText(f"{job.elapsed:.1f} s")
        if job.finished:
            self.finish(job.error)

    def finish(self, error):
        job, self.job = self.job, None
        self.timer.stop()
        self.set_busy(False)
        elapsed = job.elapsed
        self.form.elapsed_label.setText(f"{elapsed:.1f} s")
        document = self.obj.Document
        if error is None:
            try:
                api.store_mesh(self.obj, job.result)
            except MeshingError as store_error:
                error = store_error
            else:
                document.commitTransaction()
                self._applied_once = True
                self.form.progress.setRange(0, 1)
                self.form.progress.setValue(1)
                self.set_status(f"Meshed in {elapsed:.1f} s.")
                self.log(f"Done: {job.result.quality.summary()}", seconds=elapsed)
                self.show_result()
                return
        self.keep_previous_mesh(error, elapsed)

    def keep_previous_mesh(self, error, elapsed):
        """Undo what Apply wrote (the transaction, the properties) and say why nothing was meshed."""
        self.obj.Document.abortTransaction()
        if self._saved_properties is not None:
            self.restore_properties(self._saved_properties)
        self.form.progress.setRange(0, 1)
        self.form.progress.setValue(0)
        if isinstance(error, MeshingCancelledError):
            self.set_status("Stopped; the previous mesh is kept.")
            self.log("Stopped; the previous mesh and parameters are kept.", seconds=elapsed)
            FreeCAD.Console.PrintMessage(f"{self.obj.Label}: meshing stopped, previous mesh kept\n")
        else:
            kind = type(error).__name__
            self.set_status(f"Failed ({kind}); the previous mesh is kept.")
            self.log(f"{kind}: {error}", _ERROR_COLOR, seconds=elapsed)
            FreeCAD.Console.PrintError(f"{self.obj.Label}: {kind}: {error}\n")

    def show_progress(self, seconds, phase, done, total, text):
        bar = self.form.progress
        if total > 0:
            bar.setRange(0, total)
            bar.setValue(min(done, total))
        else:
            bar.setRange(0, 0)  # busy indicator: the phase does not know its length
        bar.setFormat(f"{phase} %p% ({done}/{total})" if total > 1 else phase)
        self.set_status(f"{phase}: {text}" if text else phase)
        last = self._last_logged.get(phase)
        if last is None or seconds - last >= _LOG_INTERVAL_S or (total and done >= total):
            self._last_logged[phase] = seconds
            count = f" {done}/{total}" if total > 1 else ""
            self.log(f"{phase}{count}: {text}" if text else f"{phase}{count}", seconds=seconds)

    def set_busy(self, busy):
        self.form.parameters_group.setEnabled(not busy)
        self.form.metric_group.setEnabled(not busy)
        self.form.stop_button.setEnabled(busy)
        if busy:
            self.form.progress.setRange(0, 0)
            self.set_status("Meshing…")
            QtGui.QApplication.setOverrideCursor(QtCore.Qt.BusyCursor)
        else:
            QtGui.QApplication.restoreOverrideCursor()

    def set_status(self, text):
        self.form.status_label.setText(text)

    def log(self, text, color=None, seconds=None):
        if seconds is None and self.job is not None:
            seconds = self.job.elapsed
        escaped = _escape(text)
        stamp = f"{seconds:6.1f} s" if seconds is not None else "&nbsp;" * 8
        line = f'<span style="color:#1f5fa8">{stamp}</span>  '
        line += f'<span style="color:{color}">{escaped}</span>' if color else escaped
        self.form.log.appendHtml(line)

    # -- result ----------------------------------------------------------------------------
    def show_result(self):
        """Summary and histogram of the object's mesh, from the statistics store_mesh saved (the
        per-tet measures are computed only when asked to highlight)."""
        femmesh = self.obj.FemMesh
        self.quality = None
        if self.form.highlight_button.isChecked():
            self.form.highlight_button.setChecked(False)
        report = _saved_report(self.obj) if femmesh.VolumeCount else None
        self.form.quality_button.setEnabled(report is not None)
        worst = report.tets_under_15 if report is not None else 0
        self.form.highlight_button.setEnabled(worst > 0)
        self.form.highlight_button.setText(f"Highlight {worst} tets under 15°" if worst
                                           else "No tets under 15°")
        if report is None:
            self.form.summary_label.setText("No mesh yet: set the parameters and press Apply.")
            self.form.histogram_label.clear()
            return
        self.form.summary_label.setText(
            f"{femmesh.NodeCount} nodes, {femmesh.VolumeCount} tetrahedra ({self.obj.ElementOrder} "
            f"order). Dihedral angles {report.min_dihedral:.1f}° to {report.max_dihedral:.1f}°; "
            f"under 5/10/15°: {report.tets_under_5}/{report.tets_under_10}/{report.tets_under_15} "
            f"tets; radius ratio min {report.min_radius_ratio:.3f}, mean "
            f"{report.mean_radius_ratio:.3f}."
            + "".join(f" {label}: {value}." for label, value in mesh_object.metric_measures(self.obj)))
        self.form.histogram_label.setPixmap(histogram_pixmap(report.dihedral_histogram, width_px=340,
                                                             height_px=170))

    def toggle_highlight(self, on):
        view_object = self.obj.ViewObject
        if view_object is None:
            return
        if on:
            if self.quality is None:
                self.quality = mesh_quality.tet_quality(self.obj.FemMesh)
            if self.quality is None:
                return
            count = mesh_quality.highlight_worst(view_object, self.quality)
            self.log(f"{count} tetrahedra under 15° shown in red inside the see-through mesh.")
        else:
            mesh_quality.clear_highlight(view_object)

    def show_quality_report(self):
        from .quality_dialog import show_quality_report
        show_quality_report(self.obj)


def _saved_report(mesh_obj):
    """The QualityReport store_mesh saved in MeshStatistics; None if absent or unreadable."""
    try:
        return QualityReport(**json.loads(mesh_obj.MeshStatistics)["quality"])
    except (ValueError, KeyError, TypeError):
        return None


def _plain(value):
    """Property value as the widgets give it: lengths in mm, vectors as tuples, the rest as is."""
    if isinstance(value, FreeCAD.Units.Quantity):
        return value.getValueAs("mm").Value
    if isinstance(value, FreeCAD.Vector):
        return tuple(value)
    return value


def _millimetres(quantity_spin_box):
    return quantity_spin_box.property("value").getValueAs("mm").Value


def _literal(kind, value):
    """Python source of a property value for a doCommand line (lengths with their unit)."""
    if kind == "length":
        return repr(f"{value:.12g} mm")
    if kind == "vector":
        return f"App.Vector({', '.join(f'{component:.12g}' for component in value)})"
    if kind == "link":
        return f"App.ActiveDocument.{value.Name}" if value is not None else "None"
    return repr(value)


def _escape(text):
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def _emit_script_line(line):
    """Show the scripting equivalent of what the worker thread is doing.

    FreeCAD 1.0 records a line in the macro without running it (doCommandSkip); 0.20 lacks
    that, so the line goes to the report view there.
    """
    FreeCADGui.addModule("freecad_mesher")
    record = getattr(FreeCADGui, "doCommandSkip", None)
    if record is not None:
        record(line)
    else:
        FreeCAD.Console.PrintMessage(f"{line}  # run by the task panel in a worker thread\n")

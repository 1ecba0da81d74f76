"""One meshing run in a worker thread, polled from FreeCAD's main thread.

The main thread prepares the request (parameters and a copy of the shape); the worker runs it,
touching no document; the main thread drains the
progress events (a QTimer in the task panel), and calls store_mesh itself when the job is done.
Nothing here talks to Qt or to FreeCAD's console: both belong to the main thread.
"""
import queue
import threading
import time

from ..app import api
from ..core.errors import MeshingCancelledError


class MeshingJob:
    def __init__(self, mesh_obj):
        self.mesh_obj = mesh_obj
        self._request = api.prepare_mesh(mesh_obj)  # here, in the main thread
        self.result = None  # the VolumeMesh, once finished without error
        self.error = None  # the exception, once failed or cancelled
        self._events = queue.Queue()
        self._cancel = threading.Event()
        self._thread = threading.Thread(target=self._run, name="freecad_mesher job", daemon=True)
        self._started = None

    def start(self):
        self._started = time.monotonic()
        self._thread.start()
        return self

    def cancel(self):
        """Ask the worker to stop; the native runner kills the mesher at its next poll (50 ms)."""
        self._cancel.set()

    @property
    def cancelled(self):
        return self._cancel.is_set()

    @property
    def finished(self):
        return self._started is not None and not self._thread.is_alive()

    @property
    def elapsed(self):
        return 0.0 if self._started is None else time.monotonic() - self._started

    def events(self):
        """Progress events so far, oldest first: (seconds, phase, done, total, text)."""
        drained = []
        while True:
            try:
                drained.append(self._events.get_nowait())
            except queue.Empty:
                return drained

    def _progress(self, phase, done, total, text):
        self._events.put((self.elapsed, phase, done, total, text))

    def _run(self):
        try:
            result = self._request.run(progress=self._progress, should_cancel=self._cancel.is_set)
        except BaseException as error:  # noqa: B036  (handed to the main thread, which reports it)
            self.error = error
        else:
            if self._cancel.is_set():  # cancelled after the mesher had finished: drop the result
                self.error = MeshingCancelledError("meshing was cancelled; the previous mesh is kept")
            else:
                self.result = result

"""Which tets hold a vertex (or an edge), for local searches that move one node at a time."""
import numpy as np


class TetsHolding:
    """The indices of the tets holding an index of `table`, one row per tet: its 4 vertices, or
    the indices of its 6 edges. Built from one sort of the table."""

    def __init__(self, table):
        self._width = table.shape[1]
        self._order = np.argsort(table.ravel(), kind="stable")
        self._index_of_entry = table.ravel()[self._order]

    def __call__(self, index):
        begin, end = np.searchsorted(self._index_of_entry, (index, index + 1))
        return self._order[begin:end] // self._width

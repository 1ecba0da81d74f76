"""Which tets touch a vertex, for local searches that move one vertex at a time."""
import numpy as np


class TetsOfVertex:
    """The indices of the tets incident to a vertex, from one sort of the connectivity."""

    def __init__(self, tets):
        self._order = np.argsort(tets.ravel(), kind="stable")
        self._vertex_of_entry = tets.ravel()[self._order]

    def __call__(self, vertex):
        begin, end = np.searchsorted(self._vertex_of_entry, (vertex, vertex + 1))
        return self._order[begin:end] // 4

"""The dihedral-angle histogram as a PNG picture (matplotlib's Agg canvas, no pyplot state, so
FreeCAD's own plot windows are not disturbed)."""
import io

BIN_WIDTH_DEG = 5.0  # core.quality: 36 bins over [0, 180]
WARN_BELOW_DEG = 15.0


def histogram_png(counts, width_px=460, height_px=220, title="Dihedral angles"):
    """PNG bytes of a bar chart of `counts` (one per 5-degree bin from 0 to 180 degrees).

    Bins under 15 degrees are red; the count axis is logarithmic so that a handful of slivers
    next to thousands of good angles still shows.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    dpi = 100
    figure = Figure(figsize=(width_px / dpi, height_px / dpi), dpi=dpi)
    FigureCanvasAgg(figure)
    axes = figure.add_subplot(1, 1, 1)
    lefts = [BIN_WIDTH_DEG * i for i in range(len(counts))]
    colors = ["#d9534f" if left < WARN_BELOW_DEG else "#4a86c5" for left in lefts]
    axes.bar(lefts, counts, width=BIN_WIDTH_DEG, align="edge", color=colors, edgecolor="#1f3a5f",
             linewidth=0.4)
    if any(counts):
        axes.set_yscale("log")
        axes.set_ylim(0.7, max(counts) * 2.0)
    axes.set_xlim(0.0, BIN_WIDTH_DEG * len(counts))
    axes.set_xticks(range(0, 181, 30))
    axes.axvline(WARN_BELOW_DEG, color="#d9534f", linewidth=0.8, linestyle="--")
    axes.set_xlabel("dihedral angle (degrees)", fontsize=8)
    axes.set_ylabel("angles (log)", fontsize=8)
    axes.set_title(title, fontsize=9)
    axes.tick_params(labelsize=7)
    figure.tight_layout(pad=0.9)
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi)
    return buffer.getvalue()


def histogram_pixmap(counts, **options):
    from PySide import QtGui

    pixmap = QtGui.QPixmap()
    pixmap.loadFromData(histogram_png(counts, **options), "PNG")
    return pixmap

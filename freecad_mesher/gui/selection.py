"""What the user has selected, as the commands need it."""
import FreeCADGui


def single_selection():
    """The one selected object, or None when none or several are selected."""
    selection = FreeCADGui.Selection.getSelection()
    return selection[0] if len(selection) == 1 else None


def active_analysis(document):
    """The active FEM analysis when it belongs to `document`, else None."""
    try:
        import FemGui
        analysis = FemGui.getActiveAnalysis()
    except (ImportError, AttributeError):
        return None
    return analysis if analysis is not None and analysis.Document == document else None

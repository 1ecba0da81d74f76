"""GUI layer: commands, task panel, quality report, view provider. Imported by InitGui.Initialize()
and, for the FEM workbench's toolbar, by freecad_mesher.gui.register."""
from .commands import COMMANDS, register_commands  # noqa: F401

"""GUI layer: commands and the view provider. Imported by InitGui.Initialize() only."""
from .commands import COMMANDS, register_commands  # noqa: F401

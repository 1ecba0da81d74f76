#!/usr/bin/env bash
# README's first command: install and build everything, then mesh the bundled bracket and
# solve it with CalculiX (tools/main_job.py).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install.sh
freecadcmd tools/main_job.py 2>&1 | grep -v -E '^(FreeCAD [0-9]|\(c\) Juergen|FreeCAD is free|FreeCAD wouldn|  [# ]*#)'
exit "${PIPESTATUS[0]}"

#!/usr/bin/env bash
# README's second command (and CI's): install and build everything, then run the whole suite:
# the native CTest tests and the pytest suite on real FreeCAD, real CalculiX, the real build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install.sh --tests
ctest --test-dir native/build --output-on-failure
# pytest exits 5 when it collects nothing; that fails this script like any other failure.
/usr/bin/python3 -m pytest -p no:cacheprovider -ra tests "$@"

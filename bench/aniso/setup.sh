#!/usr/bin/env bash
# Idempotent install of what the anisotropic benchmark needs: mmgpy (MMG 5.8 and its mmg3d_O3)
# from PyPI in its own venv bench/aniso/.venv-mmg, because mmgpy 0.17 requires numpy >= 2.1 and
# bench/.venv keeps Debian's numpy 1.24 for FreeCAD; fcm-aniso built in native/build if missing.
# The benchmark itself runs on /usr/bin/python3 (numpy, scipy).
set -euo pipefail
BENCH="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
REPO="$(dirname "$BENCH")"
VENV="$BENCH/aniso/.venv-mmg"
if [ ! -x "$VENV/bin/python" ]; then
  /usr/bin/python3 -m venv "$VENV"
fi
if ! "$VENV/bin/python" -c 'import mmgpy' 2>/dev/null; then
  "$VENV/bin/pip" install --quiet --disable-pip-version-check "mmgpy==0.17.*"
fi
if [ ! -x "$REPO/native/build/aniso/fcm-aniso" ]; then
  cmake -S "$REPO/native" -B "$REPO/native/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$REPO/native/build" -j2 --target fcm-aniso
fi
echo "setup: $VENV ready (mmgpy), fcm-aniso built"

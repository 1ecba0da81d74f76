#!/usr/bin/env bash
# Idempotent install of what the benchmark needs (Debian 12, as root):
#   bench/.venv  (/usr/bin/python3 -m venv --system-site-packages, so FreeCAD's numpy and libs are seen)
#                with gmsh 4.15.x, netgen-mesher, tetgen, meshio (PyPI); matplotlib from Debian
#   bench/build/cgal_mesh3/cgal-mesh3   (CGAL Mesh_3 driver against Debian's libcgal-dev 5.5)
#   native/build/fcm-tet                (our mesher; built only if it is missing)
set -euo pipefail
BENCH="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
REPO="$(dirname "$BENCH")"

need_apt=()
dpkg -s python3-venv >/dev/null 2>&1 || need_apt+=(python3-venv)
dpkg -s python3-pip >/dev/null 2>&1 || need_apt+=(python3-pip)
dpkg -s python3-matplotlib >/dev/null 2>&1 || need_apt+=(python3-matplotlib)
dpkg -s freecad-python3 >/dev/null 2>&1 || need_apt+=(freecad-python3)
dpkg -s libcgal-dev >/dev/null 2>&1 || need_apt+=(libcgal-dev)
dpkg -s libopenmesh-dev >/dev/null 2>&1 || need_apt+=(libopenmesh-dev)
command -v cmake >/dev/null || need_apt+=(cmake)
command -v g++ >/dev/null || need_apt+=(g++)
if [ ${#need_apt[@]} -gt 0 ]; then
  echo "setup: apt-get install ${need_apt[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${need_apt[@]}"
fi

VENV="$BENCH/.venv"
if [ ! -x "$VENV/bin/python" ]; then
  /usr/bin/python3 -m venv --system-site-packages "$VENV"
fi
# numpy pinned to Debian's (FreeCAD 0.20 is built against it): pip keeps the system one.
NUMPY="$(/usr/bin/python3 -c 'import numpy; print(numpy.__version__)')"
if ! "$VENV/bin/python" - <<'PY' 2>/dev/null
import gmsh, netgen, tetgen, meshio, matplotlib
assert gmsh.__version__.startswith("4.15.")
PY
then
  "$VENV/bin/pip" install --quiet --disable-pip-version-check "gmsh==4.15.*" netgen-mesher tetgen meshio "numpy==$NUMPY"
fi

if [ ! -x "$BENCH/build/cgal_mesh3/cgal-mesh3" ] || [ "$BENCH/cgal_mesh3/main.cpp" -nt "$BENCH/build/cgal_mesh3/cgal-mesh3" ]; then
  cmake -S "$BENCH/cgal_mesh3" -B "$BENCH/build/cgal_mesh3" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$BENCH/build/cgal_mesh3" -j2
fi

if [ ! -x "$REPO/native/build/fcm-tet" ]; then
  cmake -S "$REPO/native" -B "$REPO/native/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$REPO/native/build" -j2 --target fcm-tet
fi
echo "setup: ok ($("$VENV/bin/python" -c 'import gmsh, netgen, tetgen; print("gmsh", gmsh.__version__, "netgen", netgen.__version__, "tetgen", tetgen.__version__)'))"

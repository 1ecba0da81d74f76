#!/usr/bin/env bash
# Installs what the add-on needs on Debian 12, builds native/ and links the add-on into
# FreeCAD's user Mod folder. Idempotent: packages already present are not fetched again and the
# CMake build is incremental. `--tests` also installs what the test suite needs.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  freecad-python3 calculix-ccx python3-numpy python3-scipy  # FreeCAD 0.20.2, CalculiX 2.20
  cmake make g++ libcgal-dev libgmp-dev libmpfr-dev        # the native mesher: CGAL 5.5
  libboost-dev libeigen3-dev libopenmesh-dev               # OpenMesh 9.0
)
if [[ "${1:-}" == "--tests" ]]; then
  packages+=(python3-pytest xvfb)
fi

missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if ((${#missing[@]})); then
  echo "installing Debian packages: ${missing[*]}"
  as_root=()
  [[ $(id -u) -eq 0 ]] || as_root=(sudo)
  "${as_root[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

cmake -S native -B native/build -DCMAKE_BUILD_TYPE=Release > native/build.log 2>&1 \
  || { cat native/build.log; exit 1; }
cmake --build native/build -j"$(nproc)" >> native/build.log 2>&1 || { tail -50 native/build.log; exit 1; }
echo "built native/build/fcm-tet ($(native/build/fcm-tet --version))"

# FreeCAD loads add-ons from its user Mod folder (0.20 and 1.0 on Linux: ~/.local/share/FreeCAD/Mod).
mod_folder="${HOME}/.local/share/FreeCAD/Mod"
mkdir -p "$mod_folder"
if [[ -L "$mod_folder/freecad_mesher" || ! -e "$mod_folder/freecad_mesher" ]]; then
  ln -sfn "$PWD" "$mod_folder/freecad_mesher"
  echo "linked the add-on into $mod_folder"
else
  echo "note: $mod_folder/freecad_mesher is a real folder (a copy?); left as it is"
fi

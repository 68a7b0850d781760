#!/usr/bin/env bash
# Installs what grainlab needs to build, test, plot and render, from Debian's
# packages. Idempotent: packages already present are left as they are.
#   ./install.sh                 everything, ParaView included (for scripts/paraview/render.py)
#   ./install.sh --no-paraview   without ParaView and xvfb
set -euo pipefail

with_paraview=1
case "${1:-}" in
  "") ;;
  --no-paraview) with_paraview=0 ;;
  *) echo "usage: ./install.sh [--no-paraview]" >&2; exit 2 ;;
esac

packages=(
  cmake g++ make pkg-config
  libeigen3-dev liblua5.4-dev lua5.4 libhdf5-dev hdf5-tools libvtk9-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-h5py python3-matplotlib python3-numpy
  parallel   # GNU parallel: the study driver runs its job list with it (examples/study.lua)
)
# ParaView for the render script; xvfb gives it a display on a headless machine.
[ "$with_paraview" -eq 0 ] || packages+=(paraview xvfb xauth)

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install.sh: all ${#packages[@]} packages present"
else
  echo "install.sh: installing ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
[ "$with_paraview" -eq 1 ] || exit 0

# pvpython is in python3-paraview, which Debian 12 declares in conflict with
# python3-vtk9 (both ship the `vtkmodules` Python package), and libvtk9-dev,
# which grainlab builds against, depends on python3-vtk9: installing
# python3-paraview would remove libvtk9-dev. So the package is unpacked, not
# installed, into its own folder; tools/pvpython runs it with its own
# `vtkmodules` first on the Python path.
pv_dir=/opt/grainlab/python3-paraview
version=$(dpkg-query -W -f='${Version}' paraview)
if [ "$(cat "$pv_dir/VERSION" 2>/dev/null)" = "$version" ]; then
  echo "install.sh: python3-paraview $version unpacked in $pv_dir"
  exit 0
fi
echo "install.sh: unpacking python3-paraview $version into $pv_dir"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
chmod 777 "$work"   # apt downloads as its own user _apt
(cd "$work" && apt-get download -qq "python3-paraview=$version")
$sudo rm -rf "$pv_dir"
$sudo mkdir -p "$pv_dir"
$sudo dpkg-deb -x "$work"/python3-paraview_*.deb "$pv_dir"
echo "$version" | $sudo tee "$pv_dir/VERSION" > /dev/null

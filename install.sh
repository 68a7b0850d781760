#!/usr/bin/env bash
# Installs what grainlab needs to build, test and plot, from Debian's packages.
# Idempotent: packages already present are left as they are.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libeigen3-dev liblua5.4-dev lua5.4 libhdf5-dev hdf5-tools libvtk9-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-h5py python3-matplotlib python3-numpy
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install.sh: all ${#packages[@]} packages present"
  exit 0
fi
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "install.sh: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"

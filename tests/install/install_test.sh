#!/usr/bin/env bash
# ctest: installs the build into a temporary prefix and runs an installed
# example from another folder with the installed executable, which must find
# its protocols relative to itself; a protocol folder of the user's own comes
# in through GRAINLAB_PATH.
#   install_test.sh BUILD_DIR WORK_DIR
set -euo pipefail
build=$1 work=$2
rm -rf "$work"
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" > "$work.install.log" 2>&1 || { cat "$work.install.log"; exit 1; }
exe=$prefix/bin/grainlab
share=$prefix/share/grainlab
for f in "$exe" "$share/scripts/grainlab/biaxial.lua" "$share/scripts/grainlab/render.lua" \
         "$share/scripts/paraview/render.py" "$share/scripts/plot_biaxial.py" "$share/tools/pvpython" \
         "$share/examples/settle.lua"; do
  [ -e "$f" ] || { echo "install_test: $f was not installed"; exit 1; }
done

# Away from the source and build trees: a folder of its own.
run=$work/elsewhere
mkdir -p "$run/my_protocols"
cd "$run"
"$exe" --version

# An installed example, run with the installed executable.
"$exe" "$share/examples/settle.lua" count=40 width=0.02 height=0.03 frames=3 out=settle > settle.log
grep -q "settled after" settle.log || { cat settle.log; exit 1; }
[ -f settle/settle.pvd ] && [ -f settle/history.h5 ] || { echo "install_test: no outputs"; exit 1; }
# The printed render command names the installed render script.
grep -q "$share/tools/pvpython $share/scripts/paraview/render.py" settle.log \
  || { echo "install_test: the render command does not name the installed scripts:"; cat settle.log; exit 1; }

# The installed protocols (require "grainlab.biaxial") and one of the user's own.
cat > my_protocols/mine.lua <<'LUA'
return {answer = 42}
LUA
cat > uses_both.lua <<'LUA'
local biaxial = require("grainlab.biaxial")
local mine = require("mine")
assert(type(biaxial.shear) == "function", "grainlab.biaxial not found")
assert(mine.answer == 42, "GRAINLAB_PATH module not found")
assert(grainlab.scripts_dir:find(os.getenv("SHARE"), 1, true) == 1,
       "grainlab.scripts_dir is " .. grainlab.scripts_dir .. ", not under the install prefix")
print("protocols: ok")
LUA
mkdir -p sub && mv uses_both.lua sub/   # so the script's own folder is not my_protocols
SHARE=$share GRAINLAB_PATH=$run/my_protocols "$exe" sub/uses_both.lua | grep -q "protocols: ok"
# Without GRAINLAB_PATH the user's module is not found, and the error says where it looked.
if SHARE=$share "$exe" sub/uses_both.lua > missing.log 2>&1; then
  echo "install_test: found 'mine' without GRAINLAB_PATH"; exit 1
fi
grep -q "module 'mine' not found" missing.log || { cat missing.log; exit 1; }

# A Debian package of the same files, with its library dependencies.
cd "$work"
cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/deb" > cpack.log 2>&1 || { cat cpack.log; exit 1; }
deb=$(ls "$work"/deb/grainlab_*.deb)
dpkg-deb -c "$deb" > contents.txt
for f in ./usr/bin/grainlab ./usr/share/grainlab/scripts/grainlab/biaxial.lua \
         ./usr/share/grainlab/scripts/paraview/render.py ./usr/share/grainlab/examples/settle.lua; do
  grep -q " $f\$" contents.txt || { echo "install_test: $f not in $deb"; cat contents.txt; exit 1; }
done
depends=$(dpkg-deb -f "$deb" Depends)
case "$depends" in
  *liblua5.4*hdf5*|*hdf5*liblua5.4*) ;;
  *) echo "install_test: $deb depends on '$depends', without Lua and HDF5"; exit 1 ;;
esac
echo "install_test: $(basename "$deb"), Depends: $depends"
echo "install_test: ok ($prefix)"

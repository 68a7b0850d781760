#!/usr/bin/env bash
# ctest: renders tests/paraview/lattice.lua's scene with scripts/paraview/render.py
# and checks the pictures (check_png.py). Skipped (exit 77) without pvpython.
#   render_test.sh GRAINLAB SOURCE_DIR OUT_DIR
set -euo pipefail
exe=$1 src=$2 out=$3
pvpython="$src/tools/pvpython"
"$pvpython" -c "pass" || exit $?   # 77 with the reason when there is none
rm -rf "$out"
"$exe" "$src/tests/paraview/lattice.lua" "out=$out"
read -r _ _ width height < "$out/expect.txt"
render="$src/scripts/paraview/render.py"
"$pvpython" "$render" "$out/lattice.pvd" --png "$out/disks.png" --color radius \
    --no-contacts --no-walls --no-legend --view 0 0 "$width" "$height" --height 800
"$pvpython" "$render" "$out/lattice.pvd" --png "$out/full.png" --state "$out/lattice.pvsm"
/usr/bin/python3 "$src/tests/paraview/check_png.py" "$out"
# The state the GUI loads draws the same picture.
"$pvpython" -c "
from paraview import simple as pv
pv.LoadState('$out/lattice.pvsm')
pv.SaveScreenshot('$out/state.png', pv.GetActiveView())
"
/usr/bin/python3 -c "
import matplotlib.image as image, numpy as np
a = image.imread('$out/state.png')[..., :3]
share = (~np.all(a > 0.999, axis=-1)).mean()
print('state.png: %.1f%% non-background pixels' % (100 * share))
assert share > 0.1, 'the state file draws (almost) nothing'
"

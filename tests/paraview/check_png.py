"""Checks the pictures render.py made of tests/paraview/lattice.lua's scene.

  check_png.py DIR   (DIR holds expect.txt, disks.png and full.png)

disks.png (disks only, coloured by radius, the box exactly filling the
image): the pixels not of the background must number the disks' area in
pixels, within half a pixel along every disk edge (a pixel on an edge may
go either way, and the renderer's rows may sit half a pixel off ours):
tolerance = 0.5 px x the total perimeter. A radius drawn 5% too large or a
diameter used as a radius misses by far more.
full.png (the default picture): disks, dark walls and red force chains are
all present.
"""
import sys

import matplotlib.image as image
import numpy as np


def foreground(png):
    rgb = image.imread(png)[..., :3]
    return rgb, ~np.all(rgb > 0.999, axis=-1)   # the background is white


def main(folder):
    area, perimeter, width, height = map(float, open(folder + "/expect.txt").read().split())
    rgb, disks = foreground(folder + "/disks.png")
    rows, columns = disks.shape
    per_metre = rows / height
    if abs(columns / width - per_metre) > 1.0:
        sys.exit("disks.png is %dx%d, not the aspect of the %gx%g m box" % (columns, rows, width, height))
    want = area * per_metre ** 2
    got = int(disks.sum())
    tolerance = 0.5 * perimeter * per_metre
    print("disks.png: %d disk pixels, the disks' area is %.0f pixels (difference %+.0f, %.2f%%; "
          "tolerance %.0f = half a pixel along %.4g m of edges)"
          % (got, want, got - want, 100 * (got - want) / want, tolerance, perimeter))
    if abs(got - want) > tolerance:
        sys.exit("disks.png: the disks do not cover their true area")

    rgb, anything = foreground(folder + "/full.png")
    red = (rgb[..., 0] > rgb[..., 1] + 0.25) & (rgb[..., 0] > rgb[..., 2] + 0.25)
    dark = np.all(rgb < 0.2, axis=-1)
    print("full.png: %d non-background pixels of %d, %d red (force chains), %d dark (walls, text)"
          % (anything.sum(), anything.size, red.sum(), dark.sum()))
    if anything.mean() < 0.1 or red.sum() < 100 or dark.sum() < 1000:
        sys.exit("full.png: disks, force chains or walls are missing")


if __name__ == "__main__":
    main(sys.argv[1])

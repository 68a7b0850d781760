"""Renders a grainlab VTK series (.pvd) with ParaView: disks as filled circles
of their true radius coloured by an array, the walls, force chains as tubes
whose radius and colour follow the normal force (clumps show as their member
disks). Run it with ParaView's Python, tools/pvpython (headless: under
xvfb-run):

  tools/pvpython scripts/paraview/render.py out/settle/settle.pvd
        the last frame -> out/settle/settle.png
  tools/pvpython scripts/paraview/render.py out/settle/settle.pvd --frame 0 --png first.png
  tools/pvpython scripts/paraview/render.py out/settle/settle.pvd --all out/settle/png
        every frame -> out/settle/png/settle_0000.png, ...
  tools/pvpython scripts/paraview/render.py out/settle/settle.pvd --state out/settle/settle.pvsm
        also a ParaView state for the GUI (File > Load State)

--color takes speed (the default: |velocity|) or any particle array (radius,
angular_velocity, angle, id, clump_id, the components' magnitude for vectors).
"""
import argparse
import math
import os
import sys

from paraview import simple as pv

BACKGROUND = [1.0, 1.0, 1.0]
WALL_COLOR = [0.1, 0.1, 0.1]


def parse_arguments(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("pvd", help="the series' collection file (e.g. out/settle/settle.pvd)")
    parser.add_argument("--frame", type=int, default=-1,
                        help="frame index, negative from the end (default -1: the last)")
    parser.add_argument("--png", help="image file (default: beside the .pvd, <name>.png)")
    parser.add_argument("--all", metavar="DIR", help="render every frame into DIR/<name>_NNNN.png")
    parser.add_argument("--state", metavar="FILE", help="also write a ParaView state (.pvsm) for the GUI")
    parser.add_argument("--color", default="speed", help="particle array for the disks' colour (default speed)")
    parser.add_argument("--height", type=int, default=1200, help="image height in pixels (default 1200)")
    parser.add_argument("--view", type=float, nargs=4, metavar=("XMIN", "YMIN", "XMAX", "YMAX"),
                        help="region shown, in metres (default: the walls' extent plus a margin)")
    parser.add_argument("--no-contacts", action="store_true", help="leave out the force chains")
    parser.add_argument("--no-walls", action="store_true", help="leave out the walls")
    parser.add_argument("--no-legend", action="store_true", help="leave out the colour legends")
    return parser.parse_args(argv)


def block(reader, name):
    """One named block of the series (polydata inside a one-block multiblock:
    MergeBlocks would turn it into an unstructured grid, which Tube refuses)."""
    return pv.ExtractBlock(Input=reader, Selectors=["/Root/" + name])


def bounds(source, time):
    source.UpdatePipeline(time)
    return source.GetDataInformation().GetBounds()


def array_range(source, association, name, times):
    """Range of an array over the given times (None when it has no values)."""
    low, high = math.inf, -math.inf
    for t in times:
        source.UpdatePipeline(t)
        arrays = source.PointData if association == "POINTS" else source.CellData
        if name not in arrays.keys() or source.GetDataInformation().GetNumberOfPoints() == 0:
            continue
        component = -1 if arrays[name].GetNumberOfComponents() > 1 else 0
        a, b = arrays[name].GetRange(component)
        low, high = min(low, a), max(high, b)
    return None if low > high else (low, high)


def color_array(particles, name, time):
    """(association, array, component or None) for --color; exits naming the choices."""
    if name == "speed":
        return "POINTS", "velocity", "Magnitude"
    particles.UpdatePipeline(time)
    arrays = particles.PointData
    if name not in arrays.keys():
        sys.exit("render.py: --color %s: no such particle array; choose speed or one of %s"
                 % (name, ", ".join(sorted(arrays.keys()))))
    return "POINTS", name, ("Magnitude" if arrays[name].GetNumberOfComponents() > 1 else None)


def frame_region(walls, particles, time, margin=0.04):
    source = walls if walls is not None else particles
    x0, x1, y0, y1, _, _ = bounds(source, time)
    pad = margin * max(x1 - x0, y1 - y0)
    return x0 - pad, y0 - pad, x1 + pad, y1 + pad


def place_camera(view, region, legend_room):
    """Parallel projection looking down -z, showing `region` (plus room on the
    right for the legends) at the image's aspect ratio."""
    x0, y0, x1, y1 = region
    x1 += legend_room
    width_px, height_px = view.ViewSize
    cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    view.CameraParallelProjection = 1
    view.CameraFocalPoint = [cx, cy, 0.0]
    view.CameraPosition = [cx, cy, 10.0 * max(x1 - x0, y1 - y0)]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    # ParallelScale is half the visible height.
    view.CameraParallelScale = 0.5 * max(y1 - y0, (x1 - x0) * height_px / width_px)


def legend(display, view, title, position):
    bar = pv.GetScalarBar(pv.GetColorTransferFunction(display.ColorArrayName[1]), view)
    bar.Title = title
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
    bar.WindowLocation = "Any Location"
    bar.Position = position
    bar.ScalarBarLength = 0.4
    bar.Visibility = 1


class Scene:
    """The pipeline: reader, blocks, displays. Built once, then stepped in time."""

    def __init__(self, args):
        self.args = args
        self.reader = pv.PVDReader(FileName=os.path.abspath(args.pvd))
        self.reader.UpdatePipelineInformation()
        self.times = [float(t) for t in self.reader.TimestepValues] or [0.0]
        self.view = pv.CreateView("RenderView")
        self.view.OrientationAxesVisibility = 0
        self.view.Background = BACKGROUND
        # 5.11 takes the background from the colour palette unless told otherwise.
        if hasattr(self.view, "UseColorPaletteForBackground"):
            self.view.UseColorPaletteForBackground = 0
        self.particles = block(self.reader, "particles")
        self.walls = None if args.no_walls else block(self.reader, "walls")
        self.contacts = None if args.no_contacts else block(self.reader, "contacts")

    def build(self, times):
        args, view = self.args, self.view
        last = times[-1]
        region = tuple(args.view) if args.view else frame_region(self.walls, self.particles, last)
        width = region[2] - region[0]
        height = region[3] - region[1]
        legend_room = 0.0 if args.no_legend else 0.45 * max(width, 0.5 * height)
        view.ViewSize = [int(round(args.height * (width + legend_room) / height)), args.height]

        # Disks: Point Gaussian sprites of the "Plain circle" shader are filled
        # circles of radius = the scale array when the scale function is off
        # and the Gaussian radius is 1 (a multiplier on the array).
        disks = pv.Show(self.particles, view)
        disks.SetRepresentationType("Point Gaussian")
        disks.ShaderPreset = "Plain circle"
        disks.ScaleByArray = 1
        disks.SetScaleArray = ["POINTS", "radius"]
        disks.UseScaleFunction = 0
        disks.GaussianRadius = 1.0
        association, name, component = color_array(self.particles, args.color, last)
        pv.ColorBy(disks, (association, name, component) if component else (association, name))
        lut = pv.GetColorTransferFunction(name)
        lut.ApplyPreset("Viridis (matplotlib)", True)
        # The variation over the frames rendered, so colours compare across a series.
        values = array_range(self.particles, association, name, times)
        title = "speed [m/s]" if args.color == "speed" else args.color
        if values:
            low, high = values[0], values[1] if values[1] > values[0] else values[0] + 1e-30
            lut.RescaleTransferFunction(low, high)
            # Speeds in a settling bed span many decades (rattlers against the
            # resting bulk): a linear scale would show one colour.
            if low > 0 and high > 1e3 * low:
                lut.MapControlPointsToLogSpace()
                lut.UseLogScale = 1
                title += " (log scale)"
        if not args.no_legend:
            legend(disks, view, title, [0.74, 0.55])

        mean_radius = self.mean_radius(last)
        if self.walls is not None:
            walls = pv.Show(pv.Tube(Input=self.walls, Radius=0.3 * mean_radius, NumberofSides=12), view)
            walls.ColorArrayName = ["POINTS", ""]
            walls.AmbientColor = walls.DiffuseColor = WALL_COLOR

        if self.contacts is not None:
            # Tube radius proportional to the normal force: the largest force
            # over the frames rendered gets 0.6 mean radius. The tubes straddle
            # z = 0, so their upper half lies in front of the disks.
            forces = array_range(self.contacts, "POINTS", "normal_force", times)
            fmax = forces[1] if forces and forces[1] > 0 else 1.0
            # By Absolute Scalar takes the array as the radius itself.
            radius = pv.Calculator(Input=self.contacts, AttributeType="Point Data",
                                   ResultArrayName="tube_radius",
                                   Function="normal_force*%.17g" % (0.6 * mean_radius / fmax))
            tube = pv.Tube(Input=radius, Scalars=["POINTS", "tube_radius"],
                           VaryRadius="By Absolute Scalar", NumberofSides=8)
            chains = pv.Show(tube, view)
            # Rescaled below; ColorBy's own rescale would warn on an empty frame.
            chains.ColorArrayName = ["POINTS", "normal_force"]
            chains.LookupTable = pv.GetColorTransferFunction("normal_force")
            force_lut = pv.GetColorTransferFunction("normal_force")
            force_lut.ApplyPreset("Reds", True)
            force_lut.InvertTransferFunction()  # the preset runs dark to light
            force_lut.RescaleTransferFunction(0.0, fmax)
            if not args.no_legend:
                legend(chains, view, "normal force [N]", [0.74, 0.05])
        place_camera(view, region, legend_room)

    def mean_radius(self, time):
        values = array_range(self.particles, "POINTS", "radius", [time])
        return 0.5 * (values[0] + values[1]) if values else 1.0

    def render(self, time, png):
        self.view.ViewTime = time
        # The animation's time too, so that a state saved afterwards opens at this frame
        # (otherwise the GUI and LoadState show the first one).
        pv.GetAnimationScene().AnimationTime = time
        pv._DisableFirstRenderCameraReset()  # else the first Render() undoes place_camera
        pv.Render(self.view)
        pv.SaveScreenshot(png, self.view, ImageResolution=list(self.view.ViewSize),
                          OverrideColorPalette="WhiteBackground", TransparentBackground=0)


def main(argv):
    args = parse_arguments(argv)
    if not os.path.isfile(args.pvd):
        sys.exit("render.py: no such file: %s" % args.pvd)
    scene = Scene(args)
    stem = os.path.splitext(os.path.basename(args.pvd))[0]
    if args.all:
        os.makedirs(args.all, exist_ok=True)
        scene.build(scene.times)
        for k, t in enumerate(scene.times):
            scene.render(t, os.path.join(args.all, "%s_%04d.png" % (stem, k)))
        print("render.py: %d frames -> %s/%s_NNNN.png" % (len(scene.times), args.all, stem))
    else:
        count = len(scene.times)
        if not -count <= args.frame < count:
            sys.exit("render.py: --frame %d: the series has %d frames (0..%d, or -1 for the last)"
                     % (args.frame, count, count - 1))
        time = scene.times[args.frame]
        scene.build([time])
        png = args.png or os.path.join(os.path.dirname(args.pvd), stem + ".png")
        scene.render(time, png)
        print("render.py: frame %d of %d (t = %.6g s) -> %s" % (args.frame % count, count, time, png))
    if args.state:
        pv.SaveState(os.path.abspath(args.state))
        print("render.py: ParaView state -> %s (GUI: File > Load State)" % args.state)


if __name__ == "__main__":
    main(sys.argv[1:])

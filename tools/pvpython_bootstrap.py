"""Run by tools/pvpython in front of the user's script when pvpython is the
copy unpacked outside /usr (install.sh says why): pvpython puts the system's
dist-packages, where python3-vtk9's `vtkmodules` lives, on sys.path before
PYTHONPATH, and ParaView crashes on VTK's modules. This moves the unpacked
folder back in front, then runs what pvpython would have run."""
import code
import os
import runpy
import sys

site = os.environ["GRAINLAB_PARAVIEW_SITE"]
if site in sys.path:
    sys.path.remove(site)
sys.path.insert(0, site)

args = sys.argv[1:]
if not args:
    code.interact(banner="pvpython (tools/pvpython)", local={"__name__": "__main__"})
elif args[0] == "-c":
    sys.argv = ["-c"] + args[2:]
    exec(compile(args[1], "<string>", "exec"), {"__name__": "__main__"})
else:
    sys.argv = args
    sys.path.insert(0, os.path.dirname(os.path.abspath(args[0])))
    runpy.run_path(args[0], run_name="__main__")

"""A CT drawn with local ambient occlusion by ParaView, on one process or across MPI ranks.

  mpiexec -np N pvbatch --mpi lao_render.py INPUT OUTPUT.png [--preset P] [options]
  pvbatch lao_render.py INPUT OUTPUT.png ...                  (one process)

INPUT is an image ParaView reads in pieces: a NRRD (.nrrd/.nhdr), MetaImage (.mha/.mhd) or VTK image (.vti)
with one point array in HU. DICOM: convert it first with `lao convert <folder> -o ct.nrrd` (series choice,
HU rescale and the LPS frame are the project's). Each rank reads its piece and a halo of R around it, LAO
Light lights the piece, the representation "LAO Volume" draws it, and ParaView's IceT composites the pieces.

The plugin: --plugin PATH, else $LAO_PARAVIEW_PLUGIN, else one already loaded (PV_PLUGIN_PATH), else the
build tree's build-paraview/lib/paraview-plugins/LAOParaView/LAOParaView.so. Bad input gets one line on
stderr and exit status 2; OUTPUT is written whole or not at all.
"""
import argparse
import os
import sys

from paraview import servermanager
from paraview import simple

VIEWS = {  # LPS: the direction from the volume's centre to the camera, and the view-up
    "anterior": ((0, -1, 0), (0, 0, 1)),
    "posterior": ((0, 1, 0), (0, 0, 1)),
    "left": ((1, 0, 0), (0, 0, 1)),
    "right": ((-1, 0, 0), (0, 0, 1)),
    "superior": ((0, 0, 1), (0, -1, 0)),
    "inferior": ((0, 0, -1), (0, -1, 0)),
}
READABLE = (".nrrd", ".nhdr", ".mha", ".mhd", ".vti")


def fail(message):
    sys.stderr.write("lao_render.py: %s\n" % message)
    sys.exit(2)


def arguments(argv):
    p = argparse.ArgumentParser(prog="lao_render.py", description=__doc__.split("\n")[0])
    p.add_argument("input", help="CT image (.nrrd, .nhdr, .mha, .mhd, .vti) in HU")
    p.add_argument("output", help="PNG to write")
    p.add_argument("--preset", default="ct-bone",
                   help="main TF: ct-bone, ct-soft-tissue, ct-lung, ct-vessels, a 3D Slicer preset name or "
                        "a .json/.vp file (default ct-bone)")
    p.add_argument("--plugin", help="LAOParaView.so")
    p.add_argument("--size", default="512x512", help="image size WxH (default 512x512)")
    p.add_argument("--view", choices=sorted(VIEWS), default="anterior")
    p.add_argument("--elevation", type=float, default=20.0, help="degrees above the view (default 20)")
    p.add_argument("--radius", type=float, help="LAO radius R in mm (default: LAO Light's)")
    p.add_argument("--clip", nargs=6, type=float, action="append", metavar=("OX", "OY", "OZ", "NX", "NY", "NZ"),
                   help="keep dot(p - o, n) >= 0 (LPS mm); repeatable")
    p.add_argument("--clip-mode", choices=("cropped", "context"), default="cropped")
    p.add_argument("--set", action="append", default=[], metavar="PROPERTY=VALUE",
                   help="any LAO Light property (e.g. EmissionEnabled=1, RayFamily=1); repeatable")
    p.add_argument("--exposure", type=float, default=2.0, help="LAO Exposure (default 2)")
    p.add_argument("--no-lao", action="store_true", help="the same drawing with the light forced to 1")
    p.add_argument("--expect-ranks", type=int, help="check: the run has this many ranks, each lit a piece")
    a = p.parse_args(argv)
    try:
        a.width, a.height = (int(v) for v in a.size.lower().split("x"))
        assert a.width > 0 and a.height > 0
    except (ValueError, AssertionError):
        fail("--size '%s': expected WxH, two positive integers" % a.size)
    if not os.path.isfile(a.input):
        fail("%s: no such file" % a.input)
    if not a.input.lower().endswith(READABLE):
        fail("%s: expected one of %s (DICOM: `lao convert <folder> -o ct.nrrd` first)"
             % (a.input, ", ".join(READABLE)))
    if not os.path.isdir(os.path.dirname(os.path.abspath(a.output))):
        fail("%s: its folder does not exist" % a.output)
    if os.path.abspath(a.output) == os.path.abspath(a.input):
        fail("%s: the output would overwrite the input" % a.output)
    return a


def load_plugin(path):
    if not path:
        path = os.environ.get("LAO_PARAVIEW_PLUGIN")
    if not path and hasattr(simple, "LAOLight"):
        return  # loaded from PV_PLUGIN_PATH
    if not path:
        here = os.path.dirname(os.path.abspath(__file__))
        path = os.path.join(here, "..", "..", "build-paraview", "lib", "paraview-plugins", "LAOParaView",
                            "LAOParaView.so")
    if not os.path.isfile(path):
        fail("%s: no LAO ParaView plugin there (build it with scripts/test-paraview, or give --plugin)" % path)
    simple.LoadPlugin(path, ns=vars(simple))
    if not hasattr(simple, "LAOLight"):
        fail("%s: loaded, but it defines no LAO Light filter" % path)


def lao_light(reader, a):
    light = simple.LAOLight(Input=reader)
    light.Preset = a.preset
    if a.radius is not None:
        light.Radius = a.radius
    if a.clip:
        if any(c[3:] == [0.0, 0.0, 0.0] for c in a.clip):
            fail("--clip: a plane's normal (NX NY NZ) is zero; expected a direction")
        # 3D Slicer's counted form, as the MRML attribute: the number of values, then the values.
        light.ClipPlanes = " ".join(str(v) for v in [6 * len(a.clip)] + [x for c in a.clip for x in c])
    light.ClipMode = a.clip_mode
    for assignment in a.set:
        name, sep, value = assignment.partition("=")
        if not sep or light.GetProperty(name) is None:
            fail("--set '%s': expected PROPERTY=VALUE with a property of LAO Light" % assignment)
        try:
            value = float(value) if "." in value or "e" in value.lower() else int(value)
        except ValueError:
            pass  # text: a TF or an enumeration entry
        light.SetPropertyWithName(name, value)
    return light


def place_camera(view, bounds, a):
    centre = [(bounds[2 * i] + bounds[2 * i + 1]) / 2.0 for i in range(3)]
    toward, up = VIEWS[a.view]
    from math import cos, radians, sin
    e = radians(a.elevation)
    # Tilted about the axis toward x up: the camera rises toward `up` by the elevation.
    d = [cos(e) * t + sin(e) * u for t, u in zip(toward, up)]
    view_up = [-sin(e) * t + cos(e) * u for t, u in zip(toward, up)]
    view.CameraFocalPoint = centre
    view.CameraPosition = [c + 1000.0 * x for c, x in zip(centre, d)]
    view.CameraViewUp = view_up
    view.CameraParallelProjection = 1
    view.ResetCamera(bounds)


def check_ranks(light, expected):
    ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
    light.UpdatePropertyInformation()  # what the first rank lit (LAO Light's information properties)
    own, halo = (light.GetProperty(p).GetElement(0) for p in ("OwnVoxels", "HaloVoxels"))
    e = light.GetDataInformation().GetExtent()  # the whole extent (pieces share their boundary points)
    total = (e[1] - e[0] + 1) * (e[3] - e[2] + 1) * (e[5] - e[4] + 1)
    print("lao_render.py: %d rank(s); rank 0 lit %d of %d voxels, halo %d" % (ranks, own, total, halo))
    if ranks != expected:
        fail("expected %d ranks, ran on %d (mpiexec -np %d pvbatch --mpi ...)" % (expected, ranks, expected))
    if expected > 1 and not 0 < own < total:
        fail("rank 0 lit %d of %d voxels: the volume was not split into pieces" % (own, total))


class Errors:
    """Counts the VTK errors this process reports (a setting LAO Light refused, a reader's failure)."""

    def __init__(self):
        from vtkmodules.vtkCommonCore import vtkCommand, vtkOutputWindow
        self.count = 0
        vtkOutputWindow.GetInstance().AddObserver(vtkCommand.ErrorEvent, self.seen)

    def seen(self, caller, event):
        self.count += 1


def check_parallel_rendering(view):
    """Several ranks draw only if ParaView's OpenGL check passed on every one of them. When it failed on one
    (a display it could not open), ParaView 5.11 still starts ordered compositing on rank 0 alone and waits
    for the others forever (measured: a hang in its first frame); a clear line instead."""
    ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
    if ranks > 1 and not view.GetClientSideObject().GetRemoteRenderingAvailable():
        fail("ParaView's OpenGL check failed on some of the %d ranks, so they cannot draw their pieces "
             "(each rank needs an X display or an offscreen OpenGL)" % ranks)


def main(argv):
    a = arguments(argv)
    errors = Errors()
    load_plugin(a.plugin)
    reader = simple.OpenDataFile(a.input)
    if reader is None:
        fail("%s: ParaView has no reader for it" % a.input)
    light = lao_light(reader, a)
    light.UpdatePipeline()
    if errors.count:
        fail("%s: LAO Light or the reader reported an error (the lines above say which)" % a.input)
    if light.PointData.GetArray("LAOLight") is None:
        fail("%s: LAO Light gave no light (the messages above say why)" % a.input)
    if a.expect_ranks is not None:
        check_ranks(light, a.expect_ranks)

    view = simple.CreateRenderView()
    check_parallel_rendering(view)
    view.ViewSize = [a.width, a.height]
    view.OrientationAxesVisibility = 0
    if view.GetProperty("UseColorPaletteForBackground") is not None:
        view.UseColorPaletteForBackground = 0
    view.Background = [0.0, 0.0, 0.0]
    display = simple.Show(light, view)
    display.SetRepresentationType("LAO Volume")  # its CT and main TF are LAO Light's
    display.LAOLighting = 0 if a.no_lao else 1
    display.LAOExposure = a.exposure
    place_camera(view, light.GetDataInformation().GetBounds(), a)
    simple.Render(view)

    # Whole or not at all: written beside OUTPUT, then renamed over it.
    root, ext = os.path.splitext(os.path.abspath(a.output))
    partial = "%s.partial-%d%s" % (root, os.getpid(), ext or ".png")
    try:
        simple.SaveScreenshot(partial, view, ImageResolution=[a.width, a.height])
        os.replace(partial, a.output)
    finally:
        if os.path.exists(partial):
            os.remove(partial)
    print("lao_render.py: wrote %s (%dx%d, %s, %s)" % (a.output, a.width, a.height, a.preset,
                                                        "light 1" if a.no_lao else "LAO"))


if __name__ == "__main__":
    main(sys.argv[1:])

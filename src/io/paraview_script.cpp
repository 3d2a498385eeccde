#include "io/paraview_script.hpp"

#include <fmt/format.h>

#include "io/atomic_file.hpp"

namespace gransph {

namespace fs = std::filesystem;

namespace {

// What the script does, the same for every run; the run's own numbers are in the header above it.
constexpr const char* body = R"py(
# Where the run's files are: beside this script (pvpython and the GUI's Run Script set __file__;
# pasted into a Python shell, the current folder).
HERE = os.path.dirname(os.path.abspath(__file__)) if "__file__" in globals() else os.getcwd()


def screenshot_file():
    """The PNG asked for by --screenshot FILE (or GRANSPH_PARAVIEW_SCREENSHOT), else None."""
    args = list(getattr(sys, "argv", []))[1:]
    for i, a in enumerate(args):
        if a == "--screenshot" and i + 1 < len(args):
            return args[i + 1]
        if a.startswith("--screenshot="):
            return a.split("=", 1)[1]
    return os.environ.get("GRANSPH_PARAVIEW_SCREENSHOT") or None


def time_steps(reader):
    t = reader.TimestepValues  # a number when the run has one frame
    return (list(t) if hasattr(t, "__len__") else [t]) or [0.0]


def show_discs(source, view):
    """Particles as flat discs (Point Gaussian, opaque) of radius = half the spacing: neighbours touch."""
    d = Show(source, view)
    d.SetRepresentationType("Point Gaussian")
    d.GaussianRadius = SPACING / 2
    d.ShaderPreset = "Plain circle" if DIMENSION == 2 else "Sphere"
    return d


def kind_is(source, kind, name):
    """The particles of one kind: 0 material, 1 boundary (the walls' and the bed's dummy particles)."""
    t = Threshold(registrationName=name, Input=source)
    t.Scalars = ["POINTS", "kind"]
    t.LowerThreshold = t.UpperThreshold = kind
    return t


pvd = os.path.join(HERE, NAME + ".pvd")
if not os.path.exists(pvd):
    raise RuntimeError(pvd + ": not found (has the run written its first frame?)")
particles = PVDReader(registrationName=NAME + ".pvd", FileName=pvd)
times = time_steps(particles)
# A run on several MPI ranks writes each frame as a .pvtu of pieces. Debian's ParaView 5.11 crashes
# (SIGSEGV in vtkExtractCells) thresholding that reader's output once the animation has its times;
# the grid made anew by Clean to Grid (no two particles share a position: nothing is merged) is fine.
with open(pvd) as f:
    pieces = ".pvtu" in f.read()
frames = CleantoGrid(registrationName="frames", Input=particles) if pieces else particles
material = kind_is(frames, 0, "material")
boundary = kind_is(frames, 1, "boundary")

LoadPalette("WhiteBackground")  # white background, black text (for the whole session in the GUI)
view = GetActiveViewOrCreate("RenderView")
scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()

# Material coloured by plastic strain, log scale (viridis, as `gransph render --log`): from the
# largest value / 1000 to the largest value, found in the last frame (plastic strain only grows).
# Below the range, and at 0 where the material is still elastic, the lowest colour.
discs = show_discs(material, view)
ColorBy(discs, ("POINTS", "plastic_strain"))
material.UpdatePipeline(times[-1])
top = material.PointData["plastic_strain"].GetRange()[1]
top = top if top > 0 else 1.0
lut = GetColorTransferFunction("plastic_strain")
lut.ApplyPreset("Viridis (matplotlib)", True)
lut.AutomaticRescaleRangeMode = "Never"
lut.RescaleTransferFunction(top / 1000, top)
lut.MapControlPointsToLogSpace()
lut.UseLogScale = 1
discs.SetScalarBarVisibility(view, True)
bar = GetScalarBar(lut, view)
bar.Title = "plastic strain"
bar.ComponentTitle = ""
bar.WindowLocation = "Upper Right Corner"
bar.RangeLabelFormat = "%.2g"

walls = show_discs(boundary, view)
walls.ColorArrayName = ["POINTS", ""]
walls.AmbientColor = walls.DiffuseColor = [0.6, 0.6, 0.6]
if DIMENSION == 3:
    walls.Opacity = 0.15  # see the material through the side walls

# The slip surfaces (written at the end of the run): the plastic-strain iso-line red, the dead
# zone's boundary black; lifted one spacing towards the camera so that the discs do not hide them.
# 3D: surfaces inside the mass, so the material is made see-through, the dead zone grey and
# see-through too.
slip_pvd = os.path.join(HERE, NAME + "_slip.pvd")
if os.path.exists(slip_pvd):
    slip = PVDReader(registrationName=NAME + "_slip.pvd", FileName=slip_pvd)
    lifted = Transform(registrationName="slip lifted", Input=slip)
    lifted.Transform.Translate = [0.0, 0.0, SPACING if DIMENSION == 2 else 0.0]
    for kind, colour, name in ((0, [0.85, 0.1, 0.1], "iso-line"), (1, [0.0, 0.0, 0.0], "dead zone")):
        line = Threshold(registrationName=name, Input=lifted)
        line.Scalars = ["CELLS", "kind"]
        line.LowerThreshold = line.UpperThreshold = kind
        d = Show(line, view)
        d.ColorArrayName = ["CELLS", ""]
        d.AmbientColor = d.DiffuseColor = colour
        d.LineWidth = 3
        if DIMENSION == 3 and kind == 1:
            d.AmbientColor = d.DiffuseColor = [0.5, 0.5, 0.5]
            d.Opacity = 0.25
    if DIMENSION == 3:
        discs.Opacity = 0.1

clock = AnnotateTimeFilter(registrationName="time", Input=particles)
clock.Format = NAME + "   t = {time:.3f} s"
label = Show(clock, view)
label.WindowLocation = "Upper Left Corner"
label.FontSize = 24

# The camera: 2D looks down -z with a parallel projection, framing everything at the last time;
# 3D an oblique view from downslope and above.
png = screenshot_file()
if png:
    view.ViewSize = [1280, 720]
scene.AnimationTime = times[-1]
view.OrientationAxesVisibility = 0 if DIMENSION == 2 else 1
view.CameraParallelProjection = 1
if DIMENSION == 2:
    view.InteractionMode = "2D"
    x0, x1, y0, y1 = particles.GetDataInformation().GetBounds()[:4]
    width, height = view.ViewSize
    view.CameraFocalPoint = [(x0 + x1) / 2, (y0 + y1) / 2, 0]
    view.CameraPosition = [(x0 + x1) / 2, (y0 + y1) / 2, 1]
    view.CameraViewUp = [0, 1, 0]
    view.CameraParallelScale = 0.55 * max(y1 - y0, (x1 - x0) * height / width)
else:
    view.CameraPosition, view.CameraFocalPoint, view.CameraViewUp = [1, 0.7, 1.2], [0, 0, 0], [0, 1, 0]
    view.ResetCamera(False)
Render(view)

if png:
    SaveScreenshot(png, view, ImageResolution=[1280, 720])
    print("saved " + png)
elif not paraview.fromGUI:
    Interact(view)  # pvpython: a window (needs a display; else use --screenshot); q closes it
)py";

}  // namespace

fs::path paraview_script_path(const fs::path& dir, const std::string& case_name) {
  return dir / (case_name + "_paraview.py");
}

std::string paraview_script(const Case& c) {
  const std::string script = c.name + "_paraview.py";
  return fmt::format(
             R"py(# ParaView script for the gransph run "{0}", written by `gransph run` when the run started.
#   pvpython {1}                     a window (needs a display)
#   pvpython {1} --screenshot a.png  renders off-screen, saves a.png, exits
#   ParaView: Tools > Python Shell > Run Script: the same pipeline in the GUI
# (GRANSPH_PARAVIEW_SCREENSHOT=a.png does what --screenshot does.) Edit it as you like: a restart
# keeps it, a new run into this folder (--overwrite) writes it again.
import os
import sys

import paraview
from paraview.simple import *

NAME = "{0}"  # the case: NAME.pvd, frames/NAME_NNNNNN.vtu, NAME_slip.pvd
SPACING = {2}  # numerics.particle_spacing [m]: the discs' radius is half of it
DIMENSION = {3}  # case.dimension: 2 (the plane z = 0) or 3
)py",
             c.name, script, c.particle_spacing, c.dimension) +
         body;
}

void write_paraview_script(const Case& c, const fs::path& dir) {
  write_file_atomically(paraview_script_path(dir, c.name), paraview_script(c));
}

}  // namespace gransph

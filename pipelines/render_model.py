"""Fig. 1: the 3D DEM model, rendered with ParaView from a checkpoint's XDMF sidecar: the
driving block (top), the granular gouge layer (centre) and the substrate block (bottom) in
three colours, spheres at their radii, the periodic cell outlined and the axes labelled.

    tests/paraview/headless.sh pvpython --force-offscreen-rendering pipelines/render_model.py \
        STATE.xdmf --png fig1.png

`make fig1` runs it on the prepared quick state and makes the PDF from the PNG
(pipelines/png_to_pdf.py). Debian's ParaView renders through X only, so headless.sh gives it a
private Xvfb.
"""
import argparse
import os
import re
import sys

import h5py
import numpy as np
from paraview import simple as pv

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from atomic_outputs import Outputs  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
parser.add_argument("state", help="sidecar of a checkpoint (X.xdmf beside X.h5)")
parser.add_argument("--png", required=True, help="output picture")
parser.add_argument("--size", default="1700x1500", help="picture size in pixels, WIDTHxHEIGHT")
args = parser.parse_args()

# The three parts of the model and the group-name prefixes that make them up. The scene builder
# splits each block into a kinematic boundary row and the bonded rest (substrate_base +
# substrate, driver + driver_top): the paper's figure shows blocks, not rows, so they are joined.
PARTS = [  # (legend text, group-name prefix, colour)
    ("substrate block", "substrate", (0.27, 0.45, 0.72)),
    ("gouge layer", "gouge", (0.89, 0.66, 0.25)),
    ("driving block", "driver", (0.70, 0.24, 0.24)),
]
BLACK = [0.0, 0.0, 0.0]


def fail(message):
    print(f"render_model.py: {message}", file=sys.stderr)
    sys.exit(1)


def h5_beside(xdmf):
    """The HDF5 file the sidecar points at (the part before ':' in its HDF DataItems)."""
    files = set(re.findall(r'Format="HDF">([^:<]+):', open(xdmf).read()))
    if len(files) != 1:
        fail(f"{xdmf}: expected references to one HDF5 file, found {sorted(files)}")
    return os.path.join(os.path.dirname(xdmf), files.pop())


def read_layout(h5):
    """What the picture needs beyond the sidecar: group names, the box, the particles' extent."""
    with h5py.File(h5, "r") as f:
        p = f["particles/all"]
        if "group" not in p:
            fail(f"{h5}: no particles/all/group, so no parts to colour")
        names = [n.decode() if isinstance(n, bytes) else str(n) for n in p["group"].attrs["names"]]
        group = p["group"][()]
        x = p["position/value"][-1] if isinstance(p["position"], h5py.Group) else p["position"][()]
        radius = p["radius"][()]
        # The tools write the box as a time-dependent element holding the edge matrix
        # diag(L_x, L_y, L_z) (docs/checkpoint-format.md); older files hold the edge vector.
        edges = p["box/edges"]
        edges = edges["value"][-1] if isinstance(edges, h5py.Group) else edges[()]
        edges = np.diagonal(edges) if np.ndim(edges) == 2 else edges
        boundary = [b.decode() if isinstance(b, bytes) else str(b) for b in p["box"].attrs["boundary"]]
    part_of_group = []
    for name in names:
        match = [k for k, (_, prefix, _) in enumerate(PARTS) if name.startswith(prefix)]
        if len(match) != 1:
            fail(f"{h5}: group '{name}' belongs to none of the parts {[p[1] for p in PARTS]}")
        part_of_group.append(match[0])
    counts = np.bincount(np.asarray(part_of_group)[group], minlength=len(PARTS))
    low, high = (x - radius[:, None]).min(axis=0), (x + radius[:, None]).max(axis=0)
    return names, part_of_group, counts, edges, boundary, low, high, radius.max()


def ticks(lo, hi, avoid=None):
    """Every second whole number in [lo, hi] (the default's 0.5 steps crowd the labels); with
    `avoid`, the even or the odd ones, whichever keep farther from it."""
    choices = [np.arange(np.ceil((lo - odd) / 2) * 2 + odd, hi + 1e-9, 2.0) for odd in (0, 1)]
    if avoid is not None:
        choices.sort(key=lambda t: -np.min(np.abs(t - avoid)) if len(t) else 0.0)
    return [float(t) for t in choices[0]]


state = os.path.abspath(args.state)
h5 = h5_beside(state)
names, part_of_group, counts, edges, boundary, low, high, radius_max = read_layout(h5)
width, height = (int(v) for v in args.size.split("x"))
print(f"ParaView {pv.GetParaViewVersion()}: {state}")
for (label, _, _), n in zip(PARTS, counts):
    print(f"  {label}: {n} spheres (groups {[g for g, k in zip(names, part_of_group) if PARTS[k][0] == label]})")

# The periodic cell. X and Z are periodic with edges L_x, L_z; Y has no periodicity: its box edge
# is only the room the centres may occupy (the layer sits in its lower half), so the cell is drawn
# over the height the spheres fill, which is the layer stack itself.
if boundary[0] != "periodic" or boundary[2] != "periodic" or boundary[1] != "none":
    fail(f"expected a box periodic in x and z and open in y, found {boundary}")
cell_low = np.array([0.0, low[1], 0.0])
cell_high = np.array([edges[0], high[1], edges[2]])
cell_size = cell_high - cell_low

reader = pv.Xdmf3ReaderS(FileName=state)
# One integer per sphere naming its part; the lookup from group index to part is a sum of
# indicator terms because the Python calculator evaluates one array expression.
part = pv.PythonCalculator(Input=reader, ArrayName="part", ArrayAssociation="Point Data")
part.Expression = " + ".join(f"{k} * (group == {g})" for g, k in enumerate(part_of_group) if k) or "0 * group"

glyph = pv.Glyph(Input=part, GlyphType="Sphere")
glyph.OrientationArray = ["POINTS", "No orientation array"]
glyph.ScaleArray = ["POINTS", "radius"]
glyph.ScaleFactor = 2.0  # ParaView's glyph sphere has radius 0.5: scaling by 2 r gives radius r
glyph.GlyphMode = "All Points"  # the default masks points down to a sample
glyph.GlyphType.ThetaResolution = 24
glyph.GlyphType.PhiResolution = 16

view = pv.CreateView("RenderView")
view.ViewSize = [width, height]
view.UseColorPaletteForBackground = 0
view.Background = [1.0, 1.0, 1.0]
view.OrientationAxesVisibility = 0  # the labelled axes grid below says it with units

spheres = pv.Show(glyph, view)
pv.ColorBy(spheres, ("POINTS", "part"))
lut = pv.GetColorTransferFunction("part")
lut.InterpretValuesAsCategories = 1
lut.Annotations = [str(v) for k, (label, _, _) in enumerate(PARTS) for v in (k, f"{label} ({counts[k]})")]
lut.IndexedColors = [c for _, _, colour in PARTS for c in colour]
spheres.Specular = 0.3
spheres.SpecularPower = 40.0

# The legend: the annotations are given bottom part first (the order of PARTS); reversed, the
# legend lists the top part first and reads like the stack it names.
bar = pv.GetScalarBar(lut, view)
bar.Title = ""
bar.ComponentTitle = ""
bar.Visibility = 1
bar.WindowLocation = "Any Location"
bar.Position = [0.03, 0.80]
bar.TextPosition = "Ticks left/bottom, annotations right/top"  # text right of the swatches
bar.ScalarBarLength = 0.16
bar.ScalarBarThickness = 30
bar.LabelColor = BLACK
bar.LabelFontSize = 38
bar.ReverseLegend = 1
bar.DrawAnnotations = 1
bar.AddRangeAnnotations = 0

# The periodic cell as an outline whose axes grid carries the labels and ticks, in L0 (the
# model's length unit, 150 um, the largest sphere diameter: docs/physics.md).
cell = pv.Box(XLength=cell_size[0], YLength=cell_size[1], ZLength=cell_size[2],
              Center=list((cell_low + cell_high) / 2))
outline = pv.Show(cell, view)
outline.SetRepresentationType("Outline")
outline.AmbientColor = BLACK
outline.DiffuseColor = BLACK
outline.LineWidth = 2.0
axes = outline.DataAxesGrid
axes.GridAxesVisibility = 1
axes.XTitle = "X (shear) / L0"
axes.YTitle = "Y (layer normal) / L0"
axes.ZTitle = "Z / L0"
# One labelled edge per axis, on the near side (the default labels every far edge, each axis
# twice). The grid is drawn on the left (min-X) and bottom (min-Y) faces, and an edge is labelled
# when its fixed coordinate is in AxesToLabel: max-Z labels X along the front bottom edge and Y up
# the front left edge, max-X labels Z along the right bottom edge.
MIN_X, MIN_Y, MAX_X, MAX_Z = 0x01, 0x02, 0x08, 0x20
axes.FacesToRender = MIN_X | MIN_Y
axes.AxesToLabel = MAX_X | MAX_Z
# Spheres straddling a periodic face stick out of the cell by up to a radius, and the labels are
# depth-tested: on the cell's own edges some would be hidden. The axes stand off the cell by
# the largest radius in X and Z, outside every sphere; the tick values stay the coordinates.
pad = np.array([radius_max, 0.0, radius_max])
axes.UseCustomBounds = 1
axes.CustomBounds = [v for lo, hi in zip(cell_low - pad, cell_high + pad) for v in (lo, hi)]
axes.CullBackface = 0
axes.CullFrontface = 0
axes.ShowGrid = 0
axes.ShowEdges = 0  # the outline draws the edges
axes.GridColor = BLACK
# The axis title is drawn at the middle of its edge, in line with the labels: on Y, whose title
# stands beside its labels, the labels keep clear of it.
for a, lo, hi in zip("XYZ", cell_low, cell_high):
    setattr(axes, f"{a}AxisUseCustomLabels", 1)
    setattr(axes, f"{a}AxisLabels", ticks(lo, hi, (lo + hi) / 2 if a == "Y" else None))
    setattr(axes, f"{a}TitleColor", BLACK)
    setattr(axes, f"{a}TitleFontSize", 38)
    setattr(axes, f"{a}LabelColor", BLACK)
    setattr(axes, f"{a}LabelFontSize", 30)

# Perspective from the front right and above: the front face (X-Y) shows the stack of the three
# layers, the top and the right face show that the layers are slabs. The camera is placed
# explicitly, at the distance ResetCamera would choose (the bounding sphere of the cell and its
# axes fills the view angle), so that it can then be shifted off centre.
centre = (cell_low + cell_high) / 2
view_angle = 20.0  # narrower than the default 30: less foreshortening
direction = np.array([1.0, 0.7, 2.0]) / np.linalg.norm([1.0, 0.7, 2.0])
distance = np.linalg.norm(cell_size + 2 * pad) / 2 / np.sin(np.radians(view_angle / 2))
# The Y title stands left of the cell and the X and Z labels below it: shift the view left and
# down (the picture right and up) to make room.
right = np.cross(-direction, [0.0, 1.0, 0.0])
shift = -0.18 * cell_size.max() * right / np.linalg.norm(right) - [0.0, 0.04 * cell_size.max(), 0.0]
# paraview.simple resets the camera on a session's first Render: render once before placing it.
pv.Render(view)
view.CameraParallelProjection = 0
view.CameraViewAngle = view_angle
view.CameraFocalPoint = list(centre + shift)
view.CameraPosition = list(centre + shift + distance * direction)
view.CameraViewUp = [0.0, 1.0, 0.0]

pv.Render(view)
os.makedirs(os.path.dirname(os.path.abspath(args.png)), exist_ok=True)
# Under a temporary name (hidden, with the extension ParaView takes the format from) and renamed
# when complete, so a failed render leaves no half-written picture (pipelines/atomic_outputs.py).
with Outputs(target=os.path.abspath(args.png), program="render_model.py") as outputs:
    part = outputs.part(os.path.abspath(args.png), keep_extension=True)
    if not pv.SaveScreenshot(part, view, ImageResolution=[width, height], TransparentBackground=0) or \
            not os.path.isfile(part):
        fail(f"{args.png}: ParaView wrote no picture")
print(f"wrote {args.png}")

"""Opens a checkpoint's XDMF sidecar (and a contact network's) in ParaView, headless, and checks
that ParaView sees what the HDF5 file holds; then renders the spheres and the force chains.

    tests/paraview/headless.sh pvpython --force-offscreen-rendering tests/paraview/check_xdmf.py \
        STATE.xdmf [--network NET.xdmf] --png spheres.png [--network-png chains.png]

Debian's ParaView is built for X only (no EGL, no OSMesa), so even offscreen rendering needs
an X server: headless.sh starts a private Xvfb. Every XDMF reader ParaView offers is tried
(XDMFReader is the XDMF 2 reader; Xdmf3ReaderS, its default for .xdmf, and Xdmf3ReaderT the
XDMF 3 ones). Paths are made absolute because the Xdmf3 readers resolve the HDF5 file name
wrongly for a bare .xdmf name.
Exit status 1 with a FAIL line per problem.
"""
import argparse
import os
import re
import sys

import h5py
import numpy as np
from paraview import simple as pv
from paraview import servermanager
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

parser = argparse.ArgumentParser()
parser.add_argument("state", help="sidecar of a checkpoint (X.xdmf beside X.h5)")
parser.add_argument("--network", help="sidecar of an analyze-contacts --network file")
parser.add_argument("--png", required=True, help="picture of the spheres, coloured by group")
parser.add_argument("--network-png", help="picture of the force chains, coloured by fn")
args = parser.parse_args()

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
    return ok


def h5_beside(xdmf):
    """The HDF5 file a sidecar points at (the part before ':' in its HDF DataItems)."""
    files = set(re.findall(r'Format="HDF">([^:<]+):', open(xdmf).read()))
    check(len(files) == 1, f"{xdmf}: expected references to one HDF5 file, found {sorted(files)}")
    return os.path.join(os.path.dirname(xdmf), sorted(files)[0])


def readers(path):
    yield "XDMFReader", pv.XDMFReader(FileNames=[path])
    yield "Xdmf3ReaderS", pv.Xdmf3ReaderS(FileName=path)
    yield "Xdmf3ReaderT", pv.Xdmf3ReaderT(FileName=path)


def fetch(reader):
    """The reader's output as one vtkDataSet (the readers may wrap the grid in a multiblock)."""
    reader.UpdatePipeline()
    data = servermanager.Fetch(reader)
    while data is not None and data.IsA("vtkMultiBlockDataSet"):
        data = data.GetBlock(0)
    return data


def array(data, where, name):
    a = (data.GetPointData() if where == "point" else data.GetCellData()).GetArray(name)
    return None if a is None else vtk_to_numpy(a)


def same(a, b):
    return a is not None and a.shape == b.shape and np.array_equal(a, b)


def check_state(xdmf):
    h5 = h5_beside(xdmf)
    with h5py.File(h5, "r") as f:
        p = f["particles/all"]
        x = p["position/value"][-1]
        want = {"radius": p["radius"][()], "velocity": p["velocity/value"][-1], "group": p["group"][()]}
    n = len(x)
    for name, reader in readers(xdmf):
        data = fetch(reader)
        if not check(data is not None, f"{name}: no output for {xdmf}"):
            continue
        check(data.GetNumberOfPoints() == n, f"{name}: {data.GetNumberOfPoints()} points, the file has {n} particles")
        check(data.GetNumberOfCells() == n, f"{name}: {data.GetNumberOfCells()} cells, expected {n} vertices")
        if data.GetNumberOfPoints() == n:
            check(np.array_equal(vtk_to_numpy(data.GetPoints().GetData()), x), f"{name}: positions differ from the file")
        for key, value in want.items():
            got = array(data, "point", key)
            if not check(got is not None, f"{name}: no point array '{key}'"):
                continue
            check(got.shape == value.shape, f"{name}: '{key}' has shape {got.shape}, the file {value.shape}")
            check(same(got, value), f"{name}: '{key}' differs from the file")
        r, v, g = (array(data, "point", k) for k in ("radius", "velocity", "group"))
        if r is not None and v is not None and g is not None and v.ndim == 2:
            print(f"{name}: {data.GetNumberOfPoints()} points, {data.GetNumberOfCells()} cells; radius "
                  f"[{r.min():.6g}, {r.max():.6g}] (h5py [{want['radius'].min():.6g}, {want['radius'].max():.6g}]); "
                  f"velocity {v.shape[1]} components, |v| max {np.linalg.norm(v, axis=1).max():.4g}; "
                  f"group [{g.min()}, {g.max()}]")
    return n


def check_network(xdmf):
    h5 = h5_beside(xdmf)
    with h5py.File(h5, "r") as f:
        net = f["contact_network"]
        points, fn, ft, strong = net["points"][()], net["fn"][()], net["ft"][()], net["strong"][()]
        branch = net["branch"][()]
    c = len(fn)
    for name, reader in readers(xdmf):
        data = fetch(reader)
        if not check(data is not None, f"{name}: no output for {xdmf}"):
            continue
        check(data.GetNumberOfCells() == c, f"{name}: {data.GetNumberOfCells()} cells, the file has {c} contacts")
        check(data.GetNumberOfPoints() == 2 * c, f"{name}: {data.GetNumberOfPoints()} points, expected {2 * c}")
        if data.GetNumberOfCells() == c and c > 0:
            ends = np.array([[data.GetCell(k).GetPointId(e) for e in (0, 1)] for k in range(c)])
            xyz = vtk_to_numpy(data.GetPoints().GetData())
            check(all(data.GetCell(k).GetNumberOfPoints() == 2 for k in range(c)), f"{name}: a cell is not a 2-point line")
            length = np.linalg.norm(xyz[ends[:, 1]] - xyz[ends[:, 0]], axis=1)
            check(np.allclose(length, np.linalg.norm(branch, axis=1), rtol=1e-12, atol=0),
                  f"{name}: segment lengths differ from the branch vectors")
            check(np.array_equal(xyz, points), f"{name}: segment points differ from the file")
            print(f"{name}: {c} lines, longest {length.max():.4g} (no line across the box)")
        for key, value in (("fn", fn), ("ft", ft), ("strong", strong)):
            got = array(data, "cell", key)
            if check(got is not None, f"{name}: no cell array '{key}'"):
                check(same(got.astype(value.dtype), value), f"{name}: '{key}' differs from the file")
    if c:
        print(f"network: fn [{fn.min():.6g}, {fn.max():.6g}], ft max {ft.max():.4g}, strong {strong.mean():.4f}")
    return c


def drawn(png, what):
    """The picture shows something: enough pixels differ from the background colour."""
    reader = vtkPNGReader()
    reader.SetFileName(png)
    reader.Update()
    image = reader.GetOutput()
    rgb = vtk_to_numpy(image.GetPointData().GetScalars())[:, :3]
    background = rgb[0]
    covered = np.mean(np.any(rgb != background, axis=1))
    colours = len(np.unique(rgb, axis=0))
    print(f"{png}: {image.GetDimensions()[0]} x {image.GetDimensions()[1]}, {covered:.1%} of pixels drawn, "
          f"{colours} colours ({what})")
    check(covered > 0.05 and colours > 10, f"{png}: nothing drawn ({covered:.1%} of pixels, {colours} colours)")


def render_spheres(xdmf, png):
    reader = pv.Xdmf3ReaderS(FileName=xdmf)
    glyph = pv.Glyph(Input=reader, GlyphType="Sphere")
    glyph.ScaleArray = ["POINTS", "radius"]
    glyph.ScaleFactor = 2.0  # the glyph sphere has radius 0.5: scale by the diameter
    glyph.GlyphMode = "All Points"
    glyph.GlyphType.ThetaResolution = 16
    glyph.GlyphType.PhiResolution = 12
    view = pv.CreateView("RenderView")
    display = pv.Show(glyph, view)
    pv.ColorBy(display, ("POINTS", "group"))
    display.RescaleTransferFunctionToDataRange(True)
    view.CameraPosition = [0, 0, 1]
    view.CameraViewUp = [0, 1, 0]
    view.ResetCamera()
    pv.SaveScreenshot(png, view, ImageResolution=[800, 800])
    drawn(png, "spheres coloured by group")


def render_network(state_xdmf, xdmf, png):
    view = pv.CreateView("RenderView")
    spheres = pv.Show(pv.Xdmf3ReaderS(FileName=state_xdmf), view)
    spheres.SetRepresentationType("Points")
    spheres.Opacity = 0.3
    spheres.PointSize = 3.0
    pv.ColorBy(spheres, None)
    lines = pv.Show(pv.Xdmf3ReaderS(FileName=xdmf), view)
    lines.LineWidth = 3.0
    pv.ColorBy(lines, ("CELLS", "fn"))
    lines.RescaleTransferFunctionToDataRange(True)
    view.CameraPosition = [0, 0, 1]
    view.CameraViewUp = [0, 1, 0]
    view.ResetCamera()
    pv.SaveScreenshot(png, view, ImageResolution=[800, 800])
    drawn(png, "force chains coloured by fn")


state = os.path.abspath(args.state)
print(f"ParaView {pv.GetParaViewVersion()}: {state}")
check_state(state)
render_spheres(state, os.path.abspath(args.png))
if args.network:
    network = os.path.abspath(args.network)
    print(f"network: {network}")
    check_network(network)
    if args.network_png:
        render_network(state, network, os.path.abspath(args.network_png))

if failures:
    print("\n".join("FAIL: " + m for m in failures))
    sys.exit(1)
print("ParaView check passed")

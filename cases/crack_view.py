"""The ParaView renderer behind each fracture case's view.py (cases/<case>/view.py, run with
pvbatch): the deformed mesh coloured by a stress measure or the pore pressure, the crack grid on
it coloured by its opening.

    xvfb-run -a pvbatch cases/<case>/view.py OUT/<case>.xdmf [PNG] \\
        [--time T] [--color von_mises|stress_xx|stress_yy|stress_zz|stress_xy|pressure] [--warp FACTOR] [--zoom F]

PNG defaults to OUT/<case>.png; the time to the last output step; the colour and the zoom to the
case's view.py's choice. The warp factor defaults to what makes the largest displacement 3 % of
the size of what is shown. --zoom F frames the crack grid's bounding box widened F times (0:
the whole model). The crack grid (cell fields, no displacement of its own) is moved by the
displacement of the bulk at its points (ResampleWithDataset), so it sits on the deformed mesh.
"""

import argparse
import os
import sys

from paraview import servermanager as sm
from paraview.simple import (
    ColorBy,
    GetActiveViewOrCreate,
    GetColorTransferFunction,
    GetScalarBar,
    ResampleWithDataset,
    SaveScreenshot,
    Show,
    TrivialProducer,
    WarpByVector,
    Xdmf3ReaderS,
)
from vtkmodules.vtkFiltersCore import vtkAppendFilter


def split(data):
    """The bulk (cells of the largest dimension) and the crack (lower-dimensional cells) of the
    reader's output, each as one unstructured grid."""
    leaves = []

    def walk(d):
        if d is None:
            return
        if d.IsA("vtkCompositeDataSet"):
            it = d.NewIterator()
            it.InitTraversal()
            while not it.IsDoneWithTraversal():
                leaves.append(it.GetCurrentDataObject())
                it.GoToNextItem()
        else:
            leaves.append(d)

    walk(data)
    dims = [max((l.GetCell(i).GetCellDimension() for i in range(l.GetNumberOfCells())), default=-1) for l in leaves]
    top = max(dims)
    parts = {"bulk": vtkAppendFilter(), "crack": vtkAppendFilter()}
    for leaf, dim in zip(leaves, dims):
        if dim >= 0:
            parts["bulk" if dim == top else "crack"].AddInputData(leaf)
    grids = {}
    for name, append in parts.items():
        if append.GetNumberOfInputConnections(0):
            append.Update()
            grids[name] = append.GetOutput()
    return grids


def producer(grid):
    p = TrivialProducer()
    p.GetClientSideObject().SetOutput(grid)
    return p


# stress components in the output's 3 x 3 tensor (row major)
COMPONENTS = {"stress_xx": "0", "stress_yy": "4", "stress_zz": "8", "stress_xy": "1"}


def frame(grids, zoom):
    """The (x0, x1, y0, y1) box to show: the crack's bounding box widened `zoom` times (at least
    a tenth of the model), or the whole model when zoom is 0 or there is no crack."""
    b = grids["bulk"].GetBounds()
    if not zoom or "crack" not in grids or grids["crack"].GetNumberOfCells() == 0:
        return b[0], b[1], b[2], b[3]
    c = grids["crack"].GetBounds()
    size = max(b[1] - b[0], b[3] - b[2])
    half = max(zoom * max(c[1] - c[0], c[3] - c[2]), 0.1 * size) / 2
    mid = ((c[0] + c[1]) / 2, (c[2] + c[3]) / 2)
    return (max(mid[0] - half, b[0]), min(mid[0] + half, b[1]), max(mid[1] - half, b[2]), min(mid[1] + half, b[3]))


def run(color="von_mises", zoom=0.0):
    """Renders the run named on the command line; `color` and `zoom` are the case's defaults."""
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("xdmf")
    ap.add_argument("png", nargs="?")
    ap.add_argument("--time", type=float)
    ap.add_argument("--color", default=color)
    ap.add_argument("--warp", type=float)
    ap.add_argument("--zoom", type=float, default=zoom)
    args = ap.parse_args()
    png = args.png or os.path.splitext(args.xdmf)[0] + ".png"

    reader = Xdmf3ReaderS(FileName=[args.xdmf])
    times = list(reader.TimestepValues) or [0.0]
    t = args.time if args.time is not None else times[-1]
    reader.UpdatePipeline(t)
    grids = split(sm.Fetch(reader))
    bulk = producer(grids["bulk"])

    u = grids["bulk"].GetPointData().GetArray("displacement")
    box = frame(grids, args.zoom)
    size = max(box[1] - box[0], box[3] - box[2])
    u_max = max((sum(c * c for c in u.GetTuple3(i)) ** 0.5 for i in range(u.GetNumberOfTuples())), default=0.0)
    warp = args.warp if args.warp is not None else (0.03 * size / u_max if u_max > 0 else 1.0)

    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [1200, 800]
    view.OrientationAxesVisibility = 0
    deformed = WarpByVector(Input=bulk, Vectors=["POINTS", "displacement"], ScaleFactor=warp)
    shown = Show(deformed, view)
    shown.Representation = "Surface With Edges"
    shown.EdgeColor = [0.35, 0.35, 0.35]
    if args.color in COMPONENTS:
        ColorBy(shown, ("CELLS", "stress", COMPONENTS[args.color]))
        lut_name = "stress"
    elif args.color == "pressure":
        ColorBy(shown, ("POINTS", "pressure"))
        lut_name = "pressure"
    else:
        ColorBy(shown, ("CELLS", args.color))
        lut_name = args.color
    shown.RescaleTransferFunctionToDataRange(True, False)
    shown.SetScalarBarVisibility(view, True)
    GetColorTransferFunction(lut_name).ApplyPreset("Cool to Warm", True)
    GetScalarBar(GetColorTransferFunction(lut_name), view).Title = f"{args.color} (Pa)"

    if "crack" in grids and grids["crack"].GetNumberOfCells() > 0:
        crack = producer(grids["crack"])
        moved = ResampleWithDataset(SourceDataArrays=bulk, DestinationMesh=crack)
        moved.PassCellArrays = 1
        crack_deformed = WarpByVector(Input=moved, Vectors=["POINTS", "displacement"], ScaleFactor=warp)
        lips = Show(crack_deformed, view)
        lips.LineWidth = 6.0
        ColorBy(lips, ("CELLS", "opening"))
        lips.RescaleTransferFunctionToDataRange(True, False)
        lips.SetScalarBarVisibility(view, True)
        lut = GetColorTransferFunction("opening")
        lut.ApplyPreset("Inferno (matplotlib)", True)
        bar = GetScalarBar(lut, view)
        bar.Title = "crack opening (m)"
        bar.WindowLocation = "Upper Left Corner"

    view.CameraPosition = [0, 0, 1]
    view.CameraViewUp = [0, 1, 0]
    view.ResetCamera(box[0], box[1], box[2], box[3], 0.0, 0.0)
    SaveScreenshot(png, view, ImageResolution=[1200, 800])
    print(f"view.py: wrote {png} (t = {t:g} s, displacements x {warp:.3g})")
    sys.stdout.flush()
    # pvbatch can hang in its own teardown after the work is done
    os._exit(0)

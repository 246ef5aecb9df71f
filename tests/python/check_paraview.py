#!/usr/bin/env pvbatch
"""Open a porofrac .xdmf with ParaView's XDMF 3 reader, check it, render a PNG.

Usage (ParaView's batch interpreter, no display needed):

    xvfb-run -a pvbatch tests/python/check_paraview.py OUT/case.xdmf \\
        --points N --cells M --point-fields displacement,pressure \\
        --cell-fields stress,von_mises --steps K --volume V --png out.png

Checks, at every time step (exit status 1 and one "FAIL:" line per problem otherwise):
  --steps K          the reader reports K time steps (--times t0,t1,... checks their values)
  --points N         number of points; N0,N1,... gives one value per step (topology changes)
  --cells M          number of cells, same convention
  --point-fields a,b arrays present as point data (others may exist too)
  --cell-fields c,d  arrays present as cell data
  --volume V         total measure of the cells (volume for 3D cells, area for 2D, length for
                     1D) from ParaView's IntegrateVariables equals V within --rtol (default 1e-9)
  always             every cell has a positive measure (ParaView's CellSize; an inverted or
                     mis-ordered quadratic cell fails) and all point/cell arrays are finite
  --png FILE         renders the last step coloured by |--color-by| (default displacement, else
                     the first point array) and checks the image is not blank

With several blocks (e.g. a crack grid next to the bulk) the blocks are merged before checking.
"""

import argparse
import math
import os
import sys

from paraview import servermanager as sm
from paraview.simple import (
    CellSize,
    ColorBy,
    Delete,
    ForceTime,
    GetActiveViewOrCreate,
    GetAnimationScene,
    GetColorTransferFunction,
    IntegrateVariables,
    MergeBlocks,
    ResetCamera,
    SaveScreenshot,
    Show,
)

try:
    from paraview.simple import Xdmf3ReaderS as _Reader
except ImportError:  # older ParaView: the XDMF 2 reader also reads our files
    from paraview.simple import XDMFReader as _Reader

from vtkmodules.util.numpy_support import vtk_to_numpy
import numpy as np

FAILURES = []


def fail(msg):
    FAILURES.append(msg)
    print(f"check_paraview: FAIL: {msg}", file=sys.stderr)


def int_list(text):
    return [int(v) for v in text.split(",") if v.strip()]


def name_list(text):
    return [v.strip() for v in text.split(",") if v.strip()]


def per_step(values, n_steps, what):
    """A single value applies to every step; a list must have one value per step."""
    if values is None:
        return [None] * n_steps
    if len(values) == 1:
        return values * n_steps
    if len(values) != n_steps:
        fail(f"--{what} lists {len(values)} values but the file has {n_steps} steps")
        return [None] * n_steps
    return values


def fetch(make, source):
    """Runs filter `make` on `source`, fetches its output (blocks merged) into this process and
    deletes the proxies again (a leftover IntegrateVariables proxy crashes pvbatch's exit when a
    render view exists)."""
    proxy = make(Input=source)
    data = sm.Fetch(proxy)
    if data.IsA("vtkCompositeDataSet"):
        merged = MergeBlocks(Input=proxy)
        data = sm.Fetch(merged)
        Delete(merged)
    Delete(proxy)
    return data


def array_names(attrs):
    return [attrs.GetArrayName(i) for i in range(attrs.GetNumberOfArrays())]


def measure_name(dim):
    return {3: "Volume", 2: "Area", 1: "Length"}.get(dim)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("xdmf")
    ap.add_argument("--points", type=int_list)
    ap.add_argument("--cells", type=int_list)
    ap.add_argument("--point-fields", type=name_list, default=[])
    ap.add_argument("--cell-fields", type=name_list, default=[])
    ap.add_argument("--steps", type=int)
    ap.add_argument("--times", type=lambda s: [float(v) for v in s.split(",")])
    ap.add_argument("--volume", type=float)
    ap.add_argument("--rtol", type=float, default=1e-9)
    ap.add_argument("--png")
    ap.add_argument("--color-by")
    args = ap.parse_args()

    if not os.path.isfile(args.xdmf):
        fail(f"{args.xdmf}: no such file")
        return 1

    reader = _Reader(FileName=[os.path.abspath(args.xdmf)])
    reader.UpdatePipelineInformation()
    times = reader.TimestepValues
    if times is None:
        times = []
    elif not hasattr(times, "__len__"):
        times = [times]
    times = list(times)
    n_steps = len(times)
    print(f"check_paraview: {args.xdmf}: {n_steps} time steps {times}")
    if n_steps == 0:
        fail(f"{args.xdmf}: ParaView reports no time steps (empty or unreadable file)")
        return 1
    if args.steps is not None and n_steps != args.steps:
        fail(f"{args.xdmf}: {n_steps} time steps, expected {args.steps}")
    if args.times is not None:
        if len(args.times) != n_steps or any(
            not math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-300) for a, b in zip(times, args.times)
        ):
            fail(f"{args.xdmf}: times {times}, expected {args.times}")

    points = per_step(args.points, n_steps, "points")
    cells = per_step(args.cells, n_steps, "cells")
    for k, t in enumerate(times):
        # ForceTime pins the step whatever the animation time is.
        forced = ForceTime(Input=reader, ForcedTime=t, IgnorePipelineTime=1)
        check_step(forced, f"step {k} (t = {t})", points[k], cells[k], args)
        Delete(forced)

    if args.png:
        render(reader, times[-1], args)

    if FAILURES:
        print(f"check_paraview: {len(FAILURES)} check(s) failed for {args.xdmf}", file=sys.stderr)
        return 1
    print(f"check_paraview: OK {args.xdmf}")
    return 0


def check_step(forced, where, n_points, n_cells, args):
    """All checks of one time step, on the output of the ForceTime proxy `forced`."""
    data = sm.Fetch(forced)
    if data.IsA("vtkCompositeDataSet"):
        data = fetch(MergeBlocks, forced)
    have_points, have_cells = data.GetNumberOfPoints(), data.GetNumberOfCells()
    if n_points is not None and have_points != n_points:
        fail(f"{where}: {have_points} points, expected {n_points}")
    if n_cells is not None and have_cells != n_cells:
        fail(f"{where}: {have_cells} cells, expected {n_cells}")
    pd, cd = data.GetPointData(), data.GetCellData()
    for name, attrs, kind in [(n, pd, "point") for n in args.point_fields] + [
        (n, cd, "cell") for n in args.cell_fields
    ]:
        if attrs.GetArray(name) is None:
            fail(f"{where}: no {kind} array {name!r} ({kind} arrays: {array_names(attrs)})")
    for attrs, kind in ((pd, "point"), (cd, "cell")):
        for name in array_names(attrs):
            if not np.all(np.isfinite(vtk_to_numpy(attrs.GetArray(name)))):
                fail(f"{where}: {kind} array {name!r} has non-finite values")
    if have_cells == 0:
        fail(f"{where}: no cells")
        return

    # Cell measures: positive per cell, and the total if asked for.
    dim = max(data.GetCell(i).GetCellDimension() for i in range(min(have_cells, 1000)))
    mname = measure_name(dim)
    if mname is None:
        return
    per_cell = vtk_to_numpy(fetch(CellSize, forced).GetCellData().GetArray(mname))
    bad = np.nonzero(per_cell <= 0.0)[0]
    if bad.size:
        fail(
            f"{where}: {bad.size} cells with non-positive {mname.lower()} "
            f"(first: cell {bad[0]}, {per_cell[bad[0]]}); wrong node order or inverted cells"
        )
    if args.volume is not None:
        total = fetch(IntegrateVariables, forced).GetCellData().GetArray(mname).GetValue(0)
        if not math.isclose(total, args.volume, rel_tol=args.rtol, abs_tol=0.0):
            fail(f"{where}: total {mname.lower()} {total!r}, expected {args.volume!r} (rtol {args.rtol})")
        else:
            print(f"check_paraview: {where}: total {mname.lower()} {total!r} OK")


def render(reader, t, args):
    """Colour the last step by the magnitude of a point array and save a PNG."""
    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    scene.AnimationTime = t
    view = GetActiveViewOrCreate("RenderView")
    view.ViewTime = t
    view.ViewSize = [800, 600]
    view.OrientationAxesVisibility = 0
    display = Show(reader, view)
    display.Representation = "Surface With Edges"
    reader.UpdatePipeline(t)
    point_arrays = [a.GetName() for a in reader.PointData]
    field = args.color_by or ("displacement" if "displacement" in point_arrays else None)
    if field is None and point_arrays:
        field = point_arrays[0]
    if field is not None:
        if field not in point_arrays:
            fail(f"--color-by {field!r}: no such point array ({point_arrays})")
        else:
            ncomp = reader.PointData[field].GetNumberOfComponents()
            ColorBy(display, ("POINTS", field, "Magnitude") if ncomp > 1 else ("POINTS", field))
            display.RescaleTransferFunctionToDataRange(True, False)
            display.SetScalarBarVisibility(view, True)
            lut = GetColorTransferFunction(field)
            lut.ApplyPreset("Viridis (matplotlib)", True)
    bounds = reader.GetDataInformation().GetBounds()
    flat_z = abs(bounds[5] - bounds[4]) <= 1e-12 * max(1.0, abs(bounds[1] - bounds[0]), abs(bounds[3] - bounds[2]))
    if flat_z:
        view.CameraPosition = [0, 0, 1]
        view.CameraViewUp = [0, 1, 0]
    else:
        view.CameraPosition = [1, -1.5, 1]
        view.CameraViewUp = [0, 0, 1]
    view.CameraFocalPoint = [0, 0, 0]
    ResetCamera(view)
    SaveScreenshot(args.png, view, ImageResolution=[800, 600])
    if not os.path.isfile(args.png) or os.path.getsize(args.png) == 0:
        fail(f"{args.png}: screenshot was not written")
        return
    from vtkmodules.vtkIOImage import vtkPNGReader

    png = vtkPNGReader()
    png.SetFileName(args.png)
    png.Update()
    img = png.GetOutput()
    pixels = vtk_to_numpy(img.GetPointData().GetScalars())
    colours = np.unique(pixels.reshape(pixels.shape[0], -1), axis=0).shape[0]
    if colours < 8:
        fail(f"{args.png}: rendered image has only {colours} colours (blank render?)")
    else:
        print(f"check_paraview: wrote {args.png} ({colours} colours, coloured by {field})")


if __name__ == "__main__":
    status = main()
    # Leave without ParaView's interpreter teardown: its exit status then reflects the checks
    # only (the teardown of a render window under Xvfb can fail on some drivers).
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)

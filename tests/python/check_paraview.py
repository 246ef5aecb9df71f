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
                     1D) from VTK's vtkIntegrateAttributes (ParaView's IntegrateVariables)
                     equals V within --rtol (default 1e-9)
  always             every cell has a positive measure (vtkCellSizeFilter, ParaView's CellSize;
                     an inverted or mis-ordered quadratic cell fails) and all point/cell arrays
                     are finite
  --png FILE         renders the last step coloured by |--color-by| (default displacement, else
                     the first point array) and checks the image is not blank

The checks above are on the bulk: the blocks of the data set whose cells have the largest
dimension. Blocks of lower-dimensional cells are the crack grid (porofrac's `crack` collection of
interface cells, lines in 2D, triangles in 3D), checked by:
  --crack-cells N0,N1,...  number of crack cells per step (0: an empty or absent crack grid)
  --crack-fields a,b       cell arrays of the crack at every step with crack cells
  --crack-length L0,L1,... total measure of the crack cells per step (length in 2D), within
                           --rtol; every crack cell has a positive measure
  --crack-sum NAME=S0,S1,...  sum over the crack cells (all components) of cell array NAME per
                           step (empty entries skip a step), within 1e-12 relative; repeatable

--reader picks ParaView's reader: S (Xdmf3ReaderS, the default), T (Xdmf3ReaderT) or xdmf2
(the XDMF 2 XDMFReader), the three ParaView offers for a .xdmf.
"""

import argparse
import math
import os
import sys

from paraview import servermanager as sm
from paraview.simple import (
    ColorBy,
    Delete,
    ForceTime,
    GetActiveViewOrCreate,
    GetAnimationScene,
    GetColorTransferFunction,
    ResetCamera,
    SaveScreenshot,
    Show,
)

import paraview.simple as _simple

from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkFiltersParallel import vtkIntegrateAttributes
from vtkmodules.vtkFiltersVerdict import vtkCellSizeFilter
import numpy as np


def open_reader(kind, path):
    """ParaView's XDMF reader `kind` on `path` (S: Xdmf3ReaderS, T: Xdmf3ReaderT, xdmf2)."""
    if kind == "xdmf2":
        return _simple.XDMFReader(FileNames=[path])
    name = {"S": "Xdmf3ReaderS", "T": "Xdmf3ReaderT"}[kind]
    if not hasattr(_simple, name):  # older ParaView: the XDMF 2 reader also reads our files
        return _simple.XDMFReader(FileNames=[path])
    return getattr(_simple, name)(FileName=[path])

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


def array_names(attrs):
    return [attrs.GetArrayName(i) for i in range(attrs.GetNumberOfArrays())]


def measure_name(dim):
    return {3: "Volume", 2: "Area", 1: "Length"}.get(dim)


def leaves(data):
    """The data sets of a data object: itself, or the non-empty leaves of a composite."""
    if data is None:
        return []
    if not data.IsA("vtkDataObjectTree"):
        return [data]
    out = []
    it = data.NewTreeIterator()
    it.VisitOnlyLeavesOn()
    it.SkipEmptyNodesOn()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        leaf = it.GetCurrentDataObject()
        if leaf is not None and leaf.IsA("vtkDataSet"):
            out.append(leaf)
        it.GoToNextItem()
    return out


def cell_dim(ds):
    """Largest cell dimension of a data set (-1 without cells), from its first 1000 cells."""
    n = ds.GetNumberOfCells()
    return max((ds.GetCell(i).GetCellDimension() for i in range(min(n, 1000))), default=-1)


def measures(ds, dim):
    """(per-cell measures, total) of a data set's cells of dimension `dim`: vtkCellSizeFilter
    (ParaView's CellSize) and vtkIntegrateAttributes (ParaView's IntegrateVariables)."""
    name = measure_name(dim)
    size = vtkCellSizeFilter()
    size.SetInputData(ds)
    size.Update()
    per_cell = vtk_to_numpy(size.GetOutput().GetCellData().GetArray(name))
    integrate = vtkIntegrateAttributes()
    integrate.SetInputData(ds)
    integrate.Update()
    total = integrate.GetOutput().GetCellData().GetArray(name).GetValue(0)
    return per_cell, total


def check_measures(where, parts, dim, expected, rtol, what):
    """Positive measure per cell of `parts` (data sets of cells of dimension `dim`); the total
    equals `expected` (if not None) within `rtol`."""
    mname = measure_name(dim)
    if mname is None:
        return
    total = 0.0
    for ds in parts:
        per_cell, part_total = measures(ds, dim)
        total += part_total
        bad = np.nonzero(per_cell <= 0.0)[0]
        if bad.size:
            fail(
                f"{where}: {bad.size} {what} cells with non-positive {mname.lower()} "
                f"(first: cell {bad[0]}, {per_cell[bad[0]]}); wrong node order or inverted cells"
            )
    if expected is not None:
        if not math.isclose(total, expected, rel_tol=rtol, abs_tol=0.0):
            fail(f"{where}: total {what} {mname.lower()} {total!r}, expected {expected!r} (rtol {rtol})")
        else:
            print(f"check_paraview: {where}: total {what} {mname.lower()} {total!r} OK")


def float_list(text):
    return [float(v) for v in text.split(",") if v.strip()]


def crack_sum(text):
    """NAME=S0,S1,... (an empty entry skips a step)."""
    name, _, values = text.partition("=")
    return name.strip(), [float(v) if v.strip() else None for v in values.split(",")]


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
    ap.add_argument("--reader", choices=["S", "T", "xdmf2"], default="S")
    ap.add_argument("--crack-cells", type=int_list)
    ap.add_argument("--crack-fields", type=name_list, default=[])
    ap.add_argument("--crack-length", type=float_list)
    ap.add_argument("--crack-sum", type=crack_sum, action="append", default=[])
    args = ap.parse_args()

    if not os.path.isfile(args.xdmf):
        fail(f"{args.xdmf}: no such file")
        return 1

    reader = open_reader(args.reader, os.path.abspath(args.xdmf))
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
    crack = {
        "cells": per_step(args.crack_cells, n_steps, "crack-cells"),
        "length": per_step(args.crack_length, n_steps, "crack-length"),
        "sums": [(name, per_step(v, n_steps, f"crack-sum {name}")) for name, v in args.crack_sum],
    }
    for k, t in enumerate(times):
        # ForceTime pins the step whatever the animation time is.
        forced = ForceTime(Input=reader, ForcedTime=t, IgnorePipelineTime=1)
        check_step(forced, f"step {k} (t = {t})", k, points[k], cells[k], crack, args)
        Delete(forced)

    if args.png:
        render(reader, times[-1], args)

    if FAILURES:
        print(f"check_paraview: {len(FAILURES)} check(s) failed for {args.xdmf}", file=sys.stderr)
        return 1
    print(f"check_paraview: OK {args.xdmf}")
    return 0


def check_step(forced, where, k, n_points, n_cells, crack, args):
    """All checks of one time step, on the output of the ForceTime proxy `forced`."""
    parts = leaves(sm.Fetch(forced))
    dims = [cell_dim(ds) for ds in parts]
    top = max(dims, default=-1)
    bulk = [ds for ds, d in zip(parts, dims) if d == top and d >= 0]
    lips = [ds for ds, d in zip(parts, dims) if 0 <= d < top]
    have_points = sum(ds.GetNumberOfPoints() for ds in bulk)
    have_cells = sum(ds.GetNumberOfCells() for ds in bulk)
    crack_cells = sum(ds.GetNumberOfCells() for ds in lips)
    print(f"check_paraview: {where}: bulk {have_points} points, {have_cells} cells; "
          f"crack {crack_cells} cells in {len(lips)} block(s)")
    if n_points is not None and have_points != n_points:
        fail(f"{where}: {have_points} points, expected {n_points}")
    if n_cells is not None and have_cells != n_cells:
        fail(f"{where}: {have_cells} cells, expected {n_cells}")
    for ds in bulk:
        pd, cd = ds.GetPointData(), ds.GetCellData()
        for name, attrs, kind in [(n, pd, "point") for n in args.point_fields] + [
            (n, cd, "cell") for n in args.cell_fields
        ]:
            if attrs.GetArray(name) is None:
                fail(f"{where}: no {kind} array {name!r} ({kind} arrays: {array_names(attrs)})")
    for ds in parts:
        for attrs, kind in ((ds.GetPointData(), "point"), (ds.GetCellData(), "cell")):
            for name in array_names(attrs):
                if not np.all(np.isfinite(vtk_to_numpy(attrs.GetArray(name)))):
                    fail(f"{where}: {kind} array {name!r} has non-finite values")

    # The crack grid.
    want = crack["cells"][k]
    if want is not None and crack_cells != want:
        fail(f"{where}: {crack_cells} crack cells, expected {want}")
    if crack_cells:
        for ds in lips:
            cd = ds.GetCellData()
            for name in args.crack_fields:
                if cd.GetArray(name) is None:
                    fail(f"{where}: no crack cell array {name!r} (crack cell arrays: {array_names(cd)})")
        check_measures(where, lips, top - 1, crack["length"][k], args.rtol, "crack")
        for name, sums in crack["sums"]:
            if sums[k] is None:
                continue
            arrays = [ds.GetCellData().GetArray(name) for ds in lips]
            if any(a is None for a in arrays):
                continue  # reported above if it is a --crack-fields name
            got = float(sum(vtk_to_numpy(a).sum() for a in arrays))
            if not math.isclose(got, sums[k], rel_tol=1e-12, abs_tol=1e-300):
                fail(f"{where}: crack {name} sums to {got!r}, expected {sums[k]!r}")
            else:
                print(f"check_paraview: {where}: crack {name} sum {got!r} OK")
    elif crack["length"][k]:
        fail(f"{where}: no crack cells, expected a crack of measure {crack['length'][k]}")

    if have_cells == 0:
        fail(f"{where}: no cells")
        return
    # Cell measures: positive per cell, and the total if asked for.
    check_measures(where, bulk, top, args.volume, args.rtol, "bulk")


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

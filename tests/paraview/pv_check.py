"""pvbatch half of the ParaView test (run by check_paraview.py under xvfb-run).

    pvbatch pv_check.py RUN.xdmf OUT.json PREFIX

Opens RUN.xdmf with ParaView's "XDMF Reader" and follows the README's steps (reader shown as
Surface: box outline and particle dots; Extract Block `particles` shown as Point Gaussian
scaled by `radius`, coloured by `velocity`), saves PREFIX.png (last frame) and PREFIX_box.png
(the box alone), and writes what ParaView read and what it drew to OUT.json. The checks
against the .h5 are in check_paraview.py, which has h5py; this side only reports.
"""
import json
import sys

from paraview import servermanager as sm
from paraview.simple import (ColorBy, ExtractBlock, GetActiveViewOrCreate, Hide, Render,
                             SaveScreenshot, Show, XDMFReader)
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

xdmf, out_json, prefix = sys.argv[1:4]
SIZE = [480, 480]


def blocks(reader, t):
    """Every top-level block of the reader's output at time t: points, cells, point arrays."""
    reader.UpdatePipeline(t)
    data = sm.Fetch(reader)
    out = {}
    for i in range(data.GetNumberOfBlocks()):
        name = data.GetMetaData(i).Get(data.NAME())
        b = data.GetBlock(i)
        if b is None or b.GetNumberOfPoints() == 0:
            out[name] = None
            continue
        pd = b.GetPointData()
        arrays = {pd.GetArrayName(k): vtk_to_numpy(pd.GetArray(k)).tolist()
                  for k in range(pd.GetNumberOfArrays())}
        out[name] = {
            "points": vtk_to_numpy(b.GetPoints().GetData()).tolist(),
            "cells": b.GetNumberOfCells(),
            "cell_types": sorted({b.GetCellType(c) for c in range(b.GetNumberOfCells())}),
            "cell_points": [[b.GetCell(c).GetPointId(j)
                             for j in range(b.GetCell(c).GetNumberOfPoints())]
                            for c in range(min(b.GetNumberOfCells(), 12))],
            "arrays": arrays,
        }
    return out


def png_stats(path):
    """Distinct colours, share of pixels unlike the (white) background, and the same share in
    the middle ninth of the picture, of a saved PNG."""
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    nx, ny, _ = img.GetDimensions()
    px = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(ny, nx, -1)[:, :, :3]
    ink = (px.astype(int).sum(axis=2) < 3 * 250)
    mid = ink[ny // 3:2 * ny // 3, nx // 3:2 * nx // 3]
    colours = {tuple(c) for c in px.reshape(-1, 3).tolist()}
    return {"size": [nx, ny], "distinct_colours": len(colours),
            "ink_fraction": float(ink.mean()), "ink_fraction_middle": float(mid.mean())}


reader = XDMFReader(FileNames=[xdmf])  # every grid ticked, as the GUI's default
times = list(reader.TimestepValues)
report = {"grids": list(reader.GridStatus), "point_arrays": list(reader.PointArrayStatus),
          "times": times, "first": blocks(reader, times[0]), "last": blocks(reader, times[-1])}

view = GetActiveViewOrCreate("RenderView")
view.ViewSize = SIZE
view.OrientationAxesVisibility = 0
if hasattr(view, "UseColorPaletteForBackground"):  # 5.10+: else the palette wins
    view.UseColorPaletteForBackground = 0
view.Background = [1.0, 1.0, 1.0]
view.ViewTime = times[-1]

# README step: the reader itself as Surface draws the box outline (black on white here).
rdisp = Show(reader, view)
rdisp.SetRepresentationType("Surface")
rdisp.ColorArrayName = ["POINTS", ""]  # solid colour
rdisp.AmbientColor = rdisp.DiffuseColor = [0.0, 0.0, 0.0]
rdisp.LineWidth = 2.0

# README step: Extract Block `particles`, Point Gaussian of radius `radius`, colour by velocity.
parts = ExtractBlock(Input=reader, Selectors=["/Root/particles"])
pdisp = Show(parts, view)
pdisp.SetRepresentationType("Point Gaussian")
pdisp.ShaderPreset = "Sphere"
pdisp.ScaleByArray = 1
pdisp.SetScaleArray = ["POINTS", "radius"]
pdisp.UseScaleFunction = 0  # radius as is, not through the scale transfer function
pdisp.GaussianRadius = 1.0
ColorBy(pdisp, ("POINTS", "velocity", "Magnitude"))
pdisp.RescaleTransferFunctionToDataRange(True, False)
view.ResetCamera()
Render(view)
SaveScreenshot(prefix + ".png", view, ImageResolution=SIZE)
report["colour_by"] = pdisp.ColorArrayName[1]
report["png"] = png_stats(prefix + ".png")

# The box alone (test only): an outline leaves the middle of the picture empty, a solid cell
# would fill it.
Hide(parts, view)
Hide(reader, view)
box = ExtractBlock(Input=reader, Selectors=["/Root/box"])
bdisp = Show(box, view)
bdisp.SetRepresentationType("Surface")
bdisp.ColorArrayName = ["POINTS", ""]
bdisp.AmbientColor = bdisp.DiffuseColor = [0.0, 0.0, 0.0]
bdisp.LineWidth = 2.0
view.CameraPosition = [0.3, 0.2, 1.0]
view.CameraFocalPoint = [0.0, 0.0, 0.0]
view.CameraViewUp = [0.0, 1.0, 0.0]
view.ResetCamera()
Render(view)
SaveScreenshot(prefix + "_box.png", view, ImageResolution=SIZE)
report["png_box"] = png_stats(prefix + "_box.png")

with open(out_json, "w") as f:
    json.dump(report, f)

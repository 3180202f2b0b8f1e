"""Run by pvpython (ParaView's python) for tests/integration/test_paraview.py:
opens each csph .xmf with ParaView's default reader (OpenDataFile), reads
every time step and reports what ParaView sees; optionally renders the
density of one file's last step to a PNG.

    pvpython paraview_probe.py OUT.json FILE.xmf [FILE.xmf ...] [--render FILE.xmf PNG]

OUT.json: per file, the reader's name, its time steps, and per step the
number of points and cells and the point arrays (name: [components,
type]); for the last step the arrays themselves (.npy beside OUT.json:
points and every array) for the caller to compare with the HDF5 file.
The legacy XDMF reader and Xdmf3ReaderT read the last step too (their point
counts and array names).
"""
import json
import os
import sys

from paraview import simple, servermanager  # noqa: E402
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402
import numpy as np  # noqa: E402


def read_step(reader, t):
    reader.UpdatePipeline(t)
    data = servermanager.Fetch(reader)
    if data.IsA("vtkMultiBlockDataSet"):  # a reader may wrap the grid in a block
        data = data.GetBlock(0)
    pd = data.GetPointData()
    arrays = {}
    for i in range(pd.GetNumberOfArrays()):
        a = pd.GetArray(i)
        arrays[a.GetName()] = [a.GetNumberOfComponents(), a.GetDataTypeAsString()]
    return data, {"time": t, "points": data.GetNumberOfPoints(), "cells": data.GetNumberOfCells(),
                  "arrays": arrays}


def probe(path, dump_dir):
    reader = simple.OpenDataFile(path)
    times = list(reader.TimestepValues or [])
    out = {"reader": reader.GetXMLName(), "times": times, "steps": []}
    data = None
    for t in times:
        data, info = read_step(reader, t)
        out["steps"].append(info)
    if data is not None:
        stem = os.path.join(dump_dir, os.path.splitext(os.path.basename(path))[0])
        np.save(stem + ".points.npy", vtk_to_numpy(data.GetPoints().GetData()))
        pd = data.GetPointData()
        for i in range(pd.GetNumberOfArrays()):
            np.save("%s.%s.npy" % (stem, pd.GetArray(i).GetName()), vtk_to_numpy(pd.GetArray(i)))
        cells = data.GetCells() if hasattr(data, "GetCells") else None
        if cells is not None:
            out["cell_points"] = [int(data.GetCell(k).GetPointId(0)) for k in (0, data.GetNumberOfCells() - 1)]
        out["stress_components"] = ([reader.PointData["deviatoric_stress"].GetComponentName(i) for i in range(6)]
                                    if "deviatoric_stress" in reader.PointData.keys() else [])
    for name, make in (("XDMFReader", lambda: simple.XDMFReader(FileNames=[path])),
                       ("Xdmf3ReaderT", lambda: simple.Xdmf3ReaderT(FileName=[path]))):
        other = make()
        if times:
            _, info = read_step(other, times[-1])
            out[name] = {"times": len(other.TimestepValues or []), "points": info["points"],
                         "arrays": sorted(info["arrays"])}
        simple.Delete(other)
    simple.Delete(reader)
    return out


def render(path, png):
    """The density of the last step: the r-z half plane and its mirror image
    about the axis (x = r, y = z), points coloured by rho, with a colour bar."""
    reader = simple.OpenDataFile(path)
    t = reader.TimestepValues[-1]
    view = simple.CreateRenderView(ViewSize=[900, 800], Background=[1, 1, 1])
    try:
        view.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    view.OrientationAxesVisibility = 0
    view.ViewTime = t
    mirror = simple.Reflect(Input=reader, Plane="X", CopyInput=1)
    shown = simple.Show(mirror, view)
    shown.SetRepresentationType("Points")
    shown.PointSize = 5
    simple.ColorBy(shown, ("POINTS", "rho"))
    shown.RescaleTransferFunctionToDataRange(True, False)
    shown.SetScalarBarVisibility(view, True)
    bar = simple.GetScalarBar(simple.GetColorTransferFunction("rho"), view)
    bar.Title = "rho (g/cm^3)"
    bar.ComponentTitle = ""
    bar.TitleColor = bar.LabelColor = [0, 0, 0]
    view.InteractionMode = "2D"
    view.ResetCamera()
    simple.Render(view)
    simple.SaveScreenshot(png, view, ImageResolution=[900, 800])


def main(argv):
    out_json, rest = argv[0], argv[1:]
    renders = []
    while "--render" in rest:
        k = rest.index("--render")
        renders.append((rest[k + 1], rest[k + 2]))
        del rest[k:k + 3]
    dump_dir = os.path.dirname(os.path.abspath(out_json))
    result = {path: probe(path, dump_dir) for path in rest}
    for path, png in renders:
        render(path, png)
    with open(out_json, "w") as f:
        json.dump(result, f, indent=1)


if __name__ == "__main__":
    main(sys.argv[1:])

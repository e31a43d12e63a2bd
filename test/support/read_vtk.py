#!/usr/bin/env python3
"""Reads a ridge_dem VTK series (DIR/run.pvd and every file it lists) with VTK's own XML reader
(python3-vtk9, or python3-paraview's copy of VTK) and prints what it found as JSON on stdout: the pvd's time steps and, per file,
its counts and arrays. Exit 1 when VTK reports an error for any file."""
import json
import os
import sys
import xml.etree.ElementTree as ElementTree

from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader




def read(path):
    reader = vtkXMLPolyDataReader()
    errors = []
    reader.AddObserver("ErrorEvent", lambda obj, event: errors.append(event))
    reader.SetFileName(path)
    reader.Update()
    if errors or reader.GetErrorCode() != 0:
        raise SystemExit("read_vtk: VTK could not read %s" % path)
    data = reader.GetOutput()
    out = {"points": data.GetNumberOfPoints(), "verts": data.GetNumberOfVerts(),
           "lines": data.GetNumberOfLines(), "polys": data.GetNumberOfPolys(), "bounds": list(data.GetBounds())}
    for attributes in (data.GetPointData(), data.GetCellData()):
        for k in range(attributes.GetNumberOfArrays()):
            array = attributes.GetArray(k)
            values = vtk_to_numpy(array)
            out[array.GetName()] = values.tolist() if array.GetName() in ("id", "state", "id_a", "id_b", "wall") \
                else {"components": array.GetNumberOfComponents(), "finite": bool((values == values).all())}
    return out


def main():
    directory = sys.argv[1]
    collection = ElementTree.parse(os.path.join(directory, "run.pvd")).getroot()
    files = []
    for dataset in collection.iter("DataSet"):
        entry = read(os.path.join(directory, dataset.get("file")))
        entry.update(file=dataset.get("file"), part=int(dataset.get("part")), time_s=float(dataset.get("timestep")))
        files.append(entry)
    json.dump({"files": files}, sys.stdout)


if __name__ == "__main__":
    main()

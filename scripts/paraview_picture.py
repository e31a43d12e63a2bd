#!/usr/bin/env pvbatch
"""A picture of one sample of a ridge_dem VTK series (`--vtk`), rendered by ParaView itself:
the broken bonds as red tubes (the cone of failure under the indenter), in front of the far half
of the keel cut through the indenter's axis (the plane y = 0): its blocks as translucent spheres
of their radius, its intact bonds as thin green lines, the geometry translucent.

    xvfb-run -a pvbatch scripts/paraview_picture.py RUN_DIR --png cone.png [--time-s T] [--size 1600x1000]

RUN_DIR holds vtk/run.pvd; the sample is the last one, or the one nearest T. Needs Debian's
`paraview` (pvbatch) and, without a display, `xvfb` (xvfb-run).
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ElementTree

from paraview import simple


def sample_files(vtk_dir, time_s):
    """The blocks, bonds and geometry files of the sample nearest time_s (None: the last)."""
    sets = {}
    for dataset in ElementTree.parse(os.path.join(vtk_dir, "run.pvd")).getroot().iter("DataSet"):
        sets.setdefault(float(dataset.get("timestep")), {})[int(dataset.get("part"))] = dataset.get("file")
    if not sets:
        sys.exit("paraview_picture: %s/run.pvd lists no samples" % vtk_dir)
    times = sorted(sets)
    chosen = times[-1] if time_s is None else min(times, key=lambda t: abs(t - time_s))
    parts = sets[chosen]
    return chosen, [os.path.join(vtk_dir, parts[k]) for k in (0, 1, 2)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir")
    parser.add_argument("--png", required=True)
    parser.add_argument("--time-s", type=float, default=None)
    parser.add_argument("--size", default="1600x1000")
    args = parser.parse_args()
    width, height = (int(v) for v in args.size.split("x"))
    time_s, (blocks_file, bonds_file, geometry_file) = sample_files(os.path.join(args.run_dir, "vtk"), args.time_s)

    simple._DisableFirstRenderCameraReset()  # the camera below, not one fitted to the bounds
    view = simple.CreateRenderView()
    view.ViewSize = [width, height]
    view.UseColorPaletteForBackground = 0
    view.Background = [1.0, 1.0, 1.0]
    view.OrientationAxesVisibility = 0

    def far_half(source):
        """What lies behind the plane y = 0, seen from -y."""
        clip = simple.Clip(Input=source, ClipType="Plane")
        clip.ClipType.Origin = [0.0, 0.0, 0.0]
        clip.ClipType.Normal = [0.0, 1.0, 0.0]
        clip.Invert = 0  # keeps y >= 0
        return clip

    blocks = simple.XMLPolyDataReader(FileName=[blocks_file])
    spheres = simple.Glyph(Input=blocks, GlyphType="Sphere")
    spheres.ScaleArray = ["POINTS", "radius_m"]
    spheres.ScaleFactor = 2.0  # the glyph's unit sphere has diameter 1
    spheres.GlyphMode = "All Points"
    spheres.GlyphType.ThetaResolution = 16
    spheres.GlyphType.PhiResolution = 12
    shown = simple.Show(far_half(spheres), view)
    shown.ColorArrayName = ['POINTS', '']
    shown.DiffuseColor = [0.70, 0.80, 0.90]
    shown.Opacity = 0.25

    bonds = simple.XMLPolyDataReader(FileName=[bonds_file])
    intact = simple.Threshold(Input=bonds, Scalars=["CELLS", "state"], LowerThreshold=0, UpperThreshold=0)
    shown = simple.Show(far_half(intact), view)
    shown.ColorArrayName = ['POINTS', '']
    shown.DiffuseColor = [0.15, 0.60, 0.25]
    shown.AmbientColor = shown.DiffuseColor
    shown.Opacity = 0.35
    shown.LineWidth = 1.0
    broken = simple.Threshold(Input=bonds, Scalars=["CELLS", "state"], LowerThreshold=2, UpperThreshold=2)
    tubes = simple.Tube(Input=simple.ExtractSurface(Input=broken), Radius=0.035, NumberofSides=8)
    shown = simple.Show(tubes, view)
    shown.ColorArrayName = ['POINTS', '']
    shown.DiffuseColor = [0.85, 0.10, 0.10]

    geometry = simple.XMLPolyDataReader(FileName=[geometry_file])
    shown = simple.Show(far_half(geometry), view)
    shown.ColorArrayName = ['POINTS', '']
    shown.DiffuseColor = [0.55, 0.55, 0.60]
    shown.Opacity = 0.2

    text = simple.Text(Text="t = %.1f s: broken bonds red (all), intact green (far half)" % time_s)
    shown = simple.Show(text, view)
    shown.Color = [0.1, 0.1, 0.1]
    shown.FontSize = 14
    shown.WindowLocation = "Upper Left Corner"

    view.CameraPosition = [7.0, -25.0, 4.0]
    view.CameraFocalPoint = [0.0, 0.0, -3.2]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.CameraViewAngle = 30.0
    simple.Render(view)
    simple.SaveScreenshot(args.png, view, ImageResolution=[width, height])
    print("paraview_picture: %s (t = %.3f s)" % (args.png, time_s))


if __name__ == "__main__":
    main()

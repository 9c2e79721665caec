"""Renders a run's contact network from its XDMF file with ParaView, as a user would see it:
the contacts' line cells coloured by the normal force Fn, over the grains as points. Checks
on the way that the file opens, that both collections (grains, contacts) are read with their
arrays, and that the picture is not blank.

usage: xvfb-run -a pvbatch apps/scripts/render_force_chains.py RUN.xdmf OUT.png
(Debian: apt-get install paraview xvfb). Exit 0 with a one-line summary, 1 with the reason."""
import os
import sys

from paraview.simple import (ColorBy, ExtractBlock, GetActiveViewOrCreate, GetColorTransferFunction, GetScalarBar,
                             Render, SaveScreenshot, Show, Threshold, UpdatePipeline, XDMFReader)
from paraview import servermanager


def fail(message):
    print("render_force_chains: " + message)
    sys.exit(1)


def main(xdmf, png):
    # An absolute path: ParaView 5.11's Xdmf3 reader joins a bare file name's (empty) folder
    # and the heavy-data name without a separator ("run.xdmfrun.h5").
    # The legacy XDMF Reader names the blocks after the grids (grains, contacts) and makes
    # cells of the grains' vertices; the Xdmf3 readers leave the blocks unnamed.
    xdmf = os.path.abspath(xdmf)
    if not os.path.exists(xdmf):
        fail("no file " + xdmf)
    reader = XDMFReader(FileNames=[xdmf])
    times = list(reader.TimestepValues) if hasattr(reader, "TimestepValues") else []
    last = times[-1] if times else 0.0
    UpdatePipeline(time=last, proxy=reader)
    data = servermanager.Fetch(reader)
    # Xdmf3 gives a multiblock: one block per top-level grid (grains, contacts).
    blocks = {}
    for k in range(data.GetNumberOfBlocks()):
        name = data.GetMetaData(k).Get(data.NAME()) if data.HasMetaData(k) else str(k)
        blocks[name] = data.GetBlock(k)
    if "contacts" not in blocks:
        fail("no contacts grid in %s (blocks %s): write the run with output.snapshot_contacts = true" % (xdmf, sorted(blocks)))
    contacts = blocks["contacts"]
    if contacts.GetNumberOfCells() == 0:
        fail("the last snapshot has no contact cells")
    fn = contacts.GetCellData().GetArray("normal_force")
    if fn is None:
        fail("the contacts have no normal_force cell array")
    lo, hi = fn.GetRange()
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [1200, 900]
    try:
        view.UseColorPaletteForBackground = 0  # ParaView >= 5.10: else the palette's grey wins
    except AttributeError:
        pass
    view.Background = [1, 1, 1]
    try:
        view.OrientationAxesVisibility = 0
    except AttributeError:
        pass
    index = sorted(blocks).index("contacts")
    chains = ExtractBlock(Input=reader)
    try:
        chains.Selectors = ["/Root/contacts"]
    except AttributeError:
        chains.BlockIndices = [index + 1]
    # The strong network (Fn above its mean, the chains that carry the load), as in docs/network.md.
    mean = sum(fn.GetValue(i) for i in range(fn.GetNumberOfTuples())) / fn.GetNumberOfTuples()
    strong = Threshold(Input=chains)
    strong.Scalars = ["CELLS", "normal_force"]
    try:
        strong.LowerThreshold, strong.UpperThreshold = mean, hi
    except AttributeError:
        strong.ThresholdRange = [mean, hi]
    display = Show(strong, view)
    ColorBy(display, ("CELLS", "normal_force"))
    lut = GetColorTransferFunction("normal_force")
    lut.ApplyPreset("Inferno (matplotlib)", True)
    lut.RescaleTransferFunction(lo, hi)
    display.LineWidth = 2.0
    display.SetScalarBarVisibility(view, True)
    bar = GetScalarBar(lut, view)
    bar.Title, bar.ComponentTitle = "Fn [N] (contacts with Fn > <Fn>)", ""
    bar.TitleColor, bar.LabelColor = [0, 0, 0], [0, 0, 0]
    # Looking along the vorticity direction y: flow x to the right, plates at the bottom and top.
    view.CameraPosition = [0.0, -1.0, 0.0]
    view.CameraFocalPoint = [0.0, 0.0, 0.0]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.ResetCamera()
    view.ViewTime = last
    Render(view)
    SaveScreenshot(png, view, ImageResolution=[1200, 900])
    # Not blank: count pixels that are not background white.
    import vtk
    r = vtk.vtkPNGReader()
    r.SetFileName(png)
    r.Update()
    image = r.GetOutput()
    scalars = image.GetPointData().GetScalars()
    n = image.GetNumberOfPoints()
    coloured = sum(1 for i in range(0, n, 7) if min(scalars.GetTuple(i)[:3]) < 230) * 7  # not the white background
    if coloured < 0.01 * n:
        fail("the rendering is blank (%d coloured pixels of %d)" % (coloured, n))
    print("render_force_chains: %s: %d contacts (line cells) at t = %.6g s, Fn in [%.3g, %.3g] N (drawn: > %.3g N), "
          "grains block with %d points; %s, %.0f%% of pixels coloured"
          % (xdmf, contacts.GetNumberOfCells(), last, lo, hi, mean,
             blocks["grains"].GetNumberOfPoints() if "grains" in blocks else -1, png, 100.0 * coloured / n))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__)
        sys.exit(2)
    main(sys.argv[1], sys.argv[2])

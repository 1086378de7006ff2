"""Render one snapshot of a polyoracle run off-screen with VTK, the way ParaView would show it.

    python scripts/vtk/render.py RUN_DIR STEM OUT.png [--color ARRAY|none] [--opacity X]

Reads RUN_DIR/vtk/STEM.vtu and RUN_DIR/vtk/STEM_contacts.vtu (golden/README.md, "VTK
snapshots"): the walls (`wall` = 1) as grey translucent solids, the other bodies coloured by
ARRAY (default `generation`, so that the pieces of a crushed grain stand out; `none`: one colour)
with the opacity X (default 1; below 1 the force chains inside show), and the contact
network as tubes whose radius and colour follow `normal_force`. Needs VTK's Python package
(PyPI `vtk`, with its off-screen EGL or OSMesa window); the tests do not use this script, it makes
the picture of docs/paraview.md.
"""

import argparse
import os

import vtk


def reader(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r


def threshold(port, array, lo, hi):
    t = vtk.vtkThreshold()
    t.SetInputConnection(port)
    t.SetInputArrayToProcess(0, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_CELLS, array)
    t.SetLowerThreshold(lo)
    t.SetUpperThreshold(hi)
    t.SetThresholdFunction(vtk.vtkThreshold.THRESHOLD_BETWEEN)
    g = vtk.vtkGeometryFilter()
    g.SetInputConnection(t.GetOutputPort())
    return g


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("stem")
    ap.add_argument("out")
    ap.add_argument("--color", default="generation")
    ap.add_argument("--opacity", type=float, default=1.0)
    a = ap.parse_args()
    bodies = reader(os.path.join(a.run, "vtk", a.stem + ".vtu"))
    ren = vtk.vtkRenderer()
    ren.SetBackground(1, 1, 1)

    grains = threshold(bodies.GetOutputPort(), "wall", 0, 0)
    grains.Update()
    m = vtk.vtkDataSetMapper()
    m.SetInputConnection(grains.GetOutputPort())
    if a.color == "none":
        m.ScalarVisibilityOff()
    else:
        lo, hi = grains.GetOutput().GetCellData().GetArray(a.color).GetRange()
        lut = vtk.vtkLookupTable()
        lut.SetHueRange(0.6, 0.0)
        lut.SetTableRange(lo, max(hi, lo + 1))
        lut.Build()
        m.SetScalarModeToUseCellFieldData()
        m.SelectColorArray(a.color)
        m.SetLookupTable(lut)
        m.SetScalarRange(lo, max(hi, lo + 1))
    actor = vtk.vtkActor()
    actor.SetMapper(m)
    actor.GetProperty().SetColor(0.85, 0.78, 0.65)
    actor.GetProperty().SetOpacity(a.opacity)
    actor.GetProperty().EdgeVisibilityOn()
    actor.GetProperty().SetEdgeColor(0.2, 0.2, 0.2)
    ren.AddActor(actor)

    walls = threshold(bodies.GetOutputPort(), "wall", 1, 1)
    wm = vtk.vtkDataSetMapper()
    wm.SetInputConnection(walls.GetOutputPort())
    wm.ScalarVisibilityOff()
    wa = vtk.vtkActor()
    wa.SetMapper(wm)
    wa.GetProperty().SetColor(0.7, 0.7, 0.7)
    wa.GetProperty().SetOpacity(0.25)
    ren.AddActor(wa)

    contacts = reader(os.path.join(a.run, "vtk", a.stem + "_contacts.vtu"))
    if contacts.GetOutput().GetNumberOfCells() > 0:
        c2p = vtk.vtkCellDataToPointData()
        c2p.SetInputConnection(contacts.GetOutputPort())
        geo = vtk.vtkGeometryFilter()
        geo.SetInputConnection(c2p.GetOutputPort())
        geo.Update()
        geo.GetOutput().GetPointData().SetActiveScalars("normal_force")
        tube = vtk.vtkTubeFilter()
        tube.SetInputConnection(geo.GetOutputPort())
        size = bodies.GetOutput().GetLength()
        tube.SetRadius(size * 0.002)
        tube.SetRadiusFactor(4)
        tube.SetVaryRadiusToVaryRadiusByScalar()
        tube.SetNumberOfSides(12)
        tm = vtk.vtkPolyDataMapper()
        tm.SetInputConnection(tube.GetOutputPort())
        tm.SetScalarModeToUsePointFieldData()
        tm.SelectColorArray("normal_force")
        flo, fhi = contacts.GetOutput().GetCellData().GetArray("normal_force").GetRange()
        tm.SetScalarRange(flo, fhi)
        ta = vtk.vtkActor()
        ta.SetMapper(tm)
        ren.AddActor(ta)
        bar = vtk.vtkScalarBarActor()
        bar.SetLookupTable(tm.GetLookupTable())
        bar.SetTitle("normal_force (N)")
        bar.SetNumberOfLabels(3)
        bar.GetTitleTextProperty().SetColor(0, 0, 0)
        bar.GetLabelTextProperty().SetColor(0, 0, 0)
        bar.SetWidth(0.12)
        ren.AddViewProp(bar)

    ren.ResetCamera()
    cam = ren.GetActiveCamera()
    cam.Elevation(-60)
    cam.Azimuth(30)
    cam.OrthogonalizeViewUp()
    ren.ResetCamera()
    cam.Zoom(1.3)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(800, 600)
    win.AddRenderer(ren)
    win.Render()
    img = vtk.vtkWindowToImageFilter()
    img.SetInput(win)
    img.Update()
    png = vtk.vtkPNGWriter()
    png.SetFileName(a.out)
    png.SetInputConnection(img.GetOutputPort())
    png.Write()
    print(f"scripts/vtk/render.py: {a.out}")


if __name__ == "__main__":
    main()

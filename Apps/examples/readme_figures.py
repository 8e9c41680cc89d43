"""Makes the README's pictures from the torso phantom with the BioMesh3D plugin.

    pvpython --force-offscreen-rendering Apps/examples/readme_figures.py OUT_DIR [DIMS]

Writes OUT_DIR/stair_step_surface.png (the stair-step surface, clipped open, coloured by
material pair), OUT_DIR/tet_cutaway.png (a crinkle cut through the tet mesh coloured by
material, like Figures 12 and 14 of the BioMesh3D paper) and OUT_DIR/scaled_jacobian.png (the
scaled-Jacobian histogram per material, like Figures 11 and 13). The plugin is loaded through
the `biomesh3d` module (PYTHONPATH=build/lib/python) or BIOMESH3D_PLUGIN.
"""
import os
import sys

import biomesh3d
from paraview import servermanager as sm
from paraview.simple import (Clip, CreateView, GetColorTransferFunction, GetScalarBar, Hide3DWidgets,
                             OutputPort, Render, SaveScreenshot, Show)

out = sys.argv[1]
dims = int(sys.argv[2]) if len(sys.argv) > 2 else 96
os.makedirs(out, exist_ok=True)
names = {1: "soft tissue", 2: "lungs", 3: "heart", 4: "spine", 5: "blood pool"}

r = biomesh3d.mesh_labels("phantom:torso:%d" % dims, kind="tet")
P = r.proxies
c = [dims / 2.0] * 3


def categorical(lut, values, labels, preset="Brewer Qualitative Set1"):
    lut.InterpretValuesAsCategories = 1
    lut.ApplyPreset(preset, True)
    ann = []
    for v, l in zip(values, labels):
        ann += [str(v), l]
    lut.Annotations = ann


def legend(lut, v, title):
    b = GetScalarBar(lut, v)
    b.Title = title
    b.ComponentTitle = ""
    b.DrawAnnotations = 1
    b.TitleColor = b.LabelColor = [0, 0, 0]
    b.TitleFontSize = 18
    b.LabelFontSize = 16
    b.ScalarBarLength = 0.5
    b.WindowLocation = "Any Location"
    b.Position = [0.85, 0.25]
    b.Visibility = 1


def render_view():
    v = CreateView("RenderView")
    v.ViewSize = [1000, 700]
    v.OrientationAxesVisibility = 0
    v.UseColorPaletteForBackground = 0
    v.Background = [1, 1, 1]
    return v


def camera(v):
    v.CameraFocalPoint = [c[0] + 0.12 * dims, c[1], c[2]]
    v.CameraPosition = [c[0] + 1.6 * dims, c[1] - 2.2 * dims, c[2] + 1.3 * dims]
    v.CameraViewUp = [0, 0, 1]
    v.ResetCamera()
    v.CameraParallelProjection = 0


# 1. Stair-step surface, clipped open so the interfaces inside show, coloured by material pair.
ss = P["stair-step surface"]
surf = sm.Fetch(ss)
mats = surf.GetCellData().GetArray("Materials")
pid = surf.GetCellData().GetArray("MaterialPair")
pairs = {}
for i in range(surf.GetNumberOfCells()):
    pairs[int(pid.GetValue(i))] = (int(mats.GetComponent(i, 0)), int(mats.GetComponent(i, 1)))
v = render_view()
clip = Clip(Input=ss)
clip.ClipType = "Plane"
clip.ClipType.Origin = c
clip.ClipType.Normal = [0, -1, 0]
clip.Crinkleclip = 1
d = Show(clip, v)
Hide3DWidgets(proxy=clip.ClipType)
d.ColorArrayName = ["CELLS", "MaterialPair"]
lut = GetColorTransferFunction("MaterialPair")
lbl = lambda m: "outside" if m == 0 else names.get(m, str(m))
keys = sorted(pairs)
categorical(lut, keys, ["%s / %s" % (lbl(pairs[k][0]), lbl(pairs[k][1])) for k in keys], "Brewer Qualitative Paired")
legend(lut, v, "interface")
camera(v)
Render(v)
SaveScreenshot(os.path.join(out, "stair_step_surface.png"), v, ImageResolution=[1000, 700])

# 2. Crinkle cut-away of the improved tet mesh, coloured by material, with the element edges.
v = render_view()
cut = Clip(Input=P["labels to tets"])
cut.ClipType = "Plane"
cut.ClipType.Origin = c
cut.ClipType.Normal = [0, -1, 0]
cut.Crinkleclip = 1
d = Show(cut, v)
Hide3DWidgets(proxy=cut.ClipType)
d.SetRepresentationType("Surface With Edges")
d.EdgeColor = [0.15, 0.15, 0.15]
d.ColorArrayName = ["CELLS", "Material"]
lut = GetColorTransferFunction("Material")
labels = sorted({int(m) for m in [r.mesh.GetCellData().GetArray("Material").GetValue(i)
                                  for i in range(r.mesh.GetNumberOfCells())]})
categorical(lut, labels, [names.get(m, str(m)) for m in labels])
legend(lut, v, "material")
camera(v)
Render(v)
SaveScreenshot(os.path.join(out, "tet_cutaway.png"), v, ImageResolution=[1000, 700])

# 3. Scaled-Jacobian histogram per material (bar chart of the Quality filter's third output).
chart = CreateView("XYBarChartView")
chart.ViewSize = [900, 500]
chart.LeftAxisTitle = "tetrahedra"
chart.BottomAxisTitle = "scaled Jacobian"
chart.ChartTitle = "Torso phantom %d^3: %d tets" % (dims, r.mesh.GetNumberOfCells())
hb = Show(OutputPort(P["labels to tets"], 2), chart)
series = ["Material %d" % m for m in labels]
hb.SeriesVisibility = series
hb.SeriesLabel = sum([[s, names.get(int(s.split()[1]), s)] for s in series], [])
Render(chart)
SaveScreenshot(os.path.join(out, "scaled_jacobian.png"), chart, ImageResolution=[900, 500])

sj = [q for q in r.quality if q["metric"] == "ScaledJacobian" and q["material"] == "all"][0]
print("figures in %s: %d tets, scaled Jacobian min %.3f avg %.3f" % (out, r.mesh.GetNumberOfCells(), sj["minimum"],
                                                                     sj["average"]))

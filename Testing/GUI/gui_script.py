# Runs inside the real ParaView GUI (paraview --script=gui_script.py --exit): loads the plugin,
# runs the tet pipeline on a phantom, shows a clipped mesh coloured by Material, saves a
# screenshot, and writes what it saw to $BIOMESH_GUI_RESULT (JSON) for the test driver.
import json
import os
import traceback

from paraview.simple import *  # noqa: F401,F403

result = {"ok": False}
try:
    LoadPlugin(os.environ["BIOMESH3D_PLUGIN"], ns=globals())
    src = BioMeshPhantom(PhantomType=1, Dimensions=[32, 32, 32])
    surf = BioMeshStairStepSurface(Input=src)
    fair = BioMeshFair(Input=surf)
    dec = BioMeshDecimate(Input=fair)
    tets = BioMeshTetrahedralize(Input=dec, KeepBoundary=1)
    q = BioMeshQuality(Input=tets)
    clip = Clip(Input=q)
    clip.ClipType = "Plane"
    clip.ClipType.Normal = [0, 1, 0]
    clip.ClipType.Origin = [16, 16, 16]
    clip.Crinkleclip = 1
    clip.Invert = 0  # keep y > 16; the camera looks at the cut from -y
    view = GetActiveViewOrCreate("RenderView")
    view.ViewSize = [640, 480]
    d = Show(clip, view)
    Hide3DWidgets(proxy=clip.ClipType)
    # No ColorBy: the mesh must come up coloured by Material on its own.
    result["default_colouring"] = [str(x) for x in d.ColorArrayName]
    ds = Show(dec, view)
    result["surface_colouring"] = [str(x) for x in ds.ColorArrayName]
    Hide(dec, view)
    chart = CreateView("XYBarChartView")
    hb = Show(OutputPort(q, 2), chart)
    result["histogram_x"] = str(hb.XArrayName).strip("'\"") if not hb.UseIndexForXAxis else "(index)"
    result["histogram_series"] = [str(s) for s in hb.SeriesVisibility]
    SetActiveView(view)
    d.SetScalarBarVisibility(view, True)
    view.CameraPosition = [16, -70, 40]
    view.CameraFocalPoint = [16, 16, 16]
    view.CameraViewUp = [0, 0, 1]
    view.ResetCamera()
    view.Background = [1, 1, 1]
    view.UseColorPaletteForBackground = 0
    Render(view)
    shot = os.environ["BIOMESH_GUI_SCREENSHOT"]
    SaveScreenshot(shot, view, ImageResolution=[640, 480])
    result["cells"] = tets.GetDataInformation().GetNumberOfCells()
    # The one-click recipe: listed in the BioMesh3D menu (the GUI builds its Filters menu from
    # the proxy's ShowInMenu hint), applied with its defaults, coloured by Material on its own.
    pxm = servermanager.ProxyManager()
    hints = pxm.GetPrototypeProxy("filters", "BioMeshLabelsToTets").GetHints()
    menu = hints.FindNestedElementByName("ShowInMenu") if hints else None
    result["oneclick_menu"] = menu.GetAttribute("category") if menu else None
    oneclick = BioMeshLabelsToTets(Input=src)
    od = Show(oneclick, view)
    result["oneclick_colouring"] = [str(x) for x in od.ColorArrayName]
    Hide(oneclick, view)
    result["oneclick_cells"] = oneclick.GetDataInformation().GetNumberOfCells()
    # What is on the picture: non-background pixels and distinct colours.
    from vtkmodules.vtkIOImage import vtkPNGReader
    r = vtkPNGReader()
    r.SetFileName(shot)
    r.Update()
    img = r.GetOutput()
    arr = img.GetPointData().GetScalars()
    n = arr.GetNumberOfTuples()
    nc = arr.GetNumberOfComponents()
    bg = tuple(int(arr.GetComponent(0, c)) for c in range(3))
    colours = {}
    covered = 0
    for i in range(0, n, 7):
        px = tuple(int(arr.GetComponent(i, c)) for c in range(3))
        if px != bg:
            covered += 1
            key = tuple(v // 32 for v in px)
            colours[key] = colours.get(key, 0) + 1
    result.update({"width": img.GetDimensions()[0], "height": img.GetDimensions()[1],
                   "coverage": covered / float((n + 6) // 7),
                   "colours": len([k for k, v in colours.items() if v > 20]), "ok": True})
except Exception:
    result["error"] = traceback.format_exc()
try:
    text = json.dumps(result)
except Exception:
    text = json.dumps({"ok": False, "error": traceback.format_exc()})
with open(os.environ["BIOMESH_GUI_RESULT"], "w") as f:
    f.write(text)

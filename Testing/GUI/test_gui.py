"""GUI smoke test: the real ParaView under Xvfb loads the plugin, meshes a phantom, screenshots.

Usage: python3 test_gui.py PARAVIEW PLUGIN WORK_DIR
Exits 0 when the screenshot shows the mesh, 1 on failure, and 77 (ctest SKIP_RETURN_CODE)
with a message when no X server can be started here.
"""
import json
import os
import shutil
import subprocess
import sys

paraview, plugin, work = sys.argv[1:4]
os.makedirs(work, exist_ok=True)
xvfb = shutil.which("xvfb-run")
if not xvfb or not shutil.which("Xvfb"):
    print("SKIPPED: xvfb-run / Xvfb not installed (apt-get install xvfb xauth), cannot start an X server")
    sys.exit(77)
probe = subprocess.run([xvfb, "-a", "true"], capture_output=True, text=True, timeout=60)
if probe.returncode != 0:
    print("SKIPPED: xvfb-run cannot start an X server here: %s" % probe.stderr.strip())
    sys.exit(77)

result = os.path.join(work, "gui_result.json")
shot = os.path.join(work, "gui_screenshot.png")
for f in (result, shot):
    if os.path.exists(f):
        os.remove(f)
env = dict(os.environ, BIOMESH3D_PLUGIN=plugin, BIOMESH_GUI_RESULT=result, BIOMESH_GUI_SCREENSHOT=shot,
           VTK_SMP_BACKEND_IN_USE="STDThread")
env.pop("PV_PLUGIN_PATH", None)
script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "gui_script.py")
p = subprocess.run([xvfb, "-a", "-s", "-screen 0 1280x1024x24", paraview, "--dr", "--script=" + script, "--exit"],
                   capture_output=True, text=True, env=env, timeout=600)
print("paraview exit status %d" % p.returncode)
if not os.path.exists(result):
    print(p.stdout[-3000:], p.stderr[-3000:])
    print("FAIL: the GUI script wrote no result")
    sys.exit(1)
r = json.load(open(result))
print(json.dumps({k: v for k, v in r.items() if k != "error"}))
fails = []
if not r.get("ok"):
    fails.append("the script failed in the GUI:\n" + r.get("error", ""))
else:
    if r["cells"] < 1000:
        fails.append("the tet mesh has only %d cells" % r["cells"])
    if not (r["width"] == 640 and r["height"] == 480):
        fails.append("screenshot size %dx%d" % (r["width"], r["height"]))
    if r["coverage"] < 0.05:
        fails.append("the screenshot is (nearly) blank: %.1f%% covered" % (100 * r["coverage"]))
    if r["colours"] < 4:
        fails.append("the screenshot shows %d colours, expected the materials' colours" % r["colours"])
    if r["default_colouring"] != ["CELLS", "Material"]:
        fails.append("tets not coloured by Material by default: %s" % r["default_colouring"])
    if r["surface_colouring"] != ["CELLS", "MaterialPair"]:
        fails.append("surface not coloured by material pair by default: %s" % r["surface_colouring"])
    if r["histogram_x"] != "bin_extents" or "All" not in r["histogram_series"] or \
            any(s.startswith("bin_") for s in r["histogram_series"]):
        fails.append("the histogram bar chart: x %s, series %s" % (r["histogram_x"], r["histogram_series"]))
    if r["oneclick_menu"] != "BioMesh3D" or r["oneclick_cells"] < 1000:
        fails.append("BioMesh Labels To Tets: menu %s, %d tets" % (r["oneclick_menu"], r["oneclick_cells"]))
    if r["oneclick_colouring"] != ["CELLS", "Material"]:
        fails.append("BioMesh Labels To Tets not coloured by Material by default: %s" % r["oneclick_colouring"])
if p.returncode != 0:
    fails.append("paraview exited with status %d" % p.returncode)
for f in fails:
    print("FAIL: " + f)
if not fails:
    print("ok   ParaView GUI: plugin loaded, %d tets, screenshot %.0f%% covered with %d colours"
          % (r["cells"], 100 * r["coverage"], r["colours"]))
sys.exit(1 if fails else 0)

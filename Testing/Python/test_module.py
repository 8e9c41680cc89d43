"""The pvpython module `biomesh3d` and `pvpython -m biomesh3d` against the C++ CLI.

Usage: python3 test_module.py PVPYTHON BIOMESH3D MODULE_DIR WORK_DIR
The module and the CLI build the same pipeline with the same defaults, so for the same input
they must write byte-identical solver files and the same quality table.
"""
import json
import os
import subprocess
import sys

pvpython, cli, moddir, work = sys.argv[1:5]
os.makedirs(work, exist_ok=True)
env = dict(os.environ, PYTHONPATH=moddir, VTK_SMP_BACKEND_IN_USE="STDThread")
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def path(f):
    return os.path.join(work, f)


def pv(*args, expect=0):
    p = subprocess.run([pvpython, "--force-offscreen-rendering"] + [str(a) for a in args],
                       capture_output=True, text=True, env=env)
    if p.returncode != expect:
        print(p.stdout, p.stderr)
        failures.append("pvpython exit %d for %s" % (p.returncode, args))
    return p


def run_cli(*args):
    p = subprocess.run([cli] + [str(a) for a in args], capture_output=True, text=True, env=env)
    if p.returncode != 0:
        print(p.stdout, p.stderr)
        failures.append("cli exit %d for %s" % (p.returncode, args))
    return p


def same_quality(a, b):
    if len(a) != len(b):
        return False
    for x, y in zip(a, b):
        if (x["metric"], x["material"], x["cells"]) != (y["metric"], y["material"], y["cells"]):
            return False
        for k in ("minimum", "average", "maximum"):
            if abs(x[k] - y[k]) > 1e-8 * max(1.0, abs(y[k])):
                return False
    return True


# 1. pvpython -m biomesh3d and the CLI: same mesh, same quality (phantom and NRRD file input).
run_cli("phantom", "torso", "-o", path("torso.nrrd"), "--dims", "32")
for name, inp, extra in (("phantom", "phantom:torso:24", []), ("nrrd", path("torso.nrrd"), ["--resample", "2"]),
                         ("blocks", path("torso.nrrd"), ["--blocks", "2"])):
    pv("-m", "biomesh3d", "tet", inp, "-o", path(name + "_pv.msh"), "--report", path(name + "_pv.json"), *extra)
    run_cli("tet", inp, "-o", path(name + "_cli.msh"), "--report", path(name + "_cli.json"), *extra)
    try:
        a = json.load(open(path(name + "_pv.json")))
        b = json.load(open(path(name + "_cli.json")))
        same_file = open(path(name + "_pv.msh"), "rb").read() == open(path(name + "_cli.msh"), "rb").read()
    except OSError as e:
        a, b, same_file = {"quality": []}, {"quality": [1]}, False
        print(e)
    check(same_file, "%s: pvpython -m biomesh3d and the CLI write byte-identical .msh files" % name)
    check(same_quality(a["quality"], b["quality"]), "%s: same quality table (%d rows)" % (name, len(a["quality"])))

# 1b. The one-click filter BioMesh Labels To Tets with every default, as a GUI user applies it:
# the same .msh file and the same quality table as the CLI.
oneclick = path("oneclick.py")
with open(oneclick, "w") as f:
    f.write(r'''
import json, sys
from paraview import simple
from paraview import servermanager as sm
import biomesh3d
biomesh3d.load_plugin()
src = simple.BioMeshPhantom(PhantomType=1, Dimensions=[24, 24, 24], Spacing=[1, 1, 1])
tets = simple.BioMeshLabelsToTets(Input=src)
simple.SaveData(sys.argv[1], proxy=tets)
t = sm.Fetch(tets, idx=1)
rows = []
for r in range(t.GetNumberOfRows()):
    rows.append({"metric": t.GetValueByName(r, "Metric").ToString(), "material": t.GetValueByName(r, "Material").ToString(),
                 "cells": int(t.GetValueByName(r, "Cells").ToLongLong()), "minimum": t.GetValueByName(r, "Minimum").ToDouble(),
                 "average": t.GetValueByName(r, "Average").ToDouble(), "maximum": t.GetValueByName(r, "Maximum").ToDouble()})
json.dump({"quality": rows}, open(sys.argv[2], "w"))
''')
pv(oneclick, path("oneclick.msh"), path("oneclick.json"))
try:
    same_file = open(path("oneclick.msh"), "rb").read() == open(path("phantom_cli.msh"), "rb").read()
    a = json.load(open(path("oneclick.json")))["quality"]
    b = json.load(open(path("phantom_cli.json")))["quality"]
except OSError as e:
    same_file, a, b = False, [], [1]
    print(e)
check(same_file, "one-click BioMesh Labels To Tets with its defaults writes the CLI's .msh byte for byte")
check(same_quality(a, b), "one-click filter: the CLI's quality table (%d rows)" % len(a))

# 2. The module API from a pvpython script: result, formats, errors.
script = path("api.py")
with open(script, "w") as f:
    f.write(r'''
import os, sys
import biomesh3d
from biomesh3d import mesh_labels, PipelineError
work = sys.argv[1]
fails = []
def check(c, w):
    print(("ok   " if c else "FAIL ") + w)
    if not c: fails.append(w)
r = mesh_labels("phantom:spheres:20", kind="tet", out=os.path.join(work, "spheres.inp"))
check(r.mesh.GetNumberOfCells() > 500, "mesh_labels returns the tet mesh (%d cells)" % r.mesh.GetNumberOfCells())
check(r.mesh.GetCellData().GetArray("Material") is not None and r.mesh.GetCellData().GetArray("ScaledJacobian") is not None,
      "the mesh carries Material and quality arrays")
allsj = [q for q in r.quality if q["metric"] == "ScaledJacobian" and q["material"] == "all"]
check(len(allsj) == 1 and allsj[0]["cells"] == r.mesh.GetNumberOfCells() and allsj[0]["minimum"] > 0,
      "quality table: scaled Jacobian over all cells, none inverted")
check(sum(r.histogram["All"]) == r.mesh.GetNumberOfCells(), "histogram counts every cell")
check(os.path.getsize(os.path.join(work, "spheres.inp")) > 1000, "out= writes the Abaqus file")
check(set(r.proxies) >= {"stair-step surface", "labels to tets"}, "stage proxies returned")
s = mesh_labels("phantom:torso:20", kind="surface", out=os.path.join(work, "torso.vtp"))
check(s.mesh.GetCellData().GetArray("Materials") is not None and s.mesh.GetNumberOfCells() > 100, "kind='surface'")
def raises(f, exc, text, what):
    try:
        f()
    except exc as e:
        check(text in str(e), what + ": " + str(e))
        return
    check(False, what + ": no exception")
raises(lambda: mesh_labels("/nonexistent/seg.nrrd"), PipelineError, "cannot read", "missing file")
raises(lambda: mesh_labels("phantom:nosuch"), PipelineError, "unknown phantom", "unknown phantom")
raises(lambda: mesh_labels("phantom:torso:20", kind="prism"), ValueError, "kind", "bad kind")
raises(lambda: mesh_labels("phantom:torso:20", keep=[99]), PipelineError, "single label", "nothing left after keep")
raises(lambda: mesh_labels("phantom:torso:20", out="/nonexistent/dir/x.msh"), PipelineError, "cannot write", "unwritable out")
sys.exit(1 if fails else 0)
''')
p = pv(script, work)
print(p.stdout)
check(p.returncode == 0, "module API script")

# 3. Bad arguments to pvpython -m biomesh3d.
p = pv("-m", "biomesh3d", "tet", "phantom:torso:16", expect=2)
check("-o" in p.stderr, "missing -o: usage error")
p = pv("-m", "biomesh3d", "tet", "/nonexistent.nrrd", "-o", path("x.msh"), expect=1)
check("cannot read" in p.stderr and "Traceback" not in p.stderr, "missing input: one clear line, no traceback")

if failures:
    print("%d FAILED" % len(failures))
    sys.exit(1)
print("all passed")

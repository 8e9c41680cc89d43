"""pvpython test: load the BioMesh3D plugin and run every proxy through paraview.simple.

Usage: pvpython --force-offscreen-rendering test_plugin.py PLUGIN.so DATA_DIR
"""
import math
import sys

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm

plugin, data_dir = sys.argv[1], sys.argv[2]
LoadPlugin(plugin, remote=False, ns=globals())

failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


# Every proxy is there.
for name in ("BioMeshPhantom", "BioMeshStairStepSurface", "BioMeshFair", "BioMeshDecimate",
             "BioMeshSurfaceCheck", "BioMeshFillHoles", "BioMeshEditSurface", "BioMeshTetrahedralize",
             "BioMeshImproveMesh", "BioMeshQuality"):
    check(name in globals(), "proxy %s is available from paraview.simple" % name)

# The whole pipeline on a phantom, without updating in between (as a script would).
phantom = BioMeshPhantom(PhantomType="Torso", Dimensions=[40, 40, 36], Spacing=[1.0, 1.0, 1.25])
surface = BioMeshStairStepSurface(Input=phantom)
tets = BioMeshTetrahedralize(Input=surface)
quality = BioMeshQuality(Input=tets)
quality.UpdatePipeline()

s = sm.Fetch(surface)
mat2 = s.GetCellData().GetArray("Materials")
check(mat2 is not None and mat2.GetNumberOfComponents() == 2, "surface has cell array Materials with 2 components")
check(s.GetNumberOfCells() > 1000, "surface has %d triangles" % s.GetNumberOfCells())
pairs = set()
for c in range(s.GetNumberOfCells()):
    lo, hi = mat2.GetTuple2(c)
    check_pair = lo < hi
    if not check_pair:
        failures.append("Materials not sorted at face %d" % c)
        break
    pairs.add((int(lo), int(hi)))
check((2, 3) in pairs and (1, 2) in pairs and (3, 5) in pairs, "interfaces lung|heart, tissue|lung, heart|blood present")

m = sm.Fetch(tets)
mat = m.GetCellData().GetArray("Material")
check(mat is not None and mat.GetNumberOfComponents() == 1, "tet mesh has cell array Material")
labels = set(int(mat.GetValue(i)) for i in range(m.GetNumberOfCells()))
check(labels == {1, 2, 3, 4, 5}, "tet labels are the torso's: %s" % sorted(labels))
check(all(m.GetCellType(i) == 10 for i in range(0, m.GetNumberOfCells(), 97)), "cells are tetrahedra")

q = sm.Fetch(quality)
for name in ("ScaledJacobian", "AspectRatio", "Shape", "Volume", "MinDihedralAngle", "MaxDihedralAngle"):
    check(q.GetCellData().GetArray(name) is not None, "quality array %s" % name)
vol = q.GetCellData().GetArray("Volume")
check(min(vol.GetValue(i) for i in range(vol.GetNumberOfTuples())) > 0, "no tet with non-positive volume")

table = sm.Fetch(quality, idx=1)
check(table.GetNumberOfRows() == 6 * 6, "quality table has 6 metrics x (all + 5 materials) rows")
col = table.GetColumnByName("Metric")
check(col is not None and col.GetValue(0) == "ScaledJacobian", "table column Metric")
avg = table.GetColumnByName("Average").GetValue(0)
check(0.3 < avg <= 1.0, "average scaled Jacobian %.3f is plausible" % avg)
hist = sm.Fetch(quality, idx=2)
total = sum(hist.GetColumnByName("All").GetValue(r) for r in range(hist.GetNumberOfRows()))
check(total == m.GetNumberOfCells(), "histogram counts every tet")

# Volume per material equals the voxel volume (stair-step surfaces are exact).
img = sm.Fetch(phantom)
arr = img.GetPointData().GetArray("Labels")
voxels = {}
for i in range(arr.GetNumberOfTuples()):
    voxels[int(arr.GetValue(i))] = voxels.get(int(arr.GetValue(i)), 0) + 1
tetvol = {}
for i in range(vol.GetNumberOfTuples()):
    k = int(mat.GetValue(i))
    tetvol[k] = tetvol.get(k, 0.0) + vol.GetValue(i)
for k in sorted(tetvol):
    want = voxels[k] * 1.25
    check(abs(tetvol[k] - want) <= 0.005 * want, "material %d volume %.2f vs voxels %.2f" % (k, tetvol[k], want))

# A NRRD file from Data/ through ParaView's own reader.
reader = OpenDataFile(data_dir + "/torso_32.nrrd")
rs = BioMeshStairStepSurface(Input=reader)
rt = BioMeshTetrahedralize(Input=rs)
rt.UpdatePipeline()
rimg = sm.Fetch(reader)
check(abs(rimg.GetSpacing()[0] - 1.5) < 1e-12, "ParaView reads the NRRD spacing 1.5")
check(rt.GetDataInformation().GetNumberOfCells() > 0, "NRRD -> stair-step -> tets in ParaView")

# The surface improvement chain: fair, decimate, check, tets with the boundary kept.
faired = BioMeshFair(Input=surface)
decimated = BioMeshDecimate(Input=faired, TargetReduction=0.8)
checked = BioMeshSurfaceCheck(Input=decimated)
smooth = BioMeshTetrahedralize(Input=decimated, KeepBoundary=1)
smooth.UpdatePipeline()
checked.UpdatePipeline()
dsurf = sm.Fetch(decimated)
check(dsurf.GetNumberOfCells() < 0.3 * s.GetNumberOfCells(), "decimated to %d triangles" % dsurf.GetNumberOfCells())
check(dsurf.GetCellData().GetArray("Materials") is not None, "decimated surface keeps Materials")
check(sm.Fetch(faired).GetPointData().GetArray("VertexKind") is not None, "fair adds VertexKind")
summary = sm.Fetch(checked, idx=1)
blocking = sum(summary.GetColumnByName("Count").GetValue(r) * summary.GetColumnByName("BlocksTetGen").GetValue(r)
               for r in range(summary.GetNumberOfRows()))
check(blocking == 0, "the surface check finds nothing that blocks TetGen")
check(smooth.GetDataInformation().GetNumberOfCells() > 0, "tets from the decimated surface")
improved = BioMeshImproveMesh(Input=smooth)
iq = BioMeshQuality(Input=improved)
iq.UpdatePipeline()
it = sm.Fetch(iq, idx=1)
check(it.GetColumnByName("Minimum").GetValue(0) > 0, "improved mesh has no inverted tets")
edited = BioMeshEditSurface(Input=decimated, DeleteCells=[0, 1])
filled = BioMeshFillHoles(Input=edited)
filled.UpdatePipeline()
check(filled.GetDataInformation().GetNumberOfCells() >= dsurf.GetNumberOfCells() - 2, "edit then fill holes")

# Save Data offers the solver formats by extension; Exodus reads back with a block per material.
import os  # noqa: E402
import tempfile  # noqa: E402
tmp = tempfile.mkdtemp()
for ext in ("msh", "inp", "mesh", "exo"):
    f = os.path.join(tmp, "torso." + ext)
    SaveData(f, proxy=tets)
    check(os.path.exists(f) and os.path.getsize(f) > 1000, "SaveData writes .%s" % ext)
exo = OpenDataFile(os.path.join(tmp, "torso.exo"))
exo.UpdatePipeline()
blocks = list(exo.GetProperty("ElementBlocks")) if exo.GetProperty("ElementBlocks") else []
blocks = [b for b in blocks if isinstance(b, str) and not b.isdigit()]
nblocks = len(set(blocks))
check(nblocks == 5, "Exodus file read back by ParaView with %d element blocks (5 materials): %s" % (nblocks, blocks))
check(exo.GetDataInformation().GetNumberOfCells() == tets.GetDataInformation().GetNumberOfCells(),
      "Exodus read-back has as many elements as the mesh")
# Side sets: every boundary and interface face of the mesh, with the right side numbers (the
# faces ParaView rebuilds from (element, side) must be exactly the mesh's material faces).
tg = sm.Fetch(tets)
mat = tg.GetCellData().GetArray("Material")
tp = tg.GetPoints()
owner = {}
for c in range(tg.GetNumberOfCells()):
    ids = [tg.GetCell(c).GetPointId(i) for i in range(4)]
    for f in ((0, 1, 3), (1, 2, 3), (2, 0, 3), (0, 2, 1)):
        key = tuple(sorted(ids[i] for i in f))
        owner.setdefault(key, []).append(int(mat.GetValue(c)))
def pkey(x):
    return tuple(round(v, 5) for v in x)
expected = set()
for key, ms in owner.items():
    if len(ms) == 1 or ms[0] != ms[1]:
        expected.add(tuple(sorted(pkey(tp.GetPoint(i)) for i in key)))
sidesets = [n for n in exo.GetProperty("SideSetInfo") if not n.isdigit()]
check(len(sidesets) > 5 and "boundary_material_1" in sidesets, "Exodus side sets named per boundary/interface: %s" % sidesets)
exo.ElementBlocks = []
exo.SideSets = sidesets
exo.UpdatePipeline()
got = set()
ntri = 0
sides = sm.Fetch(MergeBlocks(Input=exo))
for c in range(sides.GetNumberOfCells()):
    cell = sides.GetCell(c)
    ntri += 1
    got.add(tuple(sorted(pkey(sides.GetPoint(cell.GetPointId(i))) for i in range(cell.GetNumberOfPoints()))))
check(ntri == len(expected) and got == expected,
      "Exodus side sets hold exactly the %d boundary/interface faces (read %d, %d distinct)" % (len(expected), ntri, len(got)))

# Surface nets: smooth, same faces as the stair-step surface, straight into TetGen.
nets = BioMeshSurfaceNets(Input=BioMeshPhantom(Dimensions=[32, 28, 24]))
nets.UpdatePipeline()
nt = BioMeshTetrahedralize(Input=nets)
nt.UpdatePipeline()
check(nets.GetDataInformation().GetNumberOfCells() > 1000 and nt.GetDataInformation().GetNumberOfCells() > 1000
      and nets.NumberOfIterations == 64,
      "BioMesh Surface Nets: %d triangles -> %d tets" % (nets.GetDataInformation().GetNumberOfCells(),
                                                         nt.GetDataInformation().GetNumberOfCells()))

# Hexes: from labels, and layers along a bumpy ellipsoid (a skull-like surface).
hx = BioMeshHexFromLabels(Input=BioMeshPhantom(Dimensions=[24, 24, 24]), ResampleFactor=2)
hx.UpdatePipeline()
check(hx.GetDataInformation().GetNumberOfCells() > 100, "BioMesh Hex From Labels: %d hexes" % hx.GetDataInformation().GetNumberOfCells())
# The grid is a plain image (voxel cells, one material): 16 x 14 x 12 unit cells.
skull = BioMeshEllipsoid(Radii=[5.4, 4, 3.3], BumpAmplitude=0.03, Subdivisions=3)
grid = Wavelet(WholeExtent=[-8, 8, -7, 7, -6, 6])
layers = BioMeshHexLayerInsertion(Input=grid, Surface=skull, Keep=1)
lq = BioMeshQuality(Input=layers)
lq.UpdatePipeline()
lt = sm.Fetch(lq, idx=1)
check(layers.GetDataInformation().GetNumberOfCells() > 200 and lt.GetValueByName(0, "Minimum").ToDouble() > 0,
      "BioMesh Hex Layer Insertion: %d hexes, min scaled Jacobian %.3f" % (layers.GetDataInformation().GetNumberOfCells(),
                                                                          lt.GetValueByName(0, "Minimum").ToDouble()))

# Refinement from pvpython: hexes around a sphere (automatic scheme), tets of one material.
rh = BioMeshRefineHex(Input=hx, Spheres=[12, 12, 12, 3])
rh.UpdatePipeline()
check(hx.GetDataInformation().GetNumberOfCells() < rh.GetDataInformation().GetNumberOfCells() < 10 * hx.GetDataInformation().GetNumberOfCells()
      and rh.Scheme == "Automatic" and rh.MarkArrayName == "",
      "BioMesh Refine Hex: %d -> %d hexes" % (hx.GetDataInformation().GetNumberOfCells(), rh.GetDataInformation().GetNumberOfCells()))
rt = BioMeshRefineTet(Input=nt, Materials=[3], NumberOfLevels=1)
rt.UpdatePipeline()
check(nt.GetDataInformation().GetNumberOfCells() < rt.GetDataInformation().GetNumberOfCells() < 4 * nt.GetDataInformation().GetNumberOfCells(),
      "BioMesh Refine Tet: %d -> %d tets" % (nt.GetDataInformation().GetNumberOfCells(), rt.GetDataInformation().GetNumberOfCells()))
et = BioMeshTetrahedralize(Input=nets, Electrodes=[16.2, 14.1, 12.3, 2.0, 0.8])
et.UpdatePipeline()
check(et.GetDataInformation().GetNumberOfCells() > nt.GetDataInformation().GetNumberOfCells(),
      "BioMesh Tetrahedralize with an electrode: %d tets" % et.GetDataInformation().GetNumberOfCells())

# Bad input must fail cleanly, not crash: a surface without Materials.
sph = Sphere()
bad = BioMeshTetrahedralize(Input=sph)
bad.UpdatePipeline()
check(bad.GetDataInformation().GetNumberOfCells() == 0, "a surface without Materials gives an empty result, no crash")

# Properties with their documented defaults.
check(abs(tets.RadiusEdgeRatio[0] - 1.414) < 1e-12 if hasattr(tets.RadiusEdgeRatio, "__getitem__") else abs(tets.RadiusEdgeRatio - 1.414) < 1e-12,
      "RadiusEdgeRatio default 1.414")
check(surface.BackgroundLabel == 0 and surface.ResampleFactor == 1, "stair-step defaults")

if failures:
    print("%d FAILED" % len(failures))
    sys.exit(1)
print("all passed")

"""pvpython check_pieces.py MESH.pvtu|.vtu: one distributed tet mesh, merged by its global ids.

Reads every piece, merges the nodes by GlobalPointIds (by index for a mesh without them) and
prints one JSON object: pieces, tets, nodes, nodes shared by two or more pieces, duplicate nodes
(two ids at one position), nodes whose pieces disagree on the position, faces in more than two
tets, inverted tets, the boundary area (faces in one tet), the tet volume per material, the
smallest scaled Jacobian and dihedral angle of the tets that touch a shared node ("seam") and of
the others ("rest"), and the voxel volume per material the filter reported (field data).
"""
import json
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy as v2n
from vtkmodules.vtkFiltersVerdict import vtkMeshQuality
from vtkmodules.vtkIOXML import vtkXMLPUnstructuredGridReader, vtkXMLUnstructuredGridReader

path = sys.argv[1]
if path.endswith(".pvtu"):
    import xml.etree.ElementTree as ET
    import os
    root = ET.parse(path).getroot()
    files = [os.path.join(os.path.dirname(path), p.get("Source")) for p in root.iter("Piece")]
else:
    files = [path]

pieces = []
for f in files:
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(f)
    r.Update()
    pieces.append(r.GetOutput())

points = {}     # global id -> position
owners = {}     # global id -> pieces that use it
disagree = 0
cells, mats, sj, dih = [], [], [], []
voxel_volume = {}
for k, g in enumerate(pieces):
    if g.GetNumberOfCells() == 0:
        continue
    P = v2n(g.GetPoints().GetData())
    ids_arr = g.GetPointData().GetArray("GlobalPointIds")
    ids = v2n(ids_arr) if ids_arr is not None else np.arange(len(P))
    for i, gid in enumerate(ids.tolist()):
        if gid in points:
            if not np.array_equal(points[gid], P[i]):
                disagree += 1
            owners[gid].add(k)
        else:
            points[gid] = P[i].copy()
            owners[gid] = {k}
    C = v2n(g.GetCells().GetConnectivityArray()).reshape(-1, 4)
    cells.append(ids[C])
    mats.append(v2n(g.GetCellData().GetArray("Material")))
    for name, store in (("ScaledJacobian", sj), ("MinAngle", dih)):
        q = vtkMeshQuality()
        q.SetInputData(g)
        getattr(q, "SetTetQualityMeasureTo" + name)()
        q.Update()
        store.append(v2n(q.GetOutput().GetCellData().GetArray("Quality")))
    fd = g.GetFieldData()
    if fd.GetArray("MaterialLabels") is not None and not voxel_volume:
        labels = v2n(fd.GetArray("MaterialLabels"))
        vv = v2n(fd.GetArray("MaterialVoxelVolume"))
        voxel_volume = {str(int(l)): float(v) for l, v in zip(labels, vv)}

C = np.concatenate(cells)
M = np.concatenate(mats)
SJ = np.concatenate(sj)
DIH = np.concatenate(dih)
gids = np.array(sorted(points))
index = {g: i for i, g in enumerate(gids.tolist())}
X = np.array([points[g] for g in gids.tolist()])
Cl = np.vectorize(index.get)(C)
_, counts = np.unique(X, axis=0, return_counts=True)
duplicates = int((counts - 1).sum())
F = np.sort(np.concatenate([Cl[:, [1, 2, 3]], Cl[:, [0, 2, 3]], Cl[:, [0, 1, 3]], Cl[:, [0, 1, 2]]]), axis=1)
uf, fc = np.unique(F, axis=0, return_counts=True)
b = uf[fc == 1]
area = float(np.linalg.norm(np.cross(X[b[:, 1]] - X[b[:, 0]], X[b[:, 2]] - X[b[:, 0]]), axis=1).sum() / 2)
a, bb, c, d = (X[Cl[:, i]] for i in range(4))
vol = np.einsum("ij,ij->i", np.cross(bb - a, c - a), d - a) / 6.0
shared = np.array([len(owners[g]) > 1 for g in gids.tolist()])
seam = shared[Cl].any(axis=1)
volumes = {}
for m in np.unique(M):
    volumes[str(int(m))] = float(vol[M == m].sum())
print(json.dumps({
    "pieces": len(pieces), "tets": int(len(C)), "nodes": int(len(X)), "shared_nodes": int(shared.sum()),
    "duplicates": duplicates, "disagreeing_nodes": disagree, "overshared_faces": int((fc > 2).sum()),
    "inverted": int((vol <= 0).sum()), "boundary_area": area, "volumes": volumes, "voxel_volumes": voxel_volume,
    "seam_tets": int(seam.sum()),
    "seam_sj": float(SJ[seam].min()) if seam.any() else None,
    "seam_dihedral": float(DIH[seam].min()) if seam.any() else None,
    "rest_sj": float(SJ[~seam].min()), "rest_dihedral": float(DIH[~seam].min()),
}))

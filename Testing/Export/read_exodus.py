"""Reads an Exodus file with ParaView's reader and dumps what it found as JSON.

Usage: pvpython read_exodus.py FILE.exo OUT.json
Writes {"blocks": [...], "elements": N, "sidesets": [...], "nodesets": [...],
        "faces": [[sorted rounded corner coordinates], ...]} (faces from all side sets).
"""
import json
import sys

from paraview import servermanager as sm
from paraview.simple import MergeBlocks, OpenDataFile

path, out = sys.argv[1], sys.argv[2]
names = lambda prop: [n for n in (r.GetProperty(prop) or []) if not n.isdigit()]
r = OpenDataFile(path)
r.UpdatePipeline()
res = {"blocks": names("ElementBlocks"), "elements": r.GetDataInformation().GetNumberOfCells(),
       "sidesets": names("SideSetInfo"), "nodesets": names("NodeSetInfo")}
r.ElementBlocks = []
r.SideSets = res["sidesets"]
r.UpdatePipeline()
d = sm.Fetch(MergeBlocks(Input=r))
faces = []
for c in range(d.GetNumberOfCells()):
    cell = d.GetCell(c)
    faces.append(sorted([round(v, 5) for v in d.GetPoint(cell.GetPointId(i))] for i in range(cell.GetNumberOfPoints())))
res["faces"] = faces
with open(out, "w") as f:
    json.dump(res, f)

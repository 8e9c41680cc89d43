"""Checks shared by the pvpython hex tests (the real skull, the head phantom): running the CLI,
reading surfaces, and the conformity, quality and volume figures of a hex mesh."""
import subprocess
import sys
import time

from vtkmodules.vtkFiltersCore import vtkImplicitPolyDataDistance, vtkMassProperties, vtkTriangleFilter
from vtkmodules.vtkFiltersVerdict import vtkMeshQuality
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLUnstructuredGridReader

HEX_FACES = ((0, 4, 7, 3), (1, 2, 6, 5), (0, 1, 5, 4), (3, 7, 6, 2), (0, 3, 2, 1), (4, 5, 6, 7))


def run(exe, *args):
    """Runs biomesh3d with args; prints the command, exit code and time, and the output's tail
    when it fails."""
    t0 = time.time()
    p = subprocess.run([exe] + [str(a) for a in args], capture_output=True, text=True)
    print("$ biomesh3d %s -> exit %d in %.1f s" % (" ".join(str(a) for a in args), p.returncode,
                                                  time.time() - t0))
    if p.returncode != 0:
        sys.stdout.write(p.stdout[-3000:])
        sys.stderr.write(p.stderr[-3000:])
    return p


def read_surface(path):
    """A .vtp surface as triangles."""
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    t = vtkTriangleFilter()
    t.SetInputData(r.GetOutput())
    t.Update()
    return t.GetOutput()


def enclosed(surf):
    mp = vtkMassProperties()
    mp.SetInputData(surf)
    mp.Update()
    return mp.GetVolume()


def read_hexes(path):
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def conformity_failures(g, what=""):
    """Faces in more than two hexes, and faces of one hex that are not on the grid's outer box."""
    n = g.GetNumberOfCells()
    pts = g.GetPoints()
    bounds = g.GetBounds()
    conn = g.GetCells().GetConnectivityArray()
    faces = {}
    for c in range(n):
        ids = [conn.GetValue(8 * c + k) for k in range(8)]
        for f in HEX_FACES:
            key = tuple(sorted(ids[k] for k in f))
            faces[key] = faces.get(key, 0) + 1
    failures = []
    over = sum(1 for v in faces.values() if v > 2)
    if over:
        failures.append("%s%d faces in more than two hexes" % (what, over))
    tol = 1e-6 * (bounds[1] - bounds[0])
    inner_open = 0
    for key, count in faces.items():
        if count == 1:
            on_box = False
            for a in range(3):
                vals = [pts.GetPoint(v)[a] for v in key]
                on_box |= all(abs(x - bounds[2 * a]) < tol for x in vals) or \
                    all(abs(x - bounds[2 * a + 1]) < tol for x in vals)
            inner_open += 0 if on_box else 1
    if inner_open:
        failures.append("%s%d faces of one hex inside the grid" % (what, inner_open))
    return failures


def cell_measure(g, measure):
    """Verdict's hex `measure` ("ScaledJacobian", "Volume") per cell, as a list."""
    q = vtkMeshQuality()
    q.SetInputData(g)
    getattr(q, "SetHexQualityMeasureTo" + measure)()
    q.Update()
    a = q.GetOutput().GetCellData().GetArray("Quality")
    return [a.GetValue(c) for c in range(g.GetNumberOfCells())]


def surface_nodes_off(g, surfaces):
    """The nodes marked OnSurface, and the largest distance of one of them from the nearest of
    `surfaces`."""
    dists = []
    for surf in surfaces:
        d = vtkImplicitPolyDataDistance()
        d.SetInput(surf)
        dists.append(d)
    pts = g.GetPoints()
    on = g.GetPointData().GetArray("OnSurface")
    worst, count = 0.0, 0
    for v in range(g.GetNumberOfPoints()):
        if on.GetValue(v):
            count += 1
            x = pts.GetPoint(v)
            worst = max(worst, min(abs(d.EvaluateFunction(x)) for d in dists))
    return count, worst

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


def surface_nodes_off(g, surfaces, mark=None):
    """The nodes marked OnSurface (with the value `mark` when given, any non-zero otherwise),
    and the largest distance of one of them from the nearest of `surfaces`."""
    dists = []
    for surf in surfaces:
        d = vtkImplicitPolyDataDistance()
        d.SetInput(surf)
        dists.append(d)
    pts = g.GetPoints()
    on = g.GetPointData().GetArray("OnSurface")
    worst, count = 0.0, 0
    for v in range(g.GetNumberOfPoints()):
        value = on.GetValue(v)
        if (value == mark) if mark is not None else value:
            count += 1
            x = pts.GetPoint(v)
            worst = max(worst, min(abs(d.EvaluateFunction(x)) for d in dists))
    return count, worst


def pinches(surf):
    """The non-manifold edges (more than two triangles) and vertices (triangles in more than one
    fan joined across manifold edges) of a triangle surface, as segments (a, b); a vertex is
    (a, a)."""
    tris = [[surf.GetCell(c).GetPointId(k) for k in range(3)]
            for c in range(surf.GetNumberOfCells())]
    edges = {}
    for t, tri in enumerate(tris):
        for k in range(3):
            a, b = tri[k], tri[(k + 1) % 3]
            edges.setdefault((min(a, b), max(a, b)), []).append(t)
    parent = {}

    def find(x):
        while parent.setdefault(x, x) != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    segs = []
    for (a, b), ts in edges.items():
        if len(ts) == 2:
            for v in (a, b):
                parent[find((ts[0], v))] = find((ts[1], v))
        elif len(ts) > 2:
            segs.append((surf.GetPoint(a), surf.GetPoint(b)))
    fans = {}
    for t, tri in enumerate(tris):
        for v in tri:
            fans.setdefault(v, set()).add(find((t, v)))
    segs += [(surf.GetPoint(v), surf.GetPoint(v)) for v, f in fans.items() if len(f) > 1]
    return segs


def distance_to_segments(x, segs):
    """The distance of point x to the nearest of the segments (a, b)."""
    best = float("inf")
    for a, b in segs:
        ab = [b[k] - a[k] for k in range(3)]
        ax = [x[k] - a[k] for k in range(3)]
        ll = sum(c * c for c in ab)
        t = 0.0 if ll == 0 else max(0.0, min(1.0, sum(ab[k] * ax[k] for k in range(3)) / ll))
        d = sum((ax[k] - t * ab[k]) ** 2 for k in range(3)) ** 0.5
        best = min(best, d)
    return best


def neck_failures(g, surf, radius, what=""):
    """The promise for the surface nodes on necks around pinches (OnSurface 2, hex layer
    insertion at non-manifold edges and vertices): each lies at `radius` (relative 1e-6) from a
    non-manifold edge or vertex of `surf`, and so within `radius` of the surface. Returns
    (failures, count, largest distance from the surface)."""
    d = vtkImplicitPolyDataDistance()
    d.SetInput(surf)
    segs = pinches(surf)
    pts = g.GetPoints()
    on = g.GetPointData().GetArray("OnSurface")
    failures, count, worst = [], 0, 0.0
    for v in range(g.GetNumberOfPoints()):
        if on.GetValue(v) != 2:
            continue
        count += 1
        x = pts.GetPoint(v)
        off = abs(d.EvaluateFunction(x))
        worst = max(worst, off)
        dp = distance_to_segments(x, segs)
        if not (radius > 0 and abs(dp - radius) <= 1e-6 * radius and off <= radius * (1 + 1e-6)):
            failures.append("%sneck node %d at %s: %.6g from the nearest pinch (want %.6g), %.3g "
                            "from the surface" % (what, v, x, dp, radius, off))
    return failures[:5], count, worst

"""The real CT skull from Debian's libcgal-demo (skull_2.9.inr: 64^3 float voxels, 3.94 x 3.94 x
3.65 mm), thresholded at 2.9 into bone / not bone, surfaced by `biomesh3d surface` with its
defaults and meshed by hex layer insertion with `--keep both` (issue 24's acceptance):

- no quad face in more than two hexes, and every face of one hex on the grid's outer box;
- every node marked OnSurface within 1e-6 of the bone surface;
- no hex inverted at any corner, Verdict scaled Jacobian >= 0.3 (which implies the former);
- the bone volume (hexes of side 1) within 2 % of the volume the surface encloses.

Runs with pvpython (VTK's readers and Verdict). Exits 77 (skipped) only when libcgal-demo's data
is not installed (.ci/install-deps.sh installs it).

    pvpython test_real_skull_hex.py BIOMESH3D WORKDIR [CELL_SIZE ...]   (default: 4)
"""
import os
import subprocess
import sys
import tarfile
import time

from vtkmodules.vtkFiltersCore import vtkImplicitPolyDataDistance, vtkMassProperties, vtkTriangleFilter
from vtkmodules.vtkFiltersVerdict import vtkMeshQuality
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLUnstructuredGridReader

DATA = "/usr/share/doc/libcgal-dev/data.tar.gz"
MEMBER = "data/images/skull_2.9.inr"
HEX_FACES = ((0, 4, 7, 3), (1, 2, 6, 5), (0, 1, 5, 4), (3, 7, 6, 2), (0, 3, 2, 1), (4, 5, 6, 7))


def run(exe, *args):
    t0 = time.time()
    p = subprocess.run([exe] + [str(a) for a in args], capture_output=True, text=True)
    print("$ biomesh3d %s -> exit %d in %.1f s" % (" ".join(str(a) for a in args), p.returncode,
                                                  time.time() - t0))
    return p


def check(exe, workdir, skull_vtp, h):
    out = os.path.join(workdir, "skull_hex_%g.vtu" % h)
    t0 = time.time()
    p = run(exe, "hex", "--surface", skull_vtp, "--cell-size", h, "--keep", "both", "-o", out)
    seconds = time.time() - t0
    if p.returncode != 0:
        sys.stdout.write(p.stdout[-3000:])
        sys.stderr.write(p.stderr[-3000:])
        return ["cell size %g: biomesh3d hex failed (exit %d): %s" %
                (h, p.returncode, p.stderr.strip().splitlines()[-1] if p.stderr.strip() else "")]
    failures = []
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(out)
    r.Update()
    g = r.GetOutput()
    n = g.GetNumberOfCells()
    # Faces: at most two hexes each; faces of one hex only on the outer box.
    pts = g.GetPoints()
    bounds = g.GetBounds()
    conn = g.GetCells().GetConnectivityArray()
    faces = {}
    for c in range(n):
        ids = [conn.GetValue(8 * c + k) for k in range(8)]
        for f in HEX_FACES:
            key = tuple(sorted(ids[k] for k in f))
            faces[key] = faces.get(key, 0) + 1
    over = sum(1 for v in faces.values() if v > 2)
    if over:
        failures.append("cell size %g: %d faces in more than two hexes" % (h, over))
    inner_open = 0
    tol = 1e-6 * (bounds[1] - bounds[0])
    for key, count in faces.items():
        if count == 1:
            on_box = False
            for a in range(3):
                vals = [pts.GetPoint(v)[a] for v in key]
                on_box |= all(abs(x - bounds[2 * a]) < tol for x in vals) or \
                    all(abs(x - bounds[2 * a + 1]) < tol for x in vals)
            inner_open += 0 if on_box else 1
    if inner_open:
        failures.append("cell size %g: %d faces of one hex inside the grid" % (h, inner_open))
    # Surface nodes on the surface.
    sr = vtkXMLPolyDataReader()
    sr.SetFileName(skull_vtp)
    sr.Update()
    tri = vtkTriangleFilter()
    tri.SetInputData(sr.GetOutput())
    tri.Update()
    surf = tri.GetOutput()
    dist = vtkImplicitPolyDataDistance()
    dist.SetInput(surf)
    on = g.GetPointData().GetArray("OnSurface")
    worst, onCount = 0.0, 0
    for v in range(g.GetNumberOfPoints()):
        if on.GetValue(v):
            onCount += 1
            worst = max(worst, abs(dist.EvaluateFunction(pts.GetPoint(v))))
    if onCount == 0 or worst > 1e-6 * (bounds[1] - bounds[0]):
        failures.append("cell size %g: %d surface nodes, the farthest %.3g from the surface" %
                        (h, onCount, worst))
    # Quality and volume.
    q = vtkMeshQuality()
    q.SetInputData(g)
    q.SetHexQualityMeasureToScaledJacobian()
    q.Update()
    sj = q.GetOutput().GetCellData().GetArray("Quality")
    minSJ = min(sj.GetValue(c) for c in range(n))
    q2 = vtkMeshQuality()
    q2.SetInputData(g)
    q2.SetHexQualityMeasureToVolume()
    q2.Update()
    vol = q2.GetOutput().GetCellData().GetArray("Quality")
    side = g.GetCellData().GetArray("Side")
    bone = sum(vol.GetValue(c) for c in range(n) if side.GetValue(c) == 1)
    mp = vtkMassProperties()
    mp.SetInputData(surf)
    mp.Update()
    want = mp.GetVolume()
    err = (bone - want) / want
    print("skull at %g mm: %d hexes, min scaled Jacobian %.3f, bone volume %.1f vs surface %.1f "
          "mm^3 (%+.2f %%), %d surface nodes, %.1f s" % (h, n, minSJ, bone, want, 100 * err,
                                                         onCount, seconds))
    if not minSJ >= 0.3:
        failures.append("cell size %g: min scaled Jacobian %.3f < 0.3" % (h, minSJ))
    if abs(err) > 0.02:
        failures.append("cell size %g: bone volume off by %.2f %%" % (h, 100 * err))
    return failures


def main():
    exe, workdir = sys.argv[1], sys.argv[2]
    sizes = [float(x) for x in sys.argv[3:]] or [4.0]
    if not os.path.exists(DATA):
        print("skipped: %s is missing (apt-get install libcgal-demo)" % DATA)
        return 77
    os.makedirs(workdir, exist_ok=True)
    inr = os.path.join(workdir, os.path.basename(MEMBER))
    if not os.path.exists(inr):
        with tarfile.open(DATA) as t:
            with open(inr, "wb") as o:
                o.write(t.extractfile(MEMBER).read())
    skull = os.path.join(workdir, "skull.vtp")
    # The default surface (decimation with its thickness sizing: about 3836 triangles, sharp
    # crests where the thin bone was decimated; issue 24 measured 3 hexes left inverted at 4 mm
    # before interface-node copies were kept on their own side of the surface).
    p = run(exe, "surface", inr, "--threshold", "2.9", "-o", skull)
    if p.returncode != 0:
        sys.stderr.write(p.stderr[-3000:])
        print("FAIL: biomesh3d surface --threshold 2.9 failed on the real skull")
        return 1
    failures = []
    for h in sizes:
        failures += check(exe, workdir, skull, h)
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

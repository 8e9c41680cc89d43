"""The head phantom (scalp 1, skull 2, CSF 3, brain 4; the skull 1-2 voxels thin at the temples)
with the skull's outer and inner surfaces inserted into its label grid by hex layer insertion
(issue 24's head model):

    biomesh3d phantom head --dims N -o head.nrrd
    biomesh3d surface head.nrrd --threshold 2 -o outer.vtp   (skull, CSF and brain: the skull's outside)
    biomesh3d surface head.nrrd --threshold 3 -o inner.vtp   (CSF and brain: the skull's inside)
    biomesh3d hex head.nrrd --surface outer.vtp --surface inner.vtp --keep both -o head_hex.vtu

Asserts:
- no quad face in more than two hexes, and every face of one hex on the grid's outer box;
- Verdict scaled Jacobian >= 0.3 for every hex (so no hex is inverted at any corner);
- the Material array holds the five labels; each material's volume within 2 % of what the
  surfaces and the label grid make of it (background and brain: their voxels, the 0|1 and 3|4
  interfaces being the grid's; scalp: its voxels and the skull's voxels less the outer surface's
  volume; skull: the volume between the surfaces; CSF: the inner surface's volume less the
  brain's voxels), and within 2 % of its voxels' volume (the surface pipeline keeps the
  enclosed volumes: the two references agree to 0.1 %);
- every node marked OnSurface within 1e-6 (of the box) of the outer or the inner surface.

Runs with pvpython (VTK's readers and Verdict).

    pvpython test_head_hex.py BIOMESH3D WORKDIR [DIMS]   (default 56)
"""
import os
import sys
import time

from vtkmodules.vtkIOImage import vtkNrrdReader

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Common"))
from hex_checks import (cell_measure, conformity_failures, enclosed, read_hexes,  # noqa: E402
                        read_surface, run, surface_nodes_off)


def main():
    exe, workdir = sys.argv[1], sys.argv[2]
    dims = int(sys.argv[3]) if len(sys.argv) > 3 else 56
    os.makedirs(workdir, exist_ok=True)
    labels = os.path.join(workdir, "head.nrrd")
    outer, inner = os.path.join(workdir, "outer.vtp"), os.path.join(workdir, "inner.vtp")
    out = os.path.join(workdir, "head_hex.vtu")
    t0 = time.time()
    steps = [("phantom", "head", "--dims", dims, "-o", labels),
             ("surface", labels, "--threshold", 2, "-o", outer),
             ("surface", labels, "--threshold", 3, "-o", inner),
             ("hex", labels, "--surface", outer, "--surface", inner, "--keep", "both", "-o", out)]
    for s in steps:
        if run(exe, *s).returncode != 0:
            print("FAIL: biomesh3d %s failed" % s[0])
            return 1
    seconds = time.time() - t0
    g = read_hexes(out)
    n = g.GetNumberOfCells()
    bounds = g.GetBounds()
    tol = 1e-6 * (bounds[1] - bounds[0])
    failures = conformity_failures(g)
    # Quality: the scaled Jacobian is the smallest corner's, so >= 0.3 means none inverted.
    minSJ = min(cell_measure(g, "ScaledJacobian"))
    if not minSJ >= 0.3:
        failures.append("min scaled Jacobian %.3f < 0.3" % minSJ)
    # Volumes per material against the label grid and the surfaces.
    vol = cell_measure(g, "Volume")
    mat = g.GetCellData().GetArray("Material")
    got = {}
    for c in range(n):
        m = int(mat.GetValue(c))
        got[m] = got.get(m, 0.0) + vol[c]
    nr = vtkNrrdReader()
    nr.SetFileName(labels)
    nr.Update()
    img = nr.GetOutput()
    sp = img.GetSpacing()
    vv = sp[0] * sp[1] * sp[2]
    lab = img.GetPointData().GetScalars()
    voxels = {}
    for i in range(lab.GetNumberOfTuples()):
        l = int(lab.GetTuple1(i))
        voxels[l] = voxels.get(l, 0) + 1
    label_vol = {l: c * vv for l, c in voxels.items()}
    so, si = read_surface(outer), read_surface(inner)
    vo, vi = enclosed(so), enclosed(si)
    want = {0: label_vol[0], 1: label_vol[1] + label_vol[2] + label_vol[3] + label_vol[4] - vo,
            2: vo - vi, 3: vi - label_vol[4], 4: label_vol[4]}
    names = {0: "background", 1: "scalp", 2: "skull", 3: "CSF", 4: "brain"}
    if sorted(got) != [0, 1, 2, 3, 4]:
        failures.append("materials %s, not 0-4" % sorted(got))
    errors = {}
    for m in range(5):
        v = got.get(m, 0.0)
        e_want = (v - want[m]) / want[m]
        e_label = (v - label_vol[m]) / label_vol[m]
        errors[m] = (e_want, e_label)
        print("material %d (%s): %.1f, surfaces and grid %.1f (%+.2f %%), voxels %.1f (%+.2f %%)" %
              (m, names[m], v, want[m], 100 * e_want, label_vol[m], 100 * e_label))
        if abs(e_want) > 0.02:
            failures.append("%s volume off the surfaces' and grid's by %.2f %%" % (names[m], 100 * e_want))
        if abs(e_label) > 0.02:
            failures.append("%s volume off its voxels' by %.2f %%" % (names[m], 100 * e_label))
    # Surface nodes on one of the two surfaces.
    count, worst = surface_nodes_off(g, [so, si])
    if count == 0 or worst > tol:
        failures.append("%d surface nodes, the farthest %.3g from both surfaces" % (count, worst))
    print("head %d^3: %d hexes, min scaled Jacobian %.3f, %d surface nodes (farthest %.2g), %.1f s" %
          (dims, n, minSJ, count, worst, seconds))
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

"""The real CT skull from Debian's libcgal-demo (skull_2.9.inr: 64^3 float voxels, 3.94 x 3.94 x
3.65 mm), thresholded at 2.9 into bone / not bone, surfaced by `biomesh3d surface` with its
defaults and meshed by hex layer insertion with `--keep both` (issue 24's acceptance):

- no quad face in more than two hexes, and every face of one hex on the grid's outer box;
- every node marked OnSurface 1 within 1e-6 of the bone surface, and every node marked 2 (on
  the neck around a pinch: the surface's 4 non-manifold edges and its non-manifold vertices,
  where bone voxels touch along an edge or at a corner) at half a cell from a non-manifold edge
  or vertex, so within half a cell of the surface;
- no hex inverted at any corner, Verdict scaled Jacobian >= 0.3 (which implies the former);
- the bone volume (hexes of side 1) within 2 % of the volume the surface encloses.

Runs with pvpython (VTK's readers and Verdict). Exits 77 (skipped) only when libcgal-demo's data
is not installed (.ci/install-deps.sh installs it).

    pvpython test_real_skull_hex.py BIOMESH3D WORKDIR [CELL_SIZE ...]   (default: 4)
"""
import os
import re
import sys
import tarfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Common"))
from hex_checks import (cell_measure, conformity_failures, enclosed, neck_failures,  # noqa: E402
                        read_hexes, read_surface, run, surface_nodes_off)

DATA = "/usr/share/doc/libcgal-dev/data.tar.gz"
MEMBER = "data/images/skull_2.9.inr"


def check(exe, workdir, skull_vtp, h, figures=None):
    """The failures at cell size h (empty: it passes); its figures appended to `figures` (a
    list) when given: size, hexes, min_sj, volume_error (fraction), seconds."""
    out = os.path.join(workdir, "skull_hex_%g.vtu" % h)
    t0 = time.time()
    p = run(exe, "hex", "--surface", skull_vtp, "--cell-size", h, "--keep", "both", "-o", out)
    seconds = time.time() - t0
    if p.returncode != 0:
        if figures is not None:
            figures.append({"size": h, "hexes": 0, "min_sj": float("nan"),
                            "volume_error": float("nan"), "seconds": seconds})
        return ["cell size %g: biomesh3d hex failed (exit %d): %s" %
                (h, p.returncode, p.stderr.strip().splitlines()[-1] if p.stderr.strip() else "")]
    g = read_hexes(out)
    n = g.GetNumberOfCells()
    bounds = g.GetBounds()
    failures = conformity_failures(g, "cell size %g: " % h)
    # Surface nodes on the surface (OnSurface 1), or on a neck around a pinch (OnSurface 2: at
    # half a cell from a non-manifold edge or vertex, so within half a cell of the surface).
    surf = read_surface(skull_vtp)
    onCount, worst = surface_nodes_off(g, [surf], mark=1)
    if onCount == 0 or worst > 1e-6 * (bounds[1] - bounds[0]):
        failures.append("cell size %g: %d surface nodes, the farthest %.3g from the surface" %
                        (h, onCount, worst))
    # The necks' radius, from the stage line (half the mean interface edge: about h / 2).
    m = re.search(r"neck radius ([0-9.eE+-]+)", p.stdout)
    radius = float(m.group(1)) if m else 0.0
    if radius and not 0.45 * h <= radius <= 0.55 * h:
        failures.append("cell size %g: neck radius %g, not about half a cell" % (h, radius))
    neckFailures, neckCount, neckWorst = neck_failures(g, surf, radius, "cell size %g: " % h)
    failures += neckFailures
    # Quality and volume.
    minSJ = min(cell_measure(g, "ScaledJacobian"))
    vol = cell_measure(g, "Volume")
    side = g.GetCellData().GetArray("Side")
    bone = sum(vol[c] for c in range(n) if side.GetValue(c) == 1)
    want = enclosed(surf)
    err = (bone - want) / want
    print("skull at %g mm: %d hexes, min scaled Jacobian %.3f, bone volume %.1f vs surface %.1f "
          "mm^3 (%+.2f %%), %d surface nodes on the surface, %d on necks (at most %.3g off), "
          "%.1f s" % (h, n, minSJ, bone, want, 100 * err, onCount, neckCount, neckWorst, seconds))
    if figures is not None:
        figures.append({"size": h, "hexes": n, "min_sj": minSJ, "volume_error": err,
                        "seconds": seconds, "neck_nodes": neckCount, "neck_offset": neckWorst})
    if not minSJ >= 0.3:
        failures.append("cell size %g: min scaled Jacobian %.3f < 0.3" % (h, minSJ))
    if abs(err) > 0.02:
        failures.append("cell size %g: bone volume off by %.2f %%" % (h, 100 * err))
    return failures


def prepare(exe, workdir):
    """The default surface of the thresholded skull in workdir: its path, or None (the reason
    printed)."""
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
        return None
    return skull


def main():
    exe, workdir = sys.argv[1], sys.argv[2]
    sizes = [float(x) for x in sys.argv[3:]] or [4.0]
    if not os.path.exists(DATA):
        print("skipped: %s is missing (apt-get install libcgal-demo)" % DATA)
        return 77
    skull = prepare(exe, workdir)
    if skull is None:
        return 1
    failures = []
    for h in sizes:
        failures += check(exe, workdir, skull, h)
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

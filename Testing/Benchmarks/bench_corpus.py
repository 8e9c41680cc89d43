#!/usr/bin/env python3
"""The quality and fidelity corpus: `biomesh3d tet` with its defaults on every input, one table.

Inputs: the torso phantom at a sweep of sizes (64 to 192 in steps of 8), the liver phantom, three
balls, the 11-tissue thorax phantom at 64x64x56 and 128x128x111 (ribs 0.5 and 1 voxel thick), the
latter's voxel with twice the slices (128x128x222, `thorax_tall_*`), and
at the paper's voxel size 0.7 x 0.7 x 2.5 mm (96x96x111, 128x128x111 and 256x256x111,
`thorax_paper_*`), the torso, balls and liver phantoms with slices 2.7-3x their pixels (`aniso_*`), the
real liver CT from Debian's libcgal-demo (when installed), and the synthetic phantoms
of issue 23 (Filters/Core/phantom.h): thin sheets and tubes 1-3 voxels thick, diagonal contacts,
4+ materials meeting at points, seeded random blobs (three seeds) and a finer random volume.

For each: tets, smallest dihedral angle, smallest and mean scaled Jacobian, inverted tets,
voxel-centre agreement, the worst volume error of a material of 1000+ voxels (thin ones aside),
the worst volume error of a thin material, connected components per material in the label
volume (6-connectivity) and in the mesh (tets joined through faces), and wall time. A material
is thin when every one of its voxels has a run of at most 3 voxels of its label along x, y or z
(`thickness_voxels` <= 3 in the report of `biomesh3d tet --report`): the Thin phantom's sheets
and tubes, single stray voxels, the real liver's 2-voxel label 84.

The floors of issue 23 are marked per row: min dihedral >= 15 degrees, SJ >= 0.2, no inverted tet,
agreement >= 0.99, volumes of materials with 1000+ voxels within 1 %, thin materials within 3 %,
every component of every material kept (same count in the mesh as in the labels). The exit status
is 1 when a row misses one of the floors named by --assert (default: all of them), or fails.

    python3 Testing/Benchmarks/bench_corpus.py [--cli build/bin/biomesh3d] [--quick]
        [--sizes 64,72,...] [--only torso,thin,...] [--synthetic-dims 48,96] [--assert all|F,F,...]
        [--worst N] [--out DIR]

--worst N prints, for each row that misses an angle floor, its N worst tets (worst_tets.py
under pvpython: scaled Jacobian, dihedral, centroid, material, the materials around).
--quick runs the two smallest inputs only (ctest keeps the script working with it, without
asserting the floors). --synthetic-only runs the synthetic phantoms only. The ctest
corpus.default_tet_floors runs the small sizes (--sizes 64,72 --synthetic-dims 48, the real
liver left out: it has its own test) and asserts every floor.
"""
import argparse
import json
import os
import subprocess
import sys
import tarfile
import tempfile
import time

CGAL_DATA = "/usr/share/doc/libcgal-dev/data.tar.gz"
FLOORS = {"dihedral": 15.0, "sj": 0.2, "agreement": 0.99, "volume": 0.01, "thin": 0.03}
ALL_CHECKS = ["mesh", "dihedral", "SJ", "inverted", "agreement", "volume", "thin", "components"]
THIN_VOXELS = 3
SYNTHETIC = ["thin", "contacts", "junctions", "random:1", "random:2", "random:3", "random_fine:1"]
THORAX_DIMS = ["64x64x56", "128x128x111"]
THORAX_PAPER_DIMS = ["96x96x111", "128x128x111", "256x256x111"]
# Thick slices (spacing ratios 2.7-3, where the default cuts the voxel faces into squares).
ANISOTROPIC = [("aniso_torso_96x96x32", "phantom:torso:96x96x32:1x1x3"),
               ("aniso_balls_64x64x24", "phantom:balls:64x64x24:1x1x2.7"),
               ("aniso_liver_110x88x27", "phantom:liver:110x88x27:1.6x1.6x4.5")]


def real_liver(workdir):
    out = os.path.join(workdir, "liver.inr.gz")
    if not os.path.exists(out):
        if not os.path.exists(CGAL_DATA):
            return None
        with tarfile.open(CGAL_DATA) as t:
            with open(out, "wb") as o:
                o.write(t.extractfile("data/images/liver.inr.gz").read())
    return out


def synthetic_input(cli, name, dims, workdir):
    """(row name, spec, prepare) of a synthetic phantom; prepare() writes a seeded one to .nrrd
    (biomesh3d phantom --seed), the others are phantom specs."""
    kind, _, seed = name.partition(":")
    if not seed:
        return "%s_%d" % (kind, dims), "phantom:%s:%d" % (kind, dims), None
    row = "%s_%d_seed%s" % (kind, dims, seed)
    path = os.path.join(workdir, row + ".nrrd")
    return row, path, lambda: subprocess.run(
        [cli, "phantom", kind, "--dims", str(dims), "--seed", seed, "-o", path], check=True,
        capture_output=True, text=True)


def quality(r, metric):
    return next(x for x in r["quality"] if x["metric"] == metric and x["material"] == "all")


def run(cli, name, spec, workdir):
    rep = os.path.join(workdir, name + ".json")
    t0 = time.time()
    p = subprocess.run([cli, "tet", spec, "-o", os.path.join(workdir, name + ".vtu"), "--report", rep],
                       capture_output=True, text=True)
    wall = time.time() - t0
    if p.returncode != 0:
        err = (p.stderr.strip().splitlines() or ["?"])[-1]
        return {"name": name, "failed": err, "wall": wall}
    r = json.load(open(rep))
    sj = quality(r, "ScaledJacobian")
    inputs = {x["label"]: x for x in r.get("input_labels", [])}
    worst, thin = 0.0, 0.0
    worst_label = thin_label = None
    comps = []  # (label, voxel components, mesh components) where they differ
    meshed = set()
    for m in r["materials"]:
        meshed.add(m["label"])
        err = abs(m["relative_difference"])
        if m.get("thickness_voxels", THIN_VOXELS + 1) <= THIN_VOXELS:
            if err >= thin:
                thin, thin_label = err, (m["label"], m["relative_difference"])
        elif m.get("voxels", -1) >= 1000:  # the 1 % floor is for materials of 1000+ voxels
            if err >= worst:
                worst, worst_label = err, (m["label"], m["relative_difference"])
        if m.get("voxel_components") != m.get("components"):
            comps.append((m["label"], m.get("voxel_components"), m.get("components")))
    for label, x in inputs.items():  # labels that left no tet at all (the background aside)
        if label != 0 and label not in meshed:
            comps.append((label, x["components"], 0))
    return {"name": name, "tets": sj["cells"], "dihedral": quality(r, "MinDihedralAngle")["minimum"],
            "sj": sj["minimum"], "sj_avg": sj["average"], "inverted": inverted(r),
            "agreement": r.get("label_agreement", float("nan")), "volume": worst, "thin": thin,
            "thin_labels": sorted(m["label"] for m in r["materials"]
                                  if m.get("thickness_voxels", THIN_VOXELS + 1) <= THIN_VOXELS),
            "worst_label": worst_label, "thin_label": thin_label, "components": comps, "wall": wall}


def inverted(r):
    """Inverted tets (scaled Jacobian < 0): the histogram's bins that end at or below 0 (it spans
    [-1, 1] when some tet is inverted, [0, 1] otherwise)."""
    h = r["scaled_jacobian_histogram"]
    return int(sum(c for end, c in zip(h["bin_extents_end"], h["All"]) if end <= 0))


def misses(r):
    if "failed" in r:
        return ["mesh"]
    ok = {"dihedral": r["dihedral"] >= FLOORS["dihedral"], "SJ": r["sj"] >= FLOORS["sj"],
          "inverted": r["inverted"] == 0 and r["sj"] > 0, "agreement": r["agreement"] >= FLOORS["agreement"],
          "volume": r["volume"] <= FLOORS["volume"], "thin": r["thin"] <= FLOORS["thin"],
          "components": not r["components"]}
    return [k for k in ALL_CHECKS if k in ok and not ok[k]]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", default="build/bin/biomesh3d")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--synthetic-only", action="store_true")
    ap.add_argument("--sizes", default=",".join(str(n) for n in range(64, 193, 8)))
    ap.add_argument("--synthetic-dims", default=None,
                    help="sizes of the synthetic phantoms (default 48,96; with --synthetic-only 48)")
    ap.add_argument("--only", default=None, help="comma-separated row name prefixes to keep")
    ap.add_argument("--assert", dest="checks", default="all",
                    help="floors that decide the exit status: all or a list of " + ",".join(ALL_CHECKS))
    ap.add_argument("--worst", type=int, default=0,
                    help="print where the N worst tets of each row missing an angle floor sit (pvpython)")
    ap.add_argument("--pvpython", default="pvpython")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    checks = ALL_CHECKS if a.checks == "all" else a.checks.split(",")
    unknown = [c for c in checks if c not in ALL_CHECKS]
    if unknown:
        ap.error("unknown floors %s (%s)" % (unknown, ", ".join(ALL_CHECKS)))
    work = a.out or tempfile.mkdtemp(prefix="biomesh_corpus_")
    os.makedirs(work, exist_ok=True)
    inputs = []
    if a.quick:
        inputs = [("torso_32", "phantom:torso:32", None), ("balls_32", "phantom:balls:32", None)]
    else:
        if not a.synthetic_only:
            inputs += [("torso_%d" % n, "phantom:torso:%d" % n, None) for n in (int(s) for s in a.sizes.split(","))]
            inputs += [("balls_96", "phantom:balls:96", None),
                       ("liver_phantom_219x176x82", "phantom:liver:219x176x82:1.6x1.6x3", None)]
            # The 11-tissue thorax (its default spacing: a 358.4 x 358.4 x 277.5 mm box), thin ribs.
            inputs += [("thorax_%s" % d, "phantom:thorax:%s" % d, None) for d in THORAX_DIMS]
            # Its voxel at 128x128x111 (2.8 x 2.8 x 2.5 mm) with twice the slices: a body twice as
            # tall, ribs one voxel across (the weak-scaling input of bench_mpi.py).
            inputs.append(("thorax_tall_128x128x222", "phantom:thorax:128x128x222:2.8x2.8x2.5", None))
            # The same anatomy at the paper's voxel (0.7 x 0.7 x 2.5 mm, slices 3.6x coarser than
            # the pixels): a smaller body, skin and ribs 1-3 pixels thick with 2.5 mm steps.
            inputs += [("thorax_paper_%s" % d, "phantom:thorax:%s:0.7x0.7x2.5" % d, None)
                       for d in THORAX_PAPER_DIMS]
            inputs += [(n, s, None) for n, s in ANISOTROPIC]
            liver = real_liver(work)
            if liver:
                inputs.append(("real_liver", liver, None))
            else:
                print("note: %s missing (apt-get install libcgal-demo): the real liver is left out" % CGAL_DATA)
        sdims = a.synthetic_dims or ("48" if a.synthetic_only else "48,96")
        inputs += [synthetic_input(a.cli, s, int(d), work) for d in sdims.split(",") for s in SYNTHETIC]
    if a.only:
        keep = a.only.split(",")
        inputs = [i for i in inputs if any(i[0].startswith(k) for k in keep)]
    rows = []
    for n, s, prepare in inputs:
        if prepare:
            prepare()
        rows.append(run(a.cli, n, s, work))
        print("%s: %.1f s%s" % (n, rows[-1]["wall"], " FAILED" if "failed" in rows[-1] else ""), flush=True)
    print("\n%-26s %9s %8s %7s %7s %5s %10s %8s %8s %6s %7s  %s" % (
        "input", "tets", "min dih", "SJ min", "SJ avg", "inv", "agreement", "vol err", "thin err", "comps",
        "wall s", "floors"))
    missed = 0
    asserted = 0
    notes = []
    for r in rows:
        miss = misses(r)
        missed += bool(miss)
        asserted += any(m in checks for m in miss)
        if "failed" in r:
            print("%-26s FAILED: %s" % (r["name"], r["failed"]))
            continue
        print("%-26s %9d %8.2f %7.4f %7.3f %5d %9.3f%% %7.3f%% %8s %6s %7.1f  %s" % (
            r["name"], r["tets"], r["dihedral"], r["sj"], r["sj_avg"], r["inverted"], 100 * r["agreement"],
            100 * r["volume"], "%.3f%%" % (100 * r["thin"]) if r["thin_labels"] else "-",
            "ok" if not r["components"] else "%d diff" % len(r["components"]),
            r["wall"], "ok" if not miss else "misses " + ", ".join(miss)))
        if r["components"]:
            notes.append("%s: components (label: labels -> mesh) %s" % (r["name"], ", ".join(
                "%d: %s -> %s" % c for c in r["components"])))
        if r["worst_label"] and r["volume"] > FLOORS["volume"]:
            notes.append("%s: worst volume error: material %d %+.2f %%" % (
                r["name"], r["worst_label"][0], 100 * r["worst_label"][1]))
        if r["thin_labels"]:
            notes.append("%s: thin materials (<= %d voxels) %s, worst %d %+.2f %%" % (
                r["name"], THIN_VOXELS, r["thin_labels"], r["thin_label"][0], 100 * r["thin_label"][1]))
    for n in notes:
        print("  " + n)
    if a.worst:
        script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "worst_tets.py")
        for r in rows:
            if "failed" in r or not {"dihedral", "SJ"} & set(misses(r)):
                continue
            p = subprocess.run([a.pvpython, script, os.path.join(work, r["name"] + ".vtu"), str(a.worst)],
                               capture_output=True, text=True)
            print("\n%s: the %d worst tets (coordinates in the input's units)\n%s" % (
                r["name"], a.worst, p.stdout.rstrip() or p.stderr.strip()))
    print("\n%d of %d inputs miss a floor (min dihedral %.0f deg, SJ %.1f, none inverted, agreement %.2f, "
          "volumes %.0f %%, thin %.0f %%, every component)" % (
              missed, len(rows), FLOORS["dihedral"], FLOORS["sj"], FLOORS["agreement"], 100 * FLOORS["volume"],
              100 * FLOORS["thin"]))
    if a.quick:
        return 0 if all("failed" not in r for r in rows) else 1
    if checks != ALL_CHECKS:
        print("asserted: %s; %d of %d inputs miss one of them" % (", ".join(checks), asserted, len(rows)))
    return 1 if asserted else 0


if __name__ == "__main__":
    sys.exit(main())

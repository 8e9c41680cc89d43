#!/usr/bin/env python3
"""The quality and fidelity corpus: `biomesh3d tet` with its defaults on every input, one table.

Inputs: the torso phantom at a sweep of sizes, the liver phantom, three balls, and the real liver
CT from Debian's libcgal-demo (when installed). For each: tets, smallest dihedral angle, smallest
and mean scaled Jacobian, inverted tets, voxel-centre agreement, the worst volume error of a
material of 1000+ voxels, and wall time. The floors of issue 23 (min dihedral >= 15 degrees,
SJ >= 0.2, none inverted, agreement >= 0.99, volumes within 1 %) are marked per row; the exit
status is 1 when any row misses one (the script reports, it does not hide a miss).

    python3 Testing/Benchmarks/bench_corpus.py [--cli build/bin/biomesh3d] [--quick]
        [--sizes 64,72,...] [--out DIR]

--quick runs the two smallest inputs only (ctest keeps the script working with it, without
asserting the floors).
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
FLOORS = {"dihedral": 15.0, "sj": 0.2, "agreement": 0.99, "volume": 0.01}


def real_liver(workdir):
    out = os.path.join(workdir, "liver.inr.gz")
    if not os.path.exists(out):
        if not os.path.exists(CGAL_DATA):
            return None
        with tarfile.open(CGAL_DATA) as t:
            with open(out, "wb") as o:
                o.write(t.extractfile("data/images/liver.inr.gz").read())
    return out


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
    q = {(x["metric"], x["material"]): x for x in r["quality"]}
    worst = 0.0
    for m in r["materials"]:
        if m.get("voxels", -1) >= 1000:  # the 1 % floor is for materials of 1000+ voxels
            worst = max(worst, abs(m["relative_difference"]))
    return {"name": name, "tets": q[("ScaledJacobian", "all")]["cells"],
            "dihedral": q[("MinDihedralAngle", "all")]["minimum"],
            "sj": q[("ScaledJacobian", "all")]["minimum"], "sj_avg": q[("ScaledJacobian", "all")]["average"],
            "agreement": r.get("label_agreement", float("nan")), "volume": worst,
            "materials": {m["label"]: m["relative_difference"] for m in r["materials"]}, "wall": wall}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", default="build/bin/biomesh3d")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--sizes", default="64,80,96,112,128,144,160,176,192")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    work = a.out or tempfile.mkdtemp(prefix="biomesh_corpus_")
    os.makedirs(work, exist_ok=True)
    inputs = []
    sizes = [int(s) for s in a.sizes.split(",")]
    if a.quick:
        inputs = [("torso_32", "phantom:torso:32"), ("balls_32", "phantom:balls:32")]
    else:
        inputs += [("torso_%d" % n, "phantom:torso:%d" % n) for n in sizes]
        inputs += [("balls_96", "phantom:balls:96"), ("liver_phantom_219x176x82", "phantom:liver:219x176x82:1.6x1.6x3")]
        liver = real_liver(work)
        if liver:
            inputs.append(("real_liver", liver))
        else:
            print("note: %s missing (apt-get install libcgal-demo): the real liver is left out" % CGAL_DATA)
    rows = [run(a.cli, n, s, work) for n, s in inputs]
    print("\n%-26s %9s %9s %8s %8s %10s %9s %8s  %s" % ("input", "tets", "min dih", "SJ min", "SJ avg",
                                                       "agreement", "vol err", "wall s", "floors"))
    missed = 0
    for r in rows:
        if "failed" in r:
            print("%-26s FAILED: %s" % (r["name"], r["failed"]))
            missed += 1
            continue
        miss = [k for k, ok in (("dihedral", r["dihedral"] >= FLOORS["dihedral"]), ("SJ", r["sj"] >= FLOORS["sj"]),
                                ("agreement", r["agreement"] >= FLOORS["agreement"]),
                                ("volume", r["volume"] <= FLOORS["volume"])) if not ok]
        missed += bool(miss)
        print("%-26s %9d %9.3f %8.4f %8.4f %9.3f%% %8.3f%% %8.1f  %s" % (
            r["name"], r["tets"], r["dihedral"], r["sj"], r["sj_avg"], 100 * r["agreement"], 100 * r["volume"],
            r["wall"], "ok" if not miss else "misses " + ", ".join(miss)))
    print("\n%d of %d inputs miss a floor (min dihedral %.0f deg, SJ %.1f, agreement %.2f, volumes %.0f %%)" % (
        missed, len(rows), FLOORS["dihedral"], FLOORS["sj"], FLOORS["agreement"], 100 * FLOORS["volume"]))
    if a.quick:
        return 0 if all("failed" not in r for r in rows) else 1
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())

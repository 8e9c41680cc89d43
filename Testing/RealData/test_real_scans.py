"""Real segmented scans from Debian's libcgal-demo, meshed end to end by `biomesh3d tet` with
its defaults: the real liver CT (438x353x165, labels 0/84/85/127/255, label 84 two voxels).

Asserts what a mesher must keep on a real scan: it meshes (no failure on a valid
segmentation), every label survives, no tet is inverted, voxel-centre agreement >= 0.99, each
material of 1000 voxels or more within 1 % of its voxel volume, the quality floors of issue 23
(scaled Jacobian >= 0.2, smallest dihedral angle >= 15 degrees), and the output reads back.
Exits 77 (skipped) only when libcgal-demo's data is not installed (.ci/install-deps.sh installs it).

    test_real_scans.py BIOMESH3D WORKDIR
"""
import json
import os
import subprocess
import sys
import tarfile

DATA = "/usr/share/doc/libcgal-dev/data.tar.gz"


def extract(member, workdir):
    out = os.path.join(workdir, os.path.basename(member))
    if not os.path.exists(out):
        with tarfile.open(DATA) as t:
            f = t.extractfile(member)
            with open(out, "wb") as o:
                o.write(f.read())
    return out


def main():
    exe, workdir = sys.argv[1], sys.argv[2]
    if not os.path.exists(DATA):
        print("skipped: %s is missing (apt-get install libcgal-demo)" % DATA)
        return 77
    os.makedirs(workdir, exist_ok=True)
    liver = extract("data/images/liver.inr.gz", workdir)
    out = os.path.join(workdir, "liver.vtu")
    rep = os.path.join(workdir, "liver_report.json")
    p = subprocess.run([exe, "tet", liver, "-o", out, "--report", rep], capture_output=True,
                       text=True)
    sys.stdout.write(p.stdout[-4000:])
    sys.stderr.write(p.stderr[-4000:])
    failures = []
    if p.returncode != 0:
        print("FAIL: biomesh3d tet with its defaults failed on the real liver (exit %d)" % p.returncode)
        return 1
    r = json.load(open(rep))
    voxel = 0.617188 * 0.617188 * 1.33333
    labels = {m["label"]: m for m in r["materials"]}
    for l in (84, 85, 127, 255):
        if l not in labels or labels[l]["tets"] == 0:
            failures.append("label %d has no tets" % l)
    for l, m in labels.items():
        if m["voxel_volume"] >= 1000 * voxel and abs(m["relative_difference"]) > 0.01:
            failures.append("label %d volume off by %.3f %%" % (l, 100 * m["relative_difference"]))
    if r.get("label_agreement", 0) < 0.99:
        failures.append("voxel agreement %.4f < 0.99" % r.get("label_agreement", 0))
    sj = [q for q in r["quality"] if q["metric"] == "ScaledJacobian" and q["material"] == "all"][0]
    if not sj["minimum"] > 0:
        failures.append("inverted tets: scaled Jacobian minimum %g" % sj["minimum"])
    dih = [q for q in r["quality"] if q["metric"] == "MinDihedralAngle" and q["material"] == "all"][0]
    print("real liver: %d tets, agreement %.4f, SJ min %.4f avg %.4f, min dihedral %.3f deg" %
          (sj["cells"], r["label_agreement"], sj["minimum"], sj["average"], dih["minimum"]))
    # Issue 23's quality floors, met on the real liver since the envelope.
    if sj["minimum"] < 0.2:
        failures.append("scaled Jacobian minimum %.4f < 0.2" % sj["minimum"])
    if dih["minimum"] < 15.0:
        failures.append("min dihedral angle %.3f < 15 degrees" % dih["minimum"])
    # The mesh reads back (VTK's reader, as ParaView reads it).
    q = subprocess.run([exe, "quality", out], capture_output=True, text=True)
    if q.returncode != 0 or str(sj["cells"]) not in q.stdout:
        failures.append("the written mesh does not read back with %d cells" % sj["cells"])
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

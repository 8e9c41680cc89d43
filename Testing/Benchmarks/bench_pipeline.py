#!/usr/bin/env python3
"""End-to-end benchmark: a label volume to an improved tet mesh with `biomesh3d tet`.

Runs the default pipeline (read, stair-step, fair, decimate, check, TetGen, improvement) on the
liver phantom at full size (438x353x165 = 25.5 M voxels, 0.8x0.8x1.5 mm, 4 labels) and at 1/8 of
the voxels, each written to a NRRD file first (untimed: the job is a label volume on disk to a
mesh, as for CGAL), and prints where the time goes stage by stage (wall and CPU seconds and peak
memory from the CLI's --report), the process's CPU time (user + system, children included:
TetGen runs in a child), and the ratio to CGAL Mesh_3 for the same volume: the figures quoted in
issue 4 (21 s CPU, 355 MB, 624 k tets), or with --cgal BENCH CGAL run here on the same NRRD file
(biomesh_bench_cgal_mesh3, built with -DBIOMESH_BENCH_CGAL=ON and libcgal-dev; make_mesh_3's
default perturbation and exudation, sequential), alternating with ours when --repeat N > 1.
This machine's timings vary by up to 25 % between identical runs: --repeat N runs the full size
N times and prints the lowest, median and highest CPU time.

    python3 Testing/Benchmarks/bench_pipeline.py [--cli build/bin/biomesh3d] [--quick] [--repeat N]
        [--interior-size F] [--cgal build/bin/biomesh_bench_cgal_mesh3]

--quick meshes only the small volume (used by ctest so that the script cannot rot).
--interior-size F is passed to `biomesh3d tet` (1.3 gives a mesh of CGAL's size, ~635 k tets;
the default, 1.6, ~370 k).
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time

CGAL_CPU_S, CGAL_PEAK_MB, CGAL_TETS = 21.0, 355.0, 624_000


def volume(cli, dims, workdir):
    path = os.path.join(workdir, "liver_%s.nrrd" % dims)
    if not os.path.exists(path):
        p = subprocess.run([cli, "phantom", "liver", "--dims", dims, "--spacing", "0.8x0.8x1.5", "-o", path],
                           capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit("biomesh3d phantom failed on %s:\n%s" % (dims, p.stderr))
    return path


def run(cli, dims, workdir, threads, extra=()):
    out = os.path.join(workdir, "liver_%s.vtu" % dims)
    rep = os.path.join(workdir, "liver_%s.json" % dims)
    nrrd = volume(cli, dims, workdir)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    p = subprocess.run([cli, "tet", nrrd, "-o", out, "--report", rep,
                        "--threads", str(threads)] + list(extra), capture_output=True, text=True)
    wall = time.monotonic() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        sys.exit("biomesh3d failed on %s:\n%s" % (dims, p.stderr))
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return json.load(open(rep)), wall, cpu, after.ru_maxrss / 1024.0


def run_cgal(bench, nrrd):
    """CGAL Mesh_3 on the same file: its `key value` lines, CPU time from this process's view."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    p = subprocess.run([bench, nrrd], capture_output=True, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        sys.exit("the CGAL benchmark failed:\n%s" % p.stderr)
    r = {}
    for line in p.stdout.splitlines():
        k, _, v = line.partition(" ")
        try:
            r[k] = float(v)
        except ValueError:
            pass
    # (RUSAGE_CHILDREN's peak is the largest of all children so far: the benchmark's own
    # peak_mb line is CGAL's.)
    r["process_cpu_s"] = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return r


def quality(r, metric):
    for q in r.get("quality", []):
        if q["material"] == "all" and q["metric"] == metric:
            return q["minimum"], q["average"]
    return float("nan"), float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", default=os.path.join(os.path.dirname(__file__), "..", "..", "build", "bin", "biomesh3d"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--interior-size", type=float, default=None)
    ap.add_argument("--cgal", default=None, help="biomesh_bench_cgal_mesh3: run CGAL Mesh_3 on the same volume")
    a = ap.parse_args()
    extra = [] if a.interior_size is None else ["--interior-size", str(a.interior_size)]
    sizes = ["219x176x82"] if a.quick else ["219x176x82", "438x353x165"]
    rows = []
    with tempfile.TemporaryDirectory() as d:
        for dims in sizes:
            r, wall, cpu, rss = run(a.cli, dims, d, a.threads, extra)
            voxels = r["stages"][0].get("voxels", 0)
            tets = next((s.get("cells") for s in r["stages"] if s["name"] == "improve"), None) or \
                next(s.get("tets") for s in r["stages"] if s["name"] == "tetrahedralize")
            print("\nliver %s (%.1f M voxels): %d tets, wall %.1f s, CPU %.1f s, peak %.0f MB (CLI: %.0f MiB)"
                  % (dims, voxels / 1e6, tets, wall, cpu, rss, r.get("peak_memory_mb", 0)))
            print("  %-22s %9s %9s %10s" % ("stage", "seconds", "CPU s", "peak MiB"))
            for s in r["stages"]:
                print("  %-22s %9.2f %9.2f %10.0f" % (s["name"], s["seconds"], s.get("cpu_seconds", float("nan")),
                                                    s.get("peak_memory_mb", 0)))
            sj, dh = quality(r, "ScaledJacobian"), quality(r, "MinDihedralAngle")
            print("  after improvement: scaled Jacobian min %.3f avg %.3f, min dihedral %.1f degrees"
                  % (sj[0], sj[1], dh[0]))
            rows.append((dims, voxels, tets, wall, cpu, rss))
        cgal = []
        big = os.path.join(d, "liver_%s.nrrd" % sizes[-1])
        if a.cgal and not a.quick:
            cgal.append(run_cgal(a.cgal, big))
        cpus = [rows[-1][4]]
        for _ in range(0 if a.quick else a.repeat - 1):
            cpus.append(run(a.cli, sizes[-1], d, a.threads, extra)[2])
            if a.cgal:
                cgal.append(run_cgal(a.cgal, big))
        # Ours and CGAL's run next to each other, in order (a pair shares the machine's spell).
        pairs = list(zip(cpus, [c["process_cpu_s"] for c in cgal]))
        cpus = sorted(cpus)
        if len(cpus) > 1:
            print("\nliver %s, %d runs: CPU lowest %.1f s, median %.1f s, highest %.1f s (CGAL %.0f s, issue 4)"
                  % (sizes[-1], len(cpus), cpus[0], cpus[len(cpus) // 2], cpus[-1], CGAL_CPU_S))
        if cgal:
            cc = sorted(c["process_cpu_s"] for c in cgal)
            c = cgal[0]
            print("\nCGAL Mesh_3 here on the same file (%d runs): CPU lowest %.1f s, median %.1f s, highest %.1f s; "
                  "first run: %d tets (%d before exudation), peak %.0f MB, scaled Jacobian min %.3f avg %.3f, "
                  "min dihedral %.1f degrees; refine %.1f s, perturb %.1f s, exude %.1f s CPU"
                  % (len(cc), cc[0], cc[len(cc) // 2], cc[-1], c.get("tets", 0), c.get("mesh_tets", 0),
                     c.get("peak_mb", 0), c.get("scaled_jacobian_min", float("nan")),
                     c.get("scaled_jacobian_avg", float("nan")), c.get("min_dihedral_deg", float("nan")),
                     c.get("mesh_cpu_s", 0), c.get("perturb_cpu_s", 0), c.get("exude_cpu_s", 0)))
            print("ours / CGAL here, median CPU: %.1f / %.1f s = %.2f"
                  % (cpus[len(cpus) // 2], cc[len(cc) // 2], cpus[len(cpus) // 2] / cc[len(cc) // 2]))
            ratios = sorted(o / c for o, c in pairs)
            print("run by run (ours / CGAL, CPU s): %s; median ratio %.2f"
                  % (", ".join("%.1f / %.1f" % pc for pc in pairs), ratios[len(ratios) // 2]))
    if len(rows) == 2:
        (_, v0, t0, w0, c0, m0), (_, v1, t1, w1, c1, m1) = rows
        print("\ngrowth from %.1f M to %.1f M voxels (x%.1f): tets x%.1f, CPU x%.1f, peak memory x%.1f"
              % (v0 / 1e6, v1 / 1e6, v1 / v0, t1 / t0, c1 / c0, m1 / m0))
        print("against CGAL Mesh_3 (issue 4's figures, 25.5 M voxels): CPU %.1f / %.1f s = %.2f, "
              "peak %.0f / %.0f MB = %.2f, tets %d / %d"
              % (c1, CGAL_CPU_S, c1 / CGAL_CPU_S, m1, CGAL_PEAK_MB, m1 / CGAL_PEAK_MB, t1, CGAL_TETS))


if __name__ == "__main__":
    main()

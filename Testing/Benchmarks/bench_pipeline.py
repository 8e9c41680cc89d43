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

Issue 25's acceptance harness, wall clock against CGAL Mesh_3 in parallel:

    python3 Testing/Benchmarks/bench_pipeline.py --cgal-parallel build/bin/biomesh_bench_cgal_mesh3_tbb
        [--inputs liver,torso128,torso256,thorax128,thorax512] [--repeat N] [--cli B]
        [--cgal-scale F] [--timeout S] [--quick]

runs `biomesh3d tet` (defaults, --threads 2) and CGAL-TBB (Parallel_tag, make_mesh_3's default
time-limited perturbation and exudation) on the same raw uint8 NRRD file, alternating, N pairs
each (default 3), on: the real liver CT of Debian's libcgal-demo (liver.inr.gz converted to NRRD
here, 438x353x165, 0.617x0.617x1.333 mm), the torso phantom at 128^3 and 256^3 and the 11-tissue
thorax phantom at 128x128x111 and 512x512x111 (its default spacing, 2.8x2.8x2.5 and 0.7x0.7x2.5
mm). Per run: wall clock, CPU (user + system of the process and its children: TetGen runs in a
child) and peak resident memory of the process tree as the kernel reports it for the waited-for
child (wait4), tets, scaled Jacobian min / mean and min dihedral angle of the final tets (ours
from --report, quality row of material 'all'; CGAL's from its own output, computed with the same
library functions). Ours writes its mesh (.vtu) inside the timed run, CGAL writes none. Per
input: the median of the pair-by-pair wall ratios ours / CGAL, whether every run of ours met the
floors (SJ >= 0.2, min dihedral >= 15 degrees) and the tet count ratio ours / CGAL (medians;
issue 25's bar is >= 0.75). CGAL's sizes follow the voxel as the --cgal defaults do on the real
liver: facet size = cell size = 3 g and facet distance = g, g the geometric mean of the spacing
(g = 0.796 mm on the real liver: 2.39 / 2.39 / 0.80 mm, the --cgal defaults 2.4 / 2.4 / 0.8),
times --cgal-scale (default 1). A run that fails or passes --timeout seconds (default 900) is a
failure row, and the harness goes on. With --quick it meshes a 48^3 torso once each (a check
that the script runs; no ctest needs CGAL). --ours-args "A B" adds arguments to every run of ours
(e.g. --ours-args "--blocks 2").

Issue 26's in-process blocks, wall clock of `biomesh3d tet --blocks N` against `--blocks 1`:

    python3 Testing/Benchmarks/bench_pipeline.py --blocks N [--inputs torso256,thorax128,...]
        [--repeat N] [--threads 2] [--quick]

runs the two alternating (N pairs per input, default 3) on the same inputs as --cgal-parallel and
prints per run the same columns plus TetGen's wall seconds (the tetrahedralize stage) and per
input the median pair ratio blocks N / blocks 1 of the whole run and of TetGen.
"""
import argparse
import gzip
import json
import math
import os
import resource
import shlex
import signal
import subprocess
import sys
import tarfile
import tempfile
import threading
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


CGAL_DATA = "/usr/share/doc/libcgal-dev/data.tar.gz"
# Issue 25's inputs: name -> (what, biomesh3d phantom arguments or None for the real liver).
PARALLEL_INPUTS = {
    "liver": ("real liver CT (libcgal-demo), 438x353x165", None),
    "torso128": ("torso phantom 128^3", ["torso", "--dims", "128"]),
    "torso256": ("torso phantom 256^3", ["torso", "--dims", "256"]),
    "thorax128": ("thorax phantom 128x128x111", ["thorax", "--dims", "128x128x111"]),
    "thorax512": ("thorax phantom 512x512x111", ["thorax", "--dims", "512x512x111"]),
}
QUICK_INPUTS = {"torso48": ("torso phantom 48^3 (--quick)", ["torso", "--dims", "48"])}
FLOOR_SJ, FLOOR_DIHEDRAL, TET_RATIO_BAR = 0.2, 15.0, 0.75


def inr_to_nrrd(inr_gz_bytes, path):
    """An INRimage-4 volume (256-byte text header, XDIM= VX= TYPE= PIXSIZE=, raw voxels) as a raw
    uint8 NRRD, the file both programs read. Returns (dims, spacing)."""
    data = gzip.decompress(inr_gz_bytes)
    end = data.index(b"##}") + 4  # the header ends with "##}\n", padded to a multiple of 256
    header = data[:end].decode("ascii", "replace")
    fields = dict(l.split("=", 1) for l in header.splitlines() if "=" in l)
    dims = [int(fields[k]) for k in ("XDIM", "YDIM", "ZDIM")]
    spacing = [float(fields.get(k, "1")) for k in ("VX", "VY", "VZ")]
    if fields.get("TYPE") != "unsigned fixed" or fields.get("PIXSIZE", "").split()[0] != "8" or \
            int(fields.get("VDIM", "1")) != 1:
        raise ValueError("only 8-bit unsigned scalar INR volumes are converted (%s)" % fields)
    voxels = data[end:end + dims[0] * dims[1] * dims[2]]
    if len(voxels) != dims[0] * dims[1] * dims[2]:
        raise ValueError("the INR volume has fewer voxels than its header says")
    with open(path, "wb") as f:
        f.write(("NRRD0004\n# converted from INRimage by bench_pipeline.py\ntype: uint8\ndimension: 3\n"
                 "space: left-posterior-superior\nsizes: %d %d %d\nspace directions: (%r,0,0) (0,%r,0) "
                 "(0,0,%r)\nspace origin: (0,0,0)\nkinds: domain domain domain\nendian: little\n"
                 "encoding: raw\n\n" % (tuple(dims) + tuple(spacing))).encode("ascii"))
        f.write(voxels)
    return dims, spacing


def parallel_input(cli, name, spec, workdir):
    """The input's NRRD file (written once, untimed) and its spacing, or (None, reason)."""
    path = os.path.join(workdir, name + ".nrrd")
    if spec is None:
        if not os.path.exists(CGAL_DATA):
            return None, "%s missing (apt-get install libcgal-demo)" % CGAL_DATA
        with tarfile.open(CGAL_DATA) as t:
            _, spacing = inr_to_nrrd(t.extractfile("data/images/liver.inr.gz").read(), path)
        return path, spacing
    p = subprocess.run([cli, "phantom"] + spec + ["-o", path], capture_output=True, text=True)
    if p.returncode != 0:
        return None, "biomesh3d phantom failed: %s" % (p.stderr.strip().splitlines() or ["?"])[-1]
    spacing = [1.0, 1.0, 1.0]
    with open(path, "rb") as f:
        for line in f.read(4096).split(b"\n\n")[0].decode("ascii", "replace").splitlines():
            if line.startswith("space directions:"):
                v = [float(x) for x in line.split(":", 1)[1].replace("(", " ").replace(")", " ")
                     .replace(",", " ").split()]
                spacing = [v[0], v[4], v[8]]
    return path, spacing


def timed(cmd, log, timeout):
    """Runs cmd with stdout and stderr to `log`: (return code or None on timeout, wall s, CPU s,
    peak MB). CPU and peak memory are wait4's: the process and its waited-for children."""
    with open(log, "w") as out:
        t0 = time.monotonic()
        # Its own process group, so that a timeout ends its children (TetGen) too.
        p = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, start_new_session=True)
        killed = []

        def kill():
            killed.append(1)
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except OSError:
                pass
        timer = threading.Timer(timeout, kill)
        timer.start()
        _, status, ru = os.wait4(p.pid, 0)
        wall = time.monotonic() - t0
        timer.cancel()
        p.returncode = os.waitstatus_to_exitcode(status)
    rc = None if killed else p.returncode
    return rc, wall, ru.ru_utime + ru.ru_stime, ru.ru_maxrss / 1024.0


def tail(log):
    try:
        lines = [l for l in open(log).read().strip().splitlines() if l.strip()]
    except OSError:
        return "?"
    return (lines or ["(no output)"])[-1][:100]


def run_ours_parallel(cli, nrrd, workdir, tag, threads, timeout, extra=(), who="ours"):
    rep = os.path.join(workdir, tag + ".json")
    if os.path.exists(rep):
        os.remove(rep)
    log = os.path.join(workdir, tag + ".log")
    rc, wall, cpu, peak = timed([cli, "tet", nrrd, "-o", os.path.join(workdir, tag + ".vtu"), "--report", rep,
                                 "--threads", str(threads)] + list(extra), log, timeout)
    row = {"who": who, "wall": wall, "cpu": cpu, "peak": peak}
    if rc is None:
        row["failed"] = "timed out after %.0f s" % timeout
    elif rc != 0:
        row["failed"] = "exit %d: %s" % (rc, tail(log))
    else:
        r = json.load(open(rep))
        sj, dh = quality(r, "ScaledJacobian"), quality(r, "MinDihedralAngle")
        cells = next((q["cells"] for q in r.get("quality", [])
                      if q["material"] == "all" and q["metric"] == "ScaledJacobian"), 0)
        row.update(tets=cells, sj_min=sj[0], sj_mean=sj[1], dihedral=dh[0],
                   tetgen=sum(s["seconds"] for s in r["stages"] if s["name"] == "tetrahedralize"))
    for f in (os.path.join(workdir, tag + ".vtu"),):
        if os.path.exists(f):
            os.remove(f)
    return row


def run_cgal_parallel(bench, nrrd, sizes, workdir, tag, timeout):
    log = os.path.join(workdir, tag + ".log")
    rc, wall, cpu, peak = timed([bench, nrrd, "--cell-size", "%.4g" % sizes[0], "--facet-size", "%.4g" % sizes[1],
                                 "--facet-distance", "%.4g" % sizes[2]], log, timeout)
    row = {"who": "CGAL-TBB", "wall": wall, "cpu": cpu, "peak": peak}
    if rc is None:
        row["failed"] = "timed out after %.0f s" % timeout
    elif rc != 0:
        row["failed"] = "exit %d: %s" % (rc, tail(log))
    else:
        r = {}
        for line in open(log).read().splitlines():
            k, _, v = line.partition(" ")
            try:
                r[k] = float(v)
            except ValueError:
                pass
        if "tets" not in r:
            row["failed"] = "no tets in its output: %s" % tail(log)
        else:
            row.update(tets=int(r["tets"]), sj_min=r.get("scaled_jacobian_min", float("nan")),
                       sj_mean=r.get("scaled_jacobian_avg", float("nan")),
                       dihedral=r.get("min_dihedral_deg", float("nan")), concurrency=r.get("concurrency"))
    return row


def median(xs):
    xs = sorted(xs)
    if not xs:
        return float("nan")
    n = len(xs)
    return xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2])


def fmt_row(name, i, r):
    head = "%-10s %-3d %-8s" % (name, i, r["who"])
    if "failed" in r:
        return "%s %8.1f %8.1f %8.0f  FAILED: %s" % (head, r["wall"], r["cpu"], r["peak"], r["failed"])
    return "%s %8.1f %8.1f %8.0f %10d %7.4f %7.4f %8.2f" % (head, r["wall"], r["cpu"], r["peak"], r["tets"],
                                                           r["sj_min"], r["sj_mean"], r["dihedral"])


def selected_inputs(a):
    """The input table (--quick: the small one), the names asked for (--inputs) and the pairs per
    input (--repeat, default 3; 1 with --quick)."""
    table = QUICK_INPUTS if a.quick else PARALLEL_INPUTS
    names = list(table) if not a.inputs else [n.strip() for n in a.inputs.split(",") if n.strip()]
    unknown = [n for n in names if n not in table]
    if unknown:
        sys.exit("unknown inputs %s (%s)" % (", ".join(unknown), ", ".join(table)))
    return table, names, 1 if a.quick else (a.repeat if a.repeat_given else 3)


def cgal_parallel(a):
    """Issue 25's harness: ours beside CGAL-TBB, alternating, per input."""
    table, names, repeat = selected_inputs(a)
    if not os.access(a.cgal_parallel, os.X_OK):
        sys.exit("%s is not an executable (configure with -DBIOMESH_BENCH_CGAL=ON and libtbb-dev)" % a.cgal_parallel)
    print("biomesh3d tet (defaults, --threads %d) beside %s, alternating, %d pair(s) per input; wall clock, "
          "CPU and peak memory of each process tree; timeout %.0f s per run" % (a.threads, a.cgal_parallel, repeat,
                                                                                 a.timeout), flush=True)
    hdr = "%-10s %-3s %-8s %8s %8s %8s %10s %7s %7s %8s" % ("input", "run", "who", "wall s", "CPU s", "peak MB",
                                                           "tets", "SJ min", "SJ mean", "min dih")
    summary = []
    with tempfile.TemporaryDirectory(dir=a.workdir) as d:
        for name in names:
            what, spec = table[name]
            nrrd, spacing = parallel_input(a.cli, name, spec, d)
            if nrrd is None:
                print("\n%s (%s): FAILED to make the input: %s" % (name, what, spacing), flush=True)
                summary.append((name, None, None, None, None, "no input: " + spacing))
                continue
            g = (spacing[0] * spacing[1] * spacing[2]) ** (1.0 / 3.0)
            sizes = (3 * g * a.cgal_scale, 3 * g * a.cgal_scale, g * a.cgal_scale)
            print("\n%s: %s, spacing %s mm; CGAL cell size %.3g, facet size %.3g, facet distance %.3g; "
                  "load average %.2f" % (name, what, "x".join("%.4g" % s for s in spacing), sizes[0], sizes[1],
                                         sizes[2], os.getloadavg()[0]))
            print(hdr, flush=True)
            pairs = []
            for i in range(1, repeat + 1):
                ours = run_ours_parallel(a.cli, nrrd, d, "%s_ours_%d" % (name, i), a.threads, a.timeout,
                                         a.ours_args)
                print(fmt_row(name, i, ours), flush=True)
                cg = run_cgal_parallel(a.cgal_parallel, nrrd, sizes, d, "%s_cgal_%d" % (name, i), a.timeout)
                print(fmt_row(name, i, cg), flush=True)
                pairs.append((ours, cg))
            ok = [(o, c) for o, c in pairs if "failed" not in o and "failed" not in c]
            ours_ok = [o for o, _ in pairs if "failed" not in o]
            cgal_ok = [c for _, c in pairs if "failed" not in c]
            ratio = median([o["wall"] / c["wall"] for o, c in ok]) if ok else float("nan")
            floors = bool(ours_ok) and len(ours_ok) == len(pairs) and all(
                o["sj_min"] >= FLOOR_SJ and o["dihedral"] >= FLOOR_DIHEDRAL for o in ours_ok)
            tets = (median([o["tets"] for o in ours_ok]) / median([c["tets"] for c in cgal_ok])
                    if ours_ok and cgal_ok else float("nan"))
            note = "" if len(ok) == len(pairs) else "%d of %d pairs failed" % (len(pairs) - len(ok), len(pairs))
            print("%s: median wall ours %.1f s, CGAL-TBB %.1f s; median pair ratio ours / CGAL %.2f; floors "
                  "(SJ >= %.1f, min dihedral >= %.0f) %s; tets ours / CGAL %.2f (bar >= %.2f: %s)%s"
                  % (name, median([o["wall"] for o in ours_ok]), median([c["wall"] for c in cgal_ok]), ratio,
                     FLOOR_SJ, FLOOR_DIHEDRAL, "met" if floors else "MISSED", tets, TET_RATIO_BAR,
                     "met" if tets >= TET_RATIO_BAR else "MISSED", "; " + note if note else ""), flush=True)
            summary.append((name, ratio, floors, tets, len(ok), note))
    print("\nsummary (issue 25: median wall ratio <= 1.0, floors met, tets >= %.2fx CGAL's):" % TET_RATIO_BAR)
    print("%-10s %12s %8s %11s %s" % ("input", "wall ratio", "floors", "tets ratio", ""))
    for name, ratio, floors, tets, n, note in summary:
        if ratio is None:
            print("%-10s %12s %8s %11s %s" % (name, "-", "-", "-", note))
            continue
        print("%-10s %12.2f %8s %11.2f %s" % (name, ratio, "met" if floors else "MISSED", tets, note))
    return 0


def blocks_vs_one(a):
    """Issue 26's in-process blocks: --blocks N against --blocks 1, alternating, per input."""
    table, names, repeat = selected_inputs(a)
    print("biomesh3d tet --blocks %d beside --blocks 1 (--threads %d), alternating, %d pair(s) per input"
          % (a.blocks, a.threads, repeat), flush=True)
    hdr = "%-10s %-3s %-8s %8s %8s %8s %10s %7s %7s %8s %8s" % (
        "input", "run", "who", "wall s", "CPU s", "peak MB", "tets", "SJ min", "SJ mean", "min dih", "TetGen s")
    summary = []
    with tempfile.TemporaryDirectory(dir=a.workdir) as d:
        for name in names:
            what, spec = table[name]
            nrrd, spacing = parallel_input(a.cli, name, spec, d)
            if nrrd is None:
                summary.append((name, None, None, None, "no input: " + spacing))
                continue
            print("\n%s: %s, spacing %s mm; load average %.2f" % (
                name, what, "x".join("%.4g" % s for s in spacing), os.getloadavg()[0]))
            print(hdr, flush=True)
            pairs = []
            for i in range(1, repeat + 1):
                row = []
                for nb in (1, a.blocks):
                    r = run_ours_parallel(a.cli, nrrd, d, "%s_b%d_%d" % (name, nb, i), a.threads, a.timeout,
                                          list(a.ours_args) + ["--blocks", str(nb)], "blocks %d" % nb)
                    line = fmt_row(name, i, r)
                    if "failed" not in r:
                        line += " %8.2f" % r["tetgen"]
                    print(line, flush=True)
                    row.append(r)
                pairs.append(row)
            ok = [(o, b) for o, b in pairs if "failed" not in o and "failed" not in b]
            ratio = median([b["wall"] / o["wall"] for o, b in ok]) if ok else float("nan")
            tg = median([b["tetgen"] / o["tetgen"] for o, b in ok if o["tetgen"] > 0]) if ok else float("nan")
            floors = bool(ok) and all(b["sj_min"] >= FLOOR_SJ and b["dihedral"] >= FLOOR_DIHEDRAL for _, b in ok)
            print("%s: median pair ratio blocks %d / blocks 1: wall %.2f, TetGen %.2f; floors with blocks %d %s"
                  % (name, a.blocks, ratio, tg, a.blocks, "met" if floors else "MISSED"), flush=True)
            summary.append((name, ratio, tg, floors, ""))
    print("\nsummary (issue 26: --blocks 2 <= 0.65x the wall time of --blocks 1 on 256^3):")
    print("%-10s %10s %10s %8s" % ("input", "wall", "TetGen", "floors"))
    for name, ratio, tg, floors, note in summary:
        if ratio is None:
            print("%-10s %10s %10s %8s %s" % (name, "-", "-", "-", note))
        else:
            print("%-10s %10.2f %10.2f %8s" % (name, ratio, tg, "met" if floors else "MISSED"))
    return 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", default=os.path.join(os.path.dirname(__file__), "..", "..", "build", "bin", "biomesh3d"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=None,
                    help="runs of the full size (default 1); pairs per input with --cgal-parallel (default 3)")
    ap.add_argument("--interior-size", type=float, default=None)
    ap.add_argument("--cgal", default=None, help="biomesh_bench_cgal_mesh3: run CGAL Mesh_3 on the same volume")
    ap.add_argument("--cgal-parallel", default=None, metavar="BENCH_TBB",
                    help="biomesh_bench_cgal_mesh3_tbb: issue 25's wall-clock comparison on its five inputs")
    ap.add_argument("--inputs", default=None,
                    help="with --cgal-parallel, a subset: " + ",".join(PARALLEL_INPUTS))
    ap.add_argument("--cgal-scale", type=float, default=1.0, help="with --cgal-parallel, CGAL's sizes times F")
    ap.add_argument("--timeout", type=float, default=900.0, help="with --cgal-parallel, seconds per run")
    ap.add_argument("--workdir", default=None, help="where the temporary files go (default: the system's)")
    ap.add_argument("--ours-args", default="", help="extra arguments for every run of ours (one string)")
    ap.add_argument("--blocks", type=int, default=0, metavar="N",
                    help="issue 26: --blocks N against --blocks 1 on the --cgal-parallel inputs")
    a = ap.parse_args()
    a.ours_args = shlex.split(a.ours_args)
    a.repeat_given = a.repeat is not None
    if a.repeat is None:
        a.repeat = 1
    if a.repeat < 1:
        ap.error("--repeat takes N >= 1")
    if a.blocks:
        sys.exit(blocks_vs_one(a))
    if a.cgal_parallel:
        sys.exit(cgal_parallel(a))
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

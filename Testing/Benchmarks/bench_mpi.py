#!/usr/bin/env python3
"""BioMesh Labels To Tets on MPI ranks of pvbatch: wall clock and each rank's peak memory.

    python3 Testing/Benchmarks/bench_mpi.py [--ranks 1,2,4] [--input phantom:thorax:128x128x111]
        [--repeat 3] [--moddir build/lib/python]

Runs `mpiexec -n N pvbatch Testing/Python/mpi_tet.py` for each N in turn, --repeat rounds
(alternating the rank counts within a round, since this machine's timings swing), and prints per
run the wall clock of the whole job, each rank's peak resident memory and CPU seconds (GNU time
around each rank's pvbatch), the tets and the worst quality on and off the seams
(check_pieces.py); then per N the median wall and its ratio to the first N's. More ranks than
cores are oversubscribed.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")


def median(xs):
    xs = sorted(xs)
    n = len(xs)
    return float("nan") if not n else (xs[n // 2] if n % 2 else 0.5 * (xs[n // 2 - 1] + xs[n // 2]))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ranks", default="1,2,4")
    ap.add_argument("--input", default="phantom:thorax:128x128x111")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--moddir", default=os.path.join(ROOT, "build", "lib", "python"))
    ap.add_argument("--mpiexec", default="mpiexec")
    ap.add_argument("--pvbatch", default="pvbatch")
    ap.add_argument("--pvpython", default="pvpython")
    a = ap.parse_args()
    ranks = [int(x) for x in a.ranks.split(",")]
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    walls = {n: [] for n in ranks}
    print("%s on %s MPI ranks of pvbatch, %d round(s)" % (a.input, a.ranks, a.repeat))
    print("%-5s %-5s %8s %10s %22s %22s %10s %8s %8s %8s %8s" % (
        "ranks", "round", "wall s", "tets", "peak MB per rank", "CPU s per rank", "max MB", "seam SJ", "seam dih",
        "rest SJ", "rest dih"))
    with tempfile.TemporaryDirectory() as d:
        for rnd in range(1, a.repeat + 1):
            for n in ranks:
                out = os.path.join(d, "n%d_%d.pvtu" % (n, rnd))
                cmd = [a.mpiexec, "-n", str(n), "--oversubscribe", "/usr/bin/time", "-f",
                       "rank-usage %M %U %S", a.pvbatch, "--force-offscreen-rendering",
                       os.path.join(ROOT, "Testing", "Python", "mpi_tet.py"), a.moddir, a.input, out]
                t0 = time.monotonic()
                p = subprocess.run(cmd, capture_output=True, text=True, env=env)
                wall = time.monotonic() - t0
                if p.returncode != 0:
                    print("%-5d %-5d FAILED (exit %d): %s" % (n, rnd, p.returncode, p.stderr.strip()[-300:]))
                    continue
                use = [tuple(float(x) for x in m.groups())
                       for m in re.finditer(r"rank-usage (\d+) ([\d.]+) ([\d.]+)", p.stdout + p.stderr)]
                q = subprocess.run([a.pvpython, "--force-offscreen-rendering",
                                    os.path.join(ROOT, "Testing", "Python", "check_pieces.py"), out],
                                   capture_output=True, text=True)
                r = json.loads(q.stdout.strip().splitlines()[-1]) if q.returncode == 0 else {}
                walls[n].append(wall)
                peaks = [u[0] / 1024.0 for u in use]
                cpus = [u[1] + u[2] for u in use]
                fmt = lambda v: "-" if v is None else "%.4f" % v
                print("%-5d %-5d %8.1f %10d %22s %22s %10.0f %8s %8s %8s %8s" % (
                    n, rnd, wall, r.get("tets", 0), "/".join("%.0f" % x for x in peaks),
                    "/".join("%.1f" % x for x in cpus), max(peaks) if peaks else 0, fmt(r.get("seam_sj")),
                    fmt(r.get("seam_dihedral")), fmt(r.get("rest_sj")), fmt(r.get("rest_dihedral"))), flush=True)
    base = median(walls[ranks[0]])
    print("\nmedian wall per rank count (ratio to %d rank%s):" % (ranks[0], "" if ranks[0] == 1 else "s"))
    for n in ranks:
        m = median(walls[n])
        print("  %d ranks: %.1f s (%.2f)" % (n, m, m / base if base == base and base > 0 else float("nan")))
    return 0


if __name__ == "__main__":
    sys.exit(main())

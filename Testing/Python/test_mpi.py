"""BioMesh Labels To Tets on 1, 2 and 4 MPI ranks of pvbatch (4 oversubscribed on 2 cores).

    python3 test_mpi.py MPIEXEC PVBATCH PVPYTHON MODDIR WORKDIR [INPUT]

Each rank meshes one block of the volume; the .pvtu pieces are merged by their GlobalPointIds
(check_pieces.py) and checked: one conforming mesh (no face in more than two tets, no duplicate
node, the pieces agree on every shared node's position, no inverted tet), the boundary area
within 1 % of the one-rank mesh's, every material's tet volume within 1 % of its voxel volume,
the quality floors (SJ >= 0.2, min dihedral >= 15 degrees) on the tets that touch a seam node and
on the others (the seam pass across ranks), and the same pieces byte for byte from a second run
with the same rank count.

A pvserver of 2 ranks with a pvpython client (the GUI's client-server path: Connect, the plugin
loaded on the server, the filter run there) writes the same pieces, byte for byte, as pvbatch on
2 ranks.

Then failures stay contained: a job whose ranks' TetGen runs all exceed their time limit, and a job
whose second rank alone runs out of its memory budget (an MPMD launch gives that rank
BIOMESH_MEMORY_LIMIT_MB=1), each end within two minutes with a non-zero code, every failing rank
naming its block (and for TetGen the slices), and the healthy rank saying which block failed.
"""
import json
import os
import socket
import subprocess
import sys
import time

mpiexec, pvbatch, pvpython, moddir, work = sys.argv[1:6]
spec = sys.argv[6] if len(sys.argv) > 6 else "phantom:torso:40"
pvserver = os.path.join(os.path.dirname(pvbatch), "pvserver")
here = os.path.dirname(os.path.abspath(__file__))
os.makedirs(work, exist_ok=True)
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
failures = []


def check(ok, what):
    print("%s: %s" % ("ok" if ok else "FAIL", what), flush=True)
    if not ok:
        failures.append(what)


def run(n, tag):
    out = os.path.join(work, "%s.pvtu" % tag)
    p = subprocess.run([mpiexec, "-n", str(n), "--oversubscribe", pvbatch, "--force-offscreen-rendering",
                        os.path.join(here, "mpi_tet.py"), moddir, spec, out],
                       capture_output=True, text=True, env=env, timeout=600)
    if p.returncode != 0:
        print(p.stdout[-2000:], p.stderr[-4000:])
        check(False, "%d ranks: pvbatch exit %d" % (n, p.returncode))
        return None
    q = subprocess.run([pvpython, "--force-offscreen-rendering", os.path.join(here, "check_pieces.py"), out],
                       capture_output=True, text=True, timeout=600)
    if q.returncode != 0:
        print(q.stdout[-2000:], q.stderr[-4000:])
        check(False, "%d ranks: check_pieces.py exit %d" % (n, q.returncode))
        return None
    r = json.loads(q.stdout.strip().splitlines()[-1])
    r["dir"] = os.path.join(work, tag)
    return r


def pieces_bytes(d):
    return [open(os.path.join(d, f), "rb").read() for f in sorted(os.listdir(d))]


one = run(1, "n1")
for n in (1, 2, 4):
    r = one if n == 1 else run(n, "n%d" % n)
    if r is None or one is None:
        continue
    print("%d ranks: %s" % (n, json.dumps({k: v for k, v in r.items() if k not in ("volumes", "voxel_volumes")})))
    check(r["pieces"] == n, "%d ranks: %d pieces" % (n, r["pieces"]))
    check(n == 1 or r["shared_nodes"] > 0, "%d ranks: the pieces share seam nodes (%d)" % (n, r["shared_nodes"]))
    check(r["overshared_faces"] == 0, "%d ranks: no face in more than two tets (%d)" % (n, r["overshared_faces"]))
    check(r["duplicates"] == 0, "%d ranks: no duplicate node (%d)" % (n, r["duplicates"]))
    check(r["disagreeing_nodes"] == 0, "%d ranks: the pieces agree on shared nodes (%d)" % (n, r["disagreeing_nodes"]))
    check(r["inverted"] == 0, "%d ranks: no inverted tet (%d)" % (n, r["inverted"]))
    rel = abs(r["boundary_area"] - one["boundary_area"]) / one["boundary_area"]
    check(rel <= 0.01, "%d ranks: boundary area within 1 %% of one rank's (%.3f %%)" % (n, 100 * rel))
    for m, v in r["voxel_volumes"].items():
        t = r["volumes"].get(m, 0.0)
        check(abs(t - v) <= 0.01 * v, "%d ranks: material %s volume %.1f within 1 %% of %.1f" % (n, m, t, v))
    check(r["rest_sj"] >= 0.2 and r["rest_dihedral"] >= 15.0,
          "%d ranks: floors away from the seams (SJ %.4f, dihedral %.2f)" % (n, r["rest_sj"], r["rest_dihedral"]))
    if n > 1:
        check(r["seam_tets"] > 0 and r["seam_sj"] >= 0.2 and r["seam_dihedral"] >= 15.0,
              "%d ranks: floors on the %d tets at the seams (SJ %.4f, dihedral %.2f; rest %.4f, %.2f)" % (
                  n, r["seam_tets"], r["seam_sj"], r["seam_dihedral"], r["rest_sj"], r["rest_dihedral"]))
again = run(2, "n2_again")
if again is not None and os.path.isdir(os.path.join(work, "n2")):
    check(pieces_bytes(os.path.join(work, "n2")) == pieces_bytes(os.path.join(work, "n2_again")),
          "2 ranks twice: the same pieces byte for byte")

# The client-server path: pvserver on 2 ranks, a pvpython client.
with socket.socket() as s:
    s.bind(("localhost", 0))
    port = s.getsockname()[1]
server_log = os.path.join(work, "pvserver.log")
with open(server_log, "w") as f:
    server = subprocess.Popen([mpiexec, "-n", "2", "--oversubscribe", pvserver, "--force-offscreen-rendering",
                               "--server-port=%d" % port], stdout=f, stderr=subprocess.STDOUT, env=env)
try:
    for _ in range(600):  # until it prints "Accepting connection(s): host:port" (or exits)
        if server.poll() is not None or "Accepting connection" in open(server_log).read():
            break
        time.sleep(0.1)
    c = subprocess.run([pvpython, "--force-offscreen-rendering", os.path.join(here, "mpi_tet.py"), moddir,
                        spec, os.path.join(work, "pvs.pvtu"), "--connect=%d" % port],
                       capture_output=True, text=True, env=env, timeout=600)
    if c.returncode != 0:
        print(c.stdout[-2000:], c.stderr[-4000:])
    check(c.returncode == 0 and "mesh:" in c.stdout, "pvserver on 2 ranks: the client runs the filter there")
    if c.returncode == 0 and os.path.isdir(os.path.join(work, "n2")):
        check(pieces_bytes(os.path.join(work, "pvs")) == pieces_bytes(os.path.join(work, "n2")),
              "pvserver on 2 ranks: the same pieces byte for byte as pvbatch on 2 ranks")
finally:
    try:
        server.wait(timeout=60)  # the server exits when its client disconnects
    except subprocess.TimeoutExpired:
        server.kill()
        check(False, "pvserver exits after its client")


def run_failing(tag, cmd):
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=120)
    except subprocess.TimeoutExpired:
        check(False, "%s: the job ends (it hung for 120 s)" % tag)
        return ""
    check(p.returncode != 0, "%s: the job ends with a non-zero code (%d)" % (tag, p.returncode))
    return p.stdout + p.stderr


pv = [pvbatch, "--force-offscreen-rendering"]
log = run_failing("TetGen time limit on 2 ranks",
                  [mpiexec, "-n", "2", "--oversubscribe"] + pv +
                  [os.path.join(here, "mpi_tet.py"), moddir, spec, os.path.join(work, "fail_t.pvtu"),
                   "TimeLimit=0.0001"])
for k in (1, 2):
    check(("block %d of 2 (slices " % k) in log and "TetGen exceeded the time limit" in log,
          "TetGen time limit: rank %d names its block, its slices and the cause" % k)
main = [os.path.join(moddir, "biomesh3d", "__main__.py"), "tet", spec, "-o", os.path.join(work, "fail_m.pvtu")]
log = run_failing("rank 2 out of memory",
                  [mpiexec, "--oversubscribe", "-x", "PYTHONPATH=" + moddir, "-n", "1"] + pv + main +
                  [":", "-n", "1", "-x", "BIOMESH_MEMORY_LIMIT_MB=1"] + pv + main)
check("block 2 of 2: " in log and "memory limit of 1 MiB" in log,
      "rank 2 out of memory: it names its block and the limit")
check("biomesh3d: error: labels to tets: Labels to tets: block 2 of 2 failed (its process reports why)" in log,
      "rank 2 out of memory: rank 1's command line says which block failed")
if failures:
    print("%d failures" % len(failures))
    sys.exit(1)
print("all passed")

"""Export round trips with real readers: meshio (Debian's python3-meshio) and `gmsh -check`.

Usage: /usr/bin/python3 test_export.py BIOMESH3D WORK_DIR PVPYTHON
"""
import json
import os
import subprocess
import sys

import meshio
import numpy as np

exe, work, pvpython = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(work, exist_ok=True)
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def run(*args, expect=0):
    p = subprocess.run([exe] + [str(a) for a in args], capture_output=True, text=True)
    if p.returncode != expect:
        print(p.stdout, p.stderr)
        failures.append("exit %d for %s" % (p.returncode, args))
    return p


def path(f):
    return os.path.join(work, f)


def volume_cells(m):
    n, tags = 0, []
    for i, c in enumerate(m.cells):
        if c.type in ("tetra", "hexahedron"):
            n += len(c.data)
    return n


# A tet mesh of the torso (5 materials) and its reference counts, from the .vtu via meshio.
run("tet", "phantom:torso:24", "-o", path("torso.vtu"), "--no-improve")
ref = meshio.read(path("torso.vtu"))
npts = len(ref.points)
ntets = sum(len(c.data) for c in ref.cells if c.type == "tetra")
mats = np.concatenate([d for c, d in zip(ref.cells, ref.cell_data["Material"]) if c.type == "tetra"])
labels = sorted(set(int(x) for x in mats))
print("reference: %d points, %d tets, materials %s" % (npts, ntets, labels))

# A hex mesh: two materials in a 4x3x2 grid of cubes, written with meshio (ASCII VTU).
pts, hexes, hmat = [], [], []
nx, ny, nz = 4, 3, 2
idx = lambda i, j, k: i + (nx + 1) * (j + (ny + 1) * k)
for k in range(nz + 1):
    for j in range(ny + 1):
        for i in range(nx + 1):
            pts.append((i, j, k))
for k in range(nz):
    for j in range(ny):
        for i in range(nx):
            hexes.append([idx(i, j, k), idx(i + 1, j, k), idx(i + 1, j + 1, k), idx(i, j + 1, k),
                          idx(i, j, k + 1), idx(i + 1, j, k + 1), idx(i + 1, j + 1, k + 1), idx(i, j + 1, k + 1)])
            hmat.append(7 if i < 2 else 9)
meshio.write(path("hex.vtu"), meshio.Mesh(np.array(pts, float), [("hexahedron", np.array(hexes))],
                                          cell_data={"Material": [np.array(hmat, np.int32)]}), binary=False)

for src, nvol, vlabels, vtype in ((path("torso.vtu"), ntets, labels, "tetra"), (path("hex.vtu"), len(hexes), [7, 9], "hexahedron")):
    base = os.path.splitext(os.path.basename(src))[0]
    for ext, extra in (("msh", []), ("msh", ["--msh-version", "2.2"]), ("inp", []), ("mesh", []), ("node", [])):
        if ext == "node" and vtype != "tetra":
            p = run("export", src, "-o", path(base + ".node"), expect=1)
            check("tetrahedra" in p.stderr, "TetGen format refuses hexes with a message")
            continue
        out = path("%s%s.%s" % (base, "_22" if extra else "", ext))
        run("export", src, "-o", out, *extra)
        m = meshio.read(out, file_format="tetgen") if ext == "node" else meshio.read(out)
        what = "%s %s%s" % (base, ext, " 2.2" if extra else "")
        check(len(m.points) == len(ref.points) if vtype == "tetra" else len(m.points) == len(pts), what + ": node count")
        check(volume_cells(m) == nvol, what + ": %d volume cells" % volume_cells(m))
        if ext == "msh":
            names = set(m.field_data.keys())
            check(all("material_%d" % l in names for l in vlabels), what + ": a physical volume per material")
            check(any(n.startswith("boundary_") for n in names), what + ": boundary surfaces named")
            if vtype == "tetra":
                check(any(n.startswith("interface_") for n in names), what + ": interface surfaces named")
            # physical tag of every volume cell maps to its material name
            tag_of = {v[0]: k for k, v in m.field_data.items()}
            got = []
            for c, tags in zip(m.cells, m.cell_data["gmsh:physical"]):
                if c.type == vtype:
                    got.extend(tag_of[int(t)] for t in tags)
            check(sorted(set(got)) == sorted("material_%d" % l for l in vlabels), what + ": volume tags")
            g = subprocess.run(["gmsh", out, "-check"], capture_output=True, text=True)
            check(g.returncode == 0 and "Error" not in g.stdout + g.stderr, what + ": gmsh -check accepts it")
        if ext == "inp":
            check(all("material_%d" % l in m.cell_sets for l in vlabels), what + ": *ELSET per material")
            sizes = sum(len(np.concatenate(m.cell_sets["material_%d" % l])) for l in vlabels)
            check(sizes == nvol, what + ": element sets cover every element")
        if ext == "mesh":
            refs = np.concatenate([d for c, d in zip(m.cells, m.cell_data["medit:ref"]) if c.type == vtype])
            check(sorted(set(int(x) for x in refs)) == vlabels, what + ": material references")
        if ext == "node":
            refs = np.concatenate([d for c, d in zip(m.cells, m.cell_data["tetgen:ref"]) if c.type == vtype])
            check(sorted(set(int(x) for x in refs)) == vlabels, what + ": region attributes")

# Exodus: ParaView's reader finds a named block per material and side sets whose faces are
# exactly the mesh's boundary and interface faces (which checks the side numbering).
def material_faces(points, cells, mat, vtype):
    fidx = [(0, 1, 3), (1, 2, 3), (2, 0, 3), (0, 2, 1)] if vtype == "tetra" else \
        [(0, 4, 7, 3), (1, 2, 6, 5), (0, 1, 5, 4), (3, 7, 6, 2), (0, 3, 2, 1), (4, 5, 6, 7)]
    own = {}
    for c, m in zip(cells, mat):
        for f in fidx:
            own.setdefault(tuple(sorted(int(c[i]) for i in f)), []).append(int(m))
    key = lambda ids: tuple(sorted(tuple(round(float(v), 5) for v in points[i]) for i in ids))
    return sorted(key(k) for k, ms in own.items() if len(ms) == 1 or ms[0] != ms[1])


tcells = np.concatenate([c.data for c in ref.cells if c.type == "tetra"])
for src, cells, mat, pts_, vlabels, vtype in ((path("torso.vtu"), tcells, mats, ref.points, labels, "tetra"),
                                              (path("hex.vtu"), hexes, hmat, np.array(pts, float), [7, 9], "hexahedron")):
    base = os.path.splitext(os.path.basename(src))[0]
    out = path(base + ".exo")
    run("export", src, "-o", out)
    env = dict(os.environ)
    p = subprocess.run([pvpython, "--force-offscreen-rendering", os.path.join(os.path.dirname(__file__), "read_exodus.py"),
                        out, path(base + "_exo.json")], capture_output=True, text=True, env=env)
    if p.returncode != 0:
        print(p.stdout, p.stderr)
    res = json.load(open(path(base + "_exo.json"))) if p.returncode == 0 else {"blocks": [], "elements": 0, "sidesets": [], "faces": []}
    what = base + " exo"
    check(sorted(res["blocks"]) == sorted("material_%d" % l for l in vlabels), what + ": a named block per material %s" % res["blocks"])
    check(res["elements"] == len(cells), what + ": %d elements" % res["elements"])
    check(any(n.startswith("boundary_") for n in res["sidesets"]) and len(res["nodesets"]) == len(res["sidesets"]),
          what + ": side sets and node sets %s" % res["sidesets"])
    expected = material_faces(pts_, cells, mat, vtype)
    got = sorted(tuple(tuple(v) for v in f) for f in res["faces"])
    check(got == expected, what + ": side sets hold exactly the %d boundary/interface faces (read %d)" % (len(expected), len(got)))

# The acceptance commands: biomesh3d tet phantom:torso -o torso.msh / torso.inp.
for ext in ("msh", "inp"):
    out = path("accept_torso." + ext)
    run("tet", "phantom:torso", "-o", out)
    m = meshio.read(out)
    check(volume_cells(m) > 1000, "biomesh3d tet phantom:torso -o torso.%s: %d tets read back" % (ext, volume_cells(m)))

# Per-material closed surfaces.
run("export", path("torso.vtu"), "-o", path("surf.stl"))
for l in labels:
    f = path("surf_material_%d.stl" % l)
    ok = os.path.exists(f)
    if ok:
        s = meshio.read(f)
        tris = s.cells[0].data
        # closed: every edge used twice
        edges = {}
        for t in tris:
            for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
                key = (min(a, b), max(a, b))
                edges[key] = edges.get(key, 0) + 1
        ok = all(v % 2 == 0 for v in edges.values())
    check(ok, "material %d: a closed STL surface" % l)
run("export", path("torso.vtu"), "-o", path("surf.off"))
check(os.path.exists(path("surf_material_1.off")), "OFF surfaces")
run("export", path("torso.vtu"), "-o", path("surf.vtp"))
check(all(os.path.exists(path("surf_material_%d.vtp" % l)) for l in labels), "VTP surfaces per material")
# Per interface: one open surface per pair; together they hold every boundary/interface face once.
run("export", path("torso.vtu"), "-o", path("if.stl"), "--per-interface")
tri_count = 0
names = sorted(f for f in os.listdir(work) if f.startswith("if_") and f.endswith(".stl"))
for f in names:
    tri_count += len(meshio.read(path(f)).cells[0].data)
own = {}
for c, mm in zip(tcells, mats):
    for fidx in ((0, 1, 3), (1, 2, 3), (2, 0, 3), (0, 2, 1)):
        own.setdefault(tuple(sorted(int(c[i]) for i in fidx)), []).append(int(mm))
nif = sum(1 for ms in own.values() if len(ms) == 1 or ms[0] != ms[1])
check(any(n.startswith("if_boundary_") for n in names) and any(n.startswith("if_interface_") for n in names)
      and tri_count == nif, "per-interface STL surfaces: %s hold %d of %d faces" % (names, tri_count, nif))

# Split nodes on an interface: more nodes, same elements.
run("export", path("torso.vtu"), "-o", path("split.msh"), "--split-interface", "2,3")
m = meshio.read(path("split.msh"))
check(len(m.points) > npts and volume_cells(m) == ntets, "split interface 2|3: %d -> %d nodes" % (npts, len(m.points)))

# Bad inputs: no Material, triangles, empty, unwritable path.
meshio.write(path("nomat.vtu"), meshio.Mesh(ref.points, [("tetra", np.concatenate([c.data for c in ref.cells if c.type == "tetra"]))]), binary=False)
p = run("export", path("nomat.vtu"), "-o", path("x.msh"), expect=1)
check("Material" in p.stderr, "no Material array: clear message")
meshio.write(path("tris.vtu"), meshio.Mesh(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], float), [("triangle", np.array([[0, 1, 2]]))],
                                            cell_data={"Material": [np.array([1], np.int32)]}), binary=False)
p = run("export", path("tris.vtu"), "-o", path("x.inp"), expect=1)
check("cell type" in p.stderr, "unsupported cells: clear message")
# Every writer: no Material, unsupported or mixed cell types, an empty mesh, an unwritable path.
meshio.write(path("empty.vtu"), meshio.Mesh(np.zeros((0, 3)), [("tetra", np.zeros((0, 4), int))],
                                            cell_data={"Material": [np.zeros(0, np.int32)]}), binary=False)
mixed_pts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1], [0, 0, 2]], float)
meshio.write(path("mixed.vtu"), meshio.Mesh(mixed_pts, [("hexahedron", np.array([[0, 1, 2, 3, 4, 5, 6, 7]])),
                                                        ("tetra", np.array([[4, 5, 6, 8]]))],
                                            cell_data={"Material": [np.array([1], np.int32), np.array([2], np.int32)]}), binary=False)
for ext in ("msh", "inp", "mesh", "node", "exo", "stl", "vtp"):
    for src, words in (("nomat", ["Material"]), ("tris", ["cell type"]), ("empty", ["no cells", "empty"]),
                       ("mixed", ["mixed", "cell type", "one cell type"])):
        p = run("export", path(src + ".vtu"), "-o", path("bad_%s.%s" % (src, ext)), expect=1)
        msg = p.stderr.strip()
        check(any(w in msg for w in words) and len(msg.splitlines()) == 1 and "Traceback" not in msg,
              "%s writer, %s input: %s" % (ext, src, msg))
    p = run("export", path("torso.vtu"), "-o", "/nonexistent/dir/x." + ext, expect=1)
    check(any(w in p.stderr for w in ("cannot open", "cannot create", "cannot write", "does not exist")),
          "%s writer, unwritable path: %s" % (ext, p.stderr.strip()))
p = run("export", path("torso.vtu"), "-o", path("x.xyz"), expect=2)
check("export writes" in p.stderr, "unknown extension: clear message")

if failures:
    print("%d FAILED" % len(failures))
    sys.exit(1)
print("all passed")

"""Command line tests for biomesh3d, run with pvpython (for VTK's readers).

Usage: pvpython test_cli.py BIOMESH3D WORK_DIR DATA_DIR TEST_NAME
Each TEST_NAME is one ctest test; every output file is read back with VTK's readers.
"""
import json
import os
import struct
import subprocess
import sys
import time

from paraview.vtk.vtkIOXML import vtkXMLPolyDataReader, vtkXMLUnstructuredGridReader

exe, work, data, name = sys.argv[1:5]
os.makedirs(work, exist_ok=True)


def run(*args, expect=0):
    t0 = time.time()
    p = subprocess.run([exe] + [str(a) for a in args], capture_output=True, text=True)
    dt = time.time() - t0
    print("$ biomesh3d", " ".join(str(a) for a in args), "-> exit %d in %.1f s" % (p.returncode, dt))
    if p.returncode != expect:
        print(p.stdout)
        print(p.stderr)
        raise AssertionError("exit code %d, expected %d" % (p.returncode, expect))
    return p, dt


def path(f):
    return os.path.join(work, f)


def read_vtu(f):
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(f)
    r.Update()
    return r.GetOutput()


def read_vtp(f):
    r = vtkXMLPolyDataReader()
    r.SetFileName(f)
    r.Update()
    return r.GetOutput()


def write_nrrd(f, dims, values, typ="uint8", fmt="B"):
    with open(f, "wb") as out:
        out.write(("NRRD0004\ntype: %s\ndimension: 3\nspace: left-posterior-superior\nsizes: %d %d %d\n"
                   "space directions: (1,0,0) (0,1,0) (0,0,1)\n"
                   "kinds: domain domain domain\nendian: little\nencoding: raw\n\n" % (typ, dims[0], dims[1], dims[2])).encode())
        out.write(struct.pack("<%d%s" % (len(values), fmt), *values))


def one_line_error(p, *needles):
    err = p.stderr.strip().splitlines()
    assert len(err) >= 1 and err[-1].startswith("biomesh3d: error: "), p.stderr
    for n in needles:
        assert n in err[-1], "'%s' not in: %s" % (n, err[-1])


def test_tet_phantom_with_report():
    out, rep = path("torso.vtu"), path("torso.json")
    p, _ = run("tet", "phantom:torso:40", "-o", out, "--report", rep)
    assert "ScaledJacobian" in p.stdout and "tetrahedralize" in p.stdout
    m = read_vtu(out)
    assert m.GetNumberOfCells() > 2000, m.GetNumberOfCells()
    mat = m.GetCellData().GetArray("Material")
    assert mat is not None
    assert set(int(mat.GetValue(i)) for i in range(m.GetNumberOfCells())) == {1, 2, 3, 4, 5}
    r = json.load(open(rep))
    names = [s["name"] for s in r["stages"]]
    assert names[:9] == ["read", "stair-step surface", "fair", "decimate", "surface check",
                         "tetrahedralize", "quality before", "improve", "label agreement"], names
    assert "quality_before_improvement" in r
    stages = {s["name"]: s for s in r["stages"]}
    assert stages["decimate"]["triangles"] < 0.2 * stages["stair-step surface"]["triangles"]
    assert r["smp_backend"] == "STDThread"
    assert any(q["metric"] == "MinDihedralAngle" and q["material"] == "all" for q in r["quality"])
    # Smoothing moves interfaces by a fraction of a voxel: small materials change most.
    for mm in r["materials"]:
        assert abs(mm["relative_difference"]) < 0.05, mm
    assert r["label_agreement"] > 0.97, r["label_agreement"]
    assert len(r["scaled_jacobian_histogram"]["All"]) == 20
    # Components and thickness per label: the lungs are one label in two components, in the
    # labels and in the mesh; the torso's organs are all thicker than 3 voxels at 40^3.
    ins = {x["label"]: x for x in r["input_labels"]}
    assert sorted(ins) == [0, 1, 2, 3, 4, 5], ins
    assert sum(x["voxels"] for x in ins.values()) == 40 ** 3
    assert ins[2]["components"] == 2 and ins[3]["components"] == 1, ins
    for mm in r["materials"]:
        assert mm["voxel_components"] == ins[mm["label"]]["components"], mm
        assert mm["thickness_voxels"] > 3, mm
    assert {mm["label"]: mm["components"] for mm in r["materials"]}[2] == 2, r["materials"]
    # The interior lattice seeds the inside by default; --no-lattice leaves it to TetGen.
    assert stages["tetrahedralize"]["lattice_points"] > 0, stages["tetrahedralize"]
    run("tet", "phantom:torso:40", "-o", path("nolattice.vtu"), "--no-lattice", "--no-improve",
        "--report", path("nolattice.json"))
    nl = {s["name"]: s for s in json.load(open(path("nolattice.json")))["stages"]}
    assert nl["tetrahedralize"]["lattice_points"] == 0, nl["tetrahedralize"]
    # The stair-step route keeps volumes exactly.
    run("tet", "phantom:torso:32", "-o", path("exact.vtu"), "--no-fair", "--no-decimate",
        "--report", path("exact.json"))
    ex = json.load(open(path("exact.json")))
    assert [s["name"] for s in ex["stages"]][2] == "surface check"
    for mm in ex["materials"]:
        assert abs(mm["relative_difference"]) < 1e-6, mm
    assert ex["label_agreement"] == 1.0


def test_tet_nrrd_file_and_options():
    out = path("spheres.vtu")
    run("tet", os.path.join(data, "spheres_24x24x20.nrrd"), "-o", out, "--radius-edge", "2",
        "--max-volume", "5", "--extra-point", "12,12,12", "--threads", "1")
    m = read_vtu(out)
    assert m.GetNumberOfCells() > 0
    found = any(tuple(m.GetPoint(i)) == (12.0, 12.0, 12.0) for i in range(m.GetNumberOfPoints()))
    assert found, "extra point is a mesh node"


def test_surface_and_quality():
    out = path("torso.vtp")
    run("surface", "phantom:torso:32", "-o", out, "--resample", "2")
    s = read_vtp(out)
    assert s.GetNumberOfCells() > 0
    assert s.GetCellData().GetArray("Materials").GetNumberOfComponents() == 2
    assert s.GetPointData().GetArray("VertexKind") is not None
    raw = path("raw.vtp")
    run("surface", "phantom:torso:32", "-o", raw, "--no-fair", "--no-decimate", "--quads")
    assert read_vtp(raw).GetCell(0).GetNumberOfPoints() == 4
    run("surface", "phantom:torso:32", "-o", path("half.vtp"), "--decimate", "0.5", "--fair-iterations", "5")
    mesh = path("q.vtu")
    run("tet", "phantom:spheres:20", "-o", mesh)
    p, _ = run("quality", mesh, "--report", path("q.json"))
    assert "MaxDihedralAngle" in p.stdout
    assert json.load(open(path("q.json")))["quality"][0]["cells"] == read_vtu(mesh).GetNumberOfCells()


def test_surface_nets_extraction():
    # --extract nets: a smooth partition (no fairing), every pair of the stair-step surface once.
    st, nets = path("st.vtp"), path("nets.vtp")
    run("surface", "phantom:torso:40", "-o", st, "--no-fair", "--no-decimate")
    p, _ = run("surface", "phantom:torso:40", "-o", nets, "--extract", "nets", "--no-decimate",
               "--report", path("nets.json"))
    assert "surface nets" in p.stdout and "fair" not in p.stdout.replace("surface nets", "")
    a, b = read_vtp(st), read_vtp(nets)
    assert a.GetNumberOfCells() == b.GetNumberOfCells()
    assert a.GetNumberOfPoints() == b.GetNumberOfPoints()

    def pairs(s):
        m = s.GetCellData().GetArray("Materials")
        return {(int(m.GetComponent(i, 0)), int(m.GetComponent(i, 1))) for i in range(m.GetNumberOfTuples())}
    assert pairs(a) == pairs(b)
    moved = max(abs(a.GetPoint(i)[k] - b.GetPoint(i)[k]) for i in range(a.GetNumberOfPoints()) for k in range(3))
    assert 0.05 < moved <= 0.5 + 1e-9, moved
    stages = [x["name"] for x in json.load(open(path("nets.json")))["stages"]]
    assert "surface nets" in stages, stages
    # The tet route through nets, with decimation, keeps every material.
    mesh = path("nets.vtu")
    run("tet", "phantom:torso:40", "--extract", "nets", "-o", mesh)
    m = read_vtu(mesh)
    mat = m.GetCellData().GetArray("Material")
    assert {int(mat.GetValue(i)) for i in range(mat.GetNumberOfTuples())} == {1, 2, 3, 4, 5}
    one_line_error(run("surface", "phantom:torso:20", "-o", path("x.vtp"), "--extract", "marching", expect=2)[0],
                   "--extract", "stairstep or nets")
    # --remesh (target edge in voxels) after surface nets replaces decimation.
    rm = path("remeshed.vtp")
    p, _ = run("surface", "phantom:torso:40", "-o", rm, "--extract", "nets", "--remesh", "2")
    assert "remesh" in p.stdout and "decimate" not in p.stdout, p.stdout
    r = read_vtp(rm)
    assert 0 < r.GetNumberOfCells() < b.GetNumberOfCells()
    assert pairs(r) == pairs(b)
    one_line_error(run("surface", "phantom:torso:20", "-o", path("x.vtp"), "--remesh", "0", expect=2)[0], "--remesh")
    one_line_error(run("surface", "phantom:torso:20", "-o", path("x.vtp"), "--extract", "nets", "--remesh",
                       "--remesh-adaptivity", "-1", expect=2)[0], "--remesh-adaptivity")
    ad = path("adaptive.vtp")
    run("surface", "phantom:torso:40", "-o", ad, "--extract", "nets", "--remesh", "2", "--remesh-adaptivity", "0.3",
        "--remesh-max-edge", "6")
    assert pairs(read_vtp(ad)) == pairs(b)


def test_deterministic_across_threads_and_runs():
    # The whole pipeline (surface, fair, decimate, TetGen, improvement, export) gives
    # byte-identical files for 1 and 2 threads and for repeated runs.
    outs = []
    for threads in ("1", "2", "2"):
        o = path("det_%d.msh" % len(outs))
        run("tet", "phantom:torso:40", "-o", o, "--threads", threads)
        outs.append(open(o, "rb").read())
    assert outs[0] == outs[1], "1 and 2 threads differ"
    assert outs[1] == outs[2], "two runs differ"
    nets = []
    for threads in ("1", "2"):
        o = path("detn_%s.msh" % threads)
        run("tet", "phantom:torso:32", "--extract", "nets", "--remesh", "2", "-o", o, "--threads", threads)
        nets.append(open(o, "rb").read())
    assert nets[0] == nets[1], "surface nets + remesh: 1 and 2 threads differ"
    # Decimation in blocks (the default from 100,000 triangles), forced on a small input.
    blocks = []
    for threads in ("1", "2"):
        o = path("detb_%s.msh" % threads)
        run("tet", "phantom:torso:40", "--decimate-blocks", "3", "-o", o, "--threads", threads)
        blocks.append(open(o, "rb").read())
    assert blocks[0] == blocks[1], "decimation in 3 blocks: 1 and 2 threads differ"
    assert blocks[0] != outs[0], "--decimate-blocks 3 was not used"


def test_improve_command():
    mesh = path("raw.vtu")
    run("tet", "phantom:torso:32", "-o", mesh, "--no-improve")
    out = path("improved.vtu")
    p, _ = run("improve", mesh, "-o", out, "--report", path("imp.json"))
    r = json.load(open(path("imp.json")))
    before = {(q["metric"], q["material"]): q for q in r["quality_before_improvement"]}
    after = {(q["metric"], q["material"]): q for q in r["quality"]}
    sj0, sj1 = before[("ScaledJacobian", "all")], after[("ScaledJacobian", "all")]
    print("scaled Jacobian min %.3f -> %.3f, average %.3f -> %.3f" % (sj0["minimum"], sj1["minimum"], sj0["average"], sj1["average"]))
    assert sj1["average"] > sj0["average"]
    assert sj1["minimum"] > 0
    m = read_vtu(out)
    assert m.GetCellData().GetArray("Material") is not None
    for method in ("laplacian", "smart-laplacian", "untangle", "shape"):
        run("improve", mesh, "-o", path(method + ".vtu"), "--method", method, "--iterations", "3")
    run("improve", mesh, "-o", path("crease.vtu"), "--crease-angle", "40", "--iterations", "3")
    p, _ = run("improve", mesh, "-o", path("x.vtu"), "--crease-angle", "120", expect=2)
    one_line_error(p, "--crease-angle")
    p, _ = run("improve", mesh, "-o", path("x.vtu"), "--method", "magic", expect=2)
    one_line_error(p, "--method")
    # Passed on unchecked once (the filter refused it: exit 1); now the option's range.
    for opt, bad, says in (("--iterations", "-1", ">= 0"), ("--bins", "0", "[1, 10000]")):
        p, _ = run("improve", mesh, "-o", path("x.vtu"), opt, bad, expect=2)
        one_line_error(p, opt, says)
    p, _ = run("improve", path("missing.vtu"), "-o", path("x.vtu"), expect=1)
    one_line_error(p, "cannot read")


def test_phantom_command_writes_readable_volumes():
    # Every format reads back the same labels: identical stair-step surfaces. After fairing and
    # decimation NRRD and VTI (double spacing) still agree exactly; MetaImage and NIfTI store
    # the spacing as float32 (0.8 -> 0.800000012), and where decimation meets exactly symmetric
    # stair steps (the stray voxels, which fairing leaves as cubes) ties between equal costs
    # can then fall differently: those agree within 1 %.
    stair, default = [], []
    for ext in ("nrrd", "vti", "mha", "nii", "nii.gz"):
        f = path("liver." + ext)
        run("phantom", "liver", "--dims", "40x30x20", "--spacing", "0.8x0.8x1.5", "-o", f)
        run("surface", f, "-o", path("liver_%s_stair.vtp" % ext), "--no-fair", "--no-decimate")
        run("surface", f, "-o", path("liver_%s.vtp" % ext))
        s0 = read_vtp(path("liver_%s_stair.vtp" % ext))
        s = read_vtp(path("liver_%s.vtp" % ext))
        assert s.GetNumberOfCells() > 0
        stair.append(s0.GetNumberOfCells())
        default.append(s.GetNumberOfCells())
    assert len(set(stair)) == 1, "every format gives the same stair-step surface: %s" % stair
    assert default[0] == default[1], "NRRD and VTI give the same surface: %s" % default
    assert max(default) - min(default) <= 0.01 * default[0], "all formats within 1 %%: %s" % default
    # The seeded phantoms: --seed changes the random volume, the same seed gives the same file; the
    # synthetic phantoms default to 48^3. Thickness is in voxels: the thin phantom's 1-voxel tube
    # (label 5) and 3-voxel sheet (label 4) as the report measures them.
    for seed, name in (("1", "a"), ("1", "b"), ("2", "c")):
        run("phantom", "random", "--seed", seed, "--dims", "24", "-o", path("random_%s.nrrd" % name))
    data = [open(path("random_%s.nrrd" % n), "rb").read() for n in "abc"]
    assert data[0] == data[1] and data[0] != data[2]
    p, _ = run("phantom", "thin", "-o", path("thin.nrrd"))
    assert "48 x 48 x 48" in p.stdout, p.stdout
    run("tet", path("thin.nrrd"), "-o", path("thin.vtu"), "--no-fair", "--no-decimate", "--no-improve",
        "--report", path("thin.json"))
    thick = {x["label"]: x["thickness_voxels"] for x in json.load(open(path("thin.json")))["input_labels"]}
    assert thick[5] == 1 and thick[6] == 2 and thick[4] == 3 and thick[1] > 3, thick


def test_bad_inputs():
    p, _ = run("tet", path("missing.nrrd"), "-o", path("x.vtu"), expect=1)
    one_line_error(p, "cannot read")
    # A memory limit below what a stage needs: refused before allocating, with the numbers.
    p, _ = run("tet", "phantom:torso:64", "-o", path("x.vtu"), "--memory-limit", "1", expect=1)
    one_line_error(p, "memory limit of 1 MiB")
    p, _ = run("hex", "phantom:torso:64", "-o", path("x.vtu"), "--memory-limit", "1", expect=1)
    one_line_error(p, "memory limit")
    junk = path("junk.nrrd")
    open(junk, "w").write("this is not a nrrd file\n")
    p, _ = run("tet", junk, "-o", path("x.vtu"), expect=1)
    one_line_error(p)
    flt = path("float.nrrd")
    # (VTK's NRRD reader takes a first axis of 9 or fewer samples for vector components.)
    write_nrrd(flt, (12, 12, 12), [0.5 * (i % 3) for i in range(12 ** 3)], "float", "f")
    p, _ = run("tet", flt, "-o", path("x.vtu"), expect=1)
    one_line_error(p, "non-integer")
    # --threshold makes labels of an intensity image: values >= T are 1, the rest 0 (the float
    # volume holds 0, 0.5 and 1.0 in turn: a third of it is >= 0.75, two thirds >= 0.25).
    for t, ones in (("0.75", 12 ** 3 // 3), ("0.25", 2 * 12 ** 3 // 3)):
        p, _ = run("hex", flt, "--threshold", t, "-o", path("thr.vtu"))
        assert "%d of %d voxels become label 1" % (ones, 12 ** 3) in p.stdout, p.stdout
        g = read_vtu(path("thr.vtu"))
        assert g.GetNumberOfCells() == ones, (t, g.GetNumberOfCells())
    p, _ = run("surface", flt, "--threshold", "2", "-o", path("x.vtp"), expect=1)
    one_line_error(p, "--threshold 2 puts no voxel", "values 0 to 1")
    p, _ = run("surface", flt, "--threshold", "-1", "-o", path("x.vtp"), expect=1)
    one_line_error(p, "puts every voxel")
    p, _ = run("surface", flt, "--threshold", "half", "-o", path("x.vtp"), expect=2)
    one_line_error(p, "--threshold must be a number")
    p, _ = run("hex", "--surface", path("x.vtp"), "--threshold", "1", "--cell-size", "1",
               "-o", path("x.vtu"), expect=2)
    one_line_error(p, "--threshold applies to a LABELS volume")
    single = path("single.nrrd")
    write_nrrd(single, (12, 12, 12), [3] * 12 ** 3)
    p, _ = run("tet", single, "-o", path("x.vtu"), expect=1)
    one_line_error(p, "single label")
    p, _ = run("tet", "phantom:torso:16", "--keep", "99", "-o", path("x.vtu"), expect=1)
    one_line_error(p, "empty")
    p, _ = run("tet", "phantom:nosuch", "-o", path("x.vtu"), expect=1)
    one_line_error(p, "unknown phantom")
    p, _ = run("tet", "phantom:torso:16", "-o", path("x.xyz"), expect=2)
    one_line_error(p, ".xyz")
    p, _ = run("tet", "phantom:torso:16", "-o", path("x.vtu"), "--bogus", expect=2)
    one_line_error(p, "unknown option")
    p, _ = run("tet", "phantom:torso:16", expect=2)
    one_line_error(p, "-o")
    # Out-of-range values are refused with the option's name and range, never clamped (a
    # clamped --radius-edge -1 used to turn quality refinement off without a word).
    for opt, val, says in (("--radius-edge", "-1", "[0, 100]"), ("--min-dihedral", "80", "[0, 70)"),
                           ("--gradation", "0.5", "(1, 10]"), ("--resample", "0", "[1, 64]"),
                           ("--interior-size", "-2", "[0, 1000]"), ("--min-wedge", "200", "[0, 120)"),
                           ("--iterations", "-3", ">= 0"), ("--max-volume", "-1", ">= 0"),
                           ("--decimate", "1.5", "[0, 1)"), ("--electrode", "1,2,3,-1,1", "> 0"),
                           ("--nets-iterations", "100001", "[0, 100000]"),
                           ("--material-size", "2:0", "> 0")):
        p, _ = run("tet", "phantom:torso:16", "-o", path("x.vtu"), opt, val, expect=2)
        one_line_error(p, opt)
        assert says in p.stderr, (opt, p.stderr)
    p, _ = run("quality", path("missing.vtu"), expect=1)
    one_line_error(p, "cannot read")
    p, _ = run("tet", "phantom:torso:16", "-o", "/nonexistent/dir/x.vtu", expect=1)
    one_line_error(p, "write")
    p, _ = run("tet", "phantom:torso:16", "-o", path("x.vtu"), "--resample", "0", expect=2)
    one_line_error(p, "resample")
    p, _ = run("tet", "phantom:torso:16", "-o", path("x.vtu"), "--decimate", "1.5", expect=2)
    one_line_error(p, "--decimate")
    for opt, bad in (("--lattice-spacing", "0"), ("--lattice-clearance", "0.1")):
        p, _ = run("tet", "phantom:torso:16", "-o", path("x.vtu"), opt, bad, expect=2)
        one_line_error(p, opt)
    for opt, bad in (("--decimate-min-angle", "75"), ("--decimate-finish-angle", "-1"),
                     ("--decimate-max-edge", "0.5"), ("--decimate-blocks", "65"),
                     ("--decimate-blocks", "1.5")):
        p, _ = run("surface", "phantom:torso:16", "-o", path("x.vtp"), opt, bad, expect=2)
        one_line_error(p, opt)
    p, _ = run("surface", "phantom:torso:16", "-o", path("x.vtp"), "--quads", expect=2)
    one_line_error(p, "--quads")
    # Options checked by their range in the option table (several were passed on unchecked).
    for opt, val, says in (("--bins", "0", "[1, 10000]"), ("--threads", "0", ">= 1"),
                           ("--memory-limit", "0.5", ">= 1"), ("--msh-version", "3", "2.2 or 4.1"),
                           ("--msh-version", "5", "[2.2, 4.1]"), ("--split-interface", "1,2.5", "whole"),
                           ("--threshold", "nan", "number"), ("--keep", "1,3e9", "[-2e9, 2e9]")):
        p, _ = run("tet", "phantom:torso:16", "-o", path("x.msh"), opt, val, expect=2)
        one_line_error(p, opt, says)
    for opt, val, says in (("--dims", "0", "[1, 100000]"), ("--dims", "8x8", "three"),
                           ("--spacing", "1x0x1", "> 0"), ("--seed", "-1", "[0, 2e9]")):
        p, _ = run("phantom", "torso", "-o", path("x.nrrd"), opt, val, expect=2)
        one_line_error(p, opt, says)
    p, _ = run(expect=2)


def hex_conformity(g):
    """(faces shared by more than two hexes, open boundary edges, cells that are not hexes)."""
    faces = {}
    fidx = ((0, 4, 7, 3), (1, 2, 6, 5), (0, 1, 5, 4), (3, 7, 6, 2), (0, 3, 2, 1), (4, 5, 6, 7))
    nothex = 0
    cells = []
    for c in range(g.GetNumberOfCells()):
        if g.GetCellType(c) != 12:
            nothex += 1
            continue
        cell = g.GetCell(c)
        ids = [cell.GetPointId(i) for i in range(8)]
        cells.append(ids)
        for f in fidx:
            key = tuple(sorted(ids[i] for i in f))
            faces[key] = faces.get(key, 0) + 1
    over = sum(1 for v in faces.values() if v > 2)
    edges = {}
    for ids in cells:
        for f in fidx:
            key = tuple(sorted(ids[i] for i in f))
            if faces[key] != 1:
                continue
            o = [ids[i] for i in f]
            for k in range(4):
                e = tuple(sorted((o[k], o[(k + 1) % 4])))
                edges[e] = edges.get(e, 0) + 1
    return over, sum(1 for v in edges.values() if v != 2), nothex


def test_hex_commands():
    # The grid pipeline: one hex per resampled voxel, conformal, Material kept.
    p, _ = run("hex", "phantom:torso:48", "--resample", "2", "-o", path("grid.vtu"), "--report", path("grid.json"))
    g = read_vtu(path("grid.vtu"))
    assert g.GetNumberOfCells() > 500 and hex_conformity(g) == (0, 0, 0), hex_conformity(g)
    mats = g.GetCellData().GetArray("Material")
    found = set(int(mats.GetValue(i)) for i in range(g.GetNumberOfCells()))
    assert len(found) >= 4 and found <= {1, 2, 3, 4, 5}, found
    assert "ScaledJacobian" in p.stdout
    # Layers along an image-derived surface (one material of the torso, the tet pipeline's
    # surface stage: fair + decimate).
    run("surface", "phantom:torso:40", "--keep", "1", "-o", path("body.vtp"))
    p, _ = run("hex", "--surface", path("body.vtp"), "--cell-size", "2", "-o", path("body_hex.vtu"),
               "--report", path("body_hex.json"))
    g = read_vtu(path("body_hex.vtu"))
    assert hex_conformity(g) == (0, 0, 0), hex_conformity(g)
    rep = json.load(open(path("body_hex.json")))
    sj = [q for q in rep["quality"] if q["metric"] == "ScaledJacobian" and q["material"] == "all"][0]
    assert sj["minimum"] >= 0.2, sj
    assert sum(rep["scaled_jacobian_histogram"]["All"]) == g.GetNumberOfCells()
    on = g.GetPointData().GetArray("OnSurface")
    assert on is not None and sum(on.GetValue(i) for i in range(g.GetNumberOfPoints())) > 100
    # Volume of the kept inside against the surface's enclosed volume (2 %).
    s = read_vtp(path("body.vtp"))
    vol_s = 0.0
    for c in range(s.GetNumberOfCells()):
        pts = [s.GetPoint(s.GetCell(c).GetPointId(i)) for i in range(3)]
        a, b, cc = pts
        vol_s += (a[0] * (b[1] * cc[2] - b[2] * cc[1]) - a[1] * (b[0] * cc[2] - b[2] * cc[0]) + a[2] * (b[0] * cc[1] - b[1] * cc[0])) / 6.0
    v = [q for q in rep["quality"] if q["metric"] == "Volume" and q["material"] == "all"][0]
    vol_h = v["average"] * v["cells"]
    assert abs(vol_h - abs(vol_s)) <= 0.02 * abs(vol_s), (vol_h, vol_s)
    # Both layers and the sides: keep both writes Side 1 and 2.
    run("hex", "--surface", path("body.vtp"), "--cell-size", "2", "--keep", "both", "-o", path("both.vtu"))
    side = read_vtu(path("both.vtu")).GetCellData().GetArray("Side")
    assert sorted(set(int(side.GetValue(i)) for i in range(side.GetNumberOfTuples()))) == [1, 2]
    # Solver output straight away.
    run("hex", "--surface", path("body.vtp"), "--cell-size", "2", "-o", path("body_hex.inp"))
    # Bad input: clear one-line messages.
    p, _ = run("hex", "--surface", path("missing.vtp"), "--cell-size", "2", "-o", path("x.vtu"), expect=1)
    one_line_error(p, "cannot read")
    p, _ = run("hex", "--surface", path("body.vtp"), "-o", path("x.vtu"), expect=2)
    one_line_error(p, "--cell-size")
    p, _ = run("hex", "--surface", path("body.vtp"), "--cell-size", "9", "-o", path("x.vtu"), expect=1)
    one_line_error(p, "too coarse")
    run("surface", "phantom:torso:16", "--keep", "1", "--quads", "--no-fair", "--no-decimate", "-o", path("quads.vtp"))
    p, _ = run("hex", "--surface", path("quads.vtp"), "--cell-size", "2", "-o", path("x.vtu"), expect=1)
    one_line_error(p, "triangles")
    p, _ = run("hex", "-o", path("x.vtu"), expect=2)
    one_line_error(p, "hex takes")
    # Out-of-range values: refused with the option and its range before any stage runs.
    for opt, bad, says in (("--offset", "0.5", "(0, 0.5)"), ("--rings", "21", "[0, 20]"),
                           ("--iterations", "2000", "[0, 1000]"), ("--cell-size", "0", "> 0"),
                           ("--bins", "0", "[1, 10000]")):
        p, _ = run("hex", "--surface", path("body.vtp"), "--cell-size", "2", opt, bad, "-o", path("x.vtu"),
                   expect=2)
        one_line_error(p, opt, says)
    for opt, bad, says in (("--resample", "0", "[1, 64]"), ("--keep", "1.5", "whole number"),
                           ("--background", "3e9", "[-2e9, 2e9]")):
        p, _ = run("hex", "phantom:spheres:16", opt, bad, "-o", path("x.vtu"), expect=2)
        one_line_error(p, opt, says)


def test_refine_command():
    # Tets: longest-edge bisection of one material, conforming, the others' tets untouched.
    mesh = path("ref_in.vtu")
    run("tet", "phantom:torso:32", "-o", mesh, "--no-improve")
    m0 = read_vtu(mesh)
    mats0 = m0.GetCellData().GetArray("Material")
    count0 = {}
    for i in range(m0.GetNumberOfCells()):
        count0[int(mats0.GetValue(i))] = count0.get(int(mats0.GetValue(i)), 0) + 1
    p, _ = run("refine", mesh, "-o", path("ref_tet.vtu"), "--materials", "3", "--report", path("ref_tet.json"))
    m1 = read_vtu(path("ref_tet.vtu"))
    mats1 = m1.GetCellData().GetArray("Material")
    count1 = {}
    for i in range(m1.GetNumberOfCells()):
        count1[int(mats1.GetValue(i))] = count1.get(int(mats1.GetValue(i)), 0) + 1
    assert count1[3] >= 7 * count0[3], (count0, count1)
    assert "after refinement" in p.stdout
    r = json.load(open(path("ref_tet.json")))
    sj = [q for q in r["quality"] if q["metric"] == "ScaledJacobian" and q["material"] == "all"][0]
    assert sj["minimum"] > 0, sj
    # Hexes: both schemes and the automatic rule, conformal, Material carried.
    run("hex", "phantom:torso:32", "--resample", "2", "-o", path("ref_hex_in.vtu"))
    h0 = read_vtu(path("ref_hex_in.vtu"))
    for scheme in ("convex", "node", "auto"):
        out = path("ref_hex_%s.vtu" % scheme)
        p, _ = run("refine", path("ref_hex_in.vtu"), "-o", out, "--near", "16,16,16,4", "--scheme", scheme,
                   "--report", path("ref_hex_%s.json" % scheme))
        h = read_vtu(out)
        assert h.GetNumberOfCells() > h0.GetNumberOfCells()
        assert hex_conformity(h) == (0, 0, 0), (scheme, hex_conformity(h))
        assert h.GetCellData().GetArray("Material") is not None
        notes = json.load(open(path("ref_hex_%s.json" % scheme))).get("notes", {})
        if scheme != "auto":
            assert notes.get("scheme") == scheme, notes
        print(scheme, h.GetNumberOfCells(), "hexes")
    run("refine", path("ref_hex_in.vtu"), "-o", path("ref_hex_s.vtu"), "--materials", "3", "--smooth", "--levels", "1")
    # Bad input: one-line messages.
    p, _ = run("refine", mesh, "-o", path("x.vtu"), "--near", "500,500,500,1", expect=1)
    one_line_error(p, "bounds")
    p, _ = run("refine", mesh, "-o", path("x.vtu"), expect=2)
    one_line_error(p, "--materials")
    p, _ = run("refine", mesh, "-o", path("x.vtu"), "--materials", "3", "--scheme", "node", expect=2)
    one_line_error(p, "hex")
    p, _ = run("refine", path("ref_hex_in.vtu"), "-o", path("x.vtu"), "--materials", "3", "--scheme", "best", expect=2)
    one_line_error(p, "--scheme")
    p, _ = run("refine", mesh, "-o", path("x.vtu"), "--near", "1,2,3", expect=2)
    one_line_error(p, "X,Y,Z,R")
    p, _ = run("refine", mesh, "-o", path("x.vtu"), "--near", "1,2,3,-1", expect=2)
    one_line_error(p, "--near's radius R", "> 0")
    p, _ = run("refine", mesh, "-o", path("x.vtu"), "--materials", "1.5", expect=2)
    one_line_error(p, "--materials", "whole number")
    p, _ = run("refine", mesh, "-o", path("x.vtu"), "--mark-array", "Nope", expect=1)
    one_line_error(p, "Nope")


def test_tet_electrodes():
    out = path("electrodes.vtu")
    p, _ = run("tet", "phantom:torso:32", "-o", out, "--no-improve", "--electrode", "16.2,16.1,15.3,2.5,0.7",
               "--electrode", "9.3,16.2,15.6,2,0.7", "--report", path("electrodes.json"))
    assert "electrodes:" in p.stdout, p.stdout
    m = read_vtu(out)
    pts = [m.GetPoint(i) for i in range(m.GetNumberOfPoints())]
    for e in ((16.2, 16.1, 15.3), (9.3, 16.2, 15.6)):
        assert any(abs(q[0] - e[0]) < 1e-9 and abs(q[1] - e[1]) < 1e-9 and abs(q[2] - e[2]) < 1e-9 for q in pts), e
    st = [s for s in json.load(open(path("electrodes.json")))["stages"] if s["name"] == "electrode sizing"][0]
    assert st["tets_in_spheres"] > 50 and st["max_edge_over_size_x1000"] <= 1000.001, st
    assert m.GetNumberOfCells() < st["uniform_mesh_tets"], (m.GetNumberOfCells(), st)
    # With improvement (the default): the bounds hold on the final mesh, electrode nodes stay.
    imp = path("electrodes_improved.vtu")
    electrodes = ((16.2, 16.1, 15.3, 2.5, 0.7), (9.3, 16.2, 15.6, 2.0, 0.7))
    run("tet", "phantom:torso:32", "-o", imp, *sum((["--electrode", ",".join(map(str, e))] for e in electrodes), []))
    m = read_vtu(imp)
    pts = [m.GetPoint(i) for i in range(m.GetNumberOfPoints())]
    for e in electrodes:
        assert any(abs(q[0] - e[0]) < 1e-9 and abs(q[1] - e[1]) < 1e-9 and abs(q[2] - e[2]) < 1e-9 for q in pts), e
    worst, inside = 0.0, 0
    for c in range(m.GetNumberOfCells()):
        ids = m.GetCell(c).GetPointIds()
        x = [pts[ids.GetId(i)] for i in range(4)]
        size = min([e[4] for e in electrodes for q in x
                    if sum((q[k] - e[k]) ** 2 for k in range(3)) <= e[3] ** 2] or [0])
        if size:
            inside += 1
            longest = max(sum((x[i][k] - x[j][k]) ** 2 for k in range(3)) ** 0.5 for i in range(4) for j in range(i))
            worst = max(worst, longest / size)
    assert inside > 50 and worst <= 1 + 1e-9, (inside, worst)
    p, _ = run("tet", "phantom:torso:32", "-o", path("x.vtu"), "--electrode", "1,2,3", expect=2)
    one_line_error(p, "X,Y,Z,R,SIZE")
    p, _ = run("tet", "phantom:torso:32", "-o", path("x.vtu"), "--electrode", "-90,16,15,2,0.7", expect=1)
    one_line_error(p, "outside every material")
    # Per-material sizes: more tets than the default, bad syntax refused.
    run("tet", "phantom:torso:32", "-o", path("plain.vtu"), "--no-improve")
    run("tet", "phantom:torso:32", "-o", path("heart_sized.vtu"), "--no-improve", "--material-size", "3:0.8")
    assert read_vtu(path("heart_sized.vtu")).GetNumberOfCells() > read_vtu(path("plain.vtu")).GetNumberOfCells()
    p, _ = run("tet", "phantom:torso:32", "-o", path("x.vtu"), "--material-size", "3", expect=2)
    one_line_error(p, "LABEL:SIZE")


def test_torso_96_end_to_end():
    # Acceptance: a 96^3 torso meshes end to end in under a minute (ctest TIMEOUT enforces it
    # loosely; the time is printed for the record).
    out = path("torso96.vtu")
    _, dt = run("tet", "phantom:torso:96", "-o", out, "--report", path("torso96.json"))
    print("torso 96^3 end to end: %.1f s" % dt)
    assert dt < 60, dt
    assert read_vtu(out).GetNumberOfCells() > 20000


def test_large_anisotropic_volume_resample_3():
    # Acceptance: ~25 M voxels (438x353x165, anisotropic), 4 labels, one of them a handful of
    # stray voxels, meshes with --resample 3.
    vol = path("liver_25M.nrrd")
    run("phantom", "liver", "--dims", "438x353x165", "--spacing", "0.8x0.8x1.5", "-o", vol)
    assert os.path.getsize(vol) > 25_000_000
    out = path("liver_25M.vtu")
    p, dt = run("tet", vol, "--resample", "3", "-o", out, "--report", path("liver_25M.json"))
    print("25 M voxels, --resample 3: %.1f s" % dt)
    r = json.load(open(path("liver_25M.json")))
    assert r["stages"][0]["voxels"] == 438 * 353 * 165
    m = read_vtu(out)
    labels = set(int(m.GetCellData().GetArray("Material").GetValue(i)) for i in range(m.GetNumberOfCells()))
    assert {1, 2} <= labels, labels
    assert "label 3" in p.stderr, "the vanished stray-voxel label is reported: " + p.stderr


globals()["test_" + name]()
print("passed:", name)

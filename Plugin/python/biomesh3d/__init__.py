"""BioMesh3D from pvpython / pvbatch: the whole meshing pipeline in one call.

    from biomesh3d import mesh_labels
    result = mesh_labels("seg.nrrd", kind="tet", out="mesh.msh", resample=2)
    print(result.mesh.GetNumberOfCells())
    for row in result.quality:          # one dict per metric and material
        print(row["metric"], row["material"], row["minimum"], row["average"])

The tet pipeline is the one `biomesh3d tet` runs: the plugin's BioMesh Labels To Tets filter,
which runs the recipe (biomesh::mesh_labels) with the same defaults, so all three give the
same mesh for the same input: label volume -> stair-step surface -> fairing -> topology-
preserving decimation -> surface check -> TetGen (surface kept as it is after decimation) ->
mesh improvement -> Verdict quality -> writer chosen by the extension.

`kind="surface"` runs the step-by-step surface filters (stair-step, fair, decimate, check) and
returns the surface. `pvpython -m biomesh3d`
is the command-line form (see `python -m biomesh3d --help`).

The plugin is found from, in order: proxies already loaded (ParaView's PV_PLUGIN_PATH
auto-loading), the BIOMESH3D_PLUGIN environment variable (path of BioMesh3D.so), and the path
recorded when this module was built or installed.
"""
import collections
import os

__all__ = ["load_plugin", "open_labels", "mesh_labels", "Result", "PipelineError"]

Result = collections.namedtuple("Result", "mesh quality histogram proxies")
Result.__doc__ = """What mesh_labels returns.

mesh: the final vtkUnstructuredGrid (tets with `Material` and quality arrays) or vtkPolyData
    (surface, with `Materials`), fetched to the client.
quality: list of dicts (metric, material, cells, minimum, average, maximum); empty for surfaces.
histogram: dict column name -> list of values (scaled Jacobian histogram); empty for surfaces.
proxies: the ParaView proxies of each stage, by name, to show or inspect in a view.
"""


class PipelineError(RuntimeError):
    """A stage of the pipeline failed; the message carries the filter's error."""


def _recorded_paths():
    try:
        from . import _paths as p
        return p
    except ImportError:
        return None


def _simple():
    from paraview import simple
    return simple


def load_plugin():
    """Makes the BioMesh3D proxies available in paraview.simple; returns the plugin path used
    (or None when they were already loaded)."""
    simple = _simple()
    if hasattr(simple, "BioMeshStairStepSurface"):
        return None
    candidates = []
    if os.environ.get("BIOMESH3D_PLUGIN"):
        candidates.append(os.environ["BIOMESH3D_PLUGIN"])
    p = _recorded_paths()
    if p is not None:
        candidates.extend(p.PLUGIN_CANDIDATES)
    for d in os.environ.get("PV_PLUGIN_PATH", "").split(os.pathsep):
        if d:
            candidates.append(os.path.join(d, "BioMesh3D.so"))
    for c in candidates:
        if os.path.isfile(c):
            simple.LoadPlugin(c)  # also adds the proxies to paraview.simple
            if hasattr(simple, "BioMeshStairStepSurface"):
                return c
    raise PipelineError("cannot find the BioMesh3D plugin (looked in: %s); set BIOMESH3D_PLUGIN to "
                        "the path of BioMesh3D.so or PV_PLUGIN_PATH to its directory" %
                        (", ".join(candidates) or "nowhere"))


class _Capture:
    """Collects VTK errors and warnings while a stage runs (pvpython runs filters in-process)."""

    def __enter__(self):
        from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow
        self._old = vtkOutputWindow.GetInstance()
        self._old.Register(None)
        self._win = vtkStringOutputWindow()
        vtkOutputWindow.SetInstance(self._win)
        return self

    def __exit__(self, *exc):
        from vtkmodules.vtkCommonCore import vtkOutputWindow
        vtkOutputWindow.SetInstance(self._old)
        self._old.UnRegister(None)
        return False

    def errors(self):
        lines = []
        for block in self._win.GetOutput().split("\n\n"):
            if "ERROR" in block:
                # "ERROR: In file, line N\nvtkClass (0x...): message" -> the message. The
                # executive's "returned failure for request" (with its request dumped) repeats
                # what the filter said.
                body = block.strip().splitlines()
                msg = " ".join(body[1:] if len(body) > 1 else body).split("): ", 1)[-1]
                if "returned failure for request" not in msg:
                    lines.append(msg)
        return "; ".join(lines)


def _run(proxy, stage, kind=None):
    """Updates one stage; raises PipelineError with the filter's message when it fails."""
    with _Capture() as cap:
        proxy.UpdatePipeline()
    err = cap.errors()
    info = proxy.GetDataInformation()
    if err or (kind is not None and info.GetNumberOfCells() == 0):
        raise PipelineError("%s: %s" % (stage, err or "produced no %s" % kind))


def open_labels(spec):
    """A label-volume source: a file ParaView reads (.nrrd .nhdr .nii .mha .mhd .vti) or a
    phantom spec 'phantom:NAME[:DIMS[:SPACING]]' (torso, spheres, liver, balls, thin, contacts,
    junctions, random, random_fine, thorax, head), as in the CLI."""
    simple = _simple()
    load_plugin()
    if spec.startswith("phantom:"):
        parts = spec[len("phantom:"):].split(":")
        types = {"spheres": 0, "torso": 1, "liver": 2, "balls": 3, "thin": 4, "contacts": 5,
                 "junctions": 6, "random": 7, "random_fine": 8, "thorax": 9,
                 "head": 10}
        if not parts[0] or parts[0] not in types:
            raise PipelineError("unknown phantom '%s' (%s)" % (parts[0], ", ".join(types)))

        def triple(s, what):
            v = [float(x) for x in s.split("x")]
            if len(v) == 1:
                v = v * 3
            if len(v) != 3:
                raise PipelineError("phantom %s '%s' is not N or NXxNYxNZ" % (what, s))
            return v
        # Core's phantom_default_dims / phantom_default_spacing (phantom.h).
        n0 = 48 if 4 <= types[parts[0]] <= 8 else 64
        default_dims = [64, 64, 56] if parts[0] == "thorax" else [n0, n0, n0]
        dims = triple(parts[1], "dimensions") if len(parts) > 1 else default_dims
        if len(parts) > 2:
            spacing = triple(parts[2], "spacing")
        elif parts[0] == "thorax":  # a box of 358.4 x 358.4 x 277.5 mm (0.7x0.7x2.5 at 512x512x111)
            spacing = [e / d for e, d in zip((358.4, 358.4, 277.5), dims)]
        else:
            spacing = [1, 1, 1]
        return simple.BioMeshPhantom(PhantomType=types[parts[0]], Dimensions=[int(d) for d in dims],
                                           Spacing=spacing)
    if not os.path.isfile(spec):
        raise PipelineError("cannot read '%s': no such file" % spec)
    reader = simple.OpenDataFile(spec)
    if reader is None:
        raise PipelineError("ParaView has no reader for '%s'" % spec)
    return reader


def _table_rows(table):
    names = [table.GetColumnName(c) for c in range(table.GetNumberOfColumns())]
    rows = []
    for r in range(table.GetNumberOfRows()):
        row = {}
        for n in names:
            v = table.GetValueByName(r, n)
            k = n.lower()
            row[k] = v.ToString() if k in ("metric", "material") else \
                (int(v.ToLongLong()) if k == "cells" else v.ToDouble())
        rows.append(row)
    return rows


def _table_columns(table):
    return {table.GetColumnName(c): [table.GetValue(r, c).ToDouble() for r in range(table.GetNumberOfRows())]
            for c in range(table.GetNumberOfColumns())}


def _ranks():
    """The number of data processes (MPI ranks of pvbatch or of the pvserver connected to)."""
    from paraview import servermanager as sm
    try:
        return sm.ActiveConnection.GetNumberOfDataPartitions()
    except AttributeError:
        return 1


def mesh_labels(input, kind="tet", out=None, resample=1, background=0, keep=None, fair=True,
                fair_iterations=None, decimate=True, reduction=None, radius_edge=None, max_volume=None,
                min_dihedral=None, keep_boundary=None, improve=True, method=None, iterations=None,
                bins=None, msh_version=None, envelope=None,
                fallback=None, blocks=None):
    """Meshes a label volume; returns a Result (mesh, quality, histogram, proxies).

    input: a file path or phantom spec (see open_labels) or a ParaView proxy of a label image.
    kind: "tet" (tetrahedra through TetGen) or "surface" (the checked boundary surface).
    out: optional output file; the format follows the extension as in `biomesh3d tet -o`
         (.vtu .msh .inp .mesh .node .exo .stl .off for tets, .vtp for surfaces).
    resample: majority-vote downsampling factor of the labels (1 = none).
    keep: labels to keep (others become background); background: the outside label.
    fair, decimate, improve: switch stages off; the other arguments are the stage parameters
    (None = the filter's default, the same default the CLI uses).
    Under MPI (mpiexec -n N pvbatch, or a pvserver of N ranks) each rank meshes one block of the
    volume; the Result then has no mesh or tables (they stay distributed): write `out` as .pvtu.
    envelope: how far (voxels, 0-0.5) the improvement may move surface nodes off the surface
    where sliding does not mend the worst tets (`biomesh3d tet --envelope`; default 0.5).
    fallback: where the route cannot give TetGen a surface with one label per region, mesh again
    by the next safer route with a warning (default True; `biomesh3d tet --no-fallback`: False).
    blocks: TetGen in this many blocks at once with shared seams, merged into one mesh
    (`biomesh3d tet --blocks`; default 1).
    """
    if kind not in ("tet", "surface"):
        raise ValueError("kind must be 'tet' or 'surface', not %r" % (kind,))
    if int(resample) < 1 or int(resample) > 64:
        raise ValueError("resample must be between 1 and 64")
    simple = _simple()
    load_plugin()
    proxies = collections.OrderedDict()
    src = open_labels(input) if isinstance(input, str) else input
    proxies["labels"] = src
    _run(src, "read labels")
    from paraview import servermanager as sm
    if kind == "tet":
        # The one recipe (biomesh::mesh_labels), as `biomesh3d tet` and the one-click filter run it:
        # only what the caller asks for differs from its defaults.
        tet = simple.BioMeshLabelsToTets(Input=src, ResampleFactor=int(resample), BackgroundLabel=int(background))
        if keep:
            tet.KeepLabels = [int(k) for k in keep]
        if not fair:
            tet.Fair = 0
        elif fair_iterations is not None:
            tet.FairIterations = int(fair_iterations)
        if not decimate:
            tet.Decimate = 0
        if reduction is not None:
            tet.TargetReduction = float(reduction)
        for prop, val in (("RadiusEdgeRatio", radius_edge), ("MaxVolume", max_volume),
                          ("MinDihedralAngle", min_dihedral)):
            if val is not None:
                setattr(tet, prop, float(val))
        if keep_boundary is not None:
            tet.KeepBoundary = int(bool(keep_boundary))
        if not improve:
            tet.Improve = 0
        if method is not None:
            methods = {"laplacian": 0, "smart-laplacian": 1, "untangle": 2, "shape": 3, "full": 4}
            if method not in methods:
                raise ValueError("method must be one of %s" % ", ".join(methods))
            tet.ImproveMethod = methods[method]
        if iterations is not None:
            tet.ImproveIterations = int(iterations)
        if envelope is not None:
            tet.Envelope = float(envelope)
        if fallback is not None:
            tet.Fallback = 1 if fallback else 0
        if blocks is not None:
            tet.Blocks = int(blocks)
        if bins is not None:
            tet.HistogramBins = int(bins)
        proxies["labels to tets"] = tet
        # The recipe's first stage as a proxy of its own, for looking at (not run unless shown).
        ss = simple.BioMeshStairStepSurface(Input=src, ResampleFactor=int(resample), BackgroundLabel=int(background))
        if keep:
            ss.KeepLabels = [int(k) for k in keep]
        proxies["stair-step surface"] = ss
        _run(tet, "labels to tets", "tetrahedra")
        if out:
            _save(simple, tet, out, msh_version)
        if _ranks() > 1:
            # MPI (pvbatch / pvserver): each rank holds one block's piece; fetching would run the
            # filter again for other pieces. The mesh is in `out` (.pvtu: one piece per rank).
            return Result(None, [], {}, proxies)
        return Result(sm.Fetch(tet), _table_rows(sm.Fetch(tet, idx=1)), _table_columns(sm.Fetch(tet, idx=2)),
                      proxies)

    ss = simple.BioMeshStairStepSurface(Input=src, ResampleFactor=int(resample), BackgroundLabel=int(background))
    if keep:
        ss.KeepLabels = [int(k) for k in keep]
    proxies["stair-step surface"] = ss
    _run(ss, "stair-step surface", "triangles (the volume holds a single label after resampling and label selection)")
    surface = ss
    if fair:
        f = simple.BioMeshFair(Input=surface)
        if fair_iterations is not None:
            f.NumberOfIterations = int(fair_iterations)
        proxies["fair"] = f
        _run(f, "fair", "triangles")
        surface = f
    if decimate:
        d = simple.BioMeshDecimate(Input=surface)
        if reduction is not None:
            d.TargetReduction = float(reduction)
        proxies["decimate"] = d
        _run(d, "decimate", "triangles")
        surface = d
    chk = simple.BioMeshSurfaceCheck(Input=surface)
    proxies["surface check"] = chk
    _run(chk, "surface check")
    from paraview import servermanager as sm
    summary = sm.Fetch(chk, idx=1)
    blocking = []
    for r in range(summary.GetNumberOfRows()):
        if summary.GetValueByName(r, "BlocksTetGen").ToInt() and summary.GetValueByName(r, "Count").ToLongLong():
            blocking.append("%s: %s" % (summary.GetValueByName(r, "Check").ToString(),
                                        summary.GetValueByName(r, "Count").ToString()))
    if blocking:
        raise PipelineError("surface check: problems that would make TetGen fail (%s); not calling TetGen. "
                            "Try decimate=False or fewer fair_iterations" % ", ".join(blocking))
    if out:
        _save(simple, surface, out, None)
    return Result(sm.Fetch(surface), [], {}, proxies)

def _save(simple, proxy, out, msh_version):
    d = os.path.dirname(os.path.abspath(out))
    if not os.path.isdir(d) or not os.access(d, os.W_OK):
        raise PipelineError("cannot write '%s': the directory does not exist or is not writable" % out)
    kwargs = {}
    if msh_version is not None:
        kwargs["MshVersion"] = float(msh_version)
    with _Capture() as cap:
        simple.SaveData(out, proxy=proxy, **kwargs)
    err = cap.errors()
    if err or not os.path.exists(out):
        raise PipelineError("write '%s': %s" % (out, err or "no writer for this extension"))

"""pvpython -m biomesh3d tet|surface INPUT -o OUT [options]: the pipeline of `biomesh3d tet`.

Exit status: 0 on success, 1 when the input cannot be meshed, 2 for bad arguments.
"""
import argparse
import json
import sys


def main(argv=None):
    ap = argparse.ArgumentParser(prog="pvpython -m biomesh3d",
                                 description="Mesh a label volume with the BioMesh3D ParaView plugin.")
    ap.add_argument("command", choices=["tet", "surface"])
    ap.add_argument("input", help="label volume (.nrrd .nhdr .nii .mha .vti) or phantom:NAME[:DIMS[:SPACING]]")
    ap.add_argument("-o", "--output", required=True, help="output file; the format follows the extension")
    ap.add_argument("--resample", type=int, default=1, help="majority-vote downsampling factor")
    ap.add_argument("--background", type=int, default=0)
    ap.add_argument("--keep", help="comma-separated labels to keep")
    ap.add_argument("--no-fair", action="store_true")
    ap.add_argument("--fair-iterations", type=int)
    ap.add_argument("--no-decimate", action="store_true")
    ap.add_argument("--decimate", type=float, help="fraction of triangles to remove")
    ap.add_argument("--radius-edge", type=float)
    ap.add_argument("--max-volume", type=float)
    ap.add_argument("--min-dihedral", type=float)
    ap.add_argument("--blocks", type=int, help="TetGen in N blocks at once with shared seams (default 1)")
    ap.add_argument("--no-improve", action="store_true")
    ap.add_argument("--method", choices=["laplacian", "smart-laplacian", "untangle", "shape", "full"])
    ap.add_argument("--iterations", type=int)
    ap.add_argument("--bins", type=int)
    ap.add_argument("--msh-version", type=float)
    ap.add_argument("--report", help="write the quality table and histogram as JSON")
    a = ap.parse_args(argv)
    if not 1 <= a.resample <= 64:
        ap.error("--resample must be between 1 and 64")
    try:
        keep = [int(x) for x in a.keep.split(",")] if a.keep else None
    except ValueError:
        ap.error("--keep takes comma-separated integer labels")

    import biomesh3d
    try:
        r = biomesh3d.mesh_labels(a.input, kind=a.command, out=a.output, resample=a.resample,
                                  background=a.background, keep=keep, fair=not a.no_fair,
                                  fair_iterations=a.fair_iterations, decimate=not a.no_decimate,
                                  reduction=a.decimate, radius_edge=a.radius_edge, max_volume=a.max_volume,
                                  min_dihedral=a.min_dihedral, improve=not a.no_improve, method=a.method,
                                  iterations=a.iterations, bins=a.bins, msh_version=a.msh_version,
                                  blocks=a.blocks)
    except (biomesh3d.PipelineError, ValueError) as e:
        print("biomesh3d: error: %s" % e, file=sys.stderr)
        return 1
    if r.mesh is None:
        # MPI: the mesh stays distributed (one piece per rank); the counts are ParaView's totals.
        info = r.proxies["labels to tets"].GetDataInformation()
        cells, points = info.GetNumberOfCells(), info.GetNumberOfPoints()
        print("biomesh3d %s %s -> %s: %d cells, %d points (in %d pieces; points shared by pieces counted in "
              "each)" % (a.command, a.input, a.output, cells, points, biomesh3d._ranks()))
    else:
        cells, points = r.mesh.GetNumberOfCells(), r.mesh.GetNumberOfPoints()
        print("biomesh3d %s %s -> %s: %d cells, %d points" % (a.command, a.input, a.output, cells, points))
    if r.quality:
        print("\nquality (Verdict; dihedral angles in degrees)")
        print("  %-17s %-9s %10s %12s %12s %12s" % ("metric", "material", "cells", "low", "average", "high"))
        for q in r.quality:
            print("  %-17s %-9s %10d %12.5g %12.5g %12.5g" % (q["metric"], q["material"], q["cells"], q["minimum"],
                                                             q["average"], q["maximum"]))
    if a.report:
        with open(a.report, "w") as f:
            json.dump({"command": a.command, "input": a.input, "output": a.output,
                       "cells": cells, "points": points,
                       "quality": r.quality, "scaled_jacobian_histogram": r.histogram}, f, indent=1)
    return 0


if __name__ == "__main__":
    rc = main()
    if rc:  # (pvbatch under MPI turns sys.exit(0) into an abort)
        sys.exit(rc)

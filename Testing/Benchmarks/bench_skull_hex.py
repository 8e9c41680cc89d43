"""Issue 24's real CT skull at every cell size of its acceptance (4, 3 and 2 mm): hex layer
insertion with `--keep both` on the default decimated surface, with the checks of
Testing/RealData/test_real_skull_hex.py (conformity, surface nodes on the surface, no inverted
corner, min scaled Jacobian >= 0.3, bone volume within 2 %) and a table of the figures.

ctest runs 4 mm only (real.skull_hex_layers, ~50 s); 3 mm takes ~1 min more and 2 mm ~4 min
on two cores, over the CI budget, so they live here. Time it alone, e.g.

    flock /tmp/biomesh-bench.lock pvpython --force-offscreen-rendering \\
        Testing/Benchmarks/bench_skull_hex.py build/bin/biomesh3d /tmp/skull_bench [SIZE ...]

Exits 0 when every size passes, 1 otherwise, 77 when libcgal-demo's data is missing.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "RealData"))
import test_real_skull_hex as skull  # noqa: E402


def main():
    exe, workdir = sys.argv[1], sys.argv[2]
    sizes = [float(x) for x in sys.argv[3:]] or [4.0, 3.0, 2.0]
    if not os.path.exists(skull.DATA):
        print("skipped: %s is missing (apt-get install libcgal-demo)" % skull.DATA)
        return 77
    surface = skull.prepare(exe, workdir)
    if surface is None:
        return 1
    rows, failures = [], []
    for h in sizes:
        figures = []
        f = skull.check(exe, workdir, surface, h, figures)
        failures += f
        rows.append((figures[0], not f))
    print("\n| cell size (mm) | hexes | min scaled Jacobian | bone volume error | neck nodes "
          "(max off surface, mm) | seconds | result |")
    print("|---|---|---|---|---|---|---|")
    for r, ok in rows:
        print("| %g | %d | %.3f | %+.2f %% | %d (%.3g) | %.1f | %s |" % (
            r["size"], r["hexes"], r["min_sj"], 100 * r["volume_error"], r.get("neck_nodes", 0),
            r.get("neck_offset", 0.0), r["seconds"], "pass" if ok else "FAIL"))
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

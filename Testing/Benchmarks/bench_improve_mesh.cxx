// Mesh improvement on torso meshes (stair-step, fair, decimate, TetGen -pq1.414Y with a volume
// bound) of about 100 k and 1 M tets: nodes optimised per second for each method, and the
// full method beside TetGen's own optimisation of the same mesh (-rYq1.414/15O/7: the nearest
// stock call; TetGen has no stand-alone optimiser).
#include <chrono>
#include <cstdio>

#include "bench_common.h"
#include "decimate.h"
#include "fair.h"
#include "improve_mesh.h"
#include "phantom.h"
#include "quality.h"
#include "stair_step_surface.h"
#include "tetgen_process.h"
#include "tetrahedralize.h"

using namespace biomesh;

namespace
{
void line(const char* what, const VolumeMesh& m, double seconds, double nodesPerSecond)
{
  const auto q = summarize_quality(mesh_quality(m), m.material);
  std::printf(
    "  %-28s %9lld tets  %8.2f s  %10.0f nodes/s  SJ min %.3f avg %.3f  min dihedral %5.2f\n", what,
    (long long)m.cell_count(), seconds, nodesPerSecond, q[0].minimum, q[0].average, q[4].minimum);
}
} // namespace

int main(int argc, char** argv)
{
  const bench::Options o = bench::init(argc, argv,
    "BioMesh Improve Mesh: nodes optimised per second per method; Full vs TetGen -rYq1.414/15O/7",
    "smoothing O(nodes x sweeps) (coloured parallel sweeps), flips and insertion O(tets log tets) "
    "per pass; memory: the mesh, node-to-cell lists and colours (~100 bytes per tet)");
  struct Size
  {
    int n;
    double maxVolume;
  };
  std::vector<Size> sizes = { { 64, 1.0 }, { 128, 1.0 } };
  if (o.quick)
    sizes = { { 24, 1.0 } };
  for (const Size& sz : sizes)
  {
    PhantomParams pp;
    pp.dims = { sz.n, sz.n, sz.n };
    const SurfaceMesh s = decimate(fair(stair_step_surface(make_phantom(pp), {}), {}), {});
    TetrahedralizeParams tp;
    tp.keep_boundary = true;
    tp.max_volume = sz.maxVolume;
    // TetGen's own refinement inside, not the interior lattice (whose well-shaped tets leave
    // the improvement less to do): the harder input, comparable with the figures measured
    // before the lattice existed.
    tp.interior_lattice = false;
    const VolumeMesh m = tetrahedralize(s, tp);
    std::printf("torso %d^3: %lld tets, %lld points\n", sz.n, (long long)m.cell_count(),
      (long long)m.point_count());
    line("input", m, 0, 0);
    for (ImproveMethod method : { ImproveMethod::Laplacian, ImproveMethod::SmartLaplacian,
           ImproveMethod::Shape, ImproveMethod::Full })
    {
      ImproveParams p;
      p.method = method;
      ImproveReport r;
      VolumeMesh out;
      const double t = bench::seconds([&] { out = improve_mesh(m, p, &r); }, 1);
      const double nodes = double(r.free_nodes + r.sliding_nodes) * std::max(r.sweeps, 1);
      const char* names[] = { "Laplacian", "Smart Laplacian", "", "Shape (inverse mean ratio)",
        "Full" };
      line(names[int(method)], out, t, nodes / t);
      if (method == ImproveMethod::Full)
        std::printf(
          "    full: %.2f s smoothing, %.2f s flips/insertion/splits; %lld edge removals, %lld "
          "2-3 flips, %lld insertions of which %lld edge splits\n",
          r.seconds_smoothing, r.seconds_topology, (long long)r.edge_removals, (long long)r.flips23,
          (long long)r.insertions, (long long)r.edge_splits);
    }
    TetGenInput in;
    in.points = m.points;
    for (int64_t id : m.cells)
      in.tets.push_back(int(id));
    for (int32_t l : m.material)
      in.tet_attributes.push_back(l);
    TetGenOutput tg;
    TetGenStatus st;
    const double t = bench::seconds([&] { st = run_tetgen("rzQYq1.414/15O/7", in, tg); }, 1);
    if (st.ok)
    {
      VolumeMesh r;
      r.points = tg.points;
      r.cells.assign(tg.tets.begin(), tg.tets.end());
      r.material.assign(tg.tets.size() / 4, 1);
      line("TetGen -rYq1.414/15O/7", r, t, 0);
    }
    std::printf("  peak memory %.0f MiB (this process), %.0f MiB (TetGen children)\n",
      bench::peak_rss_mb(), bench::child_peak_rss_mb());
  }
  return 0;
}

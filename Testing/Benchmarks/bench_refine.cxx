// Refinement: (1) hex refinement, convex and node schemes, on regular grids of 100 k and 1 M
// hexes beside vtkTessellatorFilter (the stock VTK filter that subdivides every cell of an
// unstructured grid; it outputs tets) on the marked hexes; (2) tet refinement (longest-edge
// bisection of the tets near a point) beside vtkSubdivideTetra (uniform 12:1 of every tet, the
// only stock tet refinement) on the same mesh; (3) electrode
// sizing: TetGen with two electrodes beside TetGen without them on the same torso surface.
#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <vtkSubdivideTetra.h>
#include <vtkTessellatorFilter.h>
#include <vtkUnstructuredGrid.h>

#include <cmath>
#include <cstdio>

#include "bench_common.h"
#include "hex_from_labels.h"
#include "hex_refine.h"
#include "phantom.h"
#include "quality.h"
#include "stair_step_surface.h"
#include "tet_refine.h"
#include "tetrahedralize.h"
#include "vtkBioMeshConvert.h"

using namespace biomesh;

namespace
{
// The mesh, or only its cells with a non-zero `only`, as the filters hand it to VTK.
vtkSmartPointer<vtkUnstructuredGrid> to_ugrid(
  const VolumeMesh& m, const std::vector<uint8_t>* only = nullptr)
{
  VolumeMesh sub;
  if (only)
  {
    sub.verts_per_cell = m.verts_per_cell;
    sub.points = m.points;
    for (int64_t c = 0; c < m.cell_count(); ++c)
      if ((*only)[size_t(c)])
      {
        sub.cells.insert(sub.cells.end(), m.cells.begin() + c * m.verts_per_cell,
          m.cells.begin() + (c + 1) * m.verts_per_cell);
        sub.material.push_back(m.material[size_t(c)]);
      }
  }
  auto ug = vtkSmartPointer<vtkUnstructuredGrid>::New();
  biomesh::vtkconv::volume_to_ugrid(only ? sub : m, ug);
  return ug;
}

double min_sj(const VolumeMesh& m)
{
  double s = 1;
  for (const CellMetrics& q : mesh_quality(m))
    s = std::min(s, q.scaled_jacobian);
  return s;
}
} // namespace

int main(int argc, char** argv)
{
  const bench::Options o = bench::init(argc, argv,
    "BioMesh Refine Hex (convex, node) vs vtkTessellatorFilter on the refined hexes; BioMesh "
    "Refine Tet (local) vs vtkSubdivideTetra (uniform); electrode sizing vs plain TetGen",
    "hex refinement O(hexes) for both schemes (one pass: marks, convex growth by a work list, one "
    "template or "
    "recursive dicing per hex), memory ~150 bytes per output hex; tet bisection O(marked tets log "
    "tets) (edge map), "
    "~200 bytes per tet; electrode sizing: TetGen -ra rounds O(tets) each, bisection O(tets in the "
    "spheres)");

  // (1) Hexes: a ball of marked hexes (about 4 % of the grid) and a wire (a diagonal line of
  // node spheres).
  std::vector<int> sizes = { 46, 100 }; // 97 k, 1 M hexes
  if (o.quick)
    sizes = { 20 };
  std::printf("\n%-8s %9s %-6s %9s %10s %9s %8s %10s %8s %9s\n", "grid", "hexes", "mark", "scheme",
    "out hexes", "ours s", "Mhex/s", "vtkTess s", "ratio", "peak MiB");
  for (int n : sizes)
  {
    const VolumeMesh g = regular_hex_grid({ 0, 0, 0 }, { double(n), double(n), double(n) }, 1.0, 1);
    for (int wire = 0; wire < 2; ++wire)
    {
      HexRefineParams p;
      if (wire)
        for (int i = 1; i < n; ++i)
          p.near.push_back({ double(i), double(i), 0.5 * n, 0.1 });
      else
        p.near = { { 0.5 * n, 0.5 * n, 0.5 * n, 0.21 * n } };
      // The stock comparison: the cells our scheme refines, tessellated by VTK.
      HexRefineReport rr;
      p.scheme = HexRefineScheme::Convex;
      const HexRefineResult probe = refine_hexes(g, p, &rr);
      std::vector<uint8_t> refined(size_t(g.cell_count()), 0);
      std::vector<int> children(size_t(g.cell_count()), 0);
      for (int64_t par : probe.parent)
        ++children[size_t(par)];
      for (size_t c = 0; c < refined.size(); ++c)
        refined[c] = children[c] > 1;
      vtkSmartPointer<vtkUnstructuredGrid> sub = to_ugrid(g, &refined);
      vtkNew<vtkTessellatorFilter> tess;
      tess->SetInputData(sub);
      tess->SetMaximumNumberOfSubdivisions(1);
      tess->MergePointsOff();
      const double tv = bench::seconds(
        [&]
        {
          tess->Modified();
          tess->Update();
        },
        o.reps);
      for (HexRefineScheme s : { HexRefineScheme::Convex, HexRefineScheme::Node })
      {
        p.scheme = s;
        HexRefineResult r;
        HexRefineReport rep;
        const double t = bench::seconds([&] { r = refine_hexes(g, p, &rep); }, o.reps);
        std::printf("%-8s %9lld %-6s %9s %10lld %9.3f %8.2f %10.3f %8.2f %9.0f   min SJ %.3f\n",
          (std::to_string(n) + "^3").c_str(), (long long)g.cell_count(), wire ? "wire" : "ball",
          s == HexRefineScheme::Convex ? "convex" : "node", (long long)rep.cells_out, t,
          double(rep.cells_out) / t * 1e-6, tv, t / tv, bench::peak_rss_mb(), min_sj(r.mesh));
      }
      std::printf("%-8s marked nodes %lld, after convex growth %lld: automatic picks %s\n", "",
        (long long)rr.marked_nodes, (long long)rr.grown_nodes,
        rr.grown_nodes < 2 * rr.marked_nodes ? "convex" : "node");
    }
  }

  // (2) Tets: the torso mesh, the tets near the heart refined one level.
  std::vector<int> tsizes = { 48, 96 };
  if (o.quick)
    tsizes = { 24 };
  std::printf("\n%-8s %9s %9s %10s %9s %12s %8s %9s\n", "torso", "tets", "marked", "out tets",
    "ours s", "vtkSubTet s", "ratio", "peak MiB");
  for (int n : tsizes)
  {
    PhantomParams pp;
    pp.dims = { n, n, n };
    const LabelVolume v = make_phantom(pp);
    TetrahedralizeParams tp;
    const VolumeMesh m = tetrahedralize(stair_step_surface(v, {}), tp);
    TetRefineParams p;
    p.near = { { 0.5 * n, 0.5 * n, 0.5 * n, 0.15 * n } };
    TetRefineReport rep;
    VolumeMesh r;
    const double t = bench::seconds([&] { r = refine_tets(m, p, &rep); }, o.reps);
    // VTK has no local conforming tet refinement: vtkSubdivideTetra splits every tet 12:1.
    vtkSmartPointer<vtkUnstructuredGrid> all = to_ugrid(m);
    vtkNew<vtkSubdivideTetra> st;
    st->SetInputData(all);
    const double tv = bench::seconds(
      [&]
      {
        st->Modified();
        st->Update();
      },
      o.reps);
    std::printf("%-8s %9lld %9lld %10lld %9.3f %12.3f %8.2f %9.0f   ours %.2f M out tets/s, "
                "vtkSubdivideTetra %lld tets, %.2f M/s; "
                "min SJ %.3f -> %.3f\n",
      (std::to_string(n) + "^3").c_str(), (long long)m.cell_count(), (long long)rep.marked,
      (long long)rep.cells_out, t, tv, t / tv, bench::peak_rss_mb(),
      1e-6 * double(rep.cells_out) / t, (long long)st->GetOutput()->GetNumberOfCells(),
      1e-6 * double(st->GetOutput()->GetNumberOfCells()) / tv, min_sj(m), min_sj(r));
  }

  // (3) Electrodes on the torso surface.
  const int en = o.quick ? 24 : 64;
  {
    PhantomParams pp;
    pp.dims = { en, en, en };
    const LabelVolume v = make_phantom(pp);
    const SurfaceMesh s = stair_step_surface(v, {});
    TetrahedralizeParams plain;
    VolumeMesh a, b;
    const double t0 = bench::seconds([&] { a = tetrahedralize(s, plain); }, 1);
    TetrahedralizeParams ep;
    const double h = 0.02 * en;
    ep.electrodes = { { 0.5 * en + 0.2, 0.5 * en + 0.1, 0.45 * en, 0.08 * en, h },
      { 0.3 * en + 0.3, 0.5 * en + 0.2, 0.4 * en, 0.06 * en, h } };
    TetrahedralizeReport rep;
    const double t1 = bench::seconds([&] { b = tetrahedralize(s, ep, &rep); }, 1);
    std::printf("\nelectrodes on the torso %d^3 (size %.2f voxels, radius %.1f and %.1f):\n", en, h,
      0.08 * en, 0.06 * en);
    std::printf("  TetGen alone %.3f s, %lld tets; with electrodes %.3f s (ratio %.2f), %lld tets, "
                "%lld in the spheres, "
                "longest edge there %.3f of the size, %d bisection rounds; a uniform mesh of the "
                "electrode size: about "
                "%.0f tets (%.0fx more)\n",
      t0, (long long)a.cell_count(), t1, t1 / t0, (long long)b.cell_count(),
      (long long)rep.electrode_tets, rep.electrode_max_edge_ratio, rep.electrode_bisection_rounds,
      rep.uniform_equivalent_tets, rep.uniform_equivalent_tets / double(b.cell_count()));
    std::printf("  peak %.0f MiB (this process), %.0f MiB (TetGen child)\n", bench::peak_rss_mb(),
      bench::child_peak_rss_mb());
  }
  return 0;
}

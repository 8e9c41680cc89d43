// Acceptance runs on the torso phantom at 128^3: decimation at 90 % and the surface route end
// to end against the stair-step route (surface improvement, about 30 s), and the surface nets +
// remeshing route against the decimated one, both improved (smooth interfaces, about 45 s), and
// the improvement's targets on the default pipeline (volumetric improvement, about 30 s).
#include <gtest/gtest.h>

#include <vtkSMPTools.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "decimate.h"
#include "fair.h"
#include "improve_mesh.h"
#include "mesh_agreement.h"
#include "phantom.h"
#include "quality.h"
#include "remesh.h"
#include "stair_step_surface.h"
#include "surface_check.h"
#include "surface_nets.h"
#include "surface_topology.h"
#include "test_helpers.h"
#include "tetrahedralize.h"

using namespace biomesh;
using namespace biomesh::test;

namespace
{
struct Torso128
{
  LabelVolume volume;
  SurfaceMesh stair, faired, decimated;
  DecimateReport report;
  Torso128()
  {
    vtkSMPTools::SetBackend("STDThread");
    PhantomParams p;
    p.dims = { 128, 128, 128 };
    volume = make_phantom(p);
    stair = stair_step_surface(volume, {});
    faired = fair(stair, {});
    decimated = decimate(faired, {}, &report);
  }
};
const Torso128& torso()
{
  static const Torso128 t;
  return t;
}

void print_quality(const char* name, const VolumeMesh& m)
{
  const auto q = summarize_quality(mesh_quality(m), m.material);
  std::printf("%-22s %8lld tets  scaled Jacobian min %.4f avg %.4f  min dihedral %.2f deg\n", name,
    (long long)m.cell_count(), q[0].minimum, q[0].average, q[4].minimum);
}
} // namespace

TEST(SurfaceAcceptance, DecimateNinetyPercentTorso128)
{
  const Torso128& t = torso();
  const SurfaceMesh& in = t.faired;
  const SurfaceMesh& out = t.decimated;
  std::printf(
    "decimate: %lld -> %lld triangles\n", (long long)in.face_count(), (long long)out.face_count());
  EXPECT_LE(double(out.face_count()), 0.1 * double(in.face_count()) + 1) << "90 % reduction";
  std::set<std::pair<int32_t, int32_t>> pairs;
  for (size_t i = 0; i < in.materials.size(); i += 2)
    pairs.insert({ in.materials[i], in.materials[i + 1] });
  for (const auto& pr : pairs)
    EXPECT_EQ(
      euler_characteristic(out, pr.first, pr.second), euler_characteristic(in, pr.first, pr.second))
      << "sheet " << pr.first << "|" << pr.second;
  EXPECT_TRUE(check_surface(out).tetgen_ready());
  EXPECT_GE(smallest_angle(out), DecimateParams().min_angle - 1e-6)
    << "no triangle below the bound";
  const double h = std::max(one_sided_hausdorff(in, out), one_sided_hausdorff(out, in));
  std::printf("symmetric Hausdorff distance to the input: %.3f voxel\n", h);
  EXPECT_LE(h, 1.0);
  const std::vector<int32_t> labels = surface_labels(in);
  const auto v0 = material_volumes(in, labels), v1 = material_volumes(out, labels);
  for (size_t i = 0; i < labels.size(); ++i)
    if (labels[i] != 0)
      EXPECT_NEAR(v1[i], v0[i], 0.01 * v0[i]) << "material " << labels[i];
  TetrahedralizeParams tp;
  tp.keep_boundary = true;
  EXPECT_GT(tetrahedralize(out, tp).cell_count(), 0) << "TetGen accepts it";
}

TEST(SurfaceAcceptance, SurfaceRouteAgainstStairStepRouteTorso128)
{
  const Torso128& t = torso();
  // The same TetGen switches for both surfaces, those `biomesh3d tet` uses after decimation:
  // -pq1.414, the boundary kept (-Y) and the interior volume bound from 1.6x the decimated
  // surface's mean edge (-a; applied to the stair-step surface as the same number).
  TetrahedralizeParams tp;
  tp.keep_boundary = true;
  tp.max_volume = interior_max_volume(t.decimated, 1.6);
  const VolumeMesh stair = tetrahedralize(t.stair, tp);
  const VolumeMesh smooth = tetrahedralize(t.decimated, tp);
  std::printf("TetGen -pq1.414Y -a%.3f on both:\n", tp.max_volume);
  print_quality("stair-step", stair);
  print_quality("fair+decimate", smooth);
  // For the record, without the volume bound (not asserted: there the average scaled
  // Jacobian of the decimated route is ~2 % lower, 0.495 against 0.506, because a fifth of
  // the stair-step route's tets fill the grid-aligned layers between parallel sheets).
  TetrahedralizeParams unbounded;
  unbounded.keep_boundary = true;
  std::printf("TetGen -pq1.414Y on both:\n");
  print_quality("stair-step", tetrahedralize(t.stair, unbounded));
  print_quality("fair+decimate", tetrahedralize(t.decimated, unbounded));
  EXPECT_GE(double(stair.cell_count()), 5.0 * double(smooth.cell_count()))
    << "at least 5x fewer tets";
  const LabelAgreement a = label_agreement(smooth, t.volume);
  std::printf("label agreement at voxel centres: %.3f %%\n", 100.0 * a.fraction());
  EXPECT_GE(a.fraction(), 0.97);
  const auto qs = summarize_quality(mesh_quality(stair), stair.material);
  const auto qm = summarize_quality(mesh_quality(smooth), smooth.material);
  EXPECT_GE(qm[0].minimum, qs[0].minimum) << "minimum scaled Jacobian no worse";
  EXPECT_GE(qm[0].average, qs[0].average) << "average scaled Jacobian no worse";
  EXPECT_GE(qm[4].minimum, qs[4].minimum) << "minimum dihedral angle no worse";
  EXPECT_EQ(count_inverted(smooth), 0);
}

// Tets from the remeshed nets surface beside the decimated stair-step route, the same TetGen
// settings for both (-pq1.414, boundary kept, interior tets sized like a regular tet of 1.3x
// the surface's mean edge), and the default improvement after it.
TEST(RemeshAcceptance, RemeshedRouteAgainstDecimatedRouteTorso128)
{
  const Torso128& t = torso();
  RemeshParams rp;
  rp.target_edge = 3.3;
  RemeshReport rr;
  const SurfaceMesh remeshed = remesh(surface_nets(t.volume, {}), rp, &rr);
  // Triangle quality of the remeshed surface.
  const std::vector<double> angles = face_min_angles(remeshed);
  const double smallest = *std::min_element(angles.begin(), angles.end());
  const double at30 =
    double(std::count_if(angles.begin(), angles.end(), [](double a) { return a >= 30; })) /
    double(angles.size());
  std::printf(
    "remeshed surface: %lld triangles in %.1f s, smallest angle %.1f deg, %.2f %% with all >= 30\n",
    (long long)remeshed.face_count(), rr.seconds, smallest, 100 * at30);
  EXPECT_GE(smallest, 15.0);
  EXPECT_GE(at30, 0.95);
  EXPECT_TRUE(find_intersections(remeshed).empty());

  TetrahedralizeParams tp;
  tp.keep_boundary = true;
  tp.interior_edge_factor = 1.3;
  auto timed = [](auto&& f, double& s)
  {
    const auto t0 = std::chrono::steady_clock::now();
    auto r = f();
    s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };
  double sd = 0, sr = 0, id = 0, ir = 0;
  const VolumeMesh dec = timed([&] { return tetrahedralize(t.decimated, tp); }, sd);
  const VolumeMesh rem = timed([&] { return tetrahedralize(remeshed, tp); }, sr);
  std::printf("TetGen: decimated %.2f s, remeshed %.2f s\n", sd, sr);
  print_quality("decimated, TetGen", dec);
  print_quality("remeshed, TetGen", rem);
  const auto qd = summarize_quality(mesh_quality(dec), dec.material);
  const auto qr = summarize_quality(mesh_quality(rem), rem.material);
  EXPECT_LT(rem.cell_count(), dec.cell_count()) << "fewer tets";
  EXPECT_GT(qr[0].minimum, qd[0].minimum) << "better minimum scaled Jacobian before improvement";
  EXPECT_GT(qr[4].minimum, qd[4].minimum) << "better minimum dihedral angle before improvement";

  const VolumeMesh decImproved = timed([&] { return improve_mesh(dec, {}); }, id);
  const VolumeMesh remImproved = timed([&] { return improve_mesh(rem, {}); }, ir);
  std::printf("improvement: decimated %.1f s, remeshed %.1f s\n", id, ir);
  print_quality("decimated, improved", decImproved);
  print_quality("remeshed, improved", remImproved);
  const auto q = summarize_quality(mesh_quality(remImproved), remImproved.material);
  EXPECT_GE(q[4].minimum, 18.0) << "minimum dihedral angle after improvement";
  EXPECT_GE(q[0].average, 0.70) << "mean scaled Jacobian after improvement";
  EXPECT_EQ(count_inverted(remImproved), 0);
}

// The default pipeline of `biomesh3d tet` (stair-step, fair, decimate, TetGen -pq1.414 with the
// boundary kept and the interior sized at 1.6x the mean surface edge) and the default
// improvement: the quality targets of the volumetric-improvement issue, labels, interfaces and
// boundary kept.
TEST(ImproveAcceptance, DefaultPipelineTorso128)
{
  const Torso128& t = torso();
  TetrahedralizeParams tp;
  tp.keep_boundary = true;
  tp.interior_edge_factor = 1.6;
  const VolumeMesh before = tetrahedralize(t.decimated, tp);
  ImproveReport rep;
  // The pipeline's envelope: half a voxel.
  ImproveParams ip;
  ip.surface_envelope =
    0.5 * std::min({ t.volume.spacing[0], t.volume.spacing[1], t.volume.spacing[2] });
  const auto t0 = std::chrono::steady_clock::now();
  const VolumeMesh after = improve_mesh(before, ip, &rep);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  print_quality("TetGen", before);
  print_quality("improved", after);
  std::printf("improvement %.1f s: %lld flips, %lld edge splits\n", secs,
    (long long)(rep.flips23 + rep.edge_removals), (long long)rep.edge_splits);
  const auto q = summarize_quality(mesh_quality(after), after.material);
  EXPECT_GE(q[0].minimum, 0.2) << "minimum scaled Jacobian";
  EXPECT_GE(q[0].average, 0.65) << "average scaled Jacobian";
  EXPECT_GE(q[4].minimum, 15.0) << "minimum dihedral angle";
  EXPECT_EQ(count_inverted(after), 0);
  // Labels: the same materials, each with its volume within 1.5 %: sliding nodes stay on the
  // input triangles, but where a face then spans two of them it is a chord of the curved
  // surface (measured: -0.3 % for the tissue, -1.0 % for the blood pool, the smallest).
  const auto v0 = material_volumes(before), v1 = material_volumes(after);
  ASSERT_EQ(v0.size(), v1.size());
  for (const auto& [label, vol] : v0)
  {
    std::printf("material %d volume %.1f -> %.1f (%+.2f %%)\n", label, vol, v1.at(label),
      100.0 * (v1.at(label) - vol) / vol);
    EXPECT_NEAR(v1.at(label), vol, 1.5e-2 * vol) << "material " << label;
  }
  // Interfaces shared: no face in more than two tets; boundary and interface faces, and their
  // nodes, found from the tets.
  std::map<std::array<int64_t, 3>, std::vector<int32_t>> faces;
  static const int fv[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
  for (int64_t c = 0; c < after.cell_count(); ++c)
    for (const auto& f : fv)
    {
      std::array<int64_t, 3> k{ after.cells[size_t(4 * c + f[0])],
        after.cells[size_t(4 * c + f[1])], after.cells[size_t(4 * c + f[2])] };
      std::sort(k.begin(), k.end());
      faces[k].push_back(after.material[size_t(c)]);
    }
  int64_t overshared = 0;
  std::set<int64_t> surfaceNodes;
  for (const auto& [k, mats] : faces)
  {
    overshared += mats.size() > 2;
    if (mats.size() == 1 || mats[0] != mats[1])
      surfaceNodes.insert(k.begin(), k.end());
  }
  EXPECT_EQ(overshared, 0);
  // Surface nodes within the envelope of the input surface (each node as a point-face, so that
  // the sampled distance is the node's own).
  SurfaceMesh nodes;
  nodes.verts_per_face = 3;
  for (int64_t v : surfaceNodes)
  {
    const int64_t id = nodes.point_count();
    nodes.points.insert(
      nodes.points.end(), after.points.begin() + 3 * v, after.points.begin() + 3 * v + 3);
    nodes.faces.insert(nodes.faces.end(), { id, id, id });
  }
  double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
  for (int64_t i = 0; i < t.decimated.point_count(); ++i)
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], t.decimated.points[size_t(3 * i + k)]);
      hi[k] = std::max(hi[k], t.decimated.points[size_t(3 * i + k)]);
    }
  const double diag =
    std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
              (hi[2] - lo[2]) * (hi[2] - lo[2]));
  const double off = one_sided_hausdorff(nodes, t.decimated);
  std::printf("%zu surface nodes, farthest from the input surface %.3g (%.3g of the diagonal)\n",
    surfaceNodes.size(), off, off / diag);
  EXPECT_LE(off, ip.surface_envelope + 1e-6 * diag);
}

#include <gtest/gtest.h>

#include <vtkSMPTools.h>

#include <cmath>
#include <map>
#include <set>

#include "errors.h"
#include "phantom.h"
#include "stair_step_surface.h"
#include "surface_check.h"
#include "surface_features.h"
#include "surface_nets.h"
#include "surface_topology.h"
#include "test_helpers.h"

using namespace biomesh;
using namespace biomesh::test;

namespace
{
// Shared partition invariants of a surface-nets result against the stair-step surface of the
// same volume: same vertices (one per voxel corner on a boundary), two triangles per voxel
// face with its pair, closed and oriented materials, sheet Euler characteristics, volumes.
void expect_partition(const SurfaceMesh& nets, const SurfaceMesh& stairs, double volumeTolerance)
{
  ASSERT_EQ(nets.verts_per_face, 3);
  EXPECT_EQ(nets.point_count(), stairs.point_count());
  EXPECT_EQ(nets.face_count(), stairs.face_count())
    << "stairs are triangles too: one per half voxel face";
  EXPECT_EQ(pairs_of(nets), pairs_of(stairs));
  const SurfaceTopology t = surface_topology(nets);
  EXPECT_TRUE(t.closed_and_oriented());
  EXPECT_EQ(t.duplicate_faces, 0);
  EXPECT_EQ(t.boundary_edges, 0);
  for (const auto& pr : pairs_of(stairs))
    EXPECT_EQ(euler_characteristic(nets, pr.first, pr.second),
      euler_characteristic(stairs, pr.first, pr.second))
      << "sheet " << pr.first << "|" << pr.second;
  std::set<int32_t> labels;
  for (int32_t l : stairs.materials)
    labels.insert(l);
  labels.erase(0);
  const std::vector<int32_t> L(labels.begin(), labels.end());
  const auto v0 = material_volumes(stairs, L), v1 = material_volumes(nets, L);
  for (size_t i = 0; i < L.size(); ++i)
  {
    EXPECT_GT(v1[i], 0.0) << "material " << L[i] << " must keep a positive volume";
    if (volumeTolerance > 0)
      EXPECT_NEAR(v1[i], v0[i], volumeTolerance * v0[i]) << "material " << L[i];
  }
  EXPECT_TRUE(find_intersections(nets).empty());
}
} // namespace

TEST(SurfaceNets, BallsPhantomIsAccurateAndAPartition)
{
  const BallsFixture& B = balls();
  SurfaceNetsReport rep;
  const SurfaceMesh s = surface_nets(B.volume, {}, &rep);
  const auto err = B.error(s);
  const auto before = B.error(B.surface);
  std::printf(
    "surface nets: RMS %.3f max %.3f voxel (stair-step RMS %.3f max %.3f); sheet %lld curve "
    "%lld corners %lld, reverted %lld in %d rounds\n",
    err.first, err.second, before.first, before.second, (long long)rep.sheet_vertices,
    (long long)rep.curve_vertices, (long long)rep.corners, (long long)rep.reverted_vertices,
    rep.reverted_rounds);
  EXPECT_LE(err.first, 0.2);
  EXPECT_LE(err.second, 0.5);
  // Volumes within 2 % of the voxel volumes (the stair-step surface encloses those exactly).
  expect_partition(s, B.surface, 0.02);
  EXPECT_EQ(rep.vertices, s.point_count());
  EXPECT_EQ(rep.sheet_vertices + rep.curve_vertices + rep.corners, s.point_count());
}

TEST(SurfaceNets, NestedSpheresWithinHalfAVoxel)
{
  PhantomParams pp;
  pp.type = PhantomType::NestedSpheres;
  pp.dims = { 64, 64, 64 };
  const LabelVolume v = make_phantom(pp);
  const auto radii = nested_sphere_radii(pp);
  const auto c = phantom_centre(pp);
  const SurfaceMesh s = surface_nets(v, {});
  std::vector<double> err(size_t(s.point_count()), 0.0);
  for (int64_t f = 0; f < s.face_count(); ++f)
  {
    const int32_t hi = s.materials[size_t(2 * f + 1)]; // pair (l-1)|l lies on sphere l
    ASSERT_GE(hi, 1);
    ASSERT_LE(hi, 3);
    for (int i = 0; i < 3; ++i)
    {
      const double* p = s.points.data() + 3 * s.faces[size_t(3 * f + i)];
      const double r = std::sqrt((p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) +
                                 (p[2] - c[2]) * (p[2] - c[2]));
      err[size_t(s.faces[size_t(3 * f + i)])] = std::abs(r - radii[size_t(hi - 1)]);
    }
  }
  double sum = 0, mx = 0;
  for (double e : err)
  {
    sum += e * e;
    mx = std::max(mx, e);
  }
  const double rms = std::sqrt(sum / double(err.size()));
  std::printf("nested spheres: RMS %.3f max %.3f voxel\n", rms, mx);
  EXPECT_LE(rms, 0.2);
  EXPECT_LE(mx, 0.5);
  expect_partition(s, stair_step_surface(v, {}), 0.02);
}

TEST(SurfaceNets, JunctionCircleIsOneLoopAndCornersStay)
{
  const BallsFixture& B = balls();
  const SurfaceMesh s = surface_nets(B.volume, {});
  const SurfaceFeatures F = classify_surface(s);
  std::map<int64_t, std::vector<int64_t>> adj;
  for (size_t e = 0; e < F.edges.size(); ++e)
  {
    std::set<std::pair<int32_t, int32_t>> pairs;
    for (int64_t k = F.edge_face_offsets[e]; k < F.edge_face_offsets[e + 1]; ++k)
    {
      const int64_t f = F.edge_faces[size_t(k)];
      pairs.insert({ s.materials[size_t(2 * f)], s.materials[size_t(2 * f + 1)] });
    }
    if (pairs.count({ 1, 2 }) && pairs.count({ 1, 3 }) && pairs.count({ 2, 3 }))
    {
      adj[F.edges[e][0]].push_back(F.edges[e][1]);
      adj[F.edges[e][1]].push_back(F.edges[e][0]);
    }
  }
  ASSERT_GT(adj.size(), 20u);
  for (const auto& [v, n] : adj)
    EXPECT_EQ(n.size(), 2u) << "vertex " << v;
  // Walk the loop: it visits every junction vertex (a single curve).
  std::set<int64_t> seen;
  int64_t prev = -1, v = adj.begin()->first;
  while (!seen.count(v))
  {
    seen.insert(v);
    const auto& n = adj[v];
    const int64_t next = n[0] != prev ? n[0] : n[1];
    prev = v;
    v = next;
  }
  EXPECT_EQ(seen.size(), adj.size());
  // The junction circle lies in the plane x = centre and on the inner spheres.
  double worst = 0;
  for (const auto& [id, n] : adj)
    worst = std::max(worst, std::abs(s.points[size_t(3 * id)] - B.g.centre[0]));
  EXPECT_LE(worst, 0.5);
}

TEST(SurfaceNets, HardFixturesStayPartitionsWithoutIntersections)
{
  for (const LabelVolume& v : { single_voxel(), block2(), three_at_corner(),
         diagonal_edge_contact(), random_volume(12, 4, 7), random_volume(10, 3, 99) })
  {
    SurfaceNetsReport rep;
    const SurfaceMesh s = surface_nets(v, {}, &rep);
    // Relaxation shrinks components of a few voxels a lot (a single voxel becomes a small
    // blob around its centre, as in Frisken's method): only positive volumes are required.
    expect_partition(s, stair_step_surface(v, {}), -1);
    // Every vertex within its cell of the dual grid (half a voxel around its corner).
    const SurfaceMesh st = stair_step_surface(v, {});
    for (int64_t i = 0; i < 3 * s.point_count(); ++i)
      EXPECT_LE(std::abs(s.points[size_t(i)] - st.points[size_t(i)]),
        0.5 * v.spacing[size_t(i % 3)] + 1e-12);
  }
}

TEST(SurfaceNets, QuadsAnisotropicSpacingAndResample)
{
  LabelVolume v = nested_balls(24, 8, 4);
  v.spacing = { 0.5, 1.0, 2.0 };
  SurfaceNetsParams p;
  p.triangles = false;
  const SurfaceMesh q = surface_nets(v, p);
  EXPECT_EQ(q.verts_per_face, 4);
  StairStepParams sp;
  sp.triangles = false;
  sp.square_faces = SquareFaces::Off; // the voxel faces, one per nets quad
  const SurfaceMesh st = stair_step_surface(v, sp);
  EXPECT_EQ(q.face_count(), st.face_count());
  EXPECT_EQ(q.materials, st.materials);
  for (int64_t i = 0; i < 3 * q.point_count(); ++i)
    EXPECT_LE(
      std::abs(q.points[size_t(i)] - st.points[size_t(i)]), 0.5 * v.spacing[size_t(i % 3)] + 1e-12);
  p.triangles = true;
  p.resample = 2;
  StairStepParams sp2;
  sp2.resample = 2;
  sp2.square_faces = SquareFaces::Off;
  expect_partition(surface_nets(v, p), stair_step_surface(v, sp2), 0.1);
}

TEST(SurfaceNets, DeterministicAcrossThreadCounts)
{
  const LabelVolume v = random_volume(20, 5, 3);
  vtkSMPTools::Initialize(1);
  const SurfaceMesh a = surface_nets(v, {});
  vtkSMPTools::Initialize(2);
  const SurfaceMesh b = surface_nets(v, {});
  const SurfaceMesh c = surface_nets(v, {});
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(b.points, c.points);
  EXPECT_EQ(a.materials, b.materials);
}

TEST(SurfaceNets, BadInputAndEmptyVolumes)
{
  LabelVolume v = nested_balls(10, 4, 2);
  SurfaceNetsParams p;
  p.relaxation = 0;
  EXPECT_THROW(surface_nets(v, p), InvalidInputError);
  p = {};
  p.constraint = 0.8;
  EXPECT_THROW(surface_nets(v, p), InvalidInputError);
  p = {};
  p.iterations = -1;
  EXPECT_THROW(surface_nets(v, p), InvalidInputError);
  p = {};
  p.resample = 0;
  EXPECT_THROW(surface_nets(v, p), InvalidInputError);
  LabelVolume bad = v;
  bad.spacing[1] = -1;
  EXPECT_THROW(surface_nets(bad, {}), InvalidInputError);
  LabelVolume none;
  EXPECT_THROW(surface_nets(none, {}), InvalidInputError);
  // All background: an empty surface, not an error (the VTK filter reports it).
  const SurfaceMesh e = surface_nets(make_volume(5, 5, 5, 0), {});
  EXPECT_EQ(e.face_count(), 0);
  // Zero iterations: the stair-step surface itself.
  p = {};
  p.iterations = 0;
  StairStepParams sp;
  sp.square_faces = SquareFaces::Off;
  const SurfaceMesh z = surface_nets(v, p);
  EXPECT_EQ(z.points, stair_step_surface(v, sp).points);
}

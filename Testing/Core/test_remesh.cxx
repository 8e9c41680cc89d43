#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "errors.h"
#include "phantom.h"
#include "remesh.h"
#include "surface_check.h"
#include "surface_features.h"
#include "surface_nets.h"
#include "surface_topology.h"
#include "test_helpers.h"

using namespace biomesh;
using namespace biomesh::test;

namespace
{
struct AngleStats
{
  double min = 180, frac30 = 0, minEdgeRatio = 1e9, maxEdgeRatio = 0;
};

AngleStats angles(const SurfaceMesh& s, double target)
{
  AngleStats a;
  int64_t good = 0;
  for (int64_t f = 0; f < s.face_count(); ++f)
  {
    double m = 180;
    for (int i = 0; i < 3; ++i)
    {
      const double* p = s.points.data() + 3 * s.faces[size_t(3 * f + i)];
      const double* q = s.points.data() + 3 * s.faces[size_t(3 * f + (i + 1) % 3)];
      const double* r = s.points.data() + 3 * s.faces[size_t(3 * f + (i + 2) % 3)];
      double u[3], v[3];
      for (int k = 0; k < 3; ++k)
      {
        u[k] = q[k] - p[k];
        v[k] = r[k] - p[k];
      }
      const double c[3] = { u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0] };
      const double ang = std::atan2(std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]),
                           u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) *
                         180 / M_PI;
      m = std::min(m, ang);
      const double l = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]) / target;
      a.minEdgeRatio = std::min(a.minEdgeRatio, l);
      a.maxEdgeRatio = std::max(a.maxEdgeRatio, l);
    }
    a.min = std::min(a.min, m);
    good += m >= 30;
  }
  a.frac30 = double(good) / double(s.face_count());
  return a;
}
// What remeshing must keep of the input partition: the same material pairs, every material's
// boundary closed and oriented, each sheet's Euler characteristic, no intersections.
void expect_partition_kept(const SurfaceMesh& in, const SurfaceMesh& out)
{
  EXPECT_EQ(pairs_of(out), pairs_of(in));
  EXPECT_TRUE(surface_topology(out).closed_and_oriented());
  for (const auto& pr : pairs_of(in))
    EXPECT_EQ(
      euler_characteristic(out, pr.first, pr.second), euler_characteristic(in, pr.first, pr.second))
      << pr.first << "|" << pr.second;
  EXPECT_TRUE(find_intersections(out).empty());
}
} // namespace

TEST(Remesh, BallsKeepPartitionAccuracyAndQuality)
{
  const BallsFixture& B = balls();
  const SurfaceMesh nets = surface_nets(B.volume, {});
  RemeshParams p;
  p.target_edge = 1.5;
  RemeshReport rep;
  const SurfaceMesh s = remesh(nets, p, &rep);
  const auto err = B.error(s);
  const AngleStats a = angles(s, p.target_edge);
  std::printf(
    "remesh balls: %lld -> %lld faces, %lld splits %lld collapses %lld flips, %lld locked, %d "
    "redos, "
    "%.2f s; RMS %.3f max %.3f; min angle %.1f, %.1f %% >= 30, edges %.2f-%.2f x target\n",
    (long long)rep.faces_in, (long long)rep.faces_out, (long long)rep.splits,
    (long long)rep.collapses, (long long)rep.flips, (long long)rep.locked_vertices, rep.redo_passes,
    rep.seconds, err.first, err.second, a.min, 100 * a.frac30, a.minEdgeRatio, a.maxEdgeRatio);
  EXPECT_LE(err.first, 0.2);
  expect_partition_kept(nets, s);
  EXPECT_LT(s.face_count(), nets.face_count());
}

TEST(Remesh, TorsoTriangleQualityAndInvariants)
{
  PhantomParams pp;
  pp.dims = { 64, 64, 64 };
  const LabelVolume v = make_phantom(pp);
  const SurfaceMesh nets = surface_nets(v, {});
  RemeshParams p;
  p.target_edge = 2.0;
  RemeshReport rep;
  const SurfaceMesh s = remesh(nets, p, &rep);
  const AngleStats a = angles(s, p.target_edge);
  std::printf(
    "remesh torso 64^3: %lld -> %lld faces, %lld locked, %d redos, %.2f s; min angle %.1f, %.2f %% "
    ">= 30, edges %.2f-%.2f x target\n",
    (long long)rep.faces_in, (long long)rep.faces_out, (long long)rep.locked_vertices,
    rep.redo_passes, rep.seconds, a.min, 100 * a.frac30, a.minEdgeRatio, a.maxEdgeRatio);
  EXPECT_GE(a.min, 15.0);
  EXPECT_GE(a.frac30, 0.95);
  EXPECT_LE(a.maxEdgeRatio, 2.0);
  // Edges shorter than half the target: only between corners (kept where they are: where
  // junction curves meet, two corners one voxel apart stay one voxel apart).
  const SurfaceFeatures F = classify_surface(s);
  int64_t shortFree = 0;
  for (const auto& e : F.edges)
  {
    const double* x = s.points.data() + 3 * e[0];
    const double* y = s.points.data() + 3 * e[1];
    const double l = std::sqrt((x[0] - y[0]) * (x[0] - y[0]) + (x[1] - y[1]) * (x[1] - y[1]) +
                               (x[2] - y[2]) * (x[2] - y[2]));
    if (l < 0.5 * p.target_edge &&
        !(F.kind[size_t(e[0])] == VertexKind::Corner || F.kind[size_t(e[1])] == VertexKind::Corner))
      ++shortFree;
  }
  // A few chords between two nearby junction curves cannot be collapsed without pinching a
  // sheet (7 of ~20 k edges at 64^3): at most 0.1 %.
  EXPECT_LE(double(shortFree), 1e-3 * double(F.edges.size()))
    << "edges below half the target away from corners";
  std::printf("edges below half the target away from corners: %lld of %lld\n", (long long)shortFree,
    (long long)F.edges.size());
  expect_partition_kept(nets, s);
  // Deterministic.
  const SurfaceMesh again = remesh(nets, p);
  EXPECT_EQ(again.points, s.points);
  EXPECT_EQ(again.faces, s.faces);
}

// Two blocks of labels 2 and 3 share a face for six layers; one layer further up, block 3 sits
// diagonally beside block 2 and the two touch only along one voxel edge: in the nets surface
// the triple curve (1|2, 1|3, 2|3) ends in a dangling one-voxel curve edge whose far end (a
// "tip") has no other feature edge (so has the line where block 3's two parts touch). Kept as a
// corner it stayed a needle of the tet mesh (the worst tets of the 128^3 torso, min dihedral 15
// degrees); the remesher retracts it.
TEST(Remesh, ShortDanglingCurveRetractsIntoItsCorner)
{
  LabelVolume v = make_volume(24, 24, 24, 1);
  for (int k = 4; k < 18; ++k)
    for (int j = 4; j < 20; ++j)
      for (int i = 4; i < 20; ++i)
      {
        if (k < 11 && j < 12 && i < 12)
          set(v, i, j, k, 2);
        else if (k < 10 && j < 12 && i >= 12)
          set(v, i, j, k, 3);
        else if (k >= 10 && j >= 12 && i >= 12)
          set(v, i, j, k, 3);
      }
  auto tips = [](const SurfaceMesh& s, double shorter)
  {
    const SurfaceFeatures F = classify_surface(s);
    std::vector<int> degree(size_t(s.point_count()), 0);
    std::vector<double> len(size_t(s.point_count()), 0);
    for (size_t e = 0; e < F.edges.size(); ++e)
      if (F.edge_is_feature[e])
      {
        const geom::V3 a = surface_point(s, F.edges[e][0]), b = surface_point(s, F.edges[e][1]);
        for (int64_t x : F.edges[e])
        {
          ++degree[size_t(x)];
          len[size_t(x)] = geom::norm(geom::sub(a, b));
        }
      }
    int n = 0;
    for (size_t x = 0; x < degree.size(); ++x)
      n += degree[x] == 1 && len[x] < shorter;
    return n;
  };
  const SurfaceMesh nets = surface_nets(v, {});
  // Two: this one, and the end of the line where the two parts of block 3 touch each other.
  ASSERT_EQ(tips(nets, 1.5), 2) << "the fixture should have two short dangling curve edges";
  RemeshParams p;
  p.target_edge = 3.0;
  const SurfaceMesh s = remesh(nets, p);
  EXPECT_EQ(tips(s, 0.5 * p.target_edge), 0);
  // The rest of the partition is kept.
  expect_partition_kept(nets, s);
}

TEST(Remesh, BadInput)
{
  const SurfaceMesh nets = surface_nets(nested_balls(12, 4, 2), {});
  RemeshParams p;
  EXPECT_THROW(remesh(nets, p), InvalidInputError) << "no target";
  p.target_edge = 1;
  SurfaceMesh quads = nets;
  quads.verts_per_face = 4;
  EXPECT_THROW(remesh(quads, p), InvalidInputError);
  SurfaceMesh noMat = nets;
  noMat.materials.clear();
  EXPECT_THROW(remesh(noMat, p), InvalidInputError);
  SurfaceMesh open = nets;
  open.faces.resize(open.faces.size() - 3);
  open.materials.resize(open.materials.size() - 2);
  EXPECT_THROW(remesh(open, p), InvalidInputError);
  SurfaceMesh nan = nets;
  nan.points[0] = std::nan("");
  EXPECT_THROW(remesh(nan, p), InvalidInputError);
  p.pinned = { -1 };
  EXPECT_THROW(remesh(nets, p), InvalidInputError);
  p.pinned = { 0 };
  const SurfaceMesh pinned = remesh(nets, p);
  bool found = false;
  for (int64_t i = 0; i < pinned.point_count(); ++i)
    found |= pinned.points[size_t(3 * i)] == nets.points[0] &&
             pinned.points[size_t(3 * i + 1)] == nets.points[1] &&
             pinned.points[size_t(3 * i + 2)] == nets.points[2];
  EXPECT_TRUE(found) << "a pinned point survives unmoved";
}

#include <gtest/gtest.h>

#include <vtkSMPTools.h>

#include <cmath>
#include <set>

#include "errors.h"
#include "fair.h"
#include "phantom.h"
#include "stair_step_surface.h"
#include "surface_check.h"
#include "surface_features.h"
#include "surface_topology.h"
#include "test_helpers.h"

using namespace biomesh;
using namespace biomesh::test;

TEST(Fair, BallsPhantomAccuracyVolumesAndNoIntersections)
{
  const BallsFixture& B = balls();
  ASSERT_GE(B.g.inner_radius, 15.0);
  const auto before = B.error(B.surface);
  EXPECT_GT(before.second, 0.8) << "stair-step vertices are up to 0.87 voxel off";
  for (FairWeighting w : { FairWeighting::Uniform, FairWeighting::Cotangent })
  {
    SCOPED_TRACE(w == FairWeighting::Uniform ? "uniform" : "cotangent");
    FairParams p;
    p.weighting = w;
    FairReport rep;
    const SurfaceMesh s = fair(B.surface, p, &rep);
    const auto after = B.error(s);
    std::printf("fair (%s): RMS %.3f max %.3f voxel (stair-step: RMS %.3f max %.3f); sheet %lld, "
                "curve %lld, corners %lld, reverted %lld, ear flips %lld\n",
      w == FairWeighting::Uniform ? "uniform" : "cotangent", after.first, after.second,
      before.first, before.second, (long long)rep.sheet_vertices, (long long)rep.curve_vertices,
      (long long)rep.corners, (long long)rep.reverted_vertices, (long long)rep.ear_flips);
    EXPECT_LE(after.first, 0.25);
    EXPECT_LE(after.second, 0.8);
    const std::vector<int32_t> labels = { 1, 2, 3 };
    const auto v0 = material_volumes(B.surface, labels), v1 = material_volumes(s, labels);
    for (size_t i = 0; i < labels.size(); ++i)
      EXPECT_NEAR(v1[i], v0[i], 0.01 * v0[i]) << "material " << labels[i];
    EXPECT_TRUE(find_intersections(s).empty());
    EXPECT_EQ(s.face_count(), B.surface.face_count());
    EXPECT_EQ(s.materials, B.surface.materials);
    EXPECT_TRUE(surface_topology(s).closed_and_oriented());
    EXPECT_EQ(rep.reverted_vertices, 0) << "no move had to be undone";
  }
}

TEST(Fair, JunctionCircleIsOneCurveThatStaysOnTheCircle)
{
  const BallsFixture& B = balls();
  const SurfaceFeatures F = classify_surface(B.surface);
  // Feature edges whose faces carry 1|2, 1|3 and 2|3: the junction circle.
  std::vector<std::array<int64_t, 2>> circle;
  for (size_t e = 0; e < F.edges.size(); ++e)
  {
    std::set<std::pair<int32_t, int32_t>> pairs;
    for (int64_t k = F.edge_face_offsets[e]; k < F.edge_face_offsets[e + 1]; ++k)
    {
      const int64_t f = F.edge_faces[size_t(k)];
      pairs.insert({ B.surface.materials[size_t(2 * f)], B.surface.materials[size_t(2 * f + 1)] });
    }
    if (pairs.count({ 1, 2 }) && pairs.count({ 1, 3 }) && pairs.count({ 2, 3 }))
      circle.push_back(F.edges[e]);
  }
  ASSERT_GT(circle.size(), 20u);
  // One closed loop: every vertex has degree 2 and the edges are connected.
  std::map<int64_t, std::vector<int64_t>> adj;
  for (const auto& e : circle)
  {
    adj[e[0]].push_back(e[1]);
    adj[e[1]].push_back(e[0]);
  }
  for (const auto& kv : adj)
    EXPECT_EQ(kv.second.size(), 2u);
  std::set<int64_t> seen;
  int64_t cur = adj.begin()->first, prev = -1;
  while (!seen.count(cur))
  {
    seen.insert(cur);
    const int64_t nxt = adj[cur][0] == prev ? adj[cur][1] : adj[cur][0];
    prev = cur;
    cur = nxt;
  }
  EXPECT_EQ(seen.size(), adj.size()) << "a single curve";
  const SurfaceMesh s = fair(B.surface, {});
  const double rc = std::sqrt(B.g.inner_radius * B.g.inner_radius - B.g.offset * B.g.offset);
  double worst = 0, worstBefore = 0;
  for (const auto& kv : adj)
  {
    auto err = [&](const SurfaceMesh& m)
    {
      const double* p = m.points.data() + 3 * kv.first;
      const double y = p[1] - B.g.centre[1], z = p[2] - B.g.centre[2];
      return std::hypot(std::abs(p[0] - B.g.centre[0]), std::hypot(y, z) - rc);
    };
    worst = std::max(worst, err(s));
    worstBefore = std::max(worstBefore, err(B.surface));
  }
  EXPECT_LT(worst, worstBefore) << "the curve gets closer to the analytic circle";
  EXPECT_LE(worst, 0.8);
}

TEST(Fair, CornersAndPinnedPointsStayAndResultIsDeterministic)
{
  const LabelVolume v = three_at_corner();
  const SurfaceMesh s = stair_step_surface(v, {});
  const SurfaceFeatures F = classify_surface(s);
  FairParams p;
  p.pinned = { 0, 5 };
  vtkSMPTools::SetBackend("STDThread");
  vtkSMPTools::Initialize(1);
  const SurfaceMesh a = fair(s, p);
  vtkSMPTools::Initialize(2);
  const SurfaceMesh b = fair(s, p);
  EXPECT_EQ(a.points, b.points) << "same result for 1 and 2 threads";
  int64_t moved = 0;
  for (int64_t i = 0; i < s.point_count(); ++i)
  {
    const bool same =
      std::equal(s.points.begin() + 3 * i, s.points.begin() + 3 * i + 3, a.points.begin() + 3 * i);
    if (F.kind[size_t(i)] == VertexKind::Corner || i == 0 || i == 5)
      EXPECT_TRUE(same) << "vertex " << i;
    moved += !same;
  }
  EXPECT_GT(moved, 0);
  EXPECT_GT(F.count(VertexKind::Curve), 0);
  EXPECT_GT(F.count(VertexKind::Corner), 0);
  EXPECT_TRUE(surface_topology(a).closed_and_oriented());
}

// Voxels of label 1 along a diagonal inside label 2 touch only along z edges (pinches: four
// faces of one material pair around an edge). The vertices of every face around a pinch edge
// keep their places with FairParams::hold_pinches (the tet pipeline's setting), the rest of the
// surface is faired; without the hold (fair()'s default), fairing moves some of them.
TEST(Fair, PinchStarsStay)
{
  LabelVolume v = make_volume(14, 14, 8);
  for (int k = 1; k < 7; ++k)
    for (int j = 1; j < 13; ++j)
      for (int i = 1; i < 13; ++i)
        set(v, i, j, k, (i == j && i > 2 && i < 11 && k > 1 && k < 6) ? 1 : 2);
  const SurfaceMesh s = stair_step_surface(v, {});
  const SurfaceFeatures F = classify_surface(s);
  std::set<int64_t> star;
  for (size_t e = 0; e < F.edges.size(); ++e)
  {
    const int64_t b = F.edge_face_offsets[e];
    if (F.edge_face_offsets[e + 1] - b == 4)
      for (int64_t k = 0; k < 4; ++k)
        for (int i = 0; i < 3; ++i)
          star.insert(s.faces[size_t(3 * F.edge_faces[size_t(b + k)] + i)]);
  }
  ASSERT_GT(star.size(), 0u);
  auto moved = [&](const SurfaceMesh& out, int64_t i)
  {
    return !std::equal(
      s.points.begin() + 3 * i, s.points.begin() + 3 * i + 3, out.points.begin() + 3 * i);
  };
  FairParams p;
  EXPECT_FALSE(p.hold_pinches) << "off for fair() alone; the tet pipeline turns it on";
  p.hold_pinches = true;
  FairReport r;
  const SurfaceMesh held = fair(s, p, &r);
  EXPECT_GT(r.pinch_held, 0);
  int64_t movedElsewhere = 0;
  for (int64_t i = 0; i < s.point_count(); ++i)
    if (star.count(i))
      EXPECT_FALSE(moved(held, i)) << "vertex " << i;
    else
      movedElsewhere += moved(held, i);
  EXPECT_GT(movedElsewhere, 0);
  p.hold_pinches = false;
  const SurfaceMesh free = fair(s, p);
  int64_t movedInStars = 0;
  for (int64_t i : star)
    movedInStars += moved(free, i);
  EXPECT_GT(movedInStars, 0);
}

TEST(Fair, ThinLayerDoesNotSelfIntersect)
{
  // A one-voxel-thin sheet of label 2 between two blocks: fairing must not cross it.
  LabelVolume v = make_volume(12, 12, 12);
  for (int k = 2; k < 10; ++k)
    for (int j = 2; j < 10; ++j)
      for (int i = 2; i < 10; ++i)
        set(v, i, j, k, i == 6 ? 2 : (i < 6 ? 1 : 3));
  FairParams p;
  p.iterations = 60;
  FairReport r;
  const SurfaceMesh s = fair(stair_step_surface(v, {}), p, &r);
  EXPECT_TRUE(find_intersections(s).empty());
}

// A single voxel of one label inside another, or alone in the background, is a closed bubble
// that Taubin's filter flattens to nothing (the liver phantom's stray voxels kept 1e-7 of their
// volume): it keeps its cube, while the block around it is faired.
TEST(Fair, StrayVoxelsKeepTheirVolume)
{
  LabelVolume v = make_volume(14, 14, 14);
  for (int k = 2; k < 11; ++k)
    for (int j = 2; j < 11; ++j)
      for (int i = 2; i < 11; ++i)
        set(v, i, j, k, 1);
  set(v, 6, 6, 6, 2);    // inside the block
  set(v, 12, 12, 12, 3); // alone in the background
  const SurfaceMesh st = stair_step_surface(v, {});
  FairReport r;
  const SurfaceMesh s = fair(st, FairParams(), &r);
  EXPECT_EQ(r.kept_bubbles, 2);
  const std::vector<int32_t> labels = { 1, 2, 3 };
  const auto v0 = material_volumes(st, labels), v1 = material_volumes(s, labels);
  EXPECT_DOUBLE_EQ(v0[1], 1.0);
  EXPECT_DOUBLE_EQ(v1[1], 1.0) << "the voxel inside the block";
  EXPECT_DOUBLE_EQ(v1[2], 1.0) << "the voxel in the background";
  EXPECT_NEAR(v1[0], v0[0], 0.05 * v0[0]);
  EXPECT_NE(s.points, st.points) << "the block itself is faired";
  EXPECT_TRUE(find_intersections(s).empty());
  EXPECT_TRUE(surface_topology(s).closed_and_oriented());
}

// On the 64^3 torso, Taubin's negative step overshoots at single-voxel notches of the outer
// surface and folds it; those vertices are put back on the stair steps (their moves undone),
// which left right-angled bends for decimation and TetGen to keep (136 sheet edges bending by
// more than 60 degrees). They are smoothed again by plain averaging: the undone vertices all
// get a smoothed place, without intersections, and almost no sharp bend is left.
TEST(Fair, UndoneVerticesAreSmoothedAgainWithoutFolds)
{
  vtkSMPTools::SetBackend("STDThread");
  PhantomParams pp;
  pp.dims = { 64, 64, 64 };
  const SurfaceMesh stair = stair_step_surface(make_phantom(pp), {});
  FairReport rep;
  const SurfaceMesh out = fair(stair, {}, &rep);
  EXPECT_GT(rep.reverted_vertices, 0) << "the fixture should fold somewhere";
  EXPECT_EQ(rep.resmoothed_vertices, rep.reverted_vertices);
  EXPECT_TRUE(find_intersections(out).empty());
  // Bends between neighbouring faces of one sheet.
  const SurfaceFeatures F = classify_surface(out);
  int64_t sharp = 0;
  for (size_t e = 0; e < F.edges.size(); ++e)
  {
    const int64_t b = F.edge_face_offsets[e], en = F.edge_face_offsets[e + 1];
    if (F.edge_is_feature[e] || en - b != 2)
      continue;
    geom::V3 n[2];
    for (int k = 0; k < 2; ++k)
    {
      const int64_t f = F.edge_faces[size_t(b + k)];
      const geom::V3 p0 = surface_point(out, out.faces[size_t(3 * f)]),
                     p1 = surface_point(out, out.faces[size_t(3 * f + 1)]),
                     p2 = surface_point(out, out.faces[size_t(3 * f + 2)]);
      n[k] = geom::cross(geom::sub(p1, p0), geom::sub(p2, p0));
    }
    sharp += geom::dot(n[0], n[1]) < 0.5 * geom::norm(n[0]) * geom::norm(n[1]);
  }
  std::printf("fair torso 64^3: %lld moves undone, %lld smoothed again; %lld sheet edges bend > 60 "
              "deg of %zu\n",
    (long long)rep.reverted_vertices, (long long)rep.resmoothed_vertices, (long long)sharp,
    F.edges.size());
  EXPECT_LE(sharp, 5);
}

TEST(Fair, BadInput)
{
  StairStepParams quads;
  quads.triangles = false;
  EXPECT_THROW(fair(stair_step_surface(block2(), quads), {}), InvalidInputError);
  SurfaceMesh s = stair_step_surface(block2(), {});
  SurfaceMesh nomat = s;
  nomat.materials.clear();
  EXPECT_THROW(fair(nomat, {}), InvalidInputError);
  FairParams bad;
  bad.lambda = 1.5;
  EXPECT_THROW(fair(s, bad), InvalidInputError);
  FairParams pin;
  pin.pinned = { 100000 };
  EXPECT_THROW(fair(s, pin), InvalidInputError);
  EXPECT_EQ(fair(SurfaceMesh(), {}).face_count(), 0) << "an empty surface stays empty";
}

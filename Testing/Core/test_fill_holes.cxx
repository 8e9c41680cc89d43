#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <map>
#include <queue>
#include <set>
#include <vector>

#include "errors.h"
#include "fair.h"
#include "fill_holes.h"
#include "stair_step_surface.h"
#include "surface_check.h"
#include "surface_edit.h"
#include "surface_topology.h"
#include "test_helpers.h"

using namespace biomesh;
using namespace biomesh::test;

namespace
{
const SurfaceMesh& stair_balls()
{
  static const SurfaceMesh s = stair_step_surface(nested_balls(16, 7, 3), {});
  return s;
}

// The stair-step balls faired into smooth spheres.
const SurfaceMesh& smooth_balls()
{
  static const SurfaceMesh s = fair(stair_balls(), FairParams{});
  return s;
}

geom::V3 centroid(const SurfaceMesh& s, int64_t f)
{
  geom::V3 c{ 0, 0, 0 };
  for (int i = 0; i < 3; ++i)
  {
    const int64_t v = s.faces[size_t(3 * f + i)];
    for (int k = 0; k < 3; ++k)
      c[size_t(k)] += s.points[size_t(3 * v + k)] / 3.0;
  }
  return c;
}

// The first face of the pair (lo, hi) whose centroid is nearest to `target`.
int64_t face_near(const SurfaceMesh& s, int32_t lo, int32_t hi, const geom::V3& target)
{
  int64_t best = -1;
  double bd = 1e300;
  for (int64_t f = 0; f < s.face_count(); ++f)
  {
    if (s.materials[size_t(2 * f)] != lo || s.materials[size_t(2 * f + 1)] != hi)
      continue;
    const double d = geom::norm(geom::sub(centroid(s, f), target));
    if (d < bd)
    {
      bd = d;
      best = f;
    }
  }
  return best;
}

using EdgeFaces = std::map<std::pair<int64_t, int64_t>, std::vector<int64_t>>;

EdgeFaces edge_faces(const SurfaceMesh& s)
{
  EdgeFaces edgeFaces;
  for (int64_t f = 0; f < s.face_count(); ++f)
    for (int i = 0; i < 3; ++i)
    {
      const int64_t a = s.faces[size_t(3 * f + i)], b = s.faces[size_t(3 * f + (i + 1) % 3)];
      edgeFaces[{ std::min(a, b), std::max(a, b) }].push_back(f);
    }
  return edgeFaces;
}

// `count` faces of seed's pair (or of any pair) around it: grown across edges, nearest centroid
// first (a disk).
std::vector<int64_t> disk(const SurfaceMesh& s, const EdgeFaces& edgeFaces, int64_t seed,
  int64_t count, bool same_pair = true)
{
  const geom::V3 c0 = centroid(s, seed);
  using Item = std::pair<double, int64_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  std::set<int64_t> seen{ seed };
  queue.push({ 0.0, seed });
  std::vector<int64_t> out;
  while (!queue.empty() && int64_t(out.size()) < count)
  {
    const int64_t f = queue.top().second;
    queue.pop();
    out.push_back(f);
    for (int i = 0; i < 3; ++i)
    {
      const int64_t a = s.faces[size_t(3 * f + i)], b = s.faces[size_t(3 * f + (i + 1) % 3)];
      for (int64_t g : edgeFaces.at({ std::min(a, b), std::max(a, b) }))
        if (!seen.count(g) &&
            (!same_pair || (s.materials[size_t(2 * g)] == s.materials[size_t(2 * f)] &&
                             s.materials[size_t(2 * g + 1)] == s.materials[size_t(2 * f + 1)])))
        {
          seen.insert(g);
          queue.push({ geom::norm(geom::sub(centroid(s, g), c0)), g });
        }
    }
  }
  return out;
}

std::vector<int64_t> disk(const SurfaceMesh& s, int64_t seed, int64_t count)
{
  return disk(s, edge_faces(s), seed, count);
}

std::vector<double> volumes(const SurfaceMesh& s)
{
  return material_volumes(s, { 1, 2 });
}

// The faces [first, last) of s as a surface of their own (only the points they use).
SurfaceMesh faces_of(const SurfaceMesh& s, int64_t first, int64_t last)
{
  SurfaceMesh p;
  p.points = s.points;
  p.faces.assign(s.faces.begin() + 3 * first, s.faces.begin() + 3 * last);
  p.materials.assign(s.materials.begin() + 2 * first, s.materials.begin() + 2 * last);
  return remove_unused_points(p);
}

double patch_min_angle(const SurfaceMesh& s, int64_t first)
{
  return smallest_angle(faces_of(s, first, s.face_count()));
}

// Invariants every filled surface must meet against the closed surface it was cut from.
void expect_repaired(const SurfaceMesh& original, const SurfaceMesh& holed,
  const SurfaceMesh& filled, double volume_tolerance)
{
  const SurfaceTopology t = surface_topology(filled);
  EXPECT_EQ(t.boundary_edges, 0);
  EXPECT_EQ(t.open_material_edges, 0);
  EXPECT_EQ(t.misoriented_material_edges, 0);
  EXPECT_EQ(t.degenerate_faces, 0);
  EXPECT_EQ(t.duplicate_faces, 0);
  EXPECT_EQ(t.nonmanifold_edges, surface_topology(original).nonmanifold_edges);
  EXPECT_EQ(euler_characteristic(filled, 0, 1), 2);
  EXPECT_EQ(euler_characteristic(filled, 1, 2), 2);
  EXPECT_TRUE(find_intersections(filled).empty());
  // Input first and unchanged.
  ASSERT_GE(filled.points.size(), holed.points.size());
  EXPECT_TRUE(std::equal(holed.points.begin(), holed.points.end(), filled.points.begin()));
  ASSERT_GE(filled.faces.size(), holed.faces.size());
  EXPECT_TRUE(std::equal(holed.faces.begin(), holed.faces.end(), filled.faces.begin()));
  EXPECT_TRUE(std::equal(holed.materials.begin(), holed.materials.end(), filled.materials.begin()));
  const auto v0 = volumes(original), v1 = volumes(filled);
  for (size_t i = 0; i < v0.size(); ++i)
    EXPECT_NEAR(v1[i], v0[i], volume_tolerance * v0[i]) << "material " << i + 1;
}
} // namespace

TEST(FillHoles, SingleMissingTriangleComesBack)
{
  const SurfaceMesh& s = stair_balls();
  const int64_t f = face_near(s, 0, 1, { 7.5, 7.5, 20 });
  const SurfaceMesh holed = delete_faces(s, { f });
  FillHolesReport r;
  const SurfaceMesh filled = fill_holes(holed, {}, &r);
  EXPECT_EQ(r.boundary_edges, 3);
  EXPECT_EQ(r.loops_found, 1);
  EXPECT_EQ(r.loops_filled, 1);
  EXPECT_EQ(r.faces_added, 1);
  EXPECT_EQ(r.points_added, 0);
  ASSERT_EQ(filled.face_count(), s.face_count());
  // The only triangle of a three-edge loop, oriented like the one removed.
  const int64_t* a = s.faces.data() + 3 * f;
  const int64_t* b = filled.faces.data() + 3 * (filled.face_count() - 1);
  bool same = false;
  for (int rot = 0; rot < 3; ++rot)
    same |= a[0] == b[rot] && a[1] == b[(rot + 1) % 3] && a[2] == b[(rot + 2) % 3];
  EXPECT_TRUE(same);
  EXPECT_EQ(filled.materials[size_t(2 * s.face_count() - 2)], 0);
  EXPECT_EQ(filled.materials[size_t(2 * s.face_count() - 1)], 1);
  expect_repaired(s, holed, filled, 1e-12);
}

TEST(FillHoles, HolesInAStairStepSurfaceAreClosedWithTheRightPair)
{
  const SurfaceMesh& s = stair_balls();
  struct Case
  {
    int32_t lo, hi;
    geom::V3 at;
    int64_t faces;
    double volume_tolerance;
  };
  const std::vector<Case> cases = { { 0, 1, { 7.5, 7.5, 20 }, 5, 0.005 },
    { 0, 1, { 20, 7.5, 7.5 }, 30, 0.01 }, { 0, 1, { 3, 3, 3 }, 30, 0.01 },
    { 1, 2, { 7.5, 7.5, 20 }, 5, 0.03 }, { 1, 2, { 7.5, 20, 7.5 }, 20, 0.05 } };
  for (const Case& c : cases)
  {
    SCOPED_TRACE(
      std::to_string(c.faces) + " faces of " + std::to_string(c.lo) + "|" + std::to_string(c.hi));
    const std::vector<int64_t> cut = disk(s, face_near(s, c.lo, c.hi, c.at), c.faces);
    ASSERT_EQ(int64_t(cut.size()), c.faces);
    const SurfaceMesh holed = delete_faces(s, cut);
    FillHolesReport r;
    const SurfaceMesh filled = fill_holes(holed, {}, &r);
    ASSERT_EQ(r.loops_found, 1);
    EXPECT_EQ(r.loops_filled, 1);
    EXPECT_EQ(r.loops_too_large + r.loops_not_closed, 0);
    EXPECT_EQ(r.mixed_pair_loops, 0);
    ASSERT_EQ(r.holes.size(), 1u);
    EXPECT_EQ(r.holes[0].status, HoleStatus::Filled);
    EXPECT_EQ(r.holes[0].edges, r.boundary_edges);
    EXPECT_EQ(r.holes[0].first_face, holed.face_count());
    EXPECT_EQ(r.faces_added, filled.face_count() - holed.face_count());
    EXPECT_EQ(r.points_added, filled.point_count() - holed.point_count());
    EXPECT_EQ(r.intersecting_patches, 0);
    for (int64_t f = holed.face_count(); f < filled.face_count(); ++f)
    {
      ASSERT_EQ(filled.materials[size_t(2 * f)], c.lo);
      ASSERT_EQ(filled.materials[size_t(2 * f + 1)], c.hi);
    }
    expect_repaired(s, holed, filled, c.volume_tolerance);
  }
}

TEST(FillHoles, PatchOnASmoothSphereIsFairAndWellShaped)
{
  const SurfaceMesh& s = smooth_balls();
  ASSERT_TRUE(surface_topology(s).closed_and_oriented());
  const double c = 7.5;
  for (int64_t count : { 30, 120 })
  {
    SCOPED_TRACE(std::to_string(count) + " faces");
    const std::vector<int64_t> cut = disk(s, face_near(s, 0, 1, { c, c, 20 }), count);
    const SurfaceMesh holed = delete_faces(s, cut);
    // The removed faces, to measure how far the patch strays from them.
    std::vector<char> in(size_t(s.face_count()), 0);
    for (int64_t f : cut)
      in[size_t(f)] = 1;
    std::vector<int64_t> rest;
    for (int64_t f = 0; f < s.face_count(); ++f)
      if (!in[size_t(f)])
        rest.push_back(f);
    const SurfaceMesh removed = remove_unused_points(delete_faces(s, rest));

    FillHolesReport r;
    const SurfaceMesh filled = fill_holes(holed, {}, &r);
    ASSERT_EQ(r.loops_filled, 1);
    EXPECT_GT(r.points_added, 0) << "refined";
    EXPECT_TRUE(r.holes[0].faired);
    EXPECT_EQ(r.fairing_reverted, 0);
    expect_repaired(s, holed, filled, 0.005);
    const double angle = patch_min_angle(filled, holed.face_count());
    EXPECT_GT(angle, 10.0);
    const SurfaceMesh patch = faces_of(filled, holed.face_count(), filled.face_count());
    const double dev = one_sided_hausdorff(patch, removed);

    // Flat (refined, not faired) patch for comparison: further from the sphere.
    FillHolesParams flat;
    flat.fair_patch = false;
    const SurfaceMesh unfaired = fill_holes(holed, flat);
    const double devFlat =
      one_sided_hausdorff(faces_of(unfaired, holed.face_count(), unfaired.face_count()), removed);
    FillHolesParams umb;
    umb.fairing = PatchFairing::Umbrella;
    const SurfaceMesh umbrella = fill_holes(holed, umb);
    expect_repaired(s, holed, umbrella, 0.02);
    const double devUmb =
      one_sided_hausdorff(faces_of(umbrella, holed.face_count(), umbrella.face_count()), removed);
    std::printf("smooth sphere, %lld-face hole (%lld edges): %lld faces and %lld points added; "
                "min angle %.1f deg; distance to the removed faces: thin plate %.3f, umbrella "
                "%.3f, unfaired %.3f\n",
      (long long)count, (long long)r.holes[0].edges, (long long)r.faces_added,
      (long long)r.points_added, angle, dev, devUmb, devFlat);
    EXPECT_LT(dev, count <= 30 ? 0.08 : 0.3);
    EXPECT_LT(dev, 0.35 * devFlat) << "fairing brings the patch back towards the sphere";
    EXPECT_GT(patch_min_angle(umbrella, holed.face_count()), 10.0);
  }
}

TEST(FillHoles, SeveralHolesAtOnceEachWithItsPair)
{
  const SurfaceMesh& s = smooth_balls();
  std::vector<int64_t> cut;
  const std::vector<std::pair<geom::V3, int32_t>> seeds = { { { 7.5, 7.5, 20 }, 1 },
    { { 7.5, 7.5, -5 }, 1 }, { { 20, 7.5, 7.5 }, 1 }, { { 7.5, 20, 7.5 }, 2 } };
  for (const auto& sd : seeds)
  {
    const auto d = disk(s, face_near(s, sd.second - 1, sd.second, sd.first), 12);
    cut.insert(cut.end(), d.begin(), d.end());
  }
  const SurfaceMesh holed = delete_faces(s, cut);
  FillHolesReport r;
  const SurfaceMesh filled = fill_holes(holed, {}, &r);
  EXPECT_EQ(r.loops_found, 4);
  EXPECT_EQ(r.loops_filled, 4);
  int inner = 0;
  for (const HoleInfo& h : r.holes)
  {
    ASSERT_EQ(h.status, HoleStatus::Filled);
    inner += h.materials[0] == 1 && h.materials[1] == 2;
    for (int64_t f = h.first_face; f < h.first_face + h.faces_added; ++f)
    {
      EXPECT_EQ(filled.materials[size_t(2 * f)], h.materials[0]);
      EXPECT_EQ(filled.materials[size_t(2 * f + 1)], h.materials[1]);
    }
  }
  EXPECT_EQ(inner, 1);
  expect_repaired(s, holed, filled, 0.01);
}

TEST(FillHoles, HolesTouchingAtAVertexAreSeparateLoops)
{
  // Two faces of one sheet sharing a single vertex: the vertex has two incoming and two
  // outgoing boundary edges, paired across each hole.
  const SurfaceMesh& s = stair_balls();
  const int64_t f0 = face_near(s, 0, 1, { 7.5, 7.5, 20 });
  const int64_t v = s.faces[size_t(3 * f0)];
  std::vector<int64_t> star;
  for (int64_t f = 0; f < s.face_count(); ++f)
    for (int i = 0; i < 3; ++i)
      if (s.faces[size_t(3 * f + i)] == v)
        star.push_back(f);
  // A face of the star sharing no edge with f0.
  int64_t f1 = -1;
  for (int64_t g : star)
  {
    int shared = 0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        shared += s.faces[size_t(3 * g + i)] == s.faces[size_t(3 * f0 + j)];
    if (shared == 1)
    {
      f1 = g;
      break;
    }
  }
  ASSERT_GE(f1, 0);
  const SurfaceMesh holed = delete_faces(s, { f0, f1 });
  FillHolesReport r;
  const SurfaceMesh filled = fill_holes(holed, {}, &r);
  EXPECT_EQ(r.loops_found, 2);
  EXPECT_EQ(r.loops_filled, 2);
  EXPECT_EQ(r.faces_added, 2);
  for (const HoleInfo& h : r.holes)
    EXPECT_EQ(h.edges, 3);
  expect_repaired(s, holed, filled, 1e-12);
}

TEST(FillHoles, HoleNextToAJunctionCurveIsClosed)
{
  // Faces of one sheet removed along a junction curve: the junction edges lose one of their
  // three faces and are hole edges too (two materials open there), so the loop closes.
  const SurfaceMesh s = stair_step_surface(three_at_corner(), {});
  const SurfaceTopology t0 = surface_topology(s);
  ASSERT_GT(t0.junction_edges, 0);
  // Top face z = 4.5: material 1 for x < 2.5, material 2 beyond (y < 2.5); junction x = 2.5.
  const int64_t seed = face_near(s, 0, 1, { 2.3, 1.5, 4.5 });
  const std::vector<int64_t> cut = disk(s, seed, 3);
  const SurfaceMesh holed = delete_faces(s, cut);
  ASSERT_GT(surface_topology(holed).open_material_edges, 0);
  FillHolesReport r;
  const SurfaceMesh filled = fill_holes(holed, {}, &r);
  EXPECT_EQ(r.loops_found, 1);
  EXPECT_EQ(r.loops_filled, 1);
  EXPECT_EQ(r.ambiguous_edges, 0);
  EXPECT_FALSE(r.holes[0].mixed_pairs);
  EXPECT_EQ(r.holes[0].materials[0], 0);
  EXPECT_EQ(r.holes[0].materials[1], 1);
  const SurfaceTopology t = surface_topology(filled);
  EXPECT_TRUE(t.closed_and_oriented());
  EXPECT_EQ(t.nonmanifold_edges, t0.nonmanifold_edges);
  EXPECT_EQ(t.junction_edges, t0.junction_edges);
  EXPECT_EQ(euler_characteristic(filled, 0, 1), euler_characteristic(s, 0, 1));
  EXPECT_TRUE(find_intersections(filled).empty());
  const std::vector<int32_t> labels = { 1, 2, 3 };
  const auto v0 = material_volumes(s, labels), v1 = material_volumes(filled, labels);
  for (size_t i = 0; i < labels.size(); ++i)
    EXPECT_NEAR(v1[i], v0[i], 0.01 * v0[i]);
}

TEST(FillHoles, HoleAcrossAJunctionGetsTheMajorityPair)
{
  // Every face near a point of the 1|2 junction curve on the top of the block removed: faces
  // of 0|1, 0|2 and 1|2. Material 0's hole is bounded by a 0|1 arc and a 0|2 arc: one loop
  // whose edges carry two pairs; it gets the pair of most of its edges. (The missing junction
  // cannot be rebuilt with one pair: the arc left over is reported as an open chain.)
  const SurfaceMesh s = stair_step_surface(three_at_corner(), {});
  const geom::V3 at{ 2.5, 1.5, 4.5 };
  std::vector<int64_t> cut;
  for (int64_t f = 0; f < s.face_count(); ++f)
    if (geom::norm(geom::sub(centroid(s, f), at)) < 0.9)
      cut.push_back(f);
  const SurfaceMesh holed = delete_faces(s, cut);
  std::set<std::pair<int32_t, int32_t>> cutPairs;
  for (int64_t f : cut)
    cutPairs.insert({ s.materials[size_t(2 * f)], s.materials[size_t(2 * f + 1)] });
  ASSERT_EQ(cutPairs.size(), 3u);
  FillHolesReport r;
  const SurfaceMesh filled = fill_holes(holed, {}, &r);
  std::printf("cut %zu faces; boundary %lld ambiguous %lld\n", cut.size(),
    (long long)r.boundary_edges, (long long)r.ambiguous_edges);
  for (const HoleInfo& h : r.holes)
    std::printf("  status %d edges %lld pair %d|%d mixed %d pair_edges %lld\n", int(h.status),
      (long long)h.edges, h.materials[0], h.materials[1], int(h.mixed_pairs),
      (long long)h.pair_edges);
  ASSERT_GE(r.mixed_pair_loops, 1);
  for (const HoleInfo& h : r.holes)
  {
    if (h.status != HoleStatus::Filled || !h.mixed_pairs)
      continue;
    EXPECT_GE(2 * h.pair_edges, h.edges) << "the pair of at least half of the loop's edges";
    EXPECT_LT(h.pair_edges, h.edges);
    EXPECT_TRUE(cutPairs.count({ h.materials[0], h.materials[1] }));
    for (int64_t f = h.first_face; f < h.first_face + h.faces_added; ++f)
    {
      EXPECT_EQ(filled.materials[size_t(2 * f)], h.materials[0]);
      EXPECT_EQ(filled.materials[size_t(2 * f + 1)], h.materials[1]);
    }
  }
  EXPECT_EQ(r.loops_found, r.loops_filled + r.loops_not_closed);
  EXPECT_TRUE(find_intersections(filled).empty());
  EXPECT_LT(
    surface_topology(filled).open_material_edges, surface_topology(holed).open_material_edges);
}

TEST(FillHoles, FacesAroundTheLoopWithDifferentPairsGiveTheMajority)
{
  // Not a partition: one face of a single-face hole's neighbours relabelled 0|2 (which opens
  // materials 1 and 2 along its other edges). The hole's own three edges: two 0|1, one 0|2.
  SurfaceMesh s = stair_balls();
  const int64_t f = face_near(s, 0, 1, { 7.5, 7.5, 20 });
  const int64_t a = s.faces[size_t(3 * f)], b = s.faces[size_t(3 * f + 1)];
  int64_t g = -1;
  for (int64_t h = 0; h < s.face_count() && g < 0; ++h)
    for (int i = 0; i < 3; ++i)
      if (h != f && s.faces[size_t(3 * h + i)] == b && s.faces[size_t(3 * h + (i + 1) % 3)] == a)
        g = h;
  ASSERT_GE(g, 0);
  s.materials[size_t(2 * g + 1)] = 2;
  const SurfaceMesh holed = delete_faces(s, { f });
  FillHolesReport r;
  const SurfaceMesh filled = fill_holes(holed, {}, &r);
  // The loop through the missing face's three edges.
  const HoleInfo* loop = nullptr;
  for (const HoleInfo& h : r.holes)
    if (h.status == HoleStatus::Filled && h.edges == 3 && h.mixed_pairs)
      loop = &h;
  ASSERT_NE(loop, nullptr);
  EXPECT_EQ(loop->pair_edges, 2);
  EXPECT_EQ(loop->materials[0], 0);
  EXPECT_EQ(loop->materials[1], loop->pair_edges == 2 ? 1 : 2);
}

TEST(FillHoles, RandomCutsInAMultiMaterialSurfaceKeepItsInvariants)
{
  // A random 3-label volume: junction curves and diagonal contacts everywhere. Holes of 1-40
  // faces, cut within one sheet (must close) or across sheets (may not: junctions missing).
  const SurfaceMesh s = stair_step_surface(random_volume(10, 3, 1), {});
  const SurfaceTopology t0 = surface_topology(s);
  ASSERT_TRUE(t0.closed_and_oriented());
  ASSERT_GT(t0.nonmanifold_edges, 100);
  const EdgeFaces adjacency = edge_faces(s);
  uint32_t x = 78;
  int64_t filled = 0;
  for (int trial = 0; trial < 40; ++trial)
  {
    SCOPED_TRACE("trial " + std::to_string(trial));
    x = x * 1664525u + 1013904223u;
    const int64_t seed = int64_t((x >> 8) % uint32_t(s.face_count()));
    x = x * 1664525u + 1013904223u;
    const int64_t count = 1 + int64_t((x >> 8) % 40u);
    const bool samePair = trial % 2 == 0;
    const SurfaceMesh holed = delete_faces(s, disk(s, adjacency, seed, count, samePair));
    const SurfaceTopology th = surface_topology(holed);
    FillHolesReport r;
    const SurfaceMesh out = fill_holes(holed, {}, &r);
    const SurfaceTopology t = surface_topology(out);
    EXPECT_EQ(
      r.loops_found, r.loops_filled + r.loops_too_large + r.loops_not_closed + r.loops_rejected);
    EXPECT_EQ(t.duplicate_faces, 0);
    EXPECT_EQ(t.degenerate_faces, 0);
    EXPECT_LE(t.nonmanifold_edges, t0.nonmanifold_edges);
    EXPECT_LE(t.open_material_edges, th.open_material_edges);
    EXPECT_EQ(t.misoriented_material_edges, 0);
    // The input is intersection free: only the patches can intersect anything.
    std::vector<int64_t> patch;
    for (int64_t f = holed.face_count(); f < out.face_count(); ++f)
      patch.push_back(f);
    EXPECT_EQ(patch.empty() || find_intersections(out, patch).empty(), r.intersecting_patches == 0);
    if (samePair)
    {
      EXPECT_EQ(r.loops_filled, r.loops_found);
      // Closed again; diagonal contacts of the sheet inside the cut may be gone (a deleted edge
      // of four faces that kept two is an ordinary edge and the patch does not rebuild it).
      EXPECT_TRUE(t.closed_and_oriented());
    }
    filled += r.loops_filled;
  }
  EXPECT_GT(filled, 30);
}

TEST(FillHoles, TooLargeHoleIsSkippedAndReported)
{
  const SurfaceMesh& s = stair_balls();
  const SurfaceMesh holed = delete_faces(s, disk(s, face_near(s, 0, 1, { 7.5, 7.5, 20 }), 20));
  FillHolesReport r0;
  fill_holes(holed, {}, &r0);
  ASSERT_EQ(r0.loops_filled, 1);
  FillHolesParams p;
  p.max_hole_edges = r0.holes[0].edges - 1;
  FillHolesReport r;
  const SurfaceMesh out = fill_holes(holed, p, &r);
  EXPECT_EQ(r.loops_found, 1);
  EXPECT_EQ(r.loops_filled, 0);
  EXPECT_EQ(r.loops_too_large, 1);
  EXPECT_EQ(r.holes[0].status, HoleStatus::TooLarge);
  EXPECT_EQ(r.holes[0].edges, r0.holes[0].edges);
  EXPECT_EQ(out.faces, holed.faces);
  EXPECT_EQ(out.points, holed.points);
  p.max_hole_edges = r0.holes[0].edges;
  FillHolesReport r2;
  fill_holes(holed, p, &r2);
  EXPECT_EQ(r2.loops_filled, 1) << "the limit is inclusive";
}

TEST(FillHoles, ChainThatDoesNotCloseIsReportedNotFilled)
{
  // Remove a face and reverse one of its neighbours: the boundary edge of that neighbour now
  // runs the wrong way, so the boundary edges form two open chains.
  SurfaceMesh s = stair_balls();
  const int64_t f = face_near(s, 0, 1, { 7.5, 7.5, 20 });
  const int64_t a = s.faces[size_t(3 * f)], b = s.faces[size_t(3 * f + 1)];
  for (int64_t h = 0; h < s.face_count(); ++h)
    for (int i = 0; i < 3; ++i)
      if (h != f && s.faces[size_t(3 * h + i)] == b && s.faces[size_t(3 * h + (i + 1) % 3)] == a)
        std::swap(s.faces[size_t(3 * h + 1)], s.faces[size_t(3 * h + 2)]);
  const SurfaceMesh holed = delete_faces(s, { f });
  FillHolesReport r;
  const SurfaceMesh out = fill_holes(holed, {}, &r);
  EXPECT_EQ(r.boundary_edges, 3);
  EXPECT_EQ(r.loops_filled, 0);
  EXPECT_GE(r.loops_not_closed, 1);
  EXPECT_EQ(r.loops_found, r.loops_not_closed);
  int64_t edges = 0;
  for (const HoleInfo& h : r.holes)
  {
    EXPECT_EQ(h.status, HoleStatus::NotClosed);
    edges += h.edges;
  }
  EXPECT_EQ(edges, 3);
  EXPECT_EQ(out.faces, holed.faces);
}

TEST(FillHoles, WithoutRefinementTheTriangulationIsMinimal)
{
  const SurfaceMesh& s = smooth_balls();
  const SurfaceMesh holed = delete_faces(s, disk(s, face_near(s, 0, 1, { 7.5, 7.5, 20 }), 40));
  FillHolesParams p;
  p.refine = false;
  FillHolesReport r;
  const SurfaceMesh filled = fill_holes(holed, p, &r);
  ASSERT_EQ(r.loops_filled, 1);
  EXPECT_EQ(r.points_added, 0);
  EXPECT_EQ(r.faces_added, r.holes[0].edges - 2) << "a triangulated polygon";
  EXPECT_FALSE(r.holes[0].faired) << "nothing to fair";
  expect_repaired(s, holed, filled, 0.01);
}

TEST(FillHoles, LargeHoleIsFilledQuickly)
{
  const SurfaceMesh& s = smooth_balls();
  const SurfaceMesh holed = delete_faces(s, disk(s, face_near(s, 0, 1, { 7.5, 7.5, 20 }), 300));
  const auto t0 = std::chrono::steady_clock::now();
  FillHolesReport r;
  const SurfaceMesh filled = fill_holes(holed, {}, &r);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.loops_filled, 1);
  std::printf("300-face hole, %lld edges: %lld faces, %lld points added in %.3f s\n",
    (long long)r.holes[0].edges, (long long)r.faces_added, (long long)r.points_added, secs);
  EXPECT_GT(r.holes[0].edges, 30);
  expect_repaired(s, holed, filled, 0.03);
  EXPECT_GT(patch_min_angle(filled, holed.face_count()), 10.0);
  EXPECT_LT(secs, 2.0);
}

TEST(FillHoles, IsDeterministic)
{
  const SurfaceMesh& s = smooth_balls();
  const SurfaceMesh holed = delete_faces(s, disk(s, face_near(s, 0, 1, { 20, 7.5, 7.5 }), 50));
  const SurfaceMesh a = fill_holes(holed), b = fill_holes(holed);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.points, b.points);
}

TEST(FillHoles, EmptyClosedAndInvalidInput)
{
  FillHolesReport r;
  const SurfaceMesh empty = fill_holes(SurfaceMesh{}, {}, &r);
  EXPECT_EQ(empty.face_count(), 0);
  EXPECT_EQ(r.loops_found, 0);
  const SurfaceMesh& s = stair_balls();
  const SurfaceMesh same = fill_holes(s, {}, &r);
  EXPECT_EQ(same.faces, s.faces);
  EXPECT_EQ(same.points, s.points);
  EXPECT_EQ(r.boundary_edges, 0);
  EXPECT_EQ(r.loops_found, 0);

  StairStepParams qp;
  qp.triangles = false;
  EXPECT_THROW(fill_holes(stair_step_surface(single_voxel(), qp)), InvalidInputError);
  SurfaceMesh bad = stair_step_surface(single_voxel(), {});
  bad.faces[0] = bad.point_count();
  EXPECT_THROW(fill_holes(bad), InvalidInputError);
  SurfaceMesh noMaterials = stair_step_surface(single_voxel(), {});
  noMaterials.materials.clear();
  EXPECT_THROW(fill_holes(noMaterials), InvalidInputError);
  FillHolesParams p;
  p.density = 0;
  EXPECT_THROW(fill_holes(s, p), InvalidInputError);
  p = {};
  p.max_hole_edges = -1;
  EXPECT_THROW(fill_holes(s, p), InvalidInputError);

  const SurfaceMesh holed = delete_faces(s, { 0 });
  EXPECT_THROW(fill_holes(holed, {}, nullptr, [](double) { return false; }), CancelledError);
  double last = -1;
  fill_holes(holed, {}, nullptr,
    [&](double f)
    {
      EXPECT_GE(f, last);
      last = f;
      return true;
    });
  EXPECT_EQ(last, 1.0);
}

TEST(FillHoles, OpenSheetBorderIsFilledWithoutReusingItsEdges)
{
  // A square of two triangles: its border is a four-edge loop. The diagonal 0-2 exists, so the
  // patch takes the other one: a closed (flat) pillow without duplicate edges or faces.
  SurfaceMesh q;
  q.points = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0 };
  q.faces = { 0, 1, 2, 0, 2, 3 };
  q.materials = { 0, 1, 0, 1 };
  FillHolesReport r;
  const SurfaceMesh c = fill_holes(q, {}, &r);
  ASSERT_EQ(r.loops_filled, 1);
  ASSERT_EQ(c.face_count(), 4);
  const SurfaceTopology t = surface_topology(c);
  EXPECT_TRUE(t.closed_and_oriented());
  EXPECT_EQ(t.nonmanifold_edges, 0);
  EXPECT_EQ(t.duplicate_faces, 0);
  for (int64_t f = 2; f < 4; ++f)
  {
    const std::set<int64_t> v(c.faces.begin() + 3 * f, c.faces.begin() + 3 * f + 3);
    EXPECT_FALSE(v.count(0) && v.count(2)) << "edge 0-2 reused";
  }

  // A lone triangle: the only fill is the same triangle reversed, a duplicate face: rejected.
  SurfaceMesh t1;
  t1.points = { 0, 0, 0, 1, 0, 0, 0, 1, 0 };
  t1.faces = { 0, 1, 2 };
  t1.materials = { 0, 1 };
  FillHolesReport r1;
  const SurfaceMesh c1 = fill_holes(t1, {}, &r1);
  EXPECT_EQ(r1.loops_found, 1);
  EXPECT_EQ(r1.loops_rejected, 1);
  EXPECT_EQ(r1.holes[0].status, HoleStatus::Rejected);
  EXPECT_EQ(c1.faces, t1.faces);
}

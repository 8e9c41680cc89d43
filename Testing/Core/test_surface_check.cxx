#include <gtest/gtest.h>

#include "errors.h"
#include "fair.h"
#include "phantom.h"
#include "stair_step_surface.h"
#include "surface_check.h"
#include "surface_features.h"
#include "test_helpers.h"
#include "triangle_geometry.h"

using namespace biomesh;
using namespace biomesh::test;

TEST(TriangleIntersection, CasesTable)
{
  using geom::V3;
  struct Case
  {
    const char* name;
    V3 a[3], b[3];
    int shared;
    bool expect;
  };
  const Case cases[] = {
    { "crossing", { { 0, 0, 0 }, { 2, 0, 0 }, { 0, 2, 0 } },
      { { 0.5, 0.5, -1 }, { 0.5, 0.5, 1 }, { 1.5, 1.5, 1 } }, 0, true },
    { "apart", { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 } }, { { 0, 0, 1 }, { 1, 0, 1 }, { 0, 1, 1 } },
      0, false },
    { "coplanar overlap", { { 0, 0, 0 }, { 2, 0, 0 }, { 0, 2, 0 } },
      { { 0.5, 0.5, 0 }, { 3, 0.5, 0 }, { 0.5, 3, 0 } }, 0, true },
    { "coplanar apart", { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 } },
      { { 2, 2, 0 }, { 3, 2, 0 }, { 2, 3, 0 } }, 0, false },
    { "touching vertex on face", { { 0, 0, 0 }, { 2, 0, 0 }, { 0, 2, 0 } },
      { { 0.5, 0.5, 0 }, { 0.5, 0.5, 1 }, { 1, 0.5, 1 } }, 0, true },
    { "shared edge, folded flat", { { 0, 0, 0 }, { 1, 0, 0 }, { 0.5, 1, 0 } },
      { { 0, 0, 0 }, { 1, 0, 0 }, { 0.5, 0.5, 0 } }, 2, true },
    { "shared edge, proper", { { 0, 0, 0 }, { 1, 0, 0 }, { 0.5, 1, 0 } },
      { { 0, 0, 0 }, { 1, 0, 0 }, { 0.5, -1, 0 } }, 2, false },
    { "shared edge, bent", { { 0, 0, 0 }, { 1, 0, 0 }, { 0.5, 1, 0 } },
      { { 0, 0, 0 }, { 1, 0, 0 }, { 0.5, 0.5, 0.5 } }, 2, false },
    { "shared vertex, apart", { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 } },
      { { 0, 0, 0 }, { -1, 0, 0 }, { 0, -1, 0 } }, 1, false },
    { "shared vertex, piercing", { { 0, 0, 0 }, { 2, 0, 0 }, { 0, 2, 0 } },
      { { 0, 0, 0 }, { 1, 0.5, -1 }, { 1, 0.5, 1 } }, 1, true },
    { "shared vertex, coplanar overlap", { { 0, 0, 0 }, { 2, 0, 0 }, { 0, 2, 0 } },
      { { 0, 0, 0 }, { 2, 1, 0 }, { 1, 2, 0 } }, 1, true },
  };
  for (const auto& c : cases)
  {
    EXPECT_EQ(geom::triangles_intersect(c.a, c.b, c.shared), c.expect) << c.name;
    EXPECT_EQ(geom::triangles_intersect(c.b, c.a, c.shared), c.expect) << c.name << " (swapped)";
  }
}

TEST(SurfaceCheck, CleanSurfacesPass)
{
  for (const LabelVolume& v :
    { single_voxel(), block2(), three_at_corner(), diagonal_edge_contact() })
  {
    const SurfaceCheckReport r = check_surface(stair_step_surface(v, {}));
    EXPECT_TRUE(r.tetgen_ready());
    EXPECT_TRUE(r.intersecting_pairs.empty());
  }
  const SurfaceCheckReport d = check_surface(stair_step_surface(diagonal_edge_contact(), {}));
  EXPECT_EQ(d.diagonal_edges.size(), 1u);
  const SurfaceCheckReport t = check_surface(stair_step_surface(three_at_corner(), {}));
  EXPECT_GT(t.junction_edges, 0);
}

TEST(SurfaceCheck, FindsEveryKindOfProblem)
{
  const SurfaceMesh base = stair_step_surface(block2(), {});
  // A hole.
  SurfaceMesh hole = base;
  hole.faces.resize(hole.faces.size() - 6);
  hole.materials.resize(hole.materials.size() - 4);
  const SurfaceCheckReport h = check_surface(hole);
  EXPECT_FALSE(h.tetgen_ready());
  EXPECT_EQ(h.boundary_loops, 1);
  EXPECT_EQ(h.open_edges.size(), 4u);
  // A duplicate and a degenerate face.
  SurfaceMesh dup = base;
  dup.faces.insert(dup.faces.end(), base.faces.begin(), base.faces.begin() + 3);
  dup.materials.insert(dup.materials.end(), { 0, 1 });
  dup.faces.insert(dup.faces.end(), { 0, 0, 1 });
  dup.materials.insert(dup.materials.end(), { 0, 1 });
  const SurfaceCheckReport d = check_surface(dup);
  EXPECT_EQ(d.duplicate_faces.size(), 1u);
  EXPECT_EQ(d.degenerate_faces.size(), 1u);
  // Two overlapping cubes intersect.
  SurfaceMesh two = base;
  const int64_t np = base.point_count();
  for (int64_t i = 0; i < np; ++i)
    for (int c = 0; c < 3; ++c)
      two.points.push_back(base.points[size_t(3 * i + c)] + (c == 0 ? 0.5 : 0.3));
  for (int64_t id : base.faces)
    two.faces.push_back(id + np);
  for (size_t i = 0; i < base.materials.size(); i += 2)
    two.materials.insert(two.materials.end(), { 0, 2 });
  const SurfaceCheckReport x = check_surface(two);
  EXPECT_FALSE(x.intersecting_pairs.empty());
  for (const auto& pr : x.intersecting_pairs)
    EXPECT_TRUE((pr.first < base.face_count()) != (pr.second < base.face_count()))
      << "one from each cube";
  EXPECT_EQ(find_intersections(two), x.intersecting_pairs);
  EXPECT_THROW(check_surface(stair_step_surface(block2(), StairStepParams{ 0, {}, 1, false })),
    InvalidInputError);
}

TEST(SurfaceCheck, MillionTrianglesInSeconds)
{
  // The torso at 300^3: about a million triangles.
  PhantomParams p;
  p.dims = { 300, 300, 300 };
  const SurfaceMesh s = stair_step_surface(make_phantom(p), {});
  ASSERT_GT(s.face_count(), 1000000);
  const SurfaceCheckReport r = check_surface(s);
  EXPECT_TRUE(r.tetgen_ready());
}

#include <gtest/gtest.h>

#include "errors.h"
#include "stair_step_surface.h"
#include "surface_topology.h"
#include "test_helpers.h"

using namespace biomesh;
using namespace biomesh::test;

TEST(SurfaceTopology, DetectsHolesAndFlippedFaces)
{
  SurfaceMesh s = stair_step_surface(block2(), {});
  ASSERT_TRUE(surface_topology(s).closed_and_oriented());
  SurfaceMesh open = s;
  open.faces.resize(open.faces.size() - 3);
  open.materials.resize(open.materials.size() - 2);
  const SurfaceTopology t = surface_topology(open);
  EXPECT_EQ(t.boundary_edges, 3);
  EXPECT_EQ(t.open_material_edges, 6) << "3 edges x 2 materials";
  EXPECT_GE(t.first_bad_edge[0], 0);

  SurfaceMesh flipped = s;
  std::swap(flipped.faces[1], flipped.faces[2]);
  const SurfaceTopology f = surface_topology(flipped);
  EXPECT_EQ(f.open_material_edges, 0);
  EXPECT_GT(f.misoriented_material_edges, 0);
}

TEST(SurfaceTopology, CountsDuplicatesDegeneratesAndBadPairs)
{
  SurfaceMesh s = stair_step_surface(single_voxel(), {});
  s.faces.insert(s.faces.end(), { s.faces[0], s.faces[2], s.faces[1] });
  s.materials.insert(s.materials.end(), { 0, 1 });
  s.faces.insert(s.faces.end(), { 0, 0, 1 });
  s.materials.insert(s.materials.end(), { 2, 1 });
  const SurfaceTopology t = surface_topology(s);
  EXPECT_EQ(t.duplicate_faces, 1);
  EXPECT_EQ(t.degenerate_faces, 1);
}

TEST(SurfaceTopology, EulerCharacteristicPerSheet)
{
  const SurfaceMesh s = stair_step_surface(nested_balls(12, 5, 2), {});
  EXPECT_EQ(euler_characteristic(s, 0, 1), 2);
  EXPECT_EQ(euler_characteristic(s, 1, 2), 2);
  EXPECT_EQ(euler_characteristic(s, 0, 2), 0) << "no such sheet";
}

TEST(SurfaceTopology, TriangulateKeepsOrientationAndVolumes)
{
  StairStepParams p;
  p.triangles = false;
  const SurfaceMesh q = stair_step_surface(three_at_corner(), p);
  const SurfaceMesh t = triangulate(q);
  EXPECT_EQ(t.face_count(), 2 * q.face_count());
  EXPECT_TRUE(surface_topology(t).closed_and_oriented());
  const std::vector<int32_t> labels = { 1, 2, 3 };
  const auto vt = material_volumes(t, labels), vq = material_volumes(q, labels);
  for (size_t i = 0; i < labels.size(); ++i)
    EXPECT_NEAR(vt[i], vq[i], 1e-12 * vq[i]);
}

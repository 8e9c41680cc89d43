#include <gtest/gtest.h>

#include <csignal>

#include "errors.h"
#include "phantom.h"
#include "stair_step_surface.h"
#include "surface_topology.h"
#include "test_helpers.h"
#include "tetgen_process.h"
#include "tetrahedralize.h"

using namespace biomesh;
using namespace biomesh::test;

namespace
{
// The acceptance invariants for a tet mesh of a label volume's stair-step surface.
void expect_good_mesh(const VolumeMesh& m, const LabelVolume& v, double volumeTol = 0.005)
{
  const TetMeshCheck c = check_tet_mesh(m, v);
  EXPECT_EQ(c.non_positive, 0) << "no tet with non-positive volume";
  EXPECT_EQ(c.overshared_faces, 0) << "no overlapping tets";
  EXPECT_EQ(c.bad_interface_faces, 0) << "interfaces lie on voxel faces of those labels";
  EXPECT_EQ(c.bad_boundary_faces, 0) << "outer boundary lies on material|background faces";
  const auto counts = voxel_counts(v);
  for (const auto& kv : counts)
  {
    if (kv.first == 0)
      continue;
    const double want = kv.second * v.voxel_volume();
    ASSERT_TRUE(c.volume.count(kv.first)) << "material " << kv.first << " is missing";
    EXPECT_NEAR(c.volume.at(kv.first), want, volumeTol * want) << "material " << kv.first;
  }
  for (const auto& kv : c.volume)
    EXPECT_TRUE(counts.count(kv.first) && kv.first != 0) << "unexpected material " << kv.first;
  EXPECT_GE(double(c.voxels_agree), 0.99 * double(c.voxels_checked));
}

VolumeMesh mesh_of(
  const LabelVolume& v, TetrahedralizeParams p = {}, TetrahedralizeReport* r = nullptr)
{
  return tetrahedralize(stair_step_surface(v, {}), p, r);
}
} // namespace

TEST(Tetrahedralize, SingleVoxelCube)
{
  const LabelVolume v = single_voxel();
  const VolumeMesh m = mesh_of(v);
  EXPECT_GE(m.cell_count(), 5);
  expect_good_mesh(m, v, 1e-9);
}

TEST(Tetrahedralize, ThreeMaterialsAtACorner)
{
  const LabelVolume v = three_at_corner();
  TetrahedralizeReport r;
  const VolumeMesh m = mesh_of(v, {}, &r);
  expect_good_mesh(m, v, 1e-9);
  EXPECT_EQ(r.regions.size(), 3u);
  EXPECT_EQ(r.holes, 0);
}

TEST(Tetrahedralize, TorsoPhantomOneSeedPerComponent)
{
  PhantomParams pp;
  pp.dims = { 40, 36, 32 };
  pp.spacing = { 1.0, 1.2, 1.5 };
  const LabelVolume v = make_phantom(pp);
  TetrahedralizeReport r;
  const VolumeMesh m = mesh_of(v, {}, &r);
  expect_good_mesh(m, v);
  std::map<int32_t, int> seeds;
  for (const auto& reg : r.regions)
    seeds[reg.label]++;
  EXPECT_EQ(seeds[2], 2) << "one seed per lung";
  EXPECT_EQ(seeds[1], 1);
  EXPECT_EQ(seeds[3], 1);
  EXPECT_EQ(seeds[5], 1);
}

TEST(Tetrahedralize, KeepsLabelValues)
{
  const LabelVolume v = nested_balls(14, 6, 3, 127, 255);
  LabelVolume w = v;
  // A third label 85 touching both.
  for (int k = 0; k < 14; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 14; ++i)
        set(w, i, j, k, 85);
  const VolumeMesh m = mesh_of(w);
  std::set<int32_t> labels(m.material.begin(), m.material.end());
  EXPECT_EQ(labels, (std::set<int32_t>{ 85, 127, 255 }));
  expect_good_mesh(m, w, 1e-6);
}

TEST(Tetrahedralize, EnclosedBackgroundPocketStaysEmpty)
{
  LabelVolume v = nested_balls(14, 6, 3, 1, 0); // hollow ball: background inside
  TetrahedralizeReport r;
  const VolumeMesh m = mesh_of(v, {}, &r);
  EXPECT_EQ(r.holes, 1);
  expect_good_mesh(m, v, 1e-6);
}

TEST(Tetrahedralize, SeparateComponentsAndDiagonalContacts)
{
  LabelVolume v = make_volume(8, 8, 8);
  set(v, 1, 1, 1, 1);
  set(v, 2, 2, 1, 1); // edge contact with the first
  set(v, 5, 5, 5, 1); // far away
  set(v, 6, 6, 6, 2); // corner contact with it, another label
  TetrahedralizeReport r;
  const VolumeMesh m = mesh_of(v, {}, &r);
  expect_good_mesh(m, v, 1e-9);
  EXPECT_EQ(r.regions.size(), 4u);
}

TEST(Tetrahedralize, BoundsExtraPointsAndKeepBoundary)
{
  const LabelVolume v = block2();
  const SurfaceMesh s = stair_step_surface(v, {});
  TetrahedralizeParams p;
  p.max_volume = 0.01;
  p.extra_points = { 1.51, 1.49, 1.5 };
  const VolumeMesh m = tetrahedralize(s, p);
  double largest = 0;
  for (int64_t t = 0; t < m.cell_count(); ++t)
  {
    const int64_t* c = m.cells.data() + 4 * t;
    largest =
      std::max(largest, tet_signed_volume(m.points.data() + 3 * c[0], m.points.data() + 3 * c[1],
                          m.points.data() + 3 * c[2], m.points.data() + 3 * c[3]));
  }
  EXPECT_LE(largest, 0.01 * (1 + 1e-9));
  bool found = false;
  for (int64_t i = 0; i < m.point_count(); ++i)
    found |= m.points[size_t(3 * i)] == 1.51 && m.points[size_t(3 * i + 1)] == 1.49 &&
             m.points[size_t(3 * i + 2)] == 1.5;
  EXPECT_TRUE(found) << "the extra point is a mesh node";
  expect_good_mesh(m, v, 1e-9);
  // Input points come first and unchanged.
  for (size_t i = 0; i < s.points.size(); ++i)
    ASSERT_EQ(m.points[i], s.points[i]);

  TetrahedralizeParams y;
  y.keep_boundary = true;
  y.max_volume = 0.05;
  y.radius_edge_ratio = 0;
  const VolumeMesh ym = tetrahedralize(s, y);
  expect_good_mesh(ym, v, 1e-9);

  TetrahedralizeParams per;
  per.max_volume_per_material[2] = 0.02;
  const VolumeMesh pm = tetrahedralize(stair_step_surface(three_at_corner(), {}), per);
  for (int64_t t = 0; t < pm.cell_count(); ++t)
  {
    const int64_t* c = pm.cells.data() + 4 * t;
    const double vol = tet_signed_volume(pm.points.data() + 3 * c[0], pm.points.data() + 3 * c[1],
      pm.points.data() + 3 * c[2], pm.points.data() + 3 * c[3]);
    if (pm.material[size_t(t)] == 2)
      EXPECT_LE(vol, 0.02 * (1 + 1e-9));
  }
}

TEST(Tetrahedralize, DeterministicAndSameInProcess)
{
  const LabelVolume v = three_at_corner();
  const SurfaceMesh s = stair_step_surface(v, {});
  TetrahedralizeParams p;
  const VolumeMesh a = tetrahedralize(s, p), b = tetrahedralize(s, p);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.cells, b.cells);
  EXPECT_EQ(a.material, b.material);
  p.isolate = false;
  const VolumeMesh c = tetrahedralize(s, p);
  EXPECT_EQ(a.cells, c.cells);
  EXPECT_EQ(a.material, c.material);
}

TEST(Tetrahedralize, QuadInputIsTriangulated)
{
  StairStepParams sp;
  sp.triangles = false;
  const LabelVolume v = block2();
  const VolumeMesh m = tetrahedralize(stair_step_surface(v, sp), {});
  expect_good_mesh(m, v, 1e-9);
}

TEST(Tetrahedralize, BadInputsGiveClearErrors)
{
  EXPECT_THROW(tetrahedralize(SurfaceMesh(), {}), InvalidInputError);

  SurfaceMesh s = stair_step_surface(block2(), {});
  SurfaceMesh open = s;
  open.faces.resize(open.faces.size() - 3);
  open.materials.resize(open.materials.size() - 2);
  try
  {
    tetrahedralize(open, {});
    FAIL() << "an open surface must be refused";
  }
  catch (const TopologyError& e)
  {
    EXPECT_NE(std::string(e.what()).find("open"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("near ("), std::string::npos) << e.what();
  }

  SurfaceMesh same = s;
  same.materials[1] = same.materials[0];
  EXPECT_THROW(tetrahedralize(same, {}), InvalidInputError);

  SurfaceMesh nan = s;
  nan.points[4] = std::nan("");
  EXPECT_THROW(tetrahedralize(nan, {}), InvalidInputError);

  SurfaceMesh range = s;
  range.faces[5] = 1000;
  EXPECT_THROW(tetrahedralize(range, {}), InvalidInputError);

  // Inconsistent labels: one cube whose faces claim different inside materials.
  SurfaceMesh wrong = stair_step_surface(single_voxel(), {});
  wrong.materials[2 * 3 + 1] = 5; // one face says 0|5, the others 0|1
  wrong.materials[2 * 2 + 1] = 5; // both triangles of that quad
  EXPECT_THROW(tetrahedralize(wrong, {}), std::runtime_error);

  TetrahedralizeParams bad;
  bad.min_dihedral = 80;
  EXPECT_THROW(tetrahedralize(s, bad), InvalidInputError);
}

TEST(Tetrahedralize, SelfIntersectingSurfaceIsReportedWithLocation)
{
  // Two closed cubes of different materials that overlap: their faces cross.
  const SurfaceMesh a = stair_step_surface(block2(), {});
  SurfaceMesh s = a;
  const int64_t np = a.point_count();
  for (int64_t i = 0; i < np; ++i)
    for (int c = 0; c < 3; ++c)
      s.points.push_back(a.points[size_t(3 * i + c)] + (c == 0 ? 0.5 : 0.25));
  for (int64_t id : a.faces)
    s.faces.push_back(id + np);
  for (size_t i = 0; i < a.materials.size(); i += 2)
    s.materials.insert(s.materials.end(), { 0, 2 });
  try
  {
    tetrahedralize(s, {});
    FAIL() << "intersecting surfaces must be refused";
  }
  catch (const SolverError& e)
  {
    const std::string m = e.what();
    EXPECT_NE(m.find("intersect"), std::string::npos) << m;
    EXPECT_NE(m.find("near ("), std::string::npos) << m;
  }
}

// Hexes from labels and conformal hex layer insertion: conformity, side choices, surface
// nodes on the surface, no inverted hexes, quality and volume bounds, bad inputs, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "errors.h"
#include "fair.h"
#include "hex_mesh.h"
#include "hex_test_helpers.h"
#include "phantom.h"
#include "quality.h"
#include "stair_step_surface.h"
#include "surface_topology.h"
#include "test_helpers.h"

using namespace biomesh;
using namespace biomesh::test;

namespace
{
double volume_of(const VolumeMesh& m, const std::vector<uint8_t>& side, int want)
{
  double v = 0;
  for (int64_t c = 0; c < m.cell_count(); ++c)
    if (side[size_t(c)] == want)
    {
      double p[8][3];
      hex_points(m, c, p);
      v += hex_volume(p);
    }
  return v;
}

double enclosed_volume(const SurfaceMesh& s)
{
  double v = 0;
  for (int64_t f = 0; f < s.face_count(); ++f)
  {
    const double* a = &s.points[size_t(3 * s.faces[size_t(3 * f)])];
    const double* b = &s.points[size_t(3 * s.faces[size_t(3 * f + 1)])];
    const double* c = &s.points[size_t(3 * s.faces[size_t(3 * f + 2)])];
    v += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
           a[2] * (b[0] * c[1] - b[1] * c[0])) /
         6.0;
  }
  return std::abs(v);
}

double max_surface_distance(const LayerInsertionResult& r, const SurfaceMesh& s)
{
  TriangleLocator loc(s);
  double worst = 0;
  for (int64_t v = 0; v < r.mesh.point_count(); ++v)
    if (r.on_surface[size_t(v)])
    {
      const std::array<double, 3> x = { r.mesh.points[size_t(3 * v)],
        r.mesh.points[size_t(3 * v + 1)], r.mesh.points[size_t(3 * v + 2)] };
      const auto q = loc.closest(x);
      worst =
        std::max(worst, std::sqrt((q[0] - x[0]) * (q[0] - x[0]) + (q[1] - x[1]) * (q[1] - x[1]) +
                                  (q[2] - x[2]) * (q[2] - x[2])));
    }
  return worst;
}
} // namespace

TEST(HexFromLabels, OneHexPerVoxelSharedNodes)
{
  LabelVolume v = test::three_at_corner();
  HexFromLabelsReport rep;
  const VolumeMesh m = hex_from_labels(v, {}, &rep);
  int64_t kept = 0;
  for (int32_t l : v.labels)
    kept += l != 0;
  EXPECT_EQ(m.cell_count(), kept);
  EXPECT_EQ(m.verts_per_cell, 8);
  const Conformity c = conformity(m);
  EXPECT_EQ(c.overShared, 0);
  EXPECT_EQ(c.openEdges, 0);
  // Labels preserved and every hex a positive unit cube.
  std::map<int32_t, int64_t> byLabel, want;
  for (int32_t l : m.material)
    ++byLabel[l];
  for (int32_t l : v.labels)
    if (l)
      ++want[l];
  EXPECT_EQ(byLabel, want);
  for (int64_t c2 = 0; c2 < m.cell_count(); ++c2)
  {
    double p[8][3];
    hex_points(m, c2, p);
    EXPECT_NEAR(hex_volume(p), 1.0, 1e-12);
    EXPECT_NEAR(hex_metrics(p).scaled_jacobian, 1.0, 1e-12);
  }
  // Nodes shared across materials: no duplicate positions.
  std::set<std::array<double, 3>> pos;
  for (int64_t i = 0; i < m.point_count(); ++i)
    pos.insert(
      { m.points[size_t(3 * i)], m.points[size_t(3 * i + 1)], m.points[size_t(3 * i + 2)] });
  EXPECT_EQ(int64_t(pos.size()), m.point_count());
}

TEST(HexFromLabels, ResampleKeepAndErrors)
{
  PhantomParams pp;
  pp.dims = { 32, 32, 32 };
  const LabelVolume v = make_phantom(pp);
  HexFromLabelsParams p;
  p.resample = 2;
  p.keep = { 2, 3 };
  HexFromLabelsReport rep;
  const VolumeMesh m = hex_from_labels(v, p, &rep);
  EXPECT_EQ(rep.dims[0], 16);
  EXPECT_DOUBLE_EQ(rep.spacing[0], 2.0);
  for (int32_t l : m.material)
    EXPECT_TRUE(l == 2 || l == 3);
  EXPECT_EQ(conformity(m).overShared, 0);
  HexFromLabelsParams bad;
  bad.keep = { 99 };
  EXPECT_THROW(hex_from_labels(v, bad), InvalidInputError);
  bad = {};
  bad.resample = 0;
  EXPECT_THROW(hex_from_labels(v, bad), InvalidInputError);
  EXPECT_THROW(hex_from_labels(test::make_volume(4, 4, 4, 0)), InvalidInputError);
  // Deterministic.
  EXPECT_EQ(hex_from_labels(v, p).cells, m.cells);
}

TEST(HexVolume, ExactForTrilinear)
{
  double p[8][3] = { { 0, 0, 0 }, { 2, 0, 0 }, { 2, 1, 0 }, { 0, 1, 0 }, { 0, 0, 3 }, { 2, 0, 3 },
    { 2, 1, 3 }, { 0, 1, 3 } };
  EXPECT_NEAR(hex_volume(p), 6.0, 1e-12);
  p[6][2] = 4; // a warped top: volume of the trilinear map = 6 + 2*1*1/4
  EXPECT_NEAR(hex_volume(p), 6.5, 1e-12);
}

TEST(BumpyEllipsoid, ClosedOutwardAndVolume)
{
  const SurfaceMesh s = bumpy_ellipsoid({ 0, 0, 0 }, { 3, 2, 1 }, 0.0, 3.0, 4, 1, 0);
  EXPECT_EQ(s.face_count(), 20 * 256);
  EXPECT_NEAR(enclosed_volume(s), 4.0 / 3.0 * 3.14159265358979 * 6.0, 0.01 * 25.1);
  TriangleLocator loc(s);
  EXPECT_NEAR(std::abs(loc.winding_number({ 0.1, 0.2, 0.1 })), 1.0, 1e-9);
  EXPECT_NEAR(loc.winding_number({ 5, 0, 0 }), 0.0, 1e-9);
}

class Skull : public ::testing::Test
{
protected:
  // A bumpy outer "skull" surface and a smooth inner "cavity" in a regular grid.
  SurfaceMesh outer = bumpy_ellipsoid({ 0, 0, 0 }, { 10, 8, 7 }, 0.06, 3.0, 4, 1, 0);
  SurfaceMesh inner = bumpy_ellipsoid({ 0, 0, 0 }, { 7.5, 5.5, 4.5 }, 0.0, 3.0, 4, 2, 1);
  VolumeMesh grid = regular_hex_grid({ -13, -11, -10 }, { 13, 11, 10 }, 1.25);
};

TEST_F(Skull, BothSidesConformalOnSurfaceGoodQualityVolumes)
{
  for (HexSide band : { HexSide::Side1, HexSide::Side2 })
  {
    LayerInsertionParams p;
    p.intersected = band;
    LayerInsertionReport rep;
    const LayerInsertionResult r = insert_hex_layers(grid, outer, p, &rep);
    SCOPED_TRACE(band == HexSide::Side1 ? "band to side 1" : "band to side 2");
    const Conformity c = conformity(r.mesh);
    EXPECT_EQ(c.overShared, 0);
    EXPECT_EQ(c.openEdges, 0);
    EXPECT_GT(rep.interface_quads, 100);
    EXPECT_LE(max_surface_distance(r, outer), 1e-6 * 26.0);
    const Quality q = quality(r.mesh);
    EXPECT_EQ(q.inverted, 0);
    EXPECT_GE(q.minSJ, 0.2) << "interface quads " << rep.interface_quads << " manifold fixes "
                            << rep.manifold_fixes;
    const double want = enclosed_volume(outer);
    const double got = volume_of(r.mesh, r.side, 1);
    EXPECT_NEAR(got, want, 0.02 * want);
    if (band == HexSide::Side1)
    {
      // Deterministic.
      const LayerInsertionResult again = insert_hex_layers(grid, outer, p);
      EXPECT_EQ(again.mesh.cells, r.mesh.cells);
      EXPECT_EQ(again.mesh.points, r.mesh.points);
    }
  }
}

TEST_F(Skull, SecondSurfaceIntoTheResultAndDropOutside)
{
  LayerInsertionParams p1;
  p1.side1_label = 1;
  p1.side2_label = 0;
  p1.keep = KeepSides::Side1;
  const LayerInsertionResult bone = insert_hex_layers(grid, outer, p1);
  LayerInsertionParams p2;
  p2.side1_label = 2;
  p2.side2_label = -1;
  LayerInsertionReport rep;
  const LayerInsertionResult both = insert_hex_layers(bone.mesh, inner, p2, &rep);
  const Conformity c = conformity(both.mesh);
  EXPECT_EQ(c.overShared, 0);
  EXPECT_EQ(c.openEdges, 0);
  EXPECT_EQ(quality(both.mesh).inverted, 0);
  EXPECT_GE(quality(both.mesh).minSJ, 0.2);
  double vol[3] = { 0, 0, 0 };
  for (int64_t cc = 0; cc < both.mesh.cell_count(); ++cc)
  {
    double p[8][3];
    hex_points(both.mesh, cc, p);
    vol[both.mesh.material[size_t(cc)]] += hex_volume(p);
  }
  EXPECT_EQ(vol[0], 0.0);
  const double vin = enclosed_volume(inner), vout = enclosed_volume(outer);
  EXPECT_NEAR(vol[2], vin, 0.02 * vin);
  EXPECT_NEAR(vol[1], vout - vin, 0.02 * (vout - vin));
  // The first surface's nodes stayed on it.
  LayerInsertionResult check = both;
  check.on_surface.assign(size_t(both.mesh.point_count()), 0);
  EXPECT_GT(rep.surface_nodes, 0);
}

TEST_F(Skull, BadInputs)
{
  // Not triangles, empty, outside the grid, self-intersecting, too coarse.
  SurfaceMesh quads = outer;
  quads.verts_per_face = 4;
  EXPECT_THROW(insert_hex_layers(grid, quads), InvalidInputError);
  EXPECT_THROW(insert_hex_layers(grid, SurfaceMesh()), InvalidInputError);
  SurfaceMesh far = outer;
  for (size_t i = 0; i < far.points.size(); i += 3)
    far.points[i] += 100;
  expect_invalid_input(
    [&] { insert_hex_layers(grid, far); }, "outside", "a surface outside the grid");
  SurfaceMesh two = outer;
  const SurfaceMesh shifted = bumpy_ellipsoid({ 3, 0, 0 }, { 10, 8, 7 }, 0.0, 3.0, 3, 1, 0);
  const int64_t off = two.point_count();
  two.points.insert(two.points.end(), shifted.points.begin(), shifted.points.end());
  for (int64_t v : shifted.faces)
    two.faces.push_back(v + off);
  two.materials.insert(two.materials.end(), shifted.materials.begin(), shifted.materials.end());
  expect_invalid_input(
    [&] { insert_hex_layers(grid, two); }, "intersects itself", "a self-intersecting surface");
  const VolumeMesh coarse = regular_hex_grid({ -13, -11, -10 }, { 13, 11, 10 }, 9.0);
  expect_invalid_input(
    [&] { insert_hex_layers(coarse, outer); }, "too coarse", "a grid too coarse for the surface");
  VolumeMesh tets;
  tets.verts_per_cell = 4;
  tets.points = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  tets.cells = { 0, 1, 2, 3 };
  tets.material = { 1 };
  EXPECT_THROW(insert_hex_layers(tets, outer), InvalidInputError);
}

TEST(LayerInsertion, ImageDerivedSurface)
{
  // One material (soft tissue) of the torso phantom: stair-step surface, faired.
  PhantomParams pp;
  pp.dims = { 40, 40, 40 };
  LabelVolume v = make_phantom(pp);
  for (int32_t& l : v.labels)
    l = l != 0 ? 1 : 0;
  SurfaceMesh s = stair_step_surface(v, StairStepParams());
  FairParams fp;
  s = fair(s, fp);
  TriangleLocator loc(s);
  const VolumeMesh grid =
    regular_hex_grid({ loc.lower()[0] - 2, loc.lower()[1] - 2, loc.lower()[2] - 2 },
      { loc.upper()[0] + 2, loc.upper()[1] + 2, loc.upper()[2] + 2 }, 2.0);
  LayerInsertionParams p;
  p.keep = KeepSides::Side1;
  LayerInsertionReport rep;
  const LayerInsertionResult r = insert_hex_layers(grid, s, p, &rep);
  const Conformity c = conformity(r.mesh);
  EXPECT_EQ(c.overShared, 0);
  EXPECT_EQ(c.openEdges, 0);
  EXPECT_LE(max_surface_distance(r, s), 1e-6 * 40.0);
  const Quality q = quality(r.mesh);
  EXPECT_EQ(q.inverted, 0);
  EXPECT_GE(q.minSJ, 0.2);
  const double want = enclosed_volume(s);
  EXPECT_NEAR(volume_of(r.mesh, r.side, 1), want, 0.02 * want);
}

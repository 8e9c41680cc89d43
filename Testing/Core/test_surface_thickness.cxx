// face_thickness(): the distance across a layer to the facing sheet, on surfaces whose answer
// is known (a slab, a box, a lone plate), and the decimation's thickness sizing on a thin
// stair-step layer: no edge ends longer than the factor times the layer.
#include <gtest/gtest.h>

#include <algorithm>
#define _USE_MATH_DEFINES
#include <cmath>
#include <limits>

#include "decimate.h"
#include "errors.h"
#include "fair.h"
#include "stair_step_surface.h"
#include "surface_thickness.h"

using namespace biomesh;

namespace
{
// A w x w plate at height z of n x n squares, two triangles each, normal +z (or -z).
void add_plate(SurfaceMesh& s, double w, int n, double z, bool up, int32_t a, int32_t b)
{
  const int64_t base = s.point_count();
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
    {
      s.points.push_back(w * i / n);
      s.points.push_back(w * j / n);
      s.points.push_back(z);
    }
  auto id = [&](int i, int j) { return base + j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
    {
      const int64_t q[4] = { id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1) };
      const int64_t t[2][3] = { { q[0], q[1], q[2] }, { q[0], q[2], q[3] } };
      for (const auto& f : t)
      {
        s.faces.insert(s.faces.end(), { f[0], up ? f[1] : f[2], up ? f[2] : f[1] });
        s.materials.insert(s.materials.end(), { a, b });
      }
    }
}
} // namespace

TEST(SurfaceThickness, SlabPlateAndBox)
{
  // Two facing plates 0.7 apart: every face sees the other plate at 0.7.
  SurfaceMesh slab;
  add_plate(slab, 10, 10, 0.0, true, 0, 1);
  add_plate(slab, 10, 10, 0.7, false, 0, 1);
  ThicknessParams p;
  p.max_distance = 5;
  const std::vector<double> t = face_thickness(slab, p);
  ASSERT_EQ(int64_t(t.size()), slab.face_count());
  for (double x : t)
    EXPECT_NEAR(x, 0.7, 1e-9);
  const std::vector<double> pt = point_thickness(slab, t);
  for (double x : pt)
    EXPECT_NEAR(x, 0.7, 1e-9);
  // Rays shorter than the gap find nothing.
  p.max_distance = 0.5;
  for (double x : face_thickness(slab, p))
    EXPECT_TRUE(std::isinf(x));
  // A lone plate: nothing faces it.
  SurfaceMesh plate;
  add_plate(plate, 10, 10, 0.0, true, 0, 1);
  p.max_distance = 100;
  for (double x : face_thickness(plate, p))
    EXPECT_TRUE(std::isinf(x));
  // A second plate above the first, tilted about the line y = 5, z = 2: tilted by 30 degrees
  // it faces the first (within the 45-degree facing angle), tilted by 60 it does not.
  for (double tilt : { 30.0, 60.0 })
  {
    SurfaceMesh two = plate;
    SurfaceMesh top;
    add_plate(top, 10, 10, 0.0, false, 0, 1);
    const double c = std::cos(tilt * M_PI / 180), sn = std::sin(tilt * M_PI / 180);
    for (int64_t i = 0; i < top.point_count(); ++i)
    {
      const double y = top.points[size_t(3 * i + 1)] - 5;
      top.points[size_t(3 * i + 1)] = 5 + c * y;
      top.points[size_t(3 * i + 2)] = 2 + sn * y;
    }
    const int64_t base = two.point_count();
    two.points.insert(two.points.end(), top.points.begin(), top.points.end());
    for (int64_t id : top.faces)
      two.faces.push_back(base + id);
    two.materials.insert(two.materials.end(), top.materials.begin(), top.materials.end());
    const std::vector<double> tt = face_thickness(two, p);
    int64_t seen = 0;
    for (int64_t f = 0; f < plate.face_count(); ++f)
      seen += std::isfinite(tt[size_t(f)]);
    if (tilt < 45)
      EXPECT_GT(seen, plate.face_count() / 2) << tilt;
    else
      EXPECT_EQ(seen, 0) << tilt;
  }
}

TEST(SurfaceThickness, VoxelSlabAndBadInput)
{
  // A stair-step slab of label 1, 3 voxels thick, in a 24 x 24 x 9 volume: the faces of its
  // two big sides see the other side at 3 voxels.
  LabelVolume v;
  v.dims = { 24, 24, 9 };
  v.labels.assign(size_t(v.voxel_count()), 0);
  for (int64_t k = 3; k < 6; ++k)
    for (int64_t j = 2; j < 22; ++j)
      for (int64_t i = 2; i < 22; ++i)
        v.labels[size_t(v.index(i, j, k))] = 1;
  const SurfaceMesh s = stair_step_surface(v, StairStepParams());
  ThicknessParams p;
  p.max_distance = 50;
  const std::vector<double> t = face_thickness(s, p);
  int64_t sides = 0;
  for (int64_t f = 0; f < s.face_count(); ++f)
  {
    double zmin = 1e9, zmax = -1e9;
    for (int i = 0; i < 3; ++i)
    {
      const double z = s.points[size_t(3 * s.faces[size_t(3 * f + i)] + 2)];
      zmin = std::min(zmin, z);
      zmax = std::max(zmax, z);
    }
    if (zmax - zmin < 1e-9) // on a big side
    {
      ++sides;
      EXPECT_NEAR(t[size_t(f)], 3.0, 1e-9);
    }
  }
  EXPECT_GT(sides, 1000);
  // Deterministic: the same answer again.
  EXPECT_EQ(face_thickness(s, p), t);
  SurfaceMesh quads;
  quads.verts_per_face = 4;
  EXPECT_THROW(face_thickness(quads, p), InvalidInputError);
  p.max_distance = 0;
  EXPECT_THROW(face_thickness(s, p), InvalidInputError);
  p.max_distance = 1;
  p.facing_angle = 95;
  EXPECT_THROW(face_thickness(s, p), InvalidInputError);
}

TEST(SurfaceThickness, DecimationKeepsThinLayersFine)
{
  // A 2-voxel sheet of label 2 between blocks of label 1, inside background 0: decimated with
  // the thickness sizing, no edge on the sheet's faces exceeds twice its thickness (plus the
  // fairing's slack), while without it the flat sheet is spanned by edges many times longer.
  LabelVolume v;
  v.dims = { 40, 40, 20 };
  v.labels.assign(size_t(v.voxel_count()), 0);
  for (int64_t k = 2; k < 18; ++k)
    for (int64_t j = 2; j < 38; ++j)
      for (int64_t i = 2; i < 38; ++i)
        v.labels[size_t(v.index(i, j, k))] = (k == 9 || k == 10) ? 2 : 1;
  const SurfaceMesh faired = fair(stair_step_surface(v, StairStepParams()), FairParams());
  auto longest_on_sheet = [](const SurfaceMesh& s)
  {
    double longest = 0;
    for (int64_t f = 0; f < s.face_count(); ++f)
    {
      if (s.materials[size_t(2 * f)] != 1 || s.materials[size_t(2 * f + 1)] != 2)
        continue;
      for (int i = 0; i < 3; ++i)
      {
        const int64_t a = s.faces[size_t(3 * f + i)], b = s.faces[size_t(3 * f + (i + 1) % 3)];
        double d2 = 0;
        for (int k = 0; k < 3; ++k)
          d2 += std::pow(s.points[size_t(3 * a + k)] - s.points[size_t(3 * b + k)], 2);
        longest = std::max(longest, std::sqrt(d2));
      }
    }
    return longest;
  };
  DecimateParams p;
  p.target_reduction = 0.95;
  DecimateReport r;
  const SurfaceMesh sized = decimate(faired, p, &r);
  EXPECT_GT(r.rejected_thickness, 0);
  EXPECT_LE(longest_on_sheet(sized), 2.0 * 2.0 + 0.5);
  p.thickness_factor = 0;
  const SurfaceMesh free = decimate(faired, p);
  EXPECT_GT(longest_on_sheet(free), 2.0 * longest_on_sheet(sized));
  EXPECT_LT(free.face_count(), sized.face_count());
  p.thickness_factor = 0.3;
  EXPECT_THROW(decimate(faired, p), InvalidInputError);
}

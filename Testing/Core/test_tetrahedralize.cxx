#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <iterator>
#include <set>
#include <string>

#include "decimate.h"
#include "errors.h"
#include "fair.h"
#include "phantom.h"
#include "quality.h"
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

std::string format_point(const std::array<double, 3>& p)
{
  return "(" + std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " + std::to_string(p[2]) +
         ")";
}

// The lattice points against a brute-force enumeration of the same BCC lattice: each point of
// the bounding box whose voxel is not background and that is at least the clearance from every
// face, and no other (a hollow ball: none in the pocket; three materials: interface faces count
// for the clearance).
TEST(Tetrahedralize, InteriorLatticeMatchesBruteForce)
{
  for (const LabelVolume& v :
    { nested_balls(14, 6, 3, 1, 0), nested_balls(16, 7, 4, 1, 2), three_at_corner() })
  {
    const SurfaceMesh s = stair_step_surface(v, {});
    for (const double a : { 0.7, 1.3 })
    {
      const double c = 0.9 * a;
      const std::vector<double> got = interior_lattice_points(s, 0, a, c);
      EXPECT_EQ(got, interior_lattice_points(s, 0, a, c)) << "deterministic";
      double lo[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, hi[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
      for (int64_t i = 0; i < s.point_count(); ++i)
        for (int k = 0; k < 3; ++k)
        {
          lo[k] = std::min(lo[k], s.points[size_t(3 * i + k)]);
          hi[k] = std::max(hi[k], s.points[size_t(3 * i + k)]);
        }
      // The lattice's placement (its documented offsets), computed the same way.
      std::set<std::array<double, 3>> want;
      for (const double half : { 0.0, 0.5 })
      {
        // 1/pi, 1/e, (sqrt 2 - 1) / 2 as the library writes them (the same rounding).
        const double off[3] = { 0.3183098861837907 + half, 0.3678794411714423 + half,
          0.2071067811865476 + half };
        for (int64_t k = 0; lo[2] + (double(k) + off[2]) * a <= hi[2]; ++k)
          for (int64_t j = 0; lo[1] + (double(j) + off[1]) * a <= hi[1]; ++j)
            for (int64_t i = 0; lo[0] + (double(i) + off[0]) * a <= hi[0]; ++i)
            {
              const double p[3] = { lo[0] + (double(i) + off[0]) * a,
                lo[1] + (double(j) + off[1]) * a, lo[2] + (double(k) + off[2]) * a };
              if (label_at(v, p) == 0)
                continue;
              bool clear = true;
              for (int64_t f = 0; clear && f < s.face_count(); ++f)
                clear = geom::point_triangle_distance({ p[0], p[1], p[2] },
                          surface_point(s, s.faces[size_t(3 * f)]),
                          surface_point(s, s.faces[size_t(3 * f + 1)]),
                          surface_point(s, s.faces[size_t(3 * f + 2)])) >= c;
              if (clear)
                want.insert({ p[0], p[1], p[2] });
            }
      }
      if (a < 1)
        EXPECT_FALSE(want.empty());
      std::set<std::array<double, 3>> have;
      for (size_t i = 0; i + 2 < got.size(); i += 3)
        have.insert({ got[i], got[i + 1], got[i + 2] });
      EXPECT_EQ(have.size(), got.size() / 3) << "no point twice";
      std::vector<std::array<double, 3>> missing, extra;
      std::set_difference(
        want.begin(), want.end(), have.begin(), have.end(), std::back_inserter(missing));
      std::set_difference(
        have.begin(), have.end(), want.begin(), want.end(), std::back_inserter(extra));
      EXPECT_TRUE(missing.empty() && extra.empty())
        << "spacing " << a << ": " << missing.size() << " points missing, e.g. "
        << (missing.empty() ? std::string("-") : format_point(missing[0])) << "; " << extra.size()
        << " too many, e.g. " << (extra.empty() ? std::string("-") : format_point(extra[0]));
    }
  }
  EXPECT_TRUE(interior_lattice_points(SurfaceMesh(), 0, 1.0, 0.9).empty());
}

// The lattice on a volume-bounded mesh: every lattice point becomes a node, the mesh keeps the
// invariants, its tets are better on average than TetGen's refinement alone, and the electrode
// sizing field and extra points keep the lattice away.
TEST(Tetrahedralize, InteriorLatticeSeedsTheInside)
{
  const LabelVolume v = nested_balls(32, 14, 7, 1, 2);
  const SurfaceMesh s = stair_step_surface(v, {});
  TetrahedralizeParams p;
  p.max_volume = 4.0;
  TetrahedralizeReport r;
  const VolumeMesh m = tetrahedralize(s, p, &r);
  expect_good_mesh(m, v, 1e-9);
  ASSERT_GT(r.lattice_points, 50);
  EXPECT_NEAR(r.lattice_spacing, 0.95 * std::cbrt(4.0 * 6.0 * std::sqrt(2.0)), 1e-12);
  const std::vector<double> lattice =
    interior_lattice_points(s, 0, r.lattice_spacing, p.lattice_clearance * r.lattice_spacing);
  EXPECT_EQ(int64_t(lattice.size() / 3), r.lattice_points);
  // The lattice points follow the input points, unchanged.
  for (size_t i = 0; i < lattice.size(); ++i)
    ASSERT_EQ(m.points[s.points.size() + i], lattice[i]);
  std::vector<char> used(size_t(m.point_count()), 0);
  for (int64_t id : m.cells)
    used[size_t(id)] = 1;
  for (int64_t i = 0; i < r.lattice_points; ++i)
    ASSERT_TRUE(used[size_t(s.point_count() + i)]) << "lattice point " << i << " is a node";

  // On a decimated surface (the pipeline's: faired, decimated, interior at 1.6 x its mean
  // edge), the lattice's tets are better shaped than TetGen's refinement alone, and both
  // meshes fill the same volume per material.
  PhantomParams pp;
  pp.dims = { 64, 64, 64 };
  const SurfaceMesh d = decimate(fair(stair_step_surface(make_phantom(pp), {}), {}), {});
  TetrahedralizeParams dp;
  dp.interior_edge_factor = 1.6;
  dp.keep_boundary = true;
  TetrahedralizeReport rl, ro;
  const VolumeMesh ml = tetrahedralize(d, dp, &rl);
  dp.interior_lattice = false;
  const VolumeMesh mo = tetrahedralize(d, dp, &ro);
  EXPECT_GT(rl.lattice_points, 300);
  EXPECT_EQ(ro.lattice_points, 0);
  auto mean_sj = [](const VolumeMesh& t)
  {
    double sum = 0;
    for (int64_t c = 0; c < t.cell_count(); ++c)
    {
      double q[4][3];
      for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 3; ++k)
          q[i][k] = t.points[size_t(3 * t.cells[size_t(4 * c + i)] + k)];
      EXPECT_GT(tet_signed_volume(q[0], q[1], q[2], q[3]), 0.0);
      sum += tet_scaled_jacobian(q);
    }
    return sum / double(t.cell_count());
  };
  const double sjl = mean_sj(ml), sjo = mean_sj(mo);
  std::printf(
    "torso 64^3 decimated: lattice %lld points, %lld tets, mean SJ %.4f; without %lld tets, %.4f\n",
    (long long)rl.lattice_points, (long long)ml.cell_count(), sjl, (long long)mo.cell_count(), sjo);
  EXPECT_GT(sjl, sjo + 0.015) << "lattice tets are better shaped (measured: 0.551 against 0.524)";
  const auto vl = material_volumes(ml), vo = material_volumes(mo);
  ASSERT_EQ(vl.size(), vo.size());
  for (const auto& kv : vo)
    EXPECT_NEAR(vl.at(kv.first), kv.second, 1e-9 * kv.second) << "material " << kv.first;

  // An electrode whose size is below the spacing empties the lattice around it; an extra point
  // keeps lattice points at the clearance.
  TetrahedralizeParams e = p;
  e.electrodes.push_back({ 15.5, 15.5, 15.5, 1.0, 0.5 });
  e.extra_points = { 20.0, 15.5, 15.5 };
  TetrahedralizeReport re;
  const VolumeMesh me = tetrahedralize(s, e, &re);
  expect_good_mesh(me, v, 1e-9);
  EXPECT_LT(re.lattice_points, r.lattice_points);
  const int64_t first = s.point_count() + 2; // after the extra point and the electrode
  for (int64_t i = first; i < first + re.lattice_points; ++i)
  {
    const double* x = me.points.data() + 3 * i;
    EXPECT_GE(electrode_size_at(e, x), re.lattice_spacing);
    EXPECT_GE(
      std::hypot(x[0] - 20.0, x[1] - 15.5, x[2] - 15.5), e.lattice_clearance * re.lattice_spacing);
  }

  // Per-material bounds: no lattice. Bad lattice parameters: refused.
  TetrahedralizeParams per = p;
  per.max_volume_per_material[2] = 2.0;
  TetrahedralizeReport rp;
  tetrahedralize(s, per, &rp);
  EXPECT_EQ(rp.lattice_points, 0);
  TetrahedralizeParams bad = p;
  bad.lattice_spacing = 0;
  expect_invalid_input([&] { tetrahedralize(s, bad); }, "LatticeSpacing", "zero lattice spacing");
  bad = p;
  bad.lattice_clearance = 0.1;
  expect_invalid_input(
    [&] { tetrahedralize(s, bad); }, "LatticeClearance", "tiny lattice clearance");
}

#include <gtest/gtest.h>

#include <vtkSMPTools.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>

#include "decimate.h"
#include "errors.h"
#include "fair.h"
#include "improve_mesh.h"
#include "phantom.h"
#include "quality.h"
#include "radix_sort.h"
#include "stair_step_surface.h"
#include "surface_check.h"
#include "test_helpers.h"
#include "tetrahedralize.h"
#include "triangle_geometry.h"
#include "triangle_locator.h"

using namespace biomesh;
using namespace biomesh::test;

namespace
{
// Nodes on a face that only one cell has, or on a face between two materials.
std::vector<char> surface_nodes(const VolumeMesh& m)
{
  std::map<std::array<int64_t, 4>, std::vector<int64_t>> faces;
  static const int tf[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
  static const int hf[6][4] = { { 0, 3, 2, 1 }, { 4, 5, 6, 7 }, { 0, 1, 5, 4 }, { 1, 2, 6, 5 },
    { 2, 3, 7, 6 }, { 3, 0, 4, 7 } };
  const bool tets = m.verts_per_cell == 4;
  for (int64_t c = 0; c < m.cell_count(); ++c)
    for (int f = 0; f < (tets ? 4 : 6); ++f)
    {
      std::array<int64_t, 4> k{ -1, -1, -1, -1 };
      for (int i = 0; i < (tets ? 3 : 4); ++i)
        k[size_t(i)] = m.cells[size_t(m.verts_per_cell * c + (tets ? tf[f][i] : hf[f][i]))];
      std::sort(k.begin(), k.end());
      faces[k].push_back(c);
    }
  std::vector<char> s(size_t(m.point_count()), 0);
  for (const auto& kv : faces)
    if (kv.second.size() == 1 ||
        m.material[size_t(kv.second[0])] != m.material[size_t(kv.second[1])])
      for (int64_t v : kv.first)
        if (v >= 0)
          s[size_t(v)] = 1;
  return s;
}

// A good tet mesh of a two-material block (stair-step surface, TetGen).
VolumeMesh two_material_tets()
{
  LabelVolume v = make_volume(8, 8, 8);
  for (int k = 1; k < 7; ++k)
    for (int j = 1; j < 7; ++j)
      for (int i = 1; i < 7; ++i)
        set(v, i, j, k, i < 4 ? 1 : 2);
  TetrahedralizeParams p;
  p.max_volume = 0.05;
  return tetrahedralize(stair_step_surface(v, {}), p);
}

// A regular grid of n^3 unit hexes, two materials.
VolumeMesh hex_grid(int n)
{
  VolumeMesh m;
  m.verts_per_cell = 8;
  auto id = [&](int i, int j, int k) { return int64_t(i + (n + 1) * (j + (n + 1) * k)); };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
        m.points.insert(m.points.end(), { double(i), double(j), double(k) });
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        m.cells.insert(m.cells.end(),
          { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k), id(i, j, k + 1),
            id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1) });
        m.material.push_back(i < n / 2 ? 1 : 2);
      }
  return m;
}

// Moves the interior nodes pseudo-randomly by up to `amount` times the local spacing.
void perturb(VolumeMesh& m, double amount, uint32_t seed)
{
  const std::vector<char> s = surface_nodes(m);
  uint32_t r = seed;
  auto rnd = [&]
  {
    r = r * 1664525u + 1013904223u;
    return double(r >> 8) / double(1u << 24) * 2.0 - 1.0;
  };
  for (int64_t v = 0; v < m.point_count(); ++v)
  {
    if (s[size_t(v)])
      continue;
    for (int a = 0; a < 3; ++a)
      m.points[size_t(3 * v + a)] += amount * rnd();
  }
}

double min_quality(const VolumeMesh& m)
{
  double q = 1e300;
  for (int64_t c = 0; c < m.cell_count(); ++c)
  {
    if (m.verts_per_cell == 4)
    {
      double p[4][3];
      for (int i = 0; i < 4; ++i)
        for (int a = 0; a < 3; ++a)
          p[i][a] = m.points[size_t(3 * m.cells[size_t(4 * c + i)] + a)];
      q = std::min(q, tet_mean_ratio(p));
    }
    else
    {
      double p[8][3];
      for (int i = 0; i < 8; ++i)
        for (int a = 0; a < 3; ++a)
          p[i][a] = m.points[size_t(3 * m.cells[size_t(8 * c + i)] + a)];
      q = std::min(q, hex_mean_ratio(p));
    }
  }
  return q;
}

} // namespace

TEST(MeshQualityMeasures, MeanRatioTable)
{
  const double s3 = std::sqrt(3.0), s6 = std::sqrt(6.0);
  const double regular[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0.5, s3 / 2, 0 },
    { 0.5, s3 / 6, s6 / 3 } };
  EXPECT_NEAR(tet_mean_ratio(regular), 1.0, 1e-12);
  const double inverted[4][3] = { { 0, 0, 0 }, { 0.5, s3 / 2, 0 }, { 1, 0, 0 },
    { 0.5, s3 / 6, s6 / 3 } };
  EXPECT_NEAR(tet_mean_ratio(inverted), -1.0, 1e-12);
  const double flat[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 1, 1, 0 } };
  EXPECT_EQ(tet_mean_ratio(flat), 0.0);
  const double cube[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
    { 1, 0, 1 }, { 1, 1, 1 }, { 0, 1, 1 } };
  EXPECT_NEAR(hex_mean_ratio(cube), 1.0, 1e-12);
}

TEST(MeshImprovement, UntanglesTetsAndHexes)
{
  VolumeMesh t = two_material_tets();
  perturb(t, 0.35, 7);
  const int64_t tangled = count_inverted(t);
  ASSERT_GT(tangled, 0) << "the perturbation must invert some tets";
  ImproveParams p;
  p.method = ImproveMethod::Untangle;
  ImproveReport r;
  const VolumeMesh u = improve_mesh(t, p, &r);
  EXPECT_EQ(count_inverted(u), 0) << tangled << " inverted before";
  EXPECT_EQ(r.inverted_before, tangled);
  EXPECT_EQ(u.material, t.material);

  VolumeMesh h = hex_grid(5);
  perturb(h, 0.7, 3);
  const int64_t hexTangled = count_inverted(h);
  ASSERT_GT(hexTangled, 0);
  const VolumeMesh hu = improve_mesh(h, p);
  EXPECT_EQ(count_inverted(hu), 0) << hexTangled << " inverted hexes before";
}

TEST(MeshImprovement, SmartLaplacianAndShapeNeverInvertOrLowerTheMinimum)
{
  for (bool hexes : { false, true })
  {
    SCOPED_TRACE(hexes ? "hexes" : "tets");
    VolumeMesh m = hexes ? hex_grid(5) : two_material_tets();
    perturb(m, hexes ? 0.1 : 0.03, 11);
    ASSERT_EQ(count_inverted(m), 0) << "start untangled";
    const double before = min_quality(m);
    for (ImproveMethod method : { ImproveMethod::SmartLaplacian, ImproveMethod::Shape })
    {
      ImproveParams p;
      p.method = method;
      ImproveReport r;
      const VolumeMesh o = improve_mesh(m, p, &r);
      EXPECT_EQ(count_inverted(o), 0);
      EXPECT_GE(min_quality(o), before - 1e-12);
      EXPECT_GE(r.mean_quality_after, r.mean_quality_before - 1e-12);
    }
  }
}

TEST(MeshImprovement, PlainLaplacianCanInvert)
{
  // A node inside a star-shaped but non-convex ring: the average of its neighbours lies outside
  // the ring's kernel, so the Laplacian move inverts tets. Smart Laplacian refuses the move.
  VolumeMesh m;
  m.verts_per_cell = 4;
  m.points = { 0, 0, 0 };
  const double pi = 3.14159265358979323846;
  // Counter-clockwise ring (angle in degrees, radius) with a notch at 0 degrees.
  const std::vector<std::pair<double, double>> ring = { { -5, 10 }, { 0, 0.2 }, { 5, 10 },
    { 90, 0.5 }, { 180, 0.5 }, { 270, 0.5 } };
  for (const auto& pr : ring)
    m.points.insert(m.points.end(), { pr.second * std::cos(pr.first * pi / 180),
                                      pr.second * std::sin(pr.first * pi / 180), 0.0 });
  const int64_t top = m.point_count(), bottom = top + 1;
  m.points.insert(m.points.end(), { 0, 0, 0.5, 0, 0, -0.5 });
  const int64_t n = int64_t(ring.size());
  for (int64_t i = 0; i < n; ++i)
  {
    const int64_t a = 1 + i, b = 1 + (i + 1) % n;
    m.cells.insert(m.cells.end(), { 0, a, b, top });
    m.cells.insert(m.cells.end(), { 0, b, a, bottom });
    m.material.insert(m.material.end(), { 1, 1 });
  }
  ASSERT_EQ(count_inverted(m), 0);
  ImproveParams p;
  p.surface_nodes = SurfaceNodes::Fixed;
  p.method = ImproveMethod::Laplacian;
  p.iterations = 1;
  EXPECT_GT(count_inverted(improve_mesh(m, p)), 0) << "plain Laplacian inverts";
  p.method = ImproveMethod::SmartLaplacian;
  EXPECT_EQ(count_inverted(improve_mesh(m, p)), 0);
}

TEST(MeshImprovement, FullKeepsMaterialsInterfacesBoundaryAndPins)
{
  VolumeMesh m = two_material_tets();
  perturb(m, 0.06, 5);
  const std::vector<char> surf = surface_nodes(m);
  ImproveParams p;
  p.pinned = { 20 };
  ImproveReport r;
  const VolumeMesh o = improve_mesh(m, p, &r);
  EXPECT_EQ(count_inverted(o), 0);
  EXPECT_GE(r.min_quality_after, r.min_quality_before);
  // The stair-step interfaces are flat: sliding keeps every material's volume exactly.
  const auto v0 = material_volumes(m), v1 = material_volumes(o);
  for (const auto& kv : v0)
    EXPECT_NEAR(v1.at(kv.first), kv.second, 1e-9 * kv.second) << "material " << kv.first;
  // Surface nodes stay on the input surface (the planes x,y,z = 0.5 or 6.5 or the x = 3.5
  // interface).
  for (int64_t v = 0; v < m.point_count(); ++v)
  {
    if (!surf[size_t(v)])
      continue;
    const double* a = m.points.data() + 3 * v;
    const double* b = o.points.data() + 3 * v;
    int onPlane = 0;
    for (int k = 0; k < 3; ++k)
      onPlane += (a[k] == b[k]) && (a[k] == 0.5 || a[k] == 6.5 || (k == 0 && a[k] == 3.5));
    EXPECT_GE(onPlane, 1) << "node " << v << " left its plane";
  }
  for (int a = 0; a < 3; ++a)
    EXPECT_EQ(o.points[size_t(60 + a)], m.points[size_t(60 + a)]) << "pinned node 20";
  std::map<int32_t, int64_t> labels;
  for (int32_t l : o.material)
    labels[l]++;
  EXPECT_EQ(labels.size(), 2u);
}

TEST(MeshImprovement, DeterministicAcrossThreadCounts)
{
  VolumeMesh m = two_material_tets();
  perturb(m, 0.06, 9);
  vtkSMPTools::SetBackend("STDThread");
  vtkSMPTools::Initialize(1);
  const VolumeMesh a = improve_mesh(m, {});
  vtkSMPTools::Initialize(2);
  const VolumeMesh b = improve_mesh(m, {});
  const VolumeMesh c = improve_mesh(m, {});
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.cells, b.cells);
  EXPECT_EQ(b.points, c.points);
}

TEST(MeshImprovement, BadInput)
{
  EXPECT_THROW(improve_mesh(VolumeMesh(), {}), InvalidInputError);
  VolumeMesh five;
  five.verts_per_cell = 5;
  EXPECT_THROW(improve_mesh(five, {}), InvalidInputError);
  VolumeMesh m = two_material_tets();
  ImproveParams all;
  for (int64_t v = 0; v < m.point_count(); ++v)
    all.pinned.push_back(v);
  EXPECT_THROW(improve_mesh(m, all), InvalidInputError) << "all nodes pinned";
  ImproveParams bad;
  bad.pinned = { m.point_count() };
  EXPECT_THROW(improve_mesh(m, bad), InvalidInputError);
  VolumeMesh nomat = m;
  nomat.material.pop_back();
  EXPECT_THROW(improve_mesh(nomat, {}), InvalidInputError);
  // A non-finite node is refused with its id (the full method's Morton numbering would
  // otherwise convert NaN to an integer).
  for (double x : { std::nan(""), HUGE_VAL })
  {
    VolumeMesh nan = m;
    nan.points[size_t(3 * 7 + 1)] = x;
    try
    {
      improve_mesh(nan, {});
      ADD_FAILURE() << "no error for a non-finite node";
    }
    catch (const InvalidInputError& e)
    {
      EXPECT_NE(std::string(e.what()).find("node 7"), std::string::npos) << e.what();
    }
  }
  // A face in three or more tets (two extra tets on one face of tet 0) is refused, naming it.
  {
    VolumeMesh three = m;
    const std::array<int64_t, 3> face{ three.cells[0], three.cells[1], three.cells[2] };
    for (double z : { -5.0, -6.0 })
    {
      three.cells.insert(three.cells.end(), { face[0], face[1], face[2], three.point_count() });
      three.points.insert(three.points.end(), { 0.1, 0.1, z });
      three.material.push_back(three.material[0]);
    }
    std::array<int64_t, 3> f = face;
    std::sort(f.begin(), f.end());
    const std::string want = "(" + std::to_string(f[0]) + ", " + std::to_string(f[1]) + ", " +
                             std::to_string(f[2]) + ") is shared by more than two tets";
    try
    {
      improve_mesh(three, {});
      ADD_FAILURE() << "no error for a face in three tets";
    }
    catch (const InvalidInputError& e)
    {
      EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
    }
  }
  // Degenerate (flat) tets: untangling lifts them off zero volume.
  VolumeMesh flat = m;
  perturb(flat, 0.0, 1);
  const std::vector<char> s = surface_nodes(flat);
  for (int64_t v = 0; v < flat.point_count(); ++v)
    if (!s[size_t(v)])
    {
      flat.points[size_t(3 * v + 2)] = 0.5; // squash an interior node onto a face plane
      break;
    }
  ImproveParams u;
  u.method = ImproveMethod::Untangle;
  EXPECT_EQ(count_inverted(improve_mesh(flat, u)), 0);
}

TEST(HexGradient, AnalyticMatchesFiniteDifferences)
{
  double p[8][3] = { { 0, 0, 0 }, { 1.2, 0.1, 0 }, { 1.1, 0.9, 0.2 }, { -0.1, 1, 0 }, { 0.1, 0, 1 },
    { 1, -0.2, 1.1 }, { 1.3, 1.2, 0.9 }, { 0, 0.8, 1.2 } };
  for (int which = 0; which < 8; ++which)
  {
    double g[3] = { 0, 0, 0 };
    const double f = hex_inverse_mean_ratio_and_gradient(p, which, g);
    ASSERT_TRUE(std::isfinite(f));
    for (int a = 0; a < 3; ++a)
    {
      const double h = 1e-6, keep = p[which][a];
      double dummy[3] = { 0, 0, 0 };
      p[which][a] = keep + h;
      const double fp = hex_inverse_mean_ratio_and_gradient(p, which, dummy);
      p[which][a] = keep - h;
      const double fm = hex_inverse_mean_ratio_and_gradient(p, which, dummy);
      p[which][a] = keep;
      EXPECT_NEAR(g[a], (fp - fm) / (2 * h), 1e-6) << "node " << which << " axis " << a;
    }
  }
}

namespace
{
// Boundary and interface triangles of a tet mesh.
std::vector<std::array<int64_t, 3>> surface_triangles(const VolumeMesh& m)
{
  static const int tf[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
  std::map<std::array<int64_t, 3>, std::vector<int64_t>> faces;
  for (int64_t c = 0; c < m.cell_count(); ++c)
    for (const auto& f : tf)
    {
      std::array<int64_t, 3> k{ m.cells[size_t(4 * c + f[0])], m.cells[size_t(4 * c + f[1])],
        m.cells[size_t(4 * c + f[2])] };
      std::sort(k.begin(), k.end());
      faces[k].push_back(c);
    }
  std::vector<std::array<int64_t, 3>> out;
  for (const auto& kv : faces)
  {
    EXPECT_LE(kv.second.size(), 2u) << "a face shared by more than two tets";
    if (kv.second.size() == 1 ||
        m.material[size_t(kv.second[0])] != m.material[size_t(kv.second[1])])
      out.push_back(kv.first);
  }
  return out;
}

geom::V3 point(const VolumeMesh& m, int64_t v)
{
  return { m.points[size_t(3 * v)], m.points[size_t(3 * v + 1)], m.points[size_t(3 * v + 2)] };
}

// Distance from x to the triangles `tris` of m (brute force).
double distance_to(
  const VolumeMesh& m, const std::vector<std::array<int64_t, 3>>& tris, const geom::V3& x)
{
  double d = 1e300;
  for (const auto& t : tris)
    d =
      std::min(d, geom::point_triangle_distance(x, point(m, t[0]), point(m, t[1]), point(m, t[2])));
  return d;
}
} // namespace

// The default pipeline's mesh of two balls sharing an interface disc inside a third
// (stair-step, fair, decimate, TetGen keeping the surface): the worst tets are caps with all
// four nodes on the surface and tets on thin surface triangles, which only edge splits reach;
// nodes on the junction circle slide along it. Every surface node, old or new, must stay on
// the input surface, the interfaces stay shared, and the volumes stay.
TEST(MeshImprovement, FullSplitsEdgesAndSlidesJunctionNodes)
{
  PhantomParams pp;
  pp.type = PhantomType::Balls;
  pp.dims = { 40, 40, 40 };
  const SurfaceMesh s = decimate(fair(stair_step_surface(make_phantom(pp), {}), {}), {});
  TetrahedralizeParams tp;
  tp.keep_boundary = true;
  tp.interior_edge_factor = 1.6;
  const VolumeMesh m = tetrahedralize(s, tp);
  ImproveReport r;
  // Junction nodes slide where their curve and sheets bend by less than the crease angle: the
  // junction circle of these small balls bends by more than the default 10 degrees.
  ImproveParams ip;
  ip.crease_angle = 25;
  const VolumeMesh o = improve_mesh(m, ip, &r);
  EXPECT_EQ(count_inverted(o), 0);
  EXPECT_GT(r.edge_splits, 0) << "the caps are split";
  const auto qm = summarize_quality(mesh_quality(m), {}),
             qo = summarize_quality(mesh_quality(o), {});
  const double sjBefore = qm[0].minimum, sjAfter = qo[0].minimum;
  const double dihBefore = qm[4].minimum, dihAfter = qo[4].minimum;
  std::printf("balls 40^3: %lld -> %lld tets, %lld edge splits; min SJ %.3f -> %.3f, min "
              "dihedral %.1f -> %.1f degrees\n",
    (long long)m.cell_count(), (long long)o.cell_count(), (long long)r.edge_splits, sjBefore,
    sjAfter, dihBefore, dihAfter);
  EXPECT_GT(sjAfter, 0.15);
  EXPECT_GT(dihAfter, 12.0);
  // Surface nodes on the input surface (to 1e-9 of the bounding box).
  const auto inTris = surface_triangles(m);
  const auto outTris = surface_triangles(o);
  double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
  for (int64_t v = 0; v < m.point_count(); ++v)
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = std::min(lo[a], m.points[size_t(3 * v + a)]);
      hi[a] = std::max(hi[a], m.points[size_t(3 * v + a)]);
    }
  const double diag =
    std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
              (hi[2] - lo[2]) * (hi[2] - lo[2]));
  std::vector<char> onSurface(size_t(o.point_count()), 0);
  for (const auto& t : outTris)
    for (int64_t v : t)
      onSurface[size_t(v)] = 1;
  double worst = 0;
  for (int64_t v = 0; v < o.point_count(); ++v)
  {
    if (!onSurface[size_t(v)])
      continue;
    worst = std::max(worst, distance_to(m, inTris, point(o, v)));
  }
  EXPECT_LE(worst, 1e-9 * diag) << "a surface node left the input surface";
  // Nodes of three materials (the junction circle: balls 2, 3 and the outer ball 1) moved.
  std::vector<std::set<int32_t>> mats(size_t(m.point_count()));
  for (int64_t c = 0; c < m.cell_count(); ++c)
    for (int k = 0; k < 4; ++k)
      mats[size_t(m.cells[size_t(4 * c + k)])].insert(m.material[size_t(c)]);
  int64_t junctionMoved = 0;
  for (int64_t v = 0; v < m.point_count(); ++v)
    junctionMoved += mats[size_t(v)].size() >= 3 && point(o, v) != point(m, v);
  EXPECT_GT(junctionMoved, 0) << "junction-curve nodes slide along their curve";
  // Volumes per material: sliding changes them only slightly, splits not at all.
  const auto v0 = material_volumes(m), v1 = material_volumes(o);
  for (const auto& kv : v0)
    EXPECT_NEAR(v1.at(kv.first), kv.second, 0.01 * kv.second) << "material " << kv.first;
  // Deterministic.
  const VolumeMesh again = improve_mesh(m, ip);
  EXPECT_EQ(again.points, o.points);
  EXPECT_EQ(again.cells, o.cells);
}

// The derivatives behind the Newton steps of shape optimisation: the value is the inverse mean
// ratio to the power, the gradient and Hessian agree with central differences, for each corner
// of a few tets (regular, flat-ish, needle-like) and for powers 1 and 4.
TEST(MeshImprovement, NewtonDerivativesMatchFiniteDifferences)
{
  const double tets[3][4][3] = {
    { { 0, 0, 0 }, { 1, 0, 0 }, { 0.5, 0.8660254, 0 }, { 0.5, 0.2886751, 0.8164966 } },
    { { 0, 0, 0 }, { 1.2, 0.1, 0 }, { 0.3, 0.9, 0.05 }, { 0.4, 0.3, 0.15 } },
    { { 0.1, 0, 0 }, { 0.3, 0.2, 0 }, { 0, 0.25, 0.05 }, { 0.15, 0.1, 2.0 } },
  };
  for (const auto& t : tets)
    for (int which = 0; which < 4; ++which)
      for (int power : { 1, 4 })
      {
        SCOPED_TRACE("corner " + std::to_string(which) + " power " + std::to_string(power));
        double p[4][3];
        std::copy(&t[0][0], &t[0][0] + 12, &p[0][0]);
        double g[3], H[6];
        const double f = tet_inverse_mean_ratio_power_hessian(p, which, power, g, H);
        ASSERT_TRUE(std::isfinite(f));
        EXPECT_NEAR(f, std::pow(1.0 / tet_mean_ratio(p), power), 1e-9 * f);
        // Central differences of the value (gradient) and of the gradient (Hessian).
        const double h = 1e-5;
        double num_g[3], num_H[3][3];
        for (int a = 0; a < 3; ++a)
        {
          double q[4][3], gp[3], gm[3], Hd[6];
          std::copy(&p[0][0], &p[0][0] + 12, &q[0][0]);
          q[which][a] = p[which][a] + h;
          const double fp = tet_inverse_mean_ratio_power_hessian(q, which, power, gp, Hd);
          q[which][a] = p[which][a] - h;
          const double fm = tet_inverse_mean_ratio_power_hessian(q, which, power, gm, Hd);
          num_g[a] = (fp - fm) / (2 * h);
          for (int b = 0; b < 3; ++b)
            num_H[a][b] = (gp[b] - gm[b]) / (2 * h);
        }
        double scale = 0;
        for (int a = 0; a < 3; ++a)
          scale = std::max(scale, std::abs(g[a]));
        for (int a = 0; a < 3; ++a)
          EXPECT_NEAR(g[a], num_g[a], 1e-5 * (1 + scale)) << "gradient " << a;
        static const int ia[6] = { 0, 0, 0, 1, 1, 2 }, ib[6] = { 0, 1, 2, 1, 2, 2 };
        double hs = 0;
        for (double x : H)
          hs = std::max(hs, std::abs(x));
        for (int k = 0; k < 6; ++k)
          EXPECT_NEAR(H[k], num_H[ia[k]][ib[k]], 1e-5 * (1 + hs)) << "hessian " << k;
        // Convex in the corner: the Hessian is positive semidefinite (its diagonal and leading
        // minors non-negative, within rounding).
        EXPECT_GE(H[0], -1e-9 * hs);
        EXPECT_GE(H[0] * H[3] - H[1] * H[1], -1e-9 * hs * hs);
      }
}

// The radix sorts give std::sort's order: plain keys (with duplicates, keys differing only in
// high, only in low or in all digits, and digits every key shares), (key, index) pairs, and
// std::stable_sort's for records with a key function.
TEST(RadixSort, EqualsStdSort)
{
  std::mt19937_64 rng(7);
  for (int shape = 0; shape < 5; ++shape)
    for (size_t n : { size_t(0), size_t(1), size_t(2), size_t(1000), size_t(70000) })
    {
      std::vector<uint64_t> keys(n);
      for (auto& k : keys)
      {
        const uint64_t r = rng();
        switch (shape)
        {
          case 0:
            k = r;
            break; // all 64 bits
          case 1:
            k = r % 37;
            break; // many duplicates
          case 2:
            k = (r & 0xffff000000000000ull) | 0x1234;
            break; // high digit only
          case 3:
            k = (r & 0x7fffffffffffffffull) >> 1;
            break; // 62 bits (Morton-like)
          default:
            k = 0xabcdull << 32 | (r & 0xffff0000ull);
            break; // one middle digit
        }
      }
      std::vector<uint64_t> expect = keys;
      std::sort(expect.begin(), expect.end());
      std::vector<uint64_t> got = keys;
      biomesh::radix_sort(got);
      EXPECT_EQ(got, expect) << "shape " << shape << ", n " << n;

      std::vector<std::pair<uint64_t, int64_t>> pairs(n);
      for (size_t i = 0; i < n; ++i)
        pairs[i] = { keys[i], int64_t(i) };
      std::vector<std::pair<uint64_t, int64_t>> expectPairs = pairs;
      std::sort(expectPairs.begin(), expectPairs.end());
      std::vector<std::pair<uint64_t, int64_t>> again = pairs, scratch(3, { 1, 2 });
      biomesh::radix_sort_by_first(pairs);
      EXPECT_EQ(pairs, expectPairs) << "shape " << shape << ", n " << n;
      biomesh::radix_sort_by_first(again, &scratch); // with a caller's buffer
      EXPECT_EQ(again, expectPairs) << "shape " << shape << ", n " << n << " (scratch)";

      // Records sorted by a key function, stably (as the surface classification sorts its
      // edge uses): equal keys keep their input order.
      struct Rec
      {
        uint32_t a, b;
        int64_t at;
        bool operator==(const Rec& o) const { return a == o.a && b == o.b && at == o.at; }
      };
      std::vector<Rec> recs(n);
      for (size_t i = 0; i < n; ++i)
        recs[i] = { uint32_t(keys[i] >> 40), uint32_t(keys[i] % 5), int64_t(i) };
      std::vector<Rec> expectRecs = recs;
      std::stable_sort(expectRecs.begin(), expectRecs.end(),
        [](const Rec& x, const Rec& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
      biomesh::stable_radix_sort_by(recs, [](const Rec& r) { return uint64_t(r.a) << 32 | r.b; });
      EXPECT_TRUE(recs == expectRecs) << "shape " << shape << ", n " << n << " (records)";
    }
}

// The envelope: where sliding within the surface does not lift the worst tets, the worst-cell
// passes move surface nodes (junction curves and corners too) off the input surface, but never
// further than the envelope, and outer-boundary nodes outwards only where the background is
// clear. On a random label volume
// (junctions of 3-4 materials everywhere) the worst tets get better, the mesh stays valid and
// conforming, and volumes and voxel agreement stay.
TEST(MeshImprovement, EnvelopeMovesSurfaceNodesOffTheSurfaceWithinItOnly)
{
  PhantomParams pp;
  pp.type = PhantomType::Random;
  pp.dims = { 32, 32, 32 };
  pp.seed = 1;
  const LabelVolume labels = make_phantom(pp);
  const SurfaceMesh s = decimate(fair(stair_step_surface(labels, {}), {}), {});
  TetrahedralizeParams tp;
  tp.keep_boundary = true;
  tp.interior_edge_factor = 1.6;
  const VolumeMesh m = tetrahedralize(s, tp);
  const double voxel = std::min({ labels.spacing[0], labels.spacing[1], labels.spacing[2] });
  ImproveParams off, on;
  on.surface_envelope = 0.25 * voxel;
  ImproveReport r0, r1, r2;
  const VolumeMesh o0 = improve_mesh(m, off, &r0);
  vtkSMPTools::SetBackend("STDThread");
  vtkSMPTools::Initialize(1);
  const VolumeMesh o1 = improve_mesh(m, on, &r1);
  // The worst-cell moves run in colours with the envelope budget applied in order: the same
  // mesh on any thread count.
  vtkSMPTools::Initialize(2);
  const VolumeMesh o2 = improve_mesh(m, on, &r2);
  EXPECT_EQ(o1.points, o2.points);
  EXPECT_EQ(o1.cells, o2.cells);
  EXPECT_EQ(r1.envelope_moves, r2.envelope_moves);
  EXPECT_EQ(r0.envelope_moves, 0);
  EXPECT_GT(r1.envelope_moves, 0);
  EXPECT_LE(r1.envelope_max_offset, on.surface_envelope * (1 + 1e-9));
  const auto q0 = summarize_quality(mesh_quality(o0), {}),
             q1 = summarize_quality(mesh_quality(o1), {});
  std::printf("random 32^3: min SJ %.4f -> %.4f, min dihedral %.2f -> %.2f degrees with the "
              "envelope (%lld moves, largest offset %.3f voxel)\n",
    q0[0].minimum, q1[0].minimum, q0[4].minimum, q1[4].minimum, (long long)r1.envelope_moves,
    r1.envelope_max_offset / voxel);
  EXPECT_GT(q1[0].minimum, q0[0].minimum) << "the worst scaled Jacobian gets better";
  EXPECT_GE(q1[4].minimum, q0[4].minimum) << "the smallest dihedral angle does not get worse";
  // Valid, conforming, labels and volumes kept.
  const TetMeshCheck c = check_tet_mesh(o1, labels);
  EXPECT_EQ(c.non_positive, 0);
  EXPECT_EQ(c.overshared_faces, 0);
  EXPECT_GE(double(c.voxels_agree), 0.99 * double(c.voxels_checked));
  const auto v0 = material_volumes(o0), v1 = material_volumes(o1);
  for (const auto& kv : v0)
    EXPECT_NEAR(v1.at(kv.first), kv.second, 0.005 * kv.second) << "material " << kv.first;
  // Every input node on the surface ends within the envelope of the input surface; outer
  // boundary nodes move outwards only where the background outside them is clear, so the
  // final outer boundary does not touch itself.
  const auto inTris = surface_triangles(m);
  SurfaceMesh boundary;
  boundary.points = m.points;
  std::vector<int64_t> boundaryFaces;
  {
    static const int tf[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
    std::map<std::array<int64_t, 3>, std::vector<std::array<int64_t, 3>>> faces;
    for (int64_t t = 0; t < m.cell_count(); ++t)
      for (const auto& f : tf)
      {
        std::array<int64_t, 3> o{ m.cells[size_t(4 * t + f[0])], m.cells[size_t(4 * t + f[1])],
          m.cells[size_t(4 * t + f[2])] };
        std::array<int64_t, 3> k = o;
        std::sort(k.begin(), k.end());
        faces[k].push_back(o);
      }
    for (const auto& kv : faces)
      if (kv.second.size() == 1)
      {
        boundaryFaces.push_back(boundary.face_count());
        boundary.faces.insert(boundary.faces.end(), kv.second[0].begin(), kv.second[0].end());
        boundary.materials.insert(boundary.materials.end(), { 0, 1 });
      }
  }
  std::vector<char> onSurface(size_t(m.point_count()), 0), onBoundary(size_t(m.point_count()), 0);
  for (const auto& t : inTris)
    for (int64_t v : t)
      onSurface[size_t(v)] = 1;
  for (int64_t f : boundaryFaces)
    for (int i = 0; i < 3; ++i)
      onBoundary[size_t(boundary.faces[size_t(3 * f + i)])] = 1;
  double worst = 0;
  int64_t offSurface = 0, outwards = 0;
  for (int64_t v = 0; v < m.point_count(); ++v)
  {
    if (!onSurface[size_t(v)] || point(o1, v) == point(m, v))
      continue;
    const geom::V3 x = point(o1, v);
    const double d = distance_to(m, inTris, x);
    worst = std::max(worst, d);
    if (d > 1e-9 * voxel)
    {
      ++offSurface;
      outwards += onBoundary[size_t(v)] && winding_number(boundary, boundaryFaces, x) < 0.5;
    }
  }
  EXPECT_GT(offSurface, 0);
  std::printf("%lld surface nodes off the surface, %lld of them outside the input boundary\n",
    (long long)offSurface, (long long)outwards);
  {
    SurfaceMesh after = boundary;
    after.points = o1.points;
    EXPECT_TRUE(find_intersections(after).empty()) << "the outer boundary touches itself";
  }
  EXPECT_LE(worst, on.surface_envelope * (1 + 1e-9)) << "a node left the envelope";
  // Off by default: the same mesh as before the envelope existed (nodes on the surface).
  EXPECT_EQ(improve_mesh(m, off).points, o0.points);
  // Refused: a negative or non-finite envelope.
  ImproveParams bad;
  bad.surface_envelope = -1;
  expect_invalid_input([&] { improve_mesh(m, bad); }, "SurfaceEnvelope", "a negative envelope");
}

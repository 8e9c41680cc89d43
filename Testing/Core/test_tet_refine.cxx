#include <gtest/gtest.h>

#include <map>
#include <set>

#include "errors.h"
#include "improve_mesh.h"
#include "memory_budget.h"
#include "phantom.h"
#include "quality.h"
#include "stair_step_surface.h"
#include "test_helpers.h"
#include "tet_refine.h"
#include "tetrahedralize.h"

using namespace biomesh;
using namespace biomesh::test;

namespace
{
struct Torso
{
  LabelVolume v;
  VolumeMesh tets;
  Torso()
  {
    PhantomParams pp;
    pp.dims = { 24, 22, 20 };
    v = make_phantom(pp);
    tets = tetrahedralize(stair_step_surface(v, {}), {});
  }
};
const Torso& torso()
{
  static const Torso t;
  return t;
}

std::map<int32_t, double> volumes(const VolumeMesh& m)
{
  std::map<int32_t, double> r;
  for (int64_t t = 0; t < m.cell_count(); ++t)
  {
    const int64_t* q = m.cells.data() + 4 * t;
    r[m.material[size_t(t)]] += tet_signed_volume(m.points.data() + 3 * q[0],
      m.points.data() + 3 * q[1], m.points.data() + 3 * q[2], m.points.data() + 3 * q[3]);
  }
  return r;
}
} // namespace

TEST(RefineTet, MaterialRefinedConformingVolumesAndInterfacesKept)
{
  const Torso& T = torso();
  TetRefineParams p;
  p.materials = { 3 }; // the heart
  TetRefineReport rep;
  const VolumeMesh r = refine_tets(T.tets, p, &rep);
  std::printf("refine heart: %lld -> %lld tets, %lld marked, %lld bisections\n",
    (long long)rep.cells_in, (long long)rep.cells_out, (long long)rep.marked,
    (long long)rep.bisections);
  EXPECT_GT(rep.marked, 0);
  int64_t before3 = 0, after3 = 0;
  for (int32_t l : T.tets.material)
    before3 += l == 3;
  for (int32_t l : r.material)
    after3 += l == 3;
  EXPECT_GE(after3, 8 * before3) << "one level: every heart tet split at least 8-fold";
  const TetMeshCheck c = check_tet_mesh(r, T.v);
  EXPECT_EQ(c.non_positive, 0);
  EXPECT_EQ(c.overshared_faces, 0) << "no face in three tets";
  EXPECT_EQ(c.bad_interface_faces, 0) << "interfaces stay on the voxel faces";
  EXPECT_EQ(c.bad_boundary_faces, 0);
  EXPECT_EQ(c.voxels_agree, c.voxels_checked);
  const auto v0 = volumes(T.tets), v1 = volumes(r);
  for (const auto& kv : v0)
    EXPECT_NEAR(v1.at(kv.first), kv.second, 1e-9 * kv.second) << "material " << kv.first;
  // One level halves the longest edge of every marked tet.
  {
    std::vector<int64_t> parent;
    const VolumeMesh r2 = refine_tets(T.tets, p, nullptr, {}, &parent);
    ASSERT_EQ(parent.size(), size_t(r2.cell_count()));
    auto longest = [](const VolumeMesh& m, int64_t t)
    {
      double best = 0;
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j)
        {
          double d = 0;
          for (int k = 0; k < 3; ++k)
            d += std::pow(m.points[size_t(3 * m.cells[size_t(4 * t + i)] + k)] -
                            m.points[size_t(3 * m.cells[size_t(4 * t + j)] + k)],
              2);
          best = std::max(best, d);
        }
      return std::sqrt(best);
    };
    double worst = 0;
    for (int64_t t = 0; t < r2.cell_count(); ++t)
      if (T.tets.material[size_t(parent[size_t(t)])] == 3)
        worst = std::max(worst, longest(r2, t) / longest(T.tets, parent[size_t(t)]));
    std::printf("heart tets: longest edge of a piece / its parent's at most %.4f\n", worst);
    EXPECT_LE(worst, 0.5 + 1e-9);
  }
  // Conforming: every face is in one or two tets, and a face in one tet lies on the outer
  // boundary (checked by check_tet_mesh's bad_boundary_faces); hanging nodes would leave a
  // face of one tet inside the mesh, which that check counts as a bad boundary face.
  // Deterministic.
  const VolumeMesh again = refine_tets(T.tets, p);
  EXPECT_EQ(again.cells, r.cells);
  EXPECT_EQ(again.points, r.points);
  // Quality does not collapse: longest-edge bisection keeps a bounded number of shapes.
  double minSJ = 1, minSJ0 = 1;
  for (const auto& m : mesh_quality(T.tets))
    minSJ0 = std::min(minSJ0, m.scaled_jacobian);
  for (const auto& m : mesh_quality(r))
    minSJ = std::min(minSJ, m.scaled_jacobian);
  std::printf("min scaled Jacobian %.4f -> %.4f\n", minSJ0, minSJ);
  EXPECT_GT(minSJ, 0.1 * minSJ0);
}

TEST(RefineTet, NearPointsLevelsMarksAndBadInput)
{
  const Torso& T = torso();
  TetRefineParams p;
  p.near = { { 12, 11, 10, 2.5 } };
  p.levels = 2;
  TetRefineReport rep;
  const VolumeMesh r = refine_tets(T.tets, p, &rep);
  EXPECT_GT(rep.cells_out, rep.cells_in + 40 * rep.marked);
  EXPECT_EQ(check_tet_mesh(r, T.v).overshared_faces, 0);
  EXPECT_EQ(count_inverted(r), 0);
  // Explicit marks.
  TetRefineParams m;
  m.marked.assign(size_t(T.tets.cell_count()), 0);
  m.marked[0] = 1;
  const VolumeMesh one = refine_tets(T.tets, m);
  EXPECT_GT(one.cell_count(), T.tets.cell_count());
  EXPECT_EQ(check_tet_mesh(one, T.v).bad_boundary_faces, 0);
  // Nothing marked or zero levels: unchanged.
  EXPECT_EQ(refine_tets(T.tets, {}).cells, T.tets.cells);
  // Bad input.
  TetRefineParams bad;
  bad.levels = 9;
  EXPECT_THROW(refine_tets(T.tets, bad), InvalidInputError);
  bad = {};
  bad.marked = { 1 };
  EXPECT_THROW(refine_tets(T.tets, bad), InvalidInputError);
  bad = {};
  bad.near = { { 0, 0, 0, -1 } };
  EXPECT_THROW(refine_tets(T.tets, bad), InvalidInputError);
  VolumeMesh hex;
  hex.verts_per_cell = 8;
  EXPECT_THROW(refine_tets(hex, {}), InvalidInputError);
  VolumeMesh broken = T.tets;
  broken.cells[0] = broken.point_count() + 5;
  EXPECT_THROW(refine_tets(broken, {}), InvalidInputError);
  // Degenerate: a tet using a node twice is refused; a flat tet is refined without crashing.
  VolumeMesh collapsed = T.tets;
  collapsed.cells[1] = collapsed.cells[0];
  EXPECT_THROW(refine_tets(collapsed, {}), InvalidInputError);
  VolumeMesh flat;
  flat.points = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0 };
  flat.cells = { 0, 1, 2, 3 };
  flat.material = { 1 };
  TetRefineParams flatParams;
  flatParams.materials = { 1 };
  EXPECT_NO_THROW(refine_tets(flat, flatParams));
  // Refinement that would exceed the memory budget is refused before allocating.
  TetRefineParams big;
  big.materials = { 1 };
  big.levels = 8;
  set_memory_limit_bytes(int64_t(256) << 20);
  EXPECT_THROW(refine_tets(T.tets, big), MemoryLimitError);
  set_memory_limit_bytes(0);
  // A sphere outside the mesh: the message gives the mesh's bounds.
  TetRefineParams away;
  away.near = { { 500, 500, 500, 1 } };
  expect_invalid_input([&] { refine_tets(T.tets, away); }, "bounds", "a sphere outside the mesh");
}

namespace
{
double longest_edge(const VolumeMesh& m, int64_t t)
{
  double best = 0;
  const int64_t* q = m.cells.data() + 4 * t;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
    {
      double d = 0;
      for (int k = 0; k < 3; ++k)
        d += std::pow(m.points[size_t(3 * q[i] + k)] - m.points[size_t(3 * q[j] + k)], 2);
      best = std::max(best, std::sqrt(d));
    }
  return best;
}
} // namespace

TEST(Electrodes, SizeInSpheresGradedNodesAndCount)
{
  const Torso& T = torso();
  const SurfaceMesh s = stair_step_surface(T.v, {});
  TetrahedralizeParams p;
  p.electrodes = { { 12.2, 11.1, 10.3, 2.0, 0.5 }, { 7.3, 11.2, 9.6, 1.5, 0.5 } };
  TetrahedralizeReport rep;
  const VolumeMesh m = tetrahedralize(s, p, &rep);
  const VolumeMesh plain = tetrahedralize(s, {});
  std::printf("electrodes: %lld tets (without electrodes %lld; uniform mesh of size 0.5 about "
              "%.0f), %lld tets in "
              "the spheres, longest edge %.3f of the size, %d bisection rounds\n",
    (long long)m.cell_count(), (long long)plain.cell_count(), rep.uniform_equivalent_tets,
    (long long)rep.electrode_tets, rep.electrode_max_edge_ratio, rep.electrode_bisection_rounds);
  EXPECT_GT(rep.electrode_tets, 100);
  EXPECT_LE(rep.electrode_max_edge_ratio, 1.0 + 1e-9);
  EXPECT_LT(double(m.cell_count()), 0.5 * rep.uniform_equivalent_tets);
  // Every tet with a node in a sphere has edges no longer than the size (checked here, not
  // only in the report).
  for (int64_t t = 0; t < m.cell_count(); ++t)
    for (int i = 0; i < 4; ++i)
    {
      const double* x = m.points.data() + 3 * m.cells[size_t(4 * t + i)];
      for (const auto& e : p.electrodes)
        if (std::pow(x[0] - e.x, 2) + std::pow(x[1] - e.y, 2) + std::pow(x[2] - e.z, 2) <=
            e.radius * e.radius)
          ASSERT_LE(longest_edge(m, t), e.size * (1 + 1e-9)) << "tet " << t;
    }
  // Electrode positions are nodes.
  for (const auto& e : p.electrodes)
  {
    bool found = false;
    for (int64_t i = 0; i < m.point_count() && !found; ++i)
      found = m.points[size_t(3 * i)] == e.x && m.points[size_t(3 * i + 1)] == e.y &&
              m.points[size_t(3 * i + 2)] == e.z;
    EXPECT_TRUE(found) << "electrode at " << e.x << "," << e.y << "," << e.z;
  }
  // Conforming, labels and volumes as without electrodes.
  const TetMeshCheck c = check_tet_mesh(m, T.v);
  EXPECT_EQ(c.overshared_faces, 0);
  EXPECT_EQ(c.bad_boundary_faces, 0);
  EXPECT_EQ(count_inverted(m), 0);
  const auto va = volumes(m), vb = volumes(plain);
  for (const auto& kv : vb)
    EXPECT_NEAR(va.at(kv.first), kv.second, 1e-9 * kv.second) << "material " << kv.first;
  // Grading: the tets' size follows the sizing field, so across every face the longest edges
  // of the two tets differ by a bounded factor, and the size far away is untouched.
  // Longest-edge ratios across every interior face, sorted.
  auto face_ratios = [](const VolumeMesh& v)
  {
    std::map<std::array<int64_t, 3>, int64_t> faceTet;
    std::vector<double> r;
    for (int64_t t = 0; t < v.cell_count(); ++t)
      for (int f = 0; f < 4; ++f)
      {
        std::array<int64_t, 3> k;
        for (int i = 0, j = 0; i < 4; ++i)
          if (i != f)
            k[size_t(j++)] = v.cells[size_t(4 * t + i)];
        std::sort(k.begin(), k.end());
        auto it = faceTet.find(k);
        if (it == faceTet.end())
          faceTet.emplace(k, t);
        else
        {
          const double a = longest_edge(v, t), b = longest_edge(v, it->second);
          r.push_back(std::max(a, b) / std::min(a, b));
        }
      }
    std::sort(r.begin(), r.end());
    return r;
  };
  const std::vector<double> ratios = face_ratios(m);
  const double worst = ratios.back(), p99 = ratios[size_t(0.99 * double(ratios.size()))];
  const double plainWorst = face_ratios(plain).back();
  std::printf("neighbour longest-edge ratio: max %.2f, 99th percentile %.2f (gradation %.2f; the "
              "mesh without "
              "electrodes: max %.2f)\n",
    worst, p99, p.gradation, plainWorst);
  EXPECT_LE(p99, 2.0);
  EXPECT_LE(worst, std::max(3.0, 1.1 * plainWorst));
  // The local size at each node (mean length of its edges): along every edge of the graded
  // zone (outside the spheres, within 6 sizes of them) the two ends' sizes differ by at most
  // about as much as in TetGen's own mesh (the same statistic without electrodes: 99th
  // percentile within 1.25x, maximum within 1.4x of it), and by at most the gradation on
  // average.
  auto node_size_ratios = [&](const VolumeMesh& v, bool zoneOnly)
  {
    std::vector<double> sum(size_t(v.point_count()), 0.0);
    std::vector<int> cnt(size_t(v.point_count()), 0);
    std::set<std::pair<int64_t, int64_t>> edges;
    for (int64_t t = 0; t < v.cell_count(); ++t)
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j)
        {
          const int64_t a = v.cells[size_t(4 * t + i)], b = v.cells[size_t(4 * t + j)];
          edges.insert({ std::min(a, b), std::max(a, b) });
        }
    for (const auto& e : edges)
    {
      double d = 0;
      for (int k = 0; k < 3; ++k)
        d += std::pow(v.points[size_t(3 * e.first + k)] - v.points[size_t(3 * e.second + k)], 2);
      d = std::sqrt(d);
      sum[size_t(e.first)] += d;
      sum[size_t(e.second)] += d;
      ++cnt[size_t(e.first)];
      ++cnt[size_t(e.second)];
    }
    std::vector<double> r;
    for (const auto& e : edges)
    {
      const double* x = v.points.data() + 3 * e.first;
      bool inZone = false;
      for (const auto& el : p.electrodes)
      {
        const double d =
          std::sqrt(std::pow(x[0] - el.x, 2) + std::pow(x[1] - el.y, 2) + std::pow(x[2] - el.z, 2));
        inZone |= d > el.radius && d < el.radius + 6 * el.size;
      }
      if (zoneOnly && !inZone)
        continue;
      const double ha = sum[size_t(e.first)] / cnt[size_t(e.first)],
                   hb = sum[size_t(e.second)] / cnt[size_t(e.second)];
      r.push_back(std::max(ha, hb) / std::min(ha, hb));
    }
    std::sort(r.begin(), r.end());
    return r;
  };
  const std::vector<double> zr = node_size_ratios(m, true), pr = node_size_ratios(plain, false);
  double zmean = 0;
  for (double x : zr)
    zmean += x / double(zr.size());
  std::printf("node sizes along edges of the graded zone: mean ratio %.3f, 99th percentile %.3f, "
              "max %.3f (mesh "
              "without electrodes: 99th percentile %.3f, max %.3f)\n",
    zmean, zr[size_t(0.99 * double(zr.size()))], zr.back(), pr[size_t(0.99 * double(pr.size()))],
    pr.back());
  EXPECT_LE(zmean, p.gradation);
  EXPECT_LE(zr[size_t(0.99 * double(zr.size()))], 1.25 * pr[size_t(0.99 * double(pr.size()))]);
  EXPECT_LE(zr.back(), 1.4 * pr.back());
  // Bad electrodes.
  TetrahedralizeParams bad;
  bad.electrodes = { { 12, 11, 10, -1, 0.5 } };
  EXPECT_THROW(tetrahedralize(s, bad), InvalidInputError);
  bad.electrodes = { { 12, 11, 10, 1, 0.5 } };
  bad.gradation = 1.0;
  EXPECT_THROW(tetrahedralize(s, bad), InvalidInputError);
  bad = {};
  bad.electrodes = { { -50, 11, 10, 1, 0.5 } };
  expect_invalid_input(
    [&] { tetrahedralize(s, bad); }, "outside every material", "an electrode outside the body");
}

TEST(MaterialSizes, RefinedAndGradedIntoNeighbours)
{
  const Torso& T = torso();
  const SurfaceMesh s = stair_step_surface(T.v, {});
  const VolumeMesh plain = tetrahedralize(s, {});
  TetrahedralizeParams p;
  p.size_per_material[3] = 0.6; // the heart
  const VolumeMesh m = tetrahedralize(s, p);
  // Mean longest edge per material, and of the body's tets next to the heart against the rest.
  auto mean_edge = [](const VolumeMesh& v, int32_t label)
  {
    double sum = 0;
    int64_t n = 0;
    for (int64_t t = 0; t < v.cell_count(); ++t)
      if (v.material[size_t(t)] == label)
      {
        sum += longest_edge(v, t);
        ++n;
      }
    return n ? sum / double(n) : 0.0;
  };
  const double heart0 = mean_edge(plain, 3), heart1 = mean_edge(m, 3);
  std::printf("heart size 0.6: %lld -> %lld tets; heart mean longest edge %.3f -> %.3f\n",
    (long long)plain.cell_count(), (long long)m.cell_count(), heart0, heart1);
  EXPECT_LT(heart1, 0.7 * heart0);
  EXPECT_LT(heart1, 1.2);
  std::set<int64_t> heartNodes;
  for (int64_t t = 0; t < m.cell_count(); ++t)
    if (m.material[size_t(t)] == 3)
      heartNodes.insert(m.cells.begin() + 4 * t, m.cells.begin() + 4 * t + 4);
  double nearSum = 0, farSum = 0;
  int64_t nearN = 0, farN = 0;
  for (int64_t t = 0; t < m.cell_count(); ++t)
  {
    if (m.material[size_t(t)] == 3)
      continue;
    bool touches = false;
    for (int i = 0; i < 4; ++i)
      touches |= heartNodes.count(m.cells[size_t(4 * t + i)]) > 0;
    (touches ? nearSum : farSum) += longest_edge(m, t);
    (touches ? nearN : farN) += 1;
  }
  std::printf("other materials: tets touching the heart mean longest edge %.3f, the rest %.3f\n",
    nearSum / double(nearN), farSum / double(farN));
  EXPECT_LT(nearSum / double(nearN), 0.8 * farSum / double(farN))
    << "the size grades into the neighbours";
  EXPECT_EQ(check_tet_mesh(m, T.v).overshared_faces, 0);
  const auto va = volumes(m), vb = volumes(plain);
  for (const auto& kv : vb)
    EXPECT_NEAR(va.at(kv.first), kv.second, 1e-9 * kv.second) << "material " << kv.first;
  TetrahedralizeParams bad;
  bad.size_per_material[3] = -1;
  EXPECT_THROW(tetrahedralize(s, bad), InvalidInputError);
}

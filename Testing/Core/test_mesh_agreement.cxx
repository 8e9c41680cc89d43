// Label agreement: every voxel centre gets the smallest label of the tets containing it
// (background when none), decided by the four sub-tet volumes. The fast plane test must give
// exactly the determinants' decisions, also for centres on faces, edges and corners of tets
// (a Kuhn grid whose nodes and faces pass through voxel centres) and in general position
// (the same grid with its inner nodes moved).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "mesh_agreement.h"

using namespace biomesh;

namespace
{
// n^3 unit cubes, six tets each (Kuhn), material by octant: 1..8.
VolumeMesh kuhn_grid(int n, double jitter, unsigned seed)
{
  VolumeMesh m;
  m.verts_per_cell = 4;
  auto id = [n](int i, int j, int k) { return int64_t(i + (n + 1) * (j + (n + 1) * k)); };
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i)
      {
        const bool inner = i > 0 && j > 0 && k > 0 && i < n && j < n && k < n;
        m.points.push_back(i + (inner ? u(rng) : 0.0));
        m.points.push_back(j + (inner ? u(rng) : 0.0));
        m.points.push_back(k + (inner ? u(rng) : 0.0));
      }
  static const int perm[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 },
    { 2, 1, 0 } };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        for (const auto& p : perm)
        {
          int c[3] = { i, j, k };
          std::array<int64_t, 4> t;
          t[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s)
          {
            ++c[p[s]];
            t[size_t(s + 1)] = id(c[0], c[1], c[2]);
          }
          m.cells.insert(m.cells.end(), t.begin(), t.end());
          m.material.push_back(1 + (2 * i >= n) + 2 * (2 * j >= n) + 4 * (2 * k >= n));
        }
  return m;
}

// The reference: the determinant test for every voxel against every tet.
std::vector<int32_t> brute_force(const VolumeMesh& m, const LabelVolume& v, int32_t background)
{
  std::vector<int32_t> found(size_t(v.voxel_count()), std::numeric_limits<int32_t>::max());
  for (int64_t t = 0; t < m.cell_count(); ++t)
  {
    const double* p[4];
    for (int i = 0; i < 4; ++i)
      p[i] = m.points.data() + 3 * m.cells[size_t(4 * t + i)];
    const double vol = tet_signed_volume(p[0], p[1], p[2], p[3]);
    const double tol = -1e-12 * std::abs(vol), s = vol > 0 ? 1.0 : -1.0;
    for (int64_t k = 0; k < v.dims[2]; ++k)
      for (int64_t j = 0; j < v.dims[1]; ++j)
        for (int64_t i = 0; i < v.dims[0]; ++i)
        {
          const double x[3] = { v.origin[0] + i * v.spacing[0], v.origin[1] + j * v.spacing[1],
            v.origin[2] + k * v.spacing[2] };
          if (s * tet_signed_volume(x, p[1], p[2], p[3]) >= tol &&
              s * tet_signed_volume(p[0], x, p[2], p[3]) >= tol &&
              s * tet_signed_volume(p[0], p[1], x, p[3]) >= tol &&
              s * tet_signed_volume(p[0], p[1], p[2], x) >= tol)
          {
            int32_t& f = found[size_t(v.index(i, j, k))];
            f = std::min(f, m.material[size_t(t)]);
          }
        }
  }
  for (int32_t& f : found)
    if (f == std::numeric_limits<int32_t>::max())
      f = background;
  return found;
}
} // namespace

TEST(LabelAgreement, EqualsTheDeterminantTestEverywhere)
{
  for (double jitter : { 0.0, 0.3 })
  {
    SCOPED_TRACE(jitter);
    const VolumeMesh m = kuhn_grid(4, jitter, 7);
    LabelVolume v;
    // Centres every half unit from -0.5 to 4.5: on nodes, edges and faces of the grid's tets,
    // and outside the mesh.
    v.dims = { 11, 11, 11 };
    v.spacing = { 0.5, 0.5, 0.5 };
    v.origin = { -0.5, -0.5, -0.5 };
    const std::vector<int32_t> ref = brute_force(m, v, 0);
    // Labels equal to the reference: any voxel decided otherwise lowers the agreement.
    v.labels = ref;
    const LabelAgreement a = label_agreement(m, v, 0);
    EXPECT_EQ(a.voxels, 11 * 11 * 11);
    EXPECT_EQ(a.agree, a.voxels);
    // And one label changed is one voxel less.
    v.labels[size_t(v.index(5, 5, 5))] = 99;
    EXPECT_EQ(label_agreement(m, v, 0).agree, a.voxels - 1);
    // Every material and the background occur (the test sees all of them).
    std::vector<int32_t> seen(ref);
    std::sort(seen.begin(), seen.end());
    seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
    EXPECT_EQ(seen.size(), 9u);
    // The same figures on the labels as uint8 and int16, read where they are (LabelView).
    const LabelAgreement c = label_agreement(m, v, 0);
    auto check = [&](auto narrowed)
    {
      using T = typename decltype(narrowed)::value_type;
      narrowed.assign(v.labels.begin(), v.labels.end());
      LabelView<T> w;
      w.labels = narrowed.data();
      w.dims = v.dims;
      w.spacing = v.spacing;
      w.origin = v.origin;
      const LabelAgreement b = label_agreement(m, w, 0);
      EXPECT_EQ(b.voxels, c.voxels);
      EXPECT_EQ(b.agree, c.agree);
      EXPECT_EQ(b.per_label, c.per_label);
      EXPECT_EQ(b.voxel_volume, c.voxel_volume);
    };
    check(std::vector<uint8_t>());
    check(std::vector<int16_t>());
  }
}

// Quality metrics as a data table (after Verdict's unit tests): element, coordinates, metric,
// expected, with a relative plus absolute tolerance.
#include <gtest/gtest.h>

#include <cmath>

#include "cell_metrics.h"
#include "quality.h"

using namespace biomesh;

namespace
{
const double kRegularDihedral = std::acos(1.0 / 3.0) * 180.0 / 3.14159265358979323846;

struct TetCase
{
  const char* name;
  double p[4][3];
  double sj, ar, shape, volume, minDihedral, maxDihedral;
};

const double s3 = std::sqrt(3.0), s6 = std::sqrt(6.0);
const TetCase kTets[] = {
  { "regular", { { 0, 0, 0 }, { 1, 0, 0 }, { 0.5, s3 / 2, 0 }, { 0.5, s3 / 6, s6 / 3 } }, 1.0, 1.0,
    1.0, std::sqrt(2.0) / 12, kRegularDihedral, kRegularDihedral },
  { "right corner", { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } }, std::sqrt(2.0) / 2,
    std::nan(""), std::nan(""), 1.0 / 6, std::atan(std::sqrt(2.0)) * 180 / 3.14159265358979323846,
    90.0 },
  { "inverted regular", { { 0, 0, 0 }, { 0.5, s3 / 2, 0 }, { 1, 0, 0 }, { 0.5, s3 / 6, s6 / 3 } },
    -1.0, std::nan(""), 0.0, -std::sqrt(2.0) / 12, kRegularDihedral, kRegularDihedral },
  { "flat (sliver)", { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 } }, 0.0, std::nan(""), 0.0,
    0.0, 0.0, 180.0 },
};

void expect_near(double got, double want, const char* what, const char* name)
{
  if (std::isnan(want))
    return;
  EXPECT_NEAR(got, want, 1e-9 + 1e-9 * std::abs(want)) << name << ": " << what;
}
} // namespace

TEST(Quality, TetTable)
{
  for (const auto& c : kTets)
  {
    const CellMetrics m = tet_metrics(c.p);
    expect_near(m.scaled_jacobian, c.sj, "scaled Jacobian", c.name);
    expect_near(m.aspect_ratio, c.ar, "aspect ratio", c.name);
    expect_near(m.shape, c.shape, "shape", c.name);
    expect_near(m.volume, c.volume, "volume", c.name);
    if (m.volume != 0)
    {
      expect_near(m.min_dihedral, c.minDihedral, "min dihedral", c.name);
      expect_near(m.max_dihedral, c.maxDihedral, "max dihedral", c.name);
    }
  }
  // The flat tet: a dihedral angle of 0 at one edge.
  const CellMetrics flat = tet_metrics(kTets[3].p);
  EXPECT_NEAR(flat.min_dihedral, 0.0, 1e-6);
}

TEST(Quality, DihedralAnglesOfASkewTetAgainstDirectComputation)
{
  const double p[4][3] = { { 0.1, 0.2, 0.0 }, { 2.0, 0.1, 0.3 }, { 0.7, 1.3, 0.2 },
    { 0.9, 0.6, 0.4 } };
  const CellMetrics m = tet_metrics(p);
  // Direct: the angle at edge (i,j) between the planes (i,j,k) and (i,j,l), measured in the
  // plane perpendicular to the edge.
  double lo = 180, hi = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
    {
      int k = -1, l = -1;
      for (int q = 0; q < 4; ++q)
        if (q != i && q != j)
          (k < 0 ? k : l) = q;
      double e[3], a[3], b[3];
      for (int d = 0; d < 3; ++d)
      {
        e[d] = p[j][d] - p[i][d];
        a[d] = p[k][d] - p[i][d];
        b[d] = p[l][d] - p[i][d];
      }
      const double ee = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
      const double ae = (a[0] * e[0] + a[1] * e[1] + a[2] * e[2]) / ee;
      const double be = (b[0] * e[0] + b[1] * e[1] + b[2] * e[2]) / ee;
      double pa[3], pb[3];
      for (int d = 0; d < 3; ++d)
      {
        pa[d] = a[d] - ae * e[d];
        pb[d] = b[d] - be * e[d];
      }
      const double c = (pa[0] * pb[0] + pa[1] * pb[1] + pa[2] * pb[2]) /
                       std::sqrt((pa[0] * pa[0] + pa[1] * pa[1] + pa[2] * pa[2]) *
                                 (pb[0] * pb[0] + pb[1] * pb[1] + pb[2] * pb[2]));
      const double ang = std::acos(c) * 180 / 3.14159265358979323846;
      lo = std::min(lo, ang);
      hi = std::max(hi, ang);
    }
  EXPECT_NEAR(m.min_dihedral, lo, 1e-9);
  EXPECT_NEAR(m.max_dihedral, hi, 1e-9);
}

TEST(Quality, UnitCubeAndSkewedHex)
{
  const double cube[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
    { 1, 0, 1 }, { 1, 1, 1 }, { 0, 1, 1 } };
  const CellMetrics m = hex_metrics(cube);
  EXPECT_NEAR(m.scaled_jacobian, 1.0, 1e-12);
  EXPECT_NEAR(m.shape, 1.0, 1e-12);
  EXPECT_NEAR(m.aspect_ratio, 1.0, 1e-12);
  EXPECT_NEAR(m.volume, 1.0, 1e-12);
  EXPECT_NEAR(m.min_dihedral, 90.0, 1e-9);
  EXPECT_NEAR(m.max_dihedral, 90.0, 1e-9);
  double sheared[8][3];
  std::copy(&cube[0][0], &cube[0][0] + 24, &sheared[0][0]);
  for (int i = 4; i < 8; ++i)
    sheared[i][0] += 1.0; // 45 degree shear
  const CellMetrics s = hex_metrics(sheared);
  EXPECT_NEAR(s.scaled_jacobian, std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(s.min_dihedral, 45.0, 1e-9);
  EXPECT_NEAR(s.max_dihedral, 135.0, 1e-9);
  EXPECT_NEAR(s.volume, 1.0, 1e-12);
}

TEST(Quality, ScaleInvariance)
{
  for (double scale : { 1e-8, 1e8 })
  {
    double p[4][3];
    for (int i = 0; i < 4; ++i)
      for (int d = 0; d < 3; ++d)
        p[i][d] = kTets[0].p[i][d] * scale;
    const CellMetrics m = tet_metrics(p);
    EXPECT_NEAR(m.scaled_jacobian, 1.0, 1e-9) << scale;
    EXPECT_NEAR(m.shape, 1.0, 1e-9) << scale;
    EXPECT_NEAR(m.aspect_ratio, 1.0, 1e-9) << scale;
    EXPECT_NEAR(m.min_dihedral, kRegularDihedral, 1e-7) << scale;
    EXPECT_NEAR(m.volume / (scale * scale * scale), std::sqrt(2.0) / 12, 1e-12) << scale;
  }
}

TEST(Quality, SummariesPerMaterialAndHistogram)
{
  VolumeMesh m;
  m.verts_per_cell = 4;
  for (const auto& c : kTets)
    for (int i = 0; i < 4; ++i)
      m.points.insert(m.points.end(), c.p[i], c.p[i] + 3);
  for (int64_t i = 0; i < 16; ++i)
    m.cells.push_back(i);
  m.material = { 5, 5, 9, 9 };
  const auto q = mesh_quality(m);
  ASSERT_EQ(q.size(), 4u);
  EXPECT_EQ(count_inverted(m), 2) << "the inverted and the flat tet";
  const auto s = summarize_quality(q, m.material);
  ASSERT_EQ(s.size(), 3 * metric_names().size());
  EXPECT_TRUE(s[0].all);
  EXPECT_EQ(s[0].metric, "ScaledJacobian");
  EXPECT_EQ(s[0].cells, 4);
  EXPECT_NEAR(s[0].minimum, -1.0, 1e-9);
  EXPECT_NEAR(s[0].maximum, 1.0, 1e-9);
  const MetricSummary& m5 = s[metric_names().size()];
  EXPECT_FALSE(m5.all);
  EXPECT_EQ(m5.material, 5);
  EXPECT_NEAR(m5.average, (1.0 + std::sqrt(0.5)) / 2, 1e-9);
  const auto h = histogram({ -1.0, 0.0, 0.5, 1.0, 0.99 }, 4, -1, 1);
  EXPECT_EQ(h, (std::vector<int64_t>{ 1, 0, 1, 3 }));
}

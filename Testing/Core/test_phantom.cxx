#include <gtest/gtest.h>

#include <queue>
#include <set>

#include "errors.h"
#include "phantom.h"
#include "test_helpers.h"

using namespace biomesh;
using namespace biomesh::test;

namespace
{
// Number of 6-connected components of a label.
int components(const LabelVolume& v, int32_t label)
{
  std::vector<char> seen(v.labels.size(), 0);
  int n = 0;
  for (int64_t start = 0; start < v.voxel_count(); ++start)
  {
    if (v.labels[size_t(start)] != label || seen[size_t(start)])
      continue;
    ++n;
    std::queue<int64_t> q;
    q.push(start);
    seen[size_t(start)] = 1;
    while (!q.empty())
    {
      const int64_t c = q.front();
      q.pop();
      const int64_t i = c % v.dims[0], j = (c / v.dims[0]) % v.dims[1],
                    k = c / (v.dims[0] * v.dims[1]);
      const int64_t nb[6][3] = { { i - 1, j, k }, { i + 1, j, k }, { i, j - 1, k }, { i, j + 1, k },
        { i, j, k - 1 }, { i, j, k + 1 } };
      for (const auto& p : nb)
      {
        if (p[0] < 0 || p[1] < 0 || p[2] < 0 || p[0] >= v.dims[0] || p[1] >= v.dims[1] ||
            p[2] >= v.dims[2])
          continue;
        const int64_t id = v.index(p[0], p[1], p[2]);
        if (v.labels[size_t(id)] == label && !seen[size_t(id)])
        {
          seen[size_t(id)] = 1;
          q.push(id);
        }
      }
    }
  }
  return n;
}

// Pairs of labels that touch across a voxel face.
std::set<std::pair<int32_t, int32_t>> contacts(const LabelVolume& v)
{
  std::set<std::pair<int32_t, int32_t>> s;
  for (int64_t k = 0; k < v.dims[2]; ++k)
    for (int64_t j = 0; j < v.dims[1]; ++j)
      for (int64_t i = 0; i < v.dims[0]; ++i)
      {
        const int32_t a = v.at(i, j, k);
        const int64_t nb[3][3] = { { i + 1, j, k }, { i, j + 1, k }, { i, j, k + 1 } };
        for (const auto& p : nb)
        {
          if (p[0] >= v.dims[0] || p[1] >= v.dims[1] || p[2] >= v.dims[2])
            continue;
          const int32_t b = v.at(p[0], p[1], p[2]);
          if (a != b)
            s.insert({ std::min(a, b), std::max(a, b) });
        }
      }
  return s;
}
} // namespace

TEST(Phantom, TorsoHasTheAdvertisedAnatomy)
{
  PhantomParams p;
  p.type = PhantomType::Torso;
  p.dims = { 64, 56, 48 };
  const LabelVolume v = make_phantom(p);
  const auto counts = voxel_counts(v);
  for (int32_t l = 0; l <= 5; ++l)
    EXPECT_GT(counts.count(l) ? counts.at(l) : 0, 0) << "label " << l;
  EXPECT_EQ(components(v, 2), 2) << "two lungs";
  EXPECT_EQ(components(v, 3), 1) << "one heart";
  const auto c = contacts(v);
  EXPECT_TRUE(c.count({ 2, 3 })) << "heart touches the lungs";
  EXPECT_TRUE(c.count({ 1, 2 }) && c.count({ 1, 3 })) << "lung-heart-tissue triple curves";
  EXPECT_TRUE(c.count({ 3, 5 }));
  EXPECT_FALSE(c.count({ 1, 5 }) || c.count({ 2, 5 }) || c.count({ 0, 5 })) << "blood inside heart";
  EXPECT_TRUE(c.count({ 1, 4 }));
  EXPECT_FALSE(c.count({ 0, 2 }) || c.count({ 0, 3 })) << "organs inside the tissue";
}

TEST(Phantom, HeartTouchesEachLung)
{
  PhantomParams p;
  p.dims = { 64, 64, 64 };
  const LabelVolume v = make_phantom(p);
  bool left = false, right = false;
  for (int64_t k = 0; k < 64; ++k)
    for (int64_t j = 0; j < 64; ++j)
      for (int64_t i = 0; i + 1 < 64; ++i)
      {
        const int32_t a = v.at(i, j, k), b = v.at(i + 1, j, k);
        if ((a == 2 && b == 3) || (a == 3 && b == 2))
          (i < 32 ? left : right) = true;
      }
  EXPECT_TRUE(left);
  EXPECT_TRUE(right);
}

TEST(Phantom, NestedSpheresMatchTheirRadii)
{
  PhantomParams p;
  p.type = PhantomType::NestedSpheres;
  p.dims = { 40, 40, 40 };
  p.spacing = { 0.5, 0.5, 0.5 };
  const LabelVolume v = make_phantom(p);
  const auto r = nested_sphere_radii(p);
  const auto counts = voxel_counts(v);
  const double pi = 3.14159265358979;
  auto ball = [&](double rr) { return 4.0 / 3.0 * pi * rr * rr * rr; };
  const double vv = v.voxel_volume();
  EXPECT_NEAR(counts.at(3) * vv, ball(r[2]), 0.08 * ball(r[2]));
  EXPECT_NEAR((counts.at(2) + counts.at(3)) * vv, ball(r[1]), 0.05 * ball(r[1]));
  EXPECT_NEAR((counts.at(1) + counts.at(2) + counts.at(3)) * vv, ball(r[0]), 0.03 * ball(r[0]));
}

TEST(Phantom, LiverHasStrayVoxelsAndIsDeterministic)
{
  PhantomParams p;
  p.type = PhantomType::Liver;
  p.dims = { 60, 50, 30 };
  p.spacing = { 0.8, 0.8, 1.5 };
  const LabelVolume a = make_phantom(p), b = make_phantom(p);
  EXPECT_EQ(a.labels, b.labels);
  const auto counts = voxel_counts(a);
  EXPECT_EQ(counts.at(3), liver_stray_voxel_count);
  EXPECT_EQ(components(a, 3), liver_stray_voxel_count);
  EXPECT_GT(counts.at(2), 0);
  p.seed = 7;
  EXPECT_NE(make_phantom(p).labels, a.labels);
}

TEST(Phantom, RejectsBadDimensions)
{
  PhantomParams p;
  p.dims = { 0, 4, 4 };
  EXPECT_THROW(make_phantom(p), InvalidInputError);
  p.dims = { 4, 4, 4 };
  p.spacing = { 1, -1, 1 };
  EXPECT_THROW(make_phantom(p), InvalidInputError);
}

TEST(Phantom, SpecParserAcceptsTheDocumentedFormsAndRefusesTheRest)
{
  PhantomParams p;
  std::string err;
  ASSERT_TRUE(parse_phantom_spec("phantom:torso", p, err)) << err;
  EXPECT_EQ(p.type, PhantomType::Torso);
  EXPECT_EQ(p.dims[0], 64);
  ASSERT_TRUE(parse_phantom_spec("phantom:liver:438x353x165:0.8x0.8x1.5", p, err)) << err;
  EXPECT_EQ(p.type, PhantomType::Liver);
  EXPECT_EQ(p.dims[1], 353);
  EXPECT_DOUBLE_EQ(p.spacing[2], 1.5);
  ASSERT_TRUE(parse_phantom_spec("phantom:balls:20", p, err)) << err;
  EXPECT_EQ(p.dims[2], 20);
  for (const char* bad :
    { "torso", "phantom:", "phantom:cube", "phantom:torso:0", "phantom:torso:12x12",
      "phantom:torso:1.5", "phantom:torso:10:0", "phantom:torso:10:inf", "phantom:torso:10:nan",
      "phantom:torso:10:1:extra", "phantom:torso:1e9", "phantom:torso:10x10x10x" })
  {
    err.clear();
    EXPECT_FALSE(parse_phantom_spec(bad, p, err)) << bad;
    EXPECT_FALSE(err.empty()) << bad;
  }
}

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <map>
#include <set>

#include "errors.h"
#include "phantom.h"
#include "test_helpers.h"

using namespace biomesh;
using namespace biomesh::test;

namespace
{
// Number of connected components of a label: 6-connected (voxels sharing a face), or with
// `corners` 26-connected (voxels sharing a face, an edge or a corner).
int components(const LabelVolume& v, int32_t label, bool corners = false)
{
  std::vector<std::array<int64_t, 3>> steps;
  for (int64_t dk = -1; dk <= 1; ++dk)
    for (int64_t dj = -1; dj <= 1; ++dj)
      for (int64_t di = -1; di <= 1; ++di)
        if ((di || dj || dk) && (corners || std::abs(di) + std::abs(dj) + std::abs(dk) == 1))
          steps.push_back({ di, dj, dk });
  std::vector<char> seen(v.labels.size(), 0);
  int n = 0;
  for (int64_t start = 0; start < v.voxel_count(); ++start)
  {
    if (v.labels[size_t(start)] != label || seen[size_t(start)])
      continue;
    ++n;
    std::vector<int64_t> stack{ start };
    seen[size_t(start)] = 1;
    while (!stack.empty())
    {
      const int64_t c = stack.back();
      stack.pop_back();
      const int64_t i = c % v.dims[0], j = (c / v.dims[0]) % v.dims[1],
                    k = c / (v.dims[0] * v.dims[1]);
      for (const auto& d : steps)
      {
        const int64_t a = i + d[0], b = j + d[1], cc = k + d[2];
        if (a < 0 || b < 0 || cc < 0 || a >= v.dims[0] || b >= v.dims[1] || cc >= v.dims[2])
          continue;
        const int64_t id = v.index(a, b, cc);
        if (v.labels[size_t(id)] == label && !seen[size_t(id)])
        {
          seen[size_t(id)] = 1;
          stack.push_back(id);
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

namespace
{
// Per voxel: the shortest run of its own label through it along x, y or z (its thickness).
std::vector<int64_t> min_axis_runs(const LabelVolume& v)
{
  std::vector<int64_t> out(v.labels.size(), INT64_MAX);
  const int64_t strides[3] = { 1, v.dims[0], v.dims[0] * v.dims[1] };
  for (int a = 0; a < 3; ++a)
    for (int64_t k = 0; k < v.dims[2]; ++k)
      for (int64_t j = 0; j < v.dims[1]; ++j)
        for (int64_t i = 0; i < v.dims[0]; ++i)
        {
          const int64_t x[3] = { i, j, k };
          const int64_t id = v.index(i, j, k);
          int64_t run = 1;
          for (int64_t t = x[a] - 1;
               t >= 0 && v.labels[size_t(id - (x[a] - t) * strides[a])] == v.labels[size_t(id)];
               --t)
            ++run;
          for (int64_t t = x[a] + 1;
               t < v.dims[a] &&
               v.labels[size_t(id + (t - x[a]) * strides[a])] == v.labels[size_t(id)];
               ++t)
            ++run;
          out[size_t(id)] = std::min(out[size_t(id)], run);
        }
  return out;
}

// Histogram of the thickness (min_axis_runs) of the voxels of `label`.
std::map<int64_t, int64_t> thickness_histogram(const LabelVolume& v, int32_t label)
{
  const auto runs = min_axis_runs(v);
  std::map<int64_t, int64_t> h;
  for (size_t i = 0; i < v.labels.size(); ++i)
    if (v.labels[i] == label)
      ++h[runs[i]];
  return h;
}

PhantomParams params_of(PhantomType t, std::array<int64_t, 3> dims)
{
  PhantomParams p;
  p.type = t;
  p.dims = dims;
  return p;
}

// Labels of voxel pairs at offset (di, dj, dk) (either order), over the whole volume.
std::set<std::pair<int32_t, int32_t>> pairs_at(const LabelVolume& v, int di, int dj, int dk)
{
  std::set<std::pair<int32_t, int32_t>> s;
  for (int64_t k = 0; k < v.dims[2]; ++k)
    for (int64_t j = 0; j < v.dims[1]; ++j)
      for (int64_t i = 0; i < v.dims[0]; ++i)
      {
        const int64_t a = i + di, b = j + dj, c = k + dk;
        if (a < 0 || b < 0 || c < 0 || a >= v.dims[0] || b >= v.dims[1] || c >= v.dims[2])
          continue;
        const int32_t x = v.at(i, j, k), y = v.at(a, b, c);
        s.insert({ std::min(x, y), std::max(x, y) });
      }
  return s;
}

// Pairs of labels whose voxels touch through a face, an edge or a corner (26-neighbours).
std::set<std::pair<int32_t, int32_t>> touching(const LabelVolume& v, int minNonZeroOffsets)
{
  std::set<std::pair<int32_t, int32_t>> s;
  for (int dk = -1; dk <= 1; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di)
        if ((di != 0) + (dj != 0) + (dk != 0) >= minNonZeroOffsets)
        {
          const auto p = pairs_at(v, di, dj, dk);
          s.insert(p.begin(), p.end());
        }
  return s;
}
} // namespace

TEST(Phantom, ThinHasSheetsAndTubesOneToThreeVoxelsThick)
{
  // Thicknesses are in voxels whatever the size: the default and an uneven one.
  for (const auto& dims : { std::array<int64_t, 3>{ 48, 48, 48 }, { 80, 64, 72 } })
  {
    SCOPED_TRACE(dims[0]);
    const LabelVolume v = make_phantom(params_of(PhantomType::Thin, dims));
    const auto counts = voxel_counts(v);
    for (int32_t l = 0; l <= 7; ++l)
      EXPECT_GT(counts.count(l) ? counts.at(l) : 0, 0) << "label " << l;
    EXPECT_EQ(counts.size(), 8u);
    EXPECT_EQ(phantom_thin_labels(PhantomType::Thin), (std::vector<int32_t>{ 2, 3, 4, 5, 6, 7 }));
    for (int32_t l : phantom_thin_labels(PhantomType::Thin))
      EXPECT_EQ(components(v, l), 1) << "label " << l;
    // The curved sheet: one voxel per column, two at the steps of the dome; at most two thick.
    const auto h2 = thickness_histogram(v, 2);
    EXPECT_EQ(h2.rbegin()->first, 2);
    std::map<int64_t, int64_t> columns; // voxels of label 2 per (i, j) column -> columns
    for (int64_t j = 0; j < v.dims[1]; ++j)
      for (int64_t i = 0; i < v.dims[0]; ++i)
      {
        int64_t n = 0;
        for (int64_t k = 0; k < v.dims[2]; ++k)
          n += v.at(i, j, k) == 2;
        if (n)
          ++columns[n];
      }
    EXPECT_EQ(columns.rbegin()->first, 2);
    EXPECT_GT(columns.at(1), columns.at(2)) << "mostly one voxel thick";
    EXPECT_GT(columns.at(2), 0) << "curved: it has steps";
    // Flat sheets and straight tubes: exactly their thickness everywhere.
    for (const auto& lt : { std::pair<int32_t, int64_t>{ 3, 2 }, { 4, 3 }, { 5, 1 }, { 6, 2 } })
    {
      const auto h = thickness_histogram(v, lt.first);
      EXPECT_EQ(h.size(), 1u) << "label " << lt.first;
      EXPECT_EQ(h.begin()->first, lt.second) << "label " << lt.first;
    }
    // The diagonal tube: three voxels across its axis (fewer at its rims), never more.
    const auto h7 = thickness_histogram(v, 7);
    EXPECT_EQ(h7.rbegin()->first, 3);
    EXPECT_GT(h7.at(3), counts.at(7) / 2);
    // The thin structures touch the tissue only, not each other or the background.
    for (const auto& pr : touching(v, 1))
      if (pr.first != pr.second)
        EXPECT_TRUE(pr.first == 0 ? pr.second == 1 : pr.first == 1)
          << pr.first << " touches " << pr.second;
  }
}

TEST(Phantom, ContactsTouchOnlyAlongEdgesAndAtCorners)
{
  const LabelVolume v = make_phantom(params_of(PhantomType::Contacts, { 48, 48, 48 }));
  const auto counts = voxel_counts(v);
  for (int32_t l = 0; l <= 8; ++l)
    EXPECT_GT(counts.count(l) ? counts.at(l) : 0, 0) << "label " << l;
  EXPECT_EQ(components(v, 2), 2) << "two blocks meeting at an edge";
  EXPECT_EQ(components(v, 8), 2) << "two cubes meeting at a corner";
  EXPECT_EQ(components(v, 7), 14) << "the checkerboard's cubes";
  EXPECT_EQ(components(v, 1), 2) << "the tissue cell enclosed by the checkerboard";
  const auto face = contacts(v);
  EXPECT_FALSE(face.count({ 3, 4 }) || face.count({ 5, 6 })) << "no face contact";
  EXPECT_TRUE(face.count({ 1, 7 }) && face.count({ 1, 2 }));
  // Diagonal neighbours: 3|4 across an edge, 5|6 across a corner only.
  bool edge34 = false;
  for (const auto& o : { std::array<int, 3>{ 1, 1, 0 }, { 1, -1, 0 } })
    edge34 = edge34 || pairs_at(v, o[0], o[1], o[2]).count({ 3, 4 });
  EXPECT_TRUE(edge34);
  EXPECT_TRUE(pairs_at(v, 1, 1, 1).count({ 5, 6 }));
  for (const auto& o : { std::array<int, 3>{ 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 1, 0 },
         { 1, -1, 0 }, { 1, 0, 1 }, { 1, 0, -1 }, { 0, 1, 1 }, { 0, 1, -1 } })
    EXPECT_FALSE(pairs_at(v, o[0], o[1], o[2]).count({ 5, 6 })) << "5|6 at a corner only";
  // The checkerboard's cubes of 7 touch one another along edges: 7 at (i, j) and (i+1, j+1)
  // with tissue at (i+1, j) and (i, j+1).
  int edges77 = 0;
  for (int64_t k = 0; k < 48; ++k)
    for (int64_t j = 0; j + 1 < 48; ++j)
      for (int64_t i = 0; i + 1 < 48; ++i)
        edges77 += v.at(i, j, k) == 7 && v.at(i + 1, j + 1, k) == 7 && v.at(i + 1, j, k) == 1 &&
                   v.at(i, j + 1, k) == 1;
  EXPECT_GT(edges77, 0);
}

TEST(Phantom, JunctionsMeetEightAndFourLabelsAtPoints)
{
  const LabelVolume v = make_phantom(params_of(PhantomType::Junctions, { 48, 48, 48 }));
  const auto counts = voxel_counts(v);
  for (int32_t l = 0; l <= 13; ++l)
    EXPECT_GT(counts.count(l) ? counts.at(l) : 0, 0) << "label " << l;
  EXPECT_EQ(phantom_max_label(PhantomType::Junctions), 13);
  // 2x2x2 blocks of voxels: the labels around their common corner.
  int eight = 0, fourOfBall2 = 0, fourOfBall3 = 0, quadCurves = 0;
  for (int64_t k = 0; k + 1 < v.dims[2]; ++k)
    for (int64_t j = 0; j + 1 < v.dims[1]; ++j)
      for (int64_t i = 0; i + 1 < v.dims[0]; ++i)
      {
        std::set<int32_t> s;
        for (int c = 0; c < 8; ++c)
          s.insert(v.at(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1)));
        int inBall2 = 0, inBall3 = 0;
        for (int32_t l : s)
        {
          inBall2 += l >= 2 && l <= 9;
          inBall3 += l >= 10 && l <= 13;
        }
        eight += inBall2 == 8;
        fourOfBall2 += inBall2 == 4 && s.size() == 4;
        fourOfBall3 += inBall3 == 4;
        quadCurves += inBall3 == 3;
      }
  EXPECT_EQ(eight, 1) << "eight labels meet at one point";
  EXPECT_GT(fourOfBall2, 10) << "four labels along the axes";
  EXPECT_GE(fourOfBall3, 1) << "four labels meet at a point";
  EXPECT_GT(quadCurves, 10) << "three labels along the junction curves";
  for (int32_t l = 2; l <= 13; ++l)
    EXPECT_EQ(components(v, l), 1) << "label " << l;
}

TEST(Phantom, RandomIsASmoothDeterministicSegmentation)
{
  std::set<std::vector<int32_t>> seen;
  for (uint32_t seed = 1; seed <= 6; ++seed)
  {
    SCOPED_TRACE(seed);
    PhantomParams p = params_of(PhantomType::Random, { 48, 48, 48 });
    p.seed = seed;
    const LabelVolume a = make_phantom(p), b = make_phantom(p);
    EXPECT_EQ(a.labels, b.labels) << "deterministic";
    seen.insert(a.labels);
    const auto counts = voxel_counts(a);
    // 4 to 6 foreground labels, all present, and some background.
    EXPECT_GE(counts.size(), 5u);
    EXPECT_LE(counts.size(), 7u);
    EXPECT_LE(counts.rbegin()->first, phantom_max_label(PhantomType::Random));
    EXPECT_GT(counts.count(0) ? counts.at(0) : 0, 0);
    for (int32_t l = 1; l < int32_t(counts.size()); ++l)
      EXPECT_GT(counts.count(l) ? counts.at(l) : 0, 500) << "label " << l;
    // Blobs, not noise: few voxel faces separate two labels.
    int64_t faces = 0, differ = 0;
    for (int64_t k = 0; k < 48; ++k)
      for (int64_t j = 0; j < 48; ++j)
        for (int64_t i = 0; i + 1 < 48; ++i, ++faces)
          differ += a.at(i, j, k) != a.at(i + 1, j, k);
    EXPECT_LT(differ, faces / 10) << "white noise would differ at most faces";
  }
  EXPECT_EQ(seen.size(), 6u) << "each seed its own volume";
  // The fine one: six labels and several times more interface.
  PhantomParams f = params_of(PhantomType::RandomFine, { 48, 48, 48 });
  const LabelVolume fine = make_phantom(f);
  EXPECT_EQ(fine.labels, make_phantom(f).labels);
  EXPECT_EQ(voxel_counts(fine).size(), 7u);
  const LabelVolume coarse = make_phantom(params_of(PhantomType::Random, { 48, 48, 48 }));
  EXPECT_GT(contacts(fine).size(), contacts(coarse).size());
}

TEST(Phantom, NewPhantomsParseWithTheirDefaultSize)
{
  const std::pair<const char*, PhantomType> names[] = { { "thin", PhantomType::Thin },
    { "contacts", PhantomType::Contacts }, { "junctions", PhantomType::Junctions },
    { "random", PhantomType::Random }, { "random_fine", PhantomType::RandomFine } };
  for (const auto& n : names)
  {
    PhantomParams p;
    std::string err;
    ASSERT_TRUE(parse_phantom_spec(std::string("phantom:") + n.first, p, err)) << err;
    EXPECT_EQ(p.type, n.second);
    EXPECT_EQ(p.dims, (std::array<int64_t, 3>{ 48, 48, 48 }));
    ASSERT_TRUE(parse_phantom_spec(std::string("phantom:") + n.first + ":20x24x28:0.5", p, err));
    EXPECT_EQ(p.dims[2], 28);
    EXPECT_DOUBLE_EQ(p.spacing[1], 0.5);
    // Tiny volumes are made too, within the advertised labels, deterministically.
    for (int64_t d : { 1, 2, 5 })
    {
      p.dims = { d, d + 1, d };
      const LabelVolume v = make_phantom(p);
      for (int32_t l : v.labels)
        EXPECT_TRUE(l >= 0 && l <= phantom_max_label(p.type)) << n.first;
      EXPECT_EQ(v.labels, make_phantom(p).labels);
    }
  }
}

namespace
{
// The largest, over the rib voxels (label 11), of the shorter of the runs of rib voxels through
// it along x and along y: the ribs' thickness in voxels across the body.
int64_t thinnest_rib_run(const LabelVolume& v)
{
  auto run = [&](int64_t i, int64_t j, int64_t k, int axis)
  {
    int64_t n = 1;
    for (int dir : { -1, 1 })
      for (int64_t s = 1;; ++s)
      {
        const int64_t a = axis == 0 ? i + dir * s : i, b = axis == 1 ? j + dir * s : j;
        if (a < 0 || b < 0 || a >= v.dims[0] || b >= v.dims[1] || v.at(a, b, k) != 11)
          break;
        ++n;
      }
    return n;
  };
  int64_t worst = 0;
  for (int64_t k = 0; k < v.dims[2]; ++k)
    for (int64_t j = 0; j < v.dims[1]; ++j)
      for (int64_t i = 0; i < v.dims[0]; ++i)
        if (v.at(i, j, k) == 11)
          worst = std::max(worst, std::min(run(i, j, k, 0), run(i, j, k, 1)));
  return worst;
}

LabelVolume thorax(const char* spec)
{
  PhantomParams p;
  std::string err;
  EXPECT_TRUE(parse_phantom_spec(spec, p, err)) << err;
  EXPECT_EQ(p.type, PhantomType::Thorax);
  return make_phantom(p);
}

// Every label's share of the voxels.
std::map<int32_t, double> fractions(const LabelVolume& v)
{
  std::map<int32_t, double> f;
  for (const auto& [l, n] : voxel_counts(v))
    f[l] = double(n) / double(v.voxel_count());
  return f;
}
} // namespace

TEST(Phantom, ThoraxParsesWithTheSizeAndSpacingOfACT)
{
  PhantomParams p;
  std::string err;
  ASSERT_TRUE(parse_phantom_spec("phantom:thorax", p, err)) << err;
  EXPECT_EQ(p.type, PhantomType::Thorax);
  EXPECT_EQ(p.dims, (std::array<int64_t, 3>{ 64, 64, 56 }));
  EXPECT_EQ(p.dims, phantom_default_dims(PhantomType::Thorax));
  ASSERT_TRUE(parse_phantom_spec("phantom:thorax:512x512x111", p, err)) << err;
  EXPECT_NEAR(p.spacing[0], 0.7, 1e-12);
  EXPECT_NEAR(p.spacing[1], 0.7, 1e-12);
  EXPECT_NEAR(p.spacing[2], 2.5, 1e-12);
  ASSERT_TRUE(parse_phantom_spec("phantom:thorax:128x128x111", p, err)) << err;
  EXPECT_NEAR(p.spacing[0], 2.8, 1e-12);
  ASSERT_TRUE(parse_phantom_spec("phantom:thorax:40:0.5x0.5x2", p, err)) << err;
  EXPECT_EQ(p.spacing, (std::array<double, 3>{ 0.5, 0.5, 2 }));
  // The other phantoms keep spacing 1 by default.
  ASSERT_TRUE(parse_phantom_spec("phantom:torso:40", p, err)) << err;
  EXPECT_EQ(p.spacing, (std::array<double, 3>{ 1, 1, 1 }));
  EXPECT_EQ(phantom_max_label(PhantomType::Thorax), 11);
  // Tiny volumes are made too, within its labels.
  for (int64_t d : { 1, 2, 5 })
  {
    p.dims = { d, d + 1, d };
    for (int32_t l : make_phantom(p).labels)
      EXPECT_TRUE(l >= 0 && l <= 11);
  }
}

TEST(Phantom, ThoraxHasElevenTissuesAndThinSeparateRibs)
{
  const LabelVolume v = thorax("phantom:thorax:128x128x111");
  EXPECT_EQ(v.labels, thorax("phantom:thorax:128x128x111").labels) << "deterministic";
  const auto counts = voxel_counts(v);
  EXPECT_EQ(counts.size(), 12u) << "background and 11 tissues";
  for (int32_t l = 0; l <= 11; ++l)
    EXPECT_GT(counts.count(l) ? counts.at(l) : 0, 0) << "label " << l;
  for (int32_t l : { 3, 4, 5, 6, 7, 8, 10 })
    EXPECT_EQ(components(v, l), 1) << "label " << l;
  EXPECT_GE(components(v, 9), 8) << "vertebrae";
  const auto c = contacts(v);
  EXPECT_TRUE(c.count({ 3, 5 }) && c.count({ 4, 5 })) << "the heart touches each lung";
  EXPECT_TRUE(c.count({ 0, 1 }) && c.count({ 1, 2 }));
  EXPECT_FALSE(c.count({ 0, 2 })) << "the muscle inside the skin and fat";
  for (int32_t l = 3; l <= 11; ++l)
    EXPECT_FALSE(c.count({ 0, l }) || c.count({ 1, l })) << l << " inside the muscle";
  for (int32_t pool : { 6, 7 })
    for (int32_t l = 0; l <= 11; ++l)
      if (l != 5 && l != pool)
        EXPECT_FALSE(c.count({ std::min(l, pool), std::max(l, pool) }))
          << "blood pool " << pool << " touches " << l;
  EXPECT_TRUE(c.count({ 2, 11 }));
  for (int32_t l = 3; l <= 10; ++l)
    EXPECT_FALSE(c.count({ l, 11 })) << "ribs lie in muscle, not on " << l;
  // Eight pairs of ribs, each its own component. About a voxel thick here: a rib's voxels stay
  // connected through edges and corners but not through faces alone where it runs diagonally.
  EXPECT_EQ(components(v, 11, true), 16);
  EXPECT_GT(components(v, 11), 16);
  // At 256 across, 2 voxels thick: 16 components through faces as well.
  const LabelVolume w = thorax("phantom:thorax:256x256x111");
  EXPECT_EQ(components(w, 11), 16);
  EXPECT_EQ(components(w, 11, true), 16);
  // Thin: across x or y, whichever is shorter, every rib voxel lies in a run of at most 2 rib
  // voxels at 128 across.
  EXPECT_LE(thinnest_rib_run(v), 2);
}

TEST(Phantom, ThoraxVolumesScaleWithTheVoxelCount)
{
  // The paper's size, 29 M voxels, and a quarter of it across: every tissue there, each taking
  // the same share of the box (the shapes are relative to the box).
  const LabelVolume small = thorax("phantom:thorax:128x128x111");
  const LabelVolume big = thorax("phantom:thorax:512x512x111");
  ASSERT_EQ(big.voxel_count(), 512 * 512 * 111);
  const auto fs = fractions(small), fb = fractions(big);
  ASSERT_EQ(fb.size(), 12u);
  for (const auto& [l, f] : fb)
  {
    ASSERT_TRUE(fs.count(l)) << l;
    // Volume = share x box volume: the same box, so counts x16 within 8 % (the thinnest: the
    // sternum, 3.8 voxels deep at 128 across).
    EXPECT_NEAR(fs.at(l) / f, 1.0, 0.08) << "label " << l;
  }
  // The ribs are 4 voxels thick here (up to 6 along x or y where a rib runs diagonally).
  const int64_t t = thinnest_rib_run(big);
  EXPECT_GE(t, 4);
  EXPECT_LE(t, 7);
  // The same physical volumes: both boxes are 358.4 x 358.4 x 277.5 mm.
  const double box = thorax_extent_mm[0] * thorax_extent_mm[1] * thorax_extent_mm[2];
  EXPECT_NEAR(small.voxel_volume() * double(small.voxel_count()), box, 1e-6 * box);
  EXPECT_NEAR(big.voxel_volume() * double(big.voxel_count()), box, 1e-6 * box);
}

namespace
{
LabelVolume head(const std::string& spec)
{
  PhantomParams p;
  std::string err;
  EXPECT_TRUE(parse_phantom_spec(spec, p, err)) << err;
  EXPECT_EQ(p.type, PhantomType::Head);
  return make_phantom(p);
}

// Voxels of `label` on the ray from voxel (i, j, k) along step d, up to the volume's edge.
int64_t run_along(
  const LabelVolume& v, int32_t label, std::array<int64_t, 3> x, const std::array<int64_t, 3>& d)
{
  int64_t n = 0;
  for (; x[0] >= 0 && x[1] >= 0 && x[2] >= 0 && x[0] < v.dims[0] && x[1] < v.dims[1] &&
         x[2] < v.dims[2];
       x[0] += d[0], x[1] += d[1], x[2] += d[2])
    n += v.at(x[0], x[1], x[2]) == label;
  return n;
}
} // namespace

TEST(Phantom, HeadIsFourNestedShellsWithAThinSkullInPlaces)
{
  const LabelVolume v = head("phantom:head");
  EXPECT_EQ(v.dims, (std::array<int64_t, 3>{ 64, 64, 64 }));
  EXPECT_EQ(v.dims, phantom_default_dims(PhantomType::Head));
  EXPECT_EQ(v.labels, head("phantom:head").labels) << "deterministic";
  EXPECT_EQ(phantom_max_label(PhantomType::Head), 4);
  const auto counts = voxel_counts(v);
  ASSERT_EQ(counts.size(), 5u) << "background, scalp, skull, CSF, brain";
  // Nested: each shell touches only the next one out and the next one in through faces; each
  // is one piece. Through edges and corners a shell 1-2 voxels thick lets its two neighbours
  // meet where it steps, but never lets the scalp or the background meet the CSF or the brain
  // (the skull stays closed: its outer and inner surfaces do not touch).
  const std::set<std::pair<int32_t, int32_t>> want{ { 0, 1 }, { 1, 2 }, { 2, 3 }, { 3, 4 } };
  EXPECT_EQ(contacts(v), want);
  for (int offsets : { 2, 3 })
    for (const auto& pr : touching(v, offsets))
      EXPECT_FALSE(pr.first <= 1 && pr.second >= 3)
        << pr.first << " meets " << pr.second << " through "
        << (offsets == 2 ? "edges" : "corners");
  for (int32_t l = 0; l <= 4; ++l)
    EXPECT_EQ(components(v, l), 1) << "label " << l;
  // The skull along the axes from the voxel at the shells' centre: thin at the temples (+-x),
  // thicker at the top (+z) and at the back (+y); not concentric (the two temples and the
  // top differ from the front and back in the other shells too).
  const std::array<int64_t, 3> c{ 32, 33, 30 }; // (0, 0.03, -0.04) of the box, in voxels
  ASSERT_EQ(v.at(c[0], c[1], c[2]), 4);
  const int64_t left = run_along(v, 2, c, { -1, 0, 0 }), right = run_along(v, 2, c, { 1, 0, 0 });
  const int64_t top = run_along(v, 2, c, { 0, 0, 1 }), back = run_along(v, 2, c, { 0, 1, 0 });
  EXPECT_GE(std::min(left, right), 1);
  EXPECT_LE(std::max(left, right), 2) << "1-2 voxels at the temples";
  EXPECT_GE(top, 3);
  EXPECT_GE(back, 3);
  EXPECT_GT(run_along(v, 1, c, { 0, 0, -1 }), run_along(v, 1, c, { 0, 0, 1 }))
    << "the scalp is thicker below";
  // Shares of the box that scale with it (the shapes are relative to the box).
  const LabelVolume big = head("phantom:head:128x128x120:0.5x0.5x0.6");
  ASSERT_EQ(voxel_counts(big).size(), 5u);
  const auto fs = fractions(v), fb = fractions(big);
  for (const auto& [l, f] : fb)
    EXPECT_NEAR(fs.at(l) / f, 1.0, 0.08) << "label " << l;
}

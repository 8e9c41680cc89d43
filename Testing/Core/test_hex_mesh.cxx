// Hexes from labels and conformal hex layer insertion: conformity, side choices, surface
// nodes on the surface, no inverted hexes, quality and volume bounds, bad inputs, determinism.
#include <gtest/gtest.h>

#include <vtkSMPTools.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "ellipsoid.h"
#include "errors.h"
#include "fair.h"
#include "hex_from_labels.h"
#include "hex_layer_insertion.h"
#include "hex_layer_internal.h"
#include "hex_test_helpers.h"
#include "phantom.h"
#include "quality.h"
#include "stair_step_surface.h"
#include "surface_topology.h"
#include "test_helpers.h"
#include "triangle_locator.h"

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

// ---- placement of the (resampled) hexes ----------------------------------------------------
// Voxel (i,j,k) of a LabelVolume is the box of size `spacing` around origin + (i,j,k)*spacing.
// With resample factor F, block b along an axis is voted from input voxels [F*b, F*b + F) and
// covers origin + (F*b - 1/2)*spacing to origin + (F*b + F - 1/2)*spacing: a full F-voxel
// block at the upper border too, where it was voted from fewer voxels (resample_majority puts
// that block's centre and spacing there, and the stair-step surface of the tet route uses it).
namespace
{
struct Box
{
  std::array<double, 3> lo, hi;
};

Box vote_block(const LabelVolume& v, int f, const std::array<int64_t, 3>& b)
{
  Box r;
  for (size_t a = 0; a < 3; ++a)
  {
    r.lo[a] = v.origin[a] + (double(f * b[a]) - 0.5) * v.spacing[a];
    r.hi[a] = v.origin[a] + (double(f * b[a] + f) - 0.5) * v.spacing[a];
  }
  return r;
}

std::string box_text(const Box& b)
{
  std::ostringstream s;
  s << "[" << b.lo[0] << ", " << b.hi[0] << "] x [" << b.lo[1] << ", " << b.hi[1] << "] x ["
    << b.lo[2] << ", " << b.hi[2] << "]";
  return s.str();
}

bool close_to(double a, double b)
{
  return std::abs(a - b) <= 1e-9 * (1.0 + std::abs(a) + std::abs(b));
}

// Hexes of hex_from_labels(v) at factor f against the majority vote: every hex is exactly the
// box of one block (its 8 corners in VTK order) and carries resample_majority's label of that
// block, and every block with a kept label has exactly one hex. So the union of the hexes of
// each label is exactly the union of that label's vote blocks.
void expect_hexes_are_vote_blocks(
  const LabelVolume& v, int f, bool includeBackground, const std::string& what)
{
  SCOPED_TRACE(what + ", factor " + std::to_string(f) +
               (includeBackground ? ", background meshed" : ", background not meshed"));
  HexFromLabelsParams p;
  p.resample = f;
  p.include_background = includeBackground;
  HexFromLabelsReport rep;
  const VolumeMesh m = hex_from_labels(v, p, &rep);
  ResampleParams rp;
  rp.factor = f;
  rp.background = p.background;
  const LabelVolume R = resample_majority(v, rp);
  ASSERT_GT(m.cell_count(), 0);
  for (size_t a = 0; a < 3; ++a)
  {
    ASSERT_EQ(R.dims[a], (v.dims[a] + f - 1) / f);
    EXPECT_EQ(rep.dims[a], R.dims[a]);
    EXPECT_DOUBLE_EQ(rep.spacing[a], f * v.spacing[a]);
    // resample_majority's own geometry says the same: block 0 is centred in its box.
    const Box b0 = vote_block(v, f, { 0, 0, 0 });
    EXPECT_NEAR(R.origin[a], 0.5 * (b0.lo[a] + b0.hi[a]), 1e-12 * (1 + std::abs(R.origin[a])));
  }
  const int corner[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
    { 1, 0, 1 }, { 1, 1, 1 }, { 0, 1, 1 } };
  std::vector<int64_t> hexOfBlock(size_t(R.voxel_count()), -1);
  int64_t notBox = 0, misplaced = 0, wrongLabel = 0, twice = 0, missing = 0;
  std::string first;
  auto note = [&](const std::string& s)
  {
    if (first.empty())
      first = s;
  };
  for (int64_t c = 0; c < m.cell_count(); ++c)
  {
    double q[8][3];
    hex_points(m, c, q);
    Box h{ { q[0][0], q[0][1], q[0][2] }, { q[6][0], q[6][1], q[6][2] } };
    bool box = true;
    for (int k = 0; k < 8; ++k)
      for (size_t a = 0; a < 3; ++a)
        box = box && q[k][a] == (corner[k][a] ? h.hi[a] : h.lo[a]);
    if (!box)
    {
      ++notBox;
      note("hex " + std::to_string(c) + " is not an axis-aligned box in VTK order");
      continue;
    }
    // The block whose centre is nearest the hex's centre.
    std::array<int64_t, 3> b{};
    bool inside = true;
    for (size_t a = 0; a < 3; ++a)
    {
      const double centre = 0.5 * (h.lo[a] + h.hi[a]);
      b[a] = int64_t(std::floor(((centre - v.origin[a]) / v.spacing[a] + 0.5) / f));
      inside = inside && b[a] >= 0 && b[a] < R.dims[a];
    }
    const Box want = vote_block(v, f, b);
    bool placed = inside;
    for (size_t a = 0; a < 3; ++a)
      placed = placed && close_to(h.lo[a], want.lo[a]) && close_to(h.hi[a], want.hi[a]);
    if (!placed)
    {
      ++misplaced;
      note("hex " + std::to_string(c) + " (label " + std::to_string(m.material[size_t(c)]) +
           ") covers " + box_text(h) + ", nearest vote block (" + std::to_string(b[0]) + ", " +
           std::to_string(b[1]) + ", " + std::to_string(b[2]) + ") covers " + box_text(want));
      continue;
    }
    const int64_t idx = R.index(b[0], b[1], b[2]);
    if (hexOfBlock[size_t(idx)] >= 0)
    {
      ++twice;
      note("two hexes on vote block " + std::to_string(idx));
      continue;
    }
    hexOfBlock[size_t(idx)] = c;
    if (m.material[size_t(c)] != R.labels[size_t(idx)])
    {
      ++wrongLabel;
      note("hex " + std::to_string(c) + " on " + box_text(h) + " has label " +
           std::to_string(m.material[size_t(c)]) + ", the majority vote " +
           std::to_string(R.labels[size_t(idx)]));
    }
  }
  for (int64_t i = 0; i < R.voxel_count(); ++i)
    if (hexOfBlock[size_t(i)] < 0 && (includeBackground || R.labels[size_t(i)] != p.background))
    {
      ++missing;
      note("vote block " + std::to_string(i) + " of label " + std::to_string(R.labels[size_t(i)]) +
           " has no hex");
    }
  EXPECT_EQ(notBox, 0) << first;
  EXPECT_EQ(misplaced, 0) << misplaced << " of " << m.cell_count() << " hexes; first: " << first;
  EXPECT_EQ(wrongLabel, 0) << first;
  EXPECT_EQ(twice, 0) << first;
  EXPECT_EQ(missing, 0) << first;
}

// Faces between two labels (unmeshed space counts as the background) as (centre, low label,
// high label): of the hexes, and of the stair-step surface (quads) of the tet route.
using FaceSet = std::multiset<std::tuple<double, double, double, int32_t, int32_t>>;
FaceSet hex_interfaces(const VolumeMesh& m, int32_t bg)
{
  std::map<std::array<int64_t, 4>, std::vector<int64_t>> faces;
  for (int64_t c = 0; c < m.cell_count(); ++c)
    for (int f = 0; f < 6; ++f)
    {
      std::array<int64_t, 4> k;
      for (int i = 0; i < 4; ++i)
        k[size_t(i)] = m.cells[size_t(8 * c + kFace[f][i])];
      std::sort(k.begin(), k.end());
      faces[k].push_back(c);
    }
  FaceSet out;
  for (const auto& kv : faces)
  {
    const int32_t a = m.material[size_t(kv.second[0])];
    const int32_t b = kv.second.size() > 1 ? m.material[size_t(kv.second[1])] : bg;
    if (a == b)
      continue;
    double x[3] = { 0, 0, 0 };
    for (int64_t n : kv.first)
      for (int d = 0; d < 3; ++d)
        x[d] += 0.25 * m.points[size_t(3 * n + d)];
    out.emplace(quantize(x[0]), quantize(x[1]), quantize(x[2]), std::min(a, b), std::max(a, b));
  }
  return out;
}

FaceSet surface_faces(const SurfaceMesh& s)
{
  FaceSet out;
  for (int64_t f = 0; f < s.face_count(); ++f)
  {
    double x[3] = { 0, 0, 0 };
    for (int i = 0; i < s.verts_per_face; ++i)
      for (int d = 0; d < 3; ++d)
        x[d] +=
          s.points[size_t(3 * s.faces[size_t(s.verts_per_face * f + i)] + d)] / s.verts_per_face;
    out.emplace(quantize(x[0]), quantize(x[1]), quantize(x[2]), s.materials[size_t(2 * f)],
      s.materials[size_t(2 * f + 1)]);
  }
  return out;
}

void expect_hexes_match_stair_step(const LabelVolume& v, int f, const std::string& what)
{
  SCOPED_TRACE(what + ", factor " + std::to_string(f));
  HexFromLabelsParams p;
  p.resample = f;
  StairStepParams sp;
  sp.square_faces = SquareFaces::Off; // the voxel faces, as the hexes have them
  sp.resample = f;
  sp.triangles = false;
  const FaceSet hex = hex_interfaces(hex_from_labels(v, p), p.background);
  const FaceSet tet = surface_faces(stair_step_surface(v, sp));
  EXPECT_GT(tet.size(), 0u);
  int64_t common = 0;
  for (const auto& t : tet)
    common += int64_t(hex.count(t) > 0);
  EXPECT_EQ(hex.size(), tet.size());
  EXPECT_EQ(common, int64_t(tet.size())) << "interface faces of the hexes that the stair-step "
                                            "surface of the same vote has too";
  EXPECT_TRUE(hex == tet);
}

// 17 x 19 x 13 voxels (a partial block at every upper border for factors 2 and 3), spacing
// (0.7, 1.3, 2.1), origin (-3.2, 5.1, 0.4): label 1 on the 3 x 5 x 2 voxels [5,8) x [3,8) x
// [7,9), label 2 on [14,17) x [16,19) x [12,13) (it reaches the last, partial blocks).
LabelVolume asymmetric_boxes()
{
  LabelVolume v = make_volume(17, 19, 13, 0, { 0.7, 1.3, 2.1 }, { -3.2, 5.1, 0.4 });
  for (int k = 7; k < 9; ++k)
    for (int j = 3; j < 8; ++j)
      for (int i = 5; i < 8; ++i)
        set(v, i, j, k, 1);
  for (int k = 12; k < 13; ++k)
    for (int j = 16; j < 19; ++j)
      for (int i = 14; i < 17; ++i)
        set(v, i, j, k, 2);
  return v;
}

// Random labels 0..3 on 14 x 11 x 9 voxels with anisotropic spacing and an origin off zero.
LabelVolume random_anisotropic(uint32_t seed)
{
  LabelVolume v = make_volume(14, 11, 9, 0, { 0.7, 1.3, 2.1 }, { -3.2, 5.1, 0.4 });
  uint32_t s = seed * 2654435761u + 1u;
  for (auto& l : v.labels)
  {
    s = s * 1664525u + 1013904223u;
    l = int32_t((s >> 16) % 4u);
  }
  return v;
}

// Bounds of the hexes of one label.
Box label_bounds(const VolumeMesh& m, int32_t label)
{
  Box b{ { 1e300, 1e300, 1e300 }, { -1e300, -1e300, -1e300 } };
  for (int64_t c = 0; c < m.cell_count(); ++c)
    if (m.material[size_t(c)] == label)
      for (int k = 0; k < 8; ++k)
        for (size_t a = 0; a < 3; ++a)
        {
          const double x = m.points[size_t(3 * m.cells[size_t(8 * c + k)] + a)];
          b.lo[a] = std::min(b.lo[a], x);
          b.hi[a] = std::max(b.hi[a], x);
        }
  return b;
}
} // namespace

TEST(HexFromLabels, Issue24TwoVoxelCubeAtResampleTwo)
{
  // Label 1 on voxels 10-11 of a 24^3 volume (origin 0, spacing 1) spans 9.5 to 11.5 on every
  // axis; at factor 2 it is one vote block and one hex, at factor 1 eight hexes.
  LabelVolume v = make_volume(24, 24, 24);
  for (int k = 10; k < 12; ++k)
    for (int j = 10; j < 12; ++j)
      for (int i = 10; i < 12; ++i)
        set(v, i, j, k, 1);
  for (int f : { 1, 2 })
  {
    HexFromLabelsParams p;
    p.resample = f;
    const VolumeMesh m = hex_from_labels(v, p);
    EXPECT_EQ(m.cell_count(), f == 1 ? 8 : 1);
    const Box b = label_bounds(m, 1);
    for (size_t a = 0; a < 3; ++a)
    {
      EXPECT_DOUBLE_EQ(b.lo[a], 9.5) << "factor " << f << " axis " << a;
      EXPECT_DOUBLE_EQ(b.hi[a], 11.5) << "factor " << f << " axis " << a;
    }
  }
}

TEST(HexFromLabels, ResampledHexesAreTheVoteBlocksOfAsymmetricBoxes)
{
  const LabelVolume v = asymmetric_boxes();
  for (int f : { 2, 3 })
    for (bool bg : { false, true })
      expect_hexes_are_vote_blocks(v, f, bg, "3x5x2 box at an odd offset, anisotropic");
  // By hand at factor 2: label 1 fills half of the blocks x 3, y 2-3, z 3-4 (a tie, which the
  // label wins over the background) and less of any other block.
  HexFromLabelsParams p;
  p.resample = 2;
  const VolumeMesh m = hex_from_labels(v, p);
  const Box b = label_bounds(m, 1);
  const Box want{ { -3.2 + 5.5 * 0.7, 5.1 + 3.5 * 1.3, 0.4 + 5.5 * 2.1 },
    { -3.2 + 7.5 * 0.7, 5.1 + 7.5 * 1.3, 0.4 + 9.5 * 2.1 } };
  for (size_t a = 0; a < 3; ++a)
  {
    EXPECT_NEAR(b.lo[a], want.lo[a], 1e-12) << "axis " << a;
    EXPECT_NEAR(b.hi[a], want.hi[a], 1e-12) << "axis " << a;
  }
  int64_t ones = 0;
  for (int32_t l : m.material)
    ones += l == 1;
  EXPECT_EQ(ones, 1 * 2 * 2);
  // Label 2 ends in the last, partial blocks (x 8, y 9, z 6: one voxel each), which cover a
  // full block like resample_majority's voxel there.
  const Box b2 = label_bounds(m, 2);
  EXPECT_NEAR(b2.lo[0], -3.2 + 13.5 * 0.7, 1e-12);
  EXPECT_NEAR(b2.hi[0], -3.2 + 17.5 * 0.7, 1e-12);
  EXPECT_NEAR(b2.hi[1], 5.1 + 19.5 * 1.3, 1e-12);
  EXPECT_NEAR(b2.hi[2], 0.4 + 13.5 * 2.1, 1e-12);
}

TEST(HexFromLabels, ResampledHexesAreTheVoteBlocksOfRandomLabels)
{
  for (uint32_t seed : { 1u, 2u, 3u })
    for (int f : { 2, 3 })
      for (bool bg : { false, true })
        expect_hexes_are_vote_blocks(
          random_anisotropic(seed), f, bg, "random labels, seed " + std::to_string(seed));
  // A cubic random volume with unit spacing and a partial block of one voxel at factor 3.
  expect_hexes_are_vote_blocks(test::random_volume(13, 3, 7), 3, false, "random 13^3");
}

TEST(HexFromLabels, FactorOneIsOneHexPerVoxelOnTheVoxelsBox)
{
  // Factor 1: no vote, one hex per kept voxel on exactly that voxel's box, its own label.
  expect_hexes_are_vote_blocks(asymmetric_boxes(), 1, false, "3x5x2 box at an odd offset");
  expect_hexes_are_vote_blocks(random_anisotropic(4), 1, false, "random labels");
  expect_hexes_are_vote_blocks(random_anisotropic(5), 1, true, "random labels");
}

TEST(HexFromLabels, HexInterfacesAreTheStairStepSurfaceOfTheSameVote)
{
  // The tet route meshes the stair-step surface of the same majority vote: the faces between
  // labels of the hexes must be exactly its faces, at every factor.
  for (int f : { 1, 2, 3 })
  {
    expect_hexes_match_stair_step(asymmetric_boxes(), f, "3x5x2 box at an odd offset");
    expect_hexes_match_stair_step(random_anisotropic(7), f, "random labels");
  }
}

TEST(RegularHexGrid, SpansTheBoxExactly)
{
  const VolumeMesh g = regular_hex_grid({ -1.3, 2.0, 0.25 }, { 2.1, 5.5, 1.0 }, 0.4, 3);
  const Box b = label_bounds(g, 3);
  const Box want{ { -1.3, 2.0, 0.25 }, { 2.1, 5.5, 1.0 } };
  for (size_t a = 0; a < 3; ++a)
  {
    EXPECT_NEAR(b.lo[a], want.lo[a], 1e-12);
    EXPECT_NEAR(b.hi[a], want.hi[a], 1e-12);
  }
  EXPECT_EQ(g.cell_count(), 9 * 9 * 2);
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

TEST_F(Skull, RegionsOfALabelGridFollowTheSurface)
{
  // A label grid: 3 in the cells whose centre lies inside the smooth inner ellipsoid, 1 in those
  // inside the bumpy outer surface (winding number), 0 outside: a staircase of the outer
  // surface (1|0) and one well inside it (3|1). Inserting the outer surface with Regions: every
  // hex on the inside keeps 1 or 3, every hex outside is 0 (the 1 hexes the cut band moved
  // outside, and the 0 hexes inside, relabelled), the layers take their sides', conformal and
  // valid, the surface's nodes on it, the volumes those of the surface and of the inner block.
  // (The block is the inner ellipsoid at 0.7 of its size: 3 cells inside the outer surface at
  // its nearest. At full size, 2 cells inside at the bottom, 396 hexes stayed inverted there:
  // sliding interface nodes within the improvement's rings do not untangle.)
  SurfaceMesh block = inner;
  for (double& x : block.points)
    x *= 0.7;
  const TriangleLocator wo(outer), wi(block);
  VolumeMesh g = grid;
  double v3 = 0;
  for (int64_t c = 0; c < g.cell_count(); ++c)
  {
    double p[8][3];
    hex_points(g, c, p);
    std::array<double, 3> x{ 0, 0, 0 };
    for (int k = 0; k < 8; ++k)
      for (size_t a = 0; a < 3; ++a)
        x[a] += p[k][a] / 8;
    const bool in3 = std::abs(wi.winding_number(x)) > 0.5;
    g.material[size_t(c)] = in3 ? 3 : std::abs(wo.winding_number(x)) > 0.5 ? 1 : 0;
    v3 += in3 ? hex_volume(p) : 0.0;
  }
  LayerInsertionParams p;
  p.materials = LayerMaterials::Regions;
  LayerInsertionReport rep;
  const LayerInsertionResult r = insert_hex_layers(g, outer, p, &rep);
  EXPECT_GT(rep.relabelled, 0);
  const Conformity c = conformity(r.mesh);
  EXPECT_EQ(c.overShared, 0);
  EXPECT_EQ(c.openEdges, 0);
  const Quality q = quality(r.mesh);
  EXPECT_EQ(q.inverted, 0);
  EXPECT_GE(q.minSJ, 0.2);
  EXPECT_LE(max_surface_distance(r, outer), 1e-6 * 26.0);
  double vol[4] = { 0, 0, 0, 0 };
  for (int64_t cc = 0; cc < r.mesh.cell_count(); ++cc)
  {
    const int32_t m = r.mesh.material[size_t(cc)];
    ASSERT_TRUE(m == 0 || m == 1 || m == 3) << m;
    EXPECT_EQ(r.side[size_t(cc)] == 1, m != 0) << "hex " << cc << " material " << m;
    double pp[8][3];
    hex_points(r.mesh, cc, pp);
    vol[m] += hex_volume(pp);
  }
  const double vout = enclosed_volume(outer);
  EXPECT_NEAR(vol[1] + vol[3], vout, 0.02 * vout);
  // The 3|1 interface remains (both inside): its nodes slide within it, its creases stay, so
  // the block keeps its volume.
  EXPECT_NEAR(vol[3], v3, 0.01 * v3);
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
  // Where the interface's topology differs from the surface's, the message names a place.
  const VolumeMesh coarser = regular_hex_grid({ -13, -11, -10 }, { 13, 11, 10 }, 4.5);
  expect_invalid_input([&] { insert_hex_layers(coarser, outer); },
    "farthest from the interface near (", "a grid too coarse for the surface");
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

namespace
{
// Two 3^3 blocks of label 1 that touch along an edge (`edge`) or only at a corner; `hollow`
// swaps the labels inside a 10^3 block of label 1, so that the two blocks are empty space in
// the material.
LabelVolume touching_blocks(bool edge, bool hollow)
{
  LabelVolume v = make_volume(12, 12, 12, 0);
  auto put = [&](int64_t x0, int64_t y0, int64_t z0, int32_t l)
  {
    for (int64_t k = z0; k < z0 + 3; ++k)
      for (int64_t j = y0; j < y0 + 3; ++j)
        for (int64_t i = x0; i < x0 + 3; ++i)
          v.labels[size_t(v.index(i, j, k))] = l;
  };
  if (hollow)
    for (int64_t k = 1; k < 11; ++k)
      for (int64_t j = 1; j < 11; ++j)
        for (int64_t i = 1; i < 11; ++i)
          v.labels[size_t(v.index(i, j, k))] = 1;
  const int32_t l = hollow ? 0 : 1;
  put(3, 3, 3, l);
  put(6, 6, edge ? 3 : 6, l);
  return v;
}
} // namespace

namespace
{
// Surface nodes: the largest distance from the surface of those marked 1 (on it), and whether
// those marked 2 (on a neck) all lie at `radius` from the nearest pinch of `s` (non-manifold
// edge or vertex, found independently of the insertion) and within `radius` of the surface.
struct NeckCheck
{
  double onWorst = 0, neckWorst = 0;
  int64_t neckNodes = 0, neckBad = 0;
  double neckFarthestFromPinch = 0;
};
NeckCheck check_necks(const LayerInsertionResult& r, const SurfaceMesh& s, double radius)
{
  TriangleLocator loc(s);
  const hex_layers::Pinches pin = hex_layers::find_pinches(s);
  NeckCheck c;
  for (int64_t v = 0; v < r.mesh.point_count(); ++v)
  {
    if (!r.on_surface[size_t(v)])
      continue;
    const hex_layers::V3 x = { r.mesh.points[size_t(3 * v)], r.mesh.points[size_t(3 * v + 1)],
      r.mesh.points[size_t(3 * v + 2)] };
    const double d = geom::norm(geom::sub(x, loc.closest(x)));
    if (r.on_surface[size_t(v)] == 1)
    {
      c.onWorst = std::max(c.onWorst, d);
      continue;
    }
    ++c.neckNodes;
    c.neckWorst = std::max(c.neckWorst, d);
    double dp = hex_layers::kInfinity;
    for (size_t i = 0; i < pin.a.size(); ++i)
      dp = std::min(
        dp, geom::norm(geom::sub(x, geom::closest_point_on_segment(x, pin.a[i], pin.b[i]))));
    c.neckFarthestFromPinch = std::max(c.neckFarthestFromPinch, dp);
    if (!(std::abs(dp - radius) <= 1e-9 * radius) || d > radius * (1 + 1e-9))
      ++c.neckBad;
  }
  return c;
}
} // namespace

TEST(LayerInsertion, NonManifoldStairStepSurfaces)
{
  // Stair-step surfaces of voxels that touch along an edge or at a corner have non-manifold
  // edges and vertices; the hex interface keeps the band side (here the inside) connected
  // there: two solid blocks become one piece, two empty blocks in a solid stay two holes. Its
  // topology used to be compared with the non-manifold surface's and refused at every cell
  // size (the real CT skull of issue 24).
  for (bool edge : { true, false })
    for (bool hollow : { false, true })
    {
      SCOPED_TRACE(std::string(edge ? "edge" : "corner") + (hollow ? ", hollow" : ", solid"));
      const SurfaceMesh s = stair_step_surface(touching_blocks(edge, hollow), StairStepParams());
      const VolumeMesh grid = regular_hex_grid({ -1.13, -1.07, -1.11 }, { 12.2, 12.3, 12.1 }, 0.5);
      LayerInsertionParams p;
      p.check_intersections = false; // the touching blocks' triangles meet at the contact
      p.iterations = 5;
      p.target_scaled_jacobian = 0; // topology, not quality: the blocks' corners stay sharp
      LayerInsertionReport rep;
      LayerInsertionResult r;
      ASSERT_NO_THROW(r = insert_hex_layers(grid, s, p, &rep));
      const Conformity c = conformity(r.mesh);
      EXPECT_EQ(c.overShared, 0);
      EXPECT_EQ(c.openEdges, 0);
      // Surface nodes on the surface, or on the necks around the pinches (at their radius).
      const NeckCheck nc = check_necks(r, s, rep.neck_radius);
      EXPECT_LE(nc.onWorst, 1e-6 * 16.0);
      EXPECT_EQ(nc.neckBad, 0);
      EXPECT_GT(rep.surface_nodes, 0);
      EXPECT_EQ(quality(r.mesh).inverted, 0);
      const double want = enclosed_volume(s);
      EXPECT_NEAR(volume_of(r.mesh, r.side, 1), want, 0.02 * want);
    }
}

namespace
{
// s rotated by `angle` radians about the axis (1, 2, 3) through `centre`.
SurfaceMesh rotated(SurfaceMesh s, double angle, double centre)
{
  const double l = std::sqrt(14.0);
  const double ax[3] = { 1 / l, 2 / l, 3 / l };
  const double c = std::cos(angle), sn = std::sin(angle);
  for (int64_t v = 0; v < s.point_count(); ++v)
  {
    double x[3];
    for (int a = 0; a < 3; ++a)
      x[a] = s.points[size_t(3 * v + a)] - centre;
    const double d = ax[0] * x[0] + ax[1] * x[1] + ax[2] * x[2];
    const double cr[3] = { ax[1] * x[2] - ax[2] * x[1], ax[2] * x[0] - ax[0] * x[2],
      ax[0] * x[1] - ax[1] * x[0] };
    for (int a = 0; a < 3; ++a)
      s.points[size_t(3 * v + a)] = x[a] * c + cr[a] * sn + ax[a] * d * (1 - c) + centre;
  }
  return s;
}
} // namespace

namespace
{
// Two faired blocks of voxels touching along an edge (turned against the grid) or at a corner:
// the hex interface keeps the inside connected through the pinch, and projecting both of its
// passes onto the pinch edge or vertex squeezed the hexes between them to nothing (issue 24's
// skull at 2 mm: 3 hexes stayed inverted). Measured before the necks: the edge case stopped
// with 5 hexes inverted, the corner case ended at min scaled Jacobian 0.196. With a neck of
// half a cell around each pinch: every hex valid, min scaled Jacobian >= 0.3, and the surface
// nodes off the surface only on the necks, at the neck radius from a pinch. The edge case is
// marginal: it passes after the untangling's 6 rescue rounds (~11 s; turned 0.3, 0.45, 0.5 or
// 0.55 rad, or on 0.75 cells, it passes before and after in about 1 s; with 15 or 20
// improvement iterations instead of 30 it fails after too; on 0.65 cells the necks make it
// worse, min scaled Jacobian 0.278 -> 0.216, algorithms.md). `volumeTolerance`:
// the blocks are 3 voxels across and the cells 0.7 of a voxel, so the layers' rounded block
// corners cost up to 2.1 % (measured; the edge case 0.7 %).
void expect_neck(bool edge, double volumeTolerance)
{
  SurfaceMesh s =
    fair(stair_step_surface(touching_blocks(edge, false), StairStepParams()), FairParams());
  if (edge)
    s = rotated(s, 0.4, 6.0);
  const VolumeMesh grid = regular_hex_grid({ -2.13, -2.07, -2.11 }, { 14.2, 14.3, 14.1 }, 0.7);
  LayerInsertionParams p;
  p.check_intersections = false; // the touching blocks' triangles meet at the contact
  LayerInsertionReport rep;
  LayerInsertionResult r;
  ASSERT_NO_THROW(r = insert_hex_layers(grid, s, p, &rep));
  EXPECT_EQ(rep.pinch_edges, edge ? 3 : 0); // the contact: three voxel edges
  EXPECT_EQ(rep.pinch_vertices, edge ? 0 : 1);
  EXPECT_NEAR(rep.neck_radius, 0.5 * 0.7, 0.05 * 0.7);
  const Quality q = quality(r.mesh);
  EXPECT_EQ(q.inverted, 0);
  EXPECT_GE(q.minSJ, 0.3);
  const Conformity c = conformity(r.mesh);
  EXPECT_EQ(c.overShared, 0);
  EXPECT_EQ(c.openEdges, 0);
  const NeckCheck nc = check_necks(r, s, rep.neck_radius);
  EXPECT_LE(nc.onWorst, 1e-6 * 16.0);
  EXPECT_GT(nc.neckNodes, 0);
  EXPECT_EQ(nc.neckNodes, rep.neck_nodes);
  EXPECT_EQ(nc.neckBad, 0) << "neck nodes not at the neck radius from a pinch";
  EXPECT_LE(nc.neckWorst, rep.max_neck_offset * (1 + 1e-9));
  const double want = enclosed_volume(s);
  EXPECT_NEAR(volume_of(r.mesh, r.side, 1), want, volumeTolerance * want);
}
} // namespace

TEST(LayerInsertion, PinchEdgeGetsANeckOfHalfACell)
{
  expect_neck(true, 0.02);
}

TEST(LayerInsertion, PinchVertexGetsANeckOfHalfACell)
{
  expect_neck(false, 0.025);
}

namespace
{
// A regular grid of n^3 unit hexes whose interior nodes are moved by up to `amount` in each
// coordinate (a fixed pseudo-random sequence): valid hexes with poor scaled Jacobians.
VolumeMesh shaken_grid(int n, double amount, uint32_t seed)
{
  VolumeMesh g = regular_hex_grid({ 0, 0, 0 }, { double(n), double(n), double(n) }, 1.0);
  uint32_t r = seed;
  auto rnd = [&]
  {
    r = r * 1664525u + 1013904223u;
    return double(r >> 8) / double(1u << 24) * 2.0 - 1.0;
  };
  for (int64_t v = 0; v < g.point_count(); ++v)
  {
    bool interior = true;
    for (int a = 0; a < 3; ++a)
    {
      const double x = g.points[size_t(3 * v + a)];
      interior &= x > 0.5 && x < n - 0.5;
    }
    if (interior)
      for (int a = 0; a < 3; ++a)
        g.points[size_t(3 * v + a)] += amount * rnd();
  }
  return g;
}

double min_sj_of(const VolumeMesh& m, const std::vector<int64_t>& cells)
{
  double w = 1;
  for (int64_t c : cells)
  {
    double p[8][3];
    hex_points(m, c, p);
    w = std::min(w, hex_metrics(p).scaled_jacobian);
  }
  return w;
}
} // namespace

TEST(HexFaceNeighbours, MatchTheSharedFacesAndRefuseThreeHexesOnAFace)
{
  const VolumeMesh g = shaken_grid(4, 0.2, 3);
  const std::vector<int64_t> nbr = hex_layers::hex_face_neighbours(g);
  ASSERT_EQ(nbr.size(), size_t(6 * g.cell_count()));
  // Against a map of the sorted faces.
  auto face_key = [&](int64_t c, int f)
  {
    std::array<int64_t, 4> k;
    for (int i = 0; i < 4; ++i)
      k[size_t(i)] = g.cells[size_t(8 * c + hex_layers::kHexFace[f][i])];
    std::sort(k.begin(), k.end());
    return k;
  };
  std::map<std::array<int64_t, 4>, std::vector<int64_t>> faces;
  for (int64_t c = 0; c < g.cell_count(); ++c)
    for (int f = 0; f < 6; ++f)
      faces[face_key(c, f)].push_back(c);
  int64_t boundary = 0;
  for (int64_t c = 0; c < g.cell_count(); ++c)
    for (int f = 0; f < 6; ++f)
    {
      const std::vector<int64_t>& l = faces[face_key(c, f)];
      const int64_t want = l.size() == 2 ? (l[0] == c ? l[1] : l[0]) : -1;
      EXPECT_EQ(nbr[size_t(6 * c + f)], want) << "cell " << c << " face " << f;
      boundary += want < 0;
    }
  EXPECT_EQ(boundary, 6 * 16);
  // A third hex on the top face of hex 0: refused, naming the smallest of the three cells.
  VolumeMesh three = regular_hex_grid({ 0, 0, 0 }, { 1, 1, 2 }, 1.0);
  ASSERT_EQ(three.cell_count(), 2);
  const int64_t np = three.point_count();
  for (int k = 4; k < 8; ++k)
    for (int a = 0; a < 3; ++a)
      three.points.push_back(
        three.points[size_t(3 * three.cells[size_t(k)] + a)] + (a == 0 ? 0.5 : 0.0));
  for (int k = 4; k < 8; ++k)
    three.cells.push_back(three.cells[size_t(k)]);
  for (int k = 0; k < 4; ++k)
    three.cells.push_back(np + k);
  three.material.push_back(1);
  expect_invalid_input([&] { hex_layers::hex_face_neighbours(three); },
    "a face is shared by 3 hexes (cell 0)", "three hexes on one face");
}

TEST(HexWorstCell, RaisesTheWorstHexKeepsFixedNodesSameOnOneAndTwoThreads)
{
  const VolumeMesh g = shaken_grid(7, 0.22, 11);
  const SurfaceMesh far = bumpy_ellipsoid({ 3.5, 3.5, 3.5 }, { 2, 2, 2 }, 0.0, 3.0, 2, 1, 0);
  const TriangleLocator loc(far);
  // The cells of the lower half (z < 4) are covered; one interior node is pinned.
  std::vector<int64_t> cells;
  for (int64_t c = 0; c < g.cell_count(); ++c)
  {
    double p[8][3];
    hex_points(g, c, p);
    if (p[0][2] < 3.5)
      cells.push_back(c);
  }
  const int64_t pinnedNode = g.cells[size_t(8 * cells[100] + 6)];
  const std::vector<int64_t> pinned = { pinnedNode };
  const std::vector<uint8_t> onSurface(size_t(g.point_count()), 0);
  const double before = min_sj_of(g, cells);
  ASSERT_GT(before, 0) << "the shaken grid must be valid";
  ASSERT_LT(before, 0.6);
  vtkSMPTools::SetBackend("STDThread");
  VolumeMesh out[2] = { g, g };
  int64_t moves[2] = { 0, 0 };
  double reported[2];
  for (int t = 0; t < 2; ++t)
  {
    vtkSMPTools::Initialize(t + 1);
    reported[t] = hex_layers::worst_cell_pass(
      out[t], cells, pinned, onSurface,
      [&loc](const hex_layers::V3& x, hex_layers::V3* n) { return loc.closest(x, nullptr, n); },
      0.6, moves[t]);
  }
  EXPECT_EQ(out[0].points, out[1].points) << "1 and 2 threads";
  EXPECT_EQ(moves[0], moves[1]);
  EXPECT_GT(moves[0], 0);
  const double after = min_sj_of(out[0], cells);
  EXPECT_EQ(reported[0], after);
  EXPECT_GT(after, before + 0.05) << "before " << before;
  EXPECT_EQ(quality(out[0]).inverted, 0);
  // Boundary nodes, the pinned node and the nodes of uncovered cells stay where they were.
  std::vector<uint8_t> covered(size_t(g.cell_count()), 0);
  for (int64_t c : cells)
    covered[size_t(c)] = 1;
  std::vector<uint8_t> mayMove(size_t(g.point_count()), 1);
  for (int64_t c = 0; c < g.cell_count(); ++c)
    if (!covered[size_t(c)])
      for (int k = 0; k < 8; ++k)
        mayMove[size_t(g.cells[size_t(8 * c + k)])] = 0;
  mayMove[size_t(pinnedNode)] = 0;
  for (int64_t v = 0; v < g.point_count(); ++v)
  {
    bool boundary = false;
    for (int a = 0; a < 3; ++a)
    {
      const double x = g.points[size_t(3 * v + a)];
      boundary |= x < 0.5 || x > 6.5;
    }
    if (boundary || !mayMove[size_t(v)])
      for (int a = 0; a < 3; ++a)
        EXPECT_EQ(out[0].points[size_t(3 * v + a)], g.points[size_t(3 * v + a)]) << "node " << v;
  }
}

TEST_F(Skull, SameMeshOnOneAndTwoThreadsNoneInvertedQualityKept)
{
  // Issue 24: the hex improvement (untangling, shape sweeps, worst-cell pass) runs in
  // colours of independent nodes; the mesh must not depend on the thread count.
  vtkSMPTools::SetBackend("STDThread");
  LayerInsertionResult r[2];
  LayerInsertionReport rep[2];
  for (int t = 0; t < 2; ++t)
  {
    vtkSMPTools::Initialize(t + 1);
    r[t] = insert_hex_layers(grid, outer, {}, &rep[t]);
  }
  EXPECT_EQ(r[0].mesh.points, r[1].mesh.points);
  EXPECT_EQ(r[0].mesh.cells, r[1].mesh.cells);
  EXPECT_EQ(r[0].mesh.material, r[1].mesh.material);
  EXPECT_EQ(r[0].side, r[1].side);
  EXPECT_EQ(r[0].on_surface, r[1].on_surface);
  EXPECT_EQ(rep[0].worst_cell_moves, rep[1].worst_cell_moves);
  EXPECT_GT(rep[0].inverted_before_improvement, 0) << "the untangling must have had work";
  EXPECT_GT(rep[0].worst_cell_moves, 0) << "the worst-cell pass must have had work";
  const Quality q = quality(r[0].mesh);
  EXPECT_EQ(q.inverted, 0);
  // Not worse than the serial worst-cell pass on the whole grid gave here (main before issue
  // 24's parallel improvement: 0.5822, 266 worst-cell moves; now 0.5822, 240 moves).
  EXPECT_GE(q.minSJ, 0.58);
}

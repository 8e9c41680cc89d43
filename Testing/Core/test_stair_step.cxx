#include <gtest/gtest.h>

#include <vtkSMPTools.h>

#include "errors.h"
#include "phantom.h"
#include "stair_step_surface.h"
#include "surface_check.h"
#include "surface_topology.h"
#include "test_helpers.h"
#include "triangle_geometry.h"

using namespace biomesh;
using namespace biomesh::test;

namespace
{
std::multiset<std::tuple<double, double, double, int32_t, int32_t>> quad_centres(
  const SurfaceMesh& s)
{
  std::multiset<std::tuple<double, double, double, int32_t, int32_t>> out;
  for (int64_t f = 0; f < s.face_count(); ++f)
  {
    double c[3] = { 0, 0, 0 };
    for (int i = 0; i < 4; ++i)
      for (int a = 0; a < 3; ++a)
        c[a] += 0.25 * s.points[size_t(3 * s.faces[size_t(4 * f + i)] + a)];
    out.emplace(quantize(c[0]), quantize(c[1]), quantize(c[2]), s.materials[size_t(2 * f)],
      s.materials[size_t(2 * f + 1)]);
  }
  return out;
}

// Every invariant of a stair-step surface of v, for any fixture.
void expect_partition(const LabelVolume& v, int32_t bg = 0)
{
  StairStepParams p;
  p.background = bg;
  p.triangles = false;
  p.square_faces = SquareFaces::Off; // the voxel faces themselves (cut ones are checked below)
  const SurfaceMesh quads = stair_step_surface(v, p);
  // Exactly the faces between different labels, each once, with the right labels.
  EXPECT_EQ(quad_centres(quads), brute_force_faces(v, bg));
  p.triangles = true;
  const SurfaceMesh tris = stair_step_surface(v, p);
  EXPECT_EQ(tris.face_count(), 2 * quads.face_count());
  EXPECT_EQ(tris.point_count(), quads.point_count());
  // Merged points: no two points coincide.
  std::set<std::array<double, 3>> pts;
  for (int64_t i = 0; i < tris.point_count(); ++i)
    pts.insert({ tris.points[size_t(3 * i)], tris.points[size_t(3 * i + 1)],
      tris.points[size_t(3 * i + 2)] });
  EXPECT_EQ(int64_t(pts.size()), tris.point_count());
  p.square_faces = SquareFaces::On;
  const SurfaceMesh square = stair_step_surface(v, p);
  for (const SurfaceMesh* s : { &quads, &tris, &square })
  {
    const SurfaceTopology t = surface_topology(*s);
    EXPECT_EQ(t.open_material_edges, 0) << "every material's boundary is closed";
    EXPECT_EQ(t.misoriented_material_edges, 0) << "and consistently oriented";
    EXPECT_EQ(t.degenerate_faces, 0);
    EXPECT_EQ(t.duplicate_faces, 0) << "no overlaps";
    EXPECT_EQ(t.bad_material_pairs, 0);
    EXPECT_EQ(t.boundary_edges, 0);
    // Enclosed volume of each material equals its voxel volume (divergence theorem).
    std::map<int32_t, int64_t> counts = voxel_counts(v);
    std::vector<int32_t> labels;
    for (const auto& kv : counts)
      if (kv.first != bg)
        labels.push_back(kv.first);
    const auto vols = material_volumes(*s, labels);
    for (size_t i = 0; i < labels.size(); ++i)
      EXPECT_NEAR(vols[i], counts[labels[i]] * v.voxel_volume(), 1e-9 * (1 + vols[i]))
        << "label " << labels[i];
  }
}
} // namespace

TEST(StairStep, SingleVoxelIsACube)
{
  StairStepParams p;
  p.triangles = false;
  const SurfaceMesh s = stair_step_surface(single_voxel(), p);
  EXPECT_EQ(s.face_count(), 6);
  EXPECT_EQ(s.point_count(), 8);
  EXPECT_EQ(euler_characteristic(s), 2);
  expect_partition(single_voxel());
}

TEST(StairStep, Block2HasTwentyFourQuads)
{
  StairStepParams p;
  p.triangles = false;
  const SurfaceMesh s = stair_step_surface(block2(), p);
  EXPECT_EQ(s.face_count(), 24);
  EXPECT_EQ(s.point_count(), 26);
  EXPECT_EQ(euler_characteristic(s), 2);
  expect_partition(block2());
}

TEST(StairStep, ThreeMaterialsAtACornerShareInterfaces)
{
  const LabelVolume v = three_at_corner();
  expect_partition(v);
  const SurfaceMesh s = stair_step_surface(v, {});
  const SurfaceTopology t = surface_topology(s);
  EXPECT_GT(t.junction_edges, 0) << "junction curves where three materials meet";
  EXPECT_GT(t.nonmanifold_edges, 0);
  // Interfaces 1|2, 1|3, 2|3 and each with background.
  std::set<std::pair<int32_t, int32_t>> pairs;
  for (int64_t f = 0; f < s.face_count(); ++f)
    pairs.insert({ s.materials[size_t(2 * f)], s.materials[size_t(2 * f + 1)] });
  EXPECT_EQ(pairs.size(), 6u);
}

TEST(StairStep, DiagonalContactStaysClosed)
{
  expect_partition(diagonal_edge_contact());
  const SurfaceTopology t = surface_topology(stair_step_surface(diagonal_edge_contact(), {}));
  EXPECT_EQ(t.nonmanifold_edges, 1) << "the shared edge carries four faces";
}

TEST(StairStep, LabelsOnTheVolumeBorderAreClosed)
{
  LabelVolume v = make_volume(3, 3, 3, 4);
  set(v, 1, 1, 1, 9);
  expect_partition(v);
}

TEST(StairStep, RandomVolumesAreExactPartitions)
{
  for (uint32_t seed = 1; seed <= 12; ++seed)
  {
    SCOPED_TRACE(seed);
    expect_partition(random_volume(7, 2 + int(seed % 5), seed));
  }
}

TEST(StairStep, AnisotropicSpacingAndOriginAndLargeLabels)
{
  LabelVolume v = nested_balls(14, 6, 3, 85, 255);
  v.spacing = { 0.7, 1.3, 2.1 };
  v.origin = { -5, 3, 100 };
  expect_partition(v);
  const SurfaceMesh s = stair_step_surface(v, {});
  const auto labels = surface_labels(s);
  EXPECT_EQ(labels, (std::vector<int32_t>{ 0, 85, 255 }));
}

TEST(StairStep, NonZeroBackground)
{
  LabelVolume v = block2();
  for (auto& l : v.labels)
    l = l == 0 ? 7 : 3;
  expect_partition(v, 7);
}

TEST(StairStep, KeepLabelsAndResample)
{
  const LabelVolume v = three_at_corner();
  StairStepParams p;
  p.keep = { 1, 3 };
  const SurfaceMesh s = stair_step_surface(v, p);
  EXPECT_EQ(surface_labels(s), (std::vector<int32_t>{ 0, 1, 3 }));
  LabelVolume kept = v;
  keep_labels(kept, { 1, 3 }, 0);
  expect_partition(kept);

  PhantomParams pp;
  pp.dims = { 48, 48, 48 };
  const LabelVolume torso = make_phantom(pp);
  StairStepParams r;
  r.resample = 2;
  const SurfaceMesh coarse = stair_step_surface(torso, r);
  ResampleParams rp;
  rp.factor = 2;
  const LabelVolume small = resample_majority(torso, rp);
  r.resample = 1;
  const SurfaceMesh direct = stair_step_surface(small, r);
  EXPECT_EQ(coarse.faces, direct.faces);
  EXPECT_EQ(coarse.points, direct.points);
  expect_partition(small);
}

TEST(StairStep, SingleLabelGivesAnEmptySurface)
{
  EXPECT_EQ(stair_step_surface(make_volume(5, 5, 5, 0), {}).face_count(), 0);
  // A label filling the whole volume still has a boundary with the outside background.
  EXPECT_EQ(stair_step_surface(make_volume(2, 2, 2, 3), {}).face_count(), 2 * 24);
}

TEST(StairStep, InvalidVolumesThrow)
{
  EXPECT_THROW(stair_step_surface(LabelVolume(), {}), InvalidInputError);
  StairStepParams p;
  p.resample = 0;
  EXPECT_THROW(stair_step_surface(block2(), p), InvalidInputError);
}

TEST(StairStep, SameOutputForOneAndTwoThreadsAndAcrossRuns)
{
  PhantomParams pp;
  pp.dims = { 40, 44, 36 };
  const LabelVolume v = make_phantom(pp);
  vtkSMPTools::SetBackend("STDThread");
  vtkSMPTools::Initialize(1);
  const SurfaceMesh one = stair_step_surface(v, {});
  vtkSMPTools::Initialize(2);
  const SurfaceMesh two = stair_step_surface(v, {});
  const SurfaceMesh again = stair_step_surface(v, {});
  EXPECT_EQ(one.points, two.points);
  EXPECT_EQ(one.faces, two.faces);
  EXPECT_EQ(one.materials, two.materials);
  EXPECT_EQ(two.faces, again.faces);
  expect_partition(v);
}

TEST(StairStep, ViewsOfNarrowTypesMatchTheInt32Path)
{
  PhantomParams pp;
  pp.dims = { 30, 26, 22 };
  const LabelVolume v = make_phantom(pp);
  std::vector<uint8_t> u8(v.labels.begin(), v.labels.end());
  std::vector<int16_t> i16(v.labels.begin(), v.labels.end());
  LabelView<uint8_t> a;
  a.labels = u8.data();
  a.dims = v.dims;
  LabelView<int16_t> b;
  b.labels = i16.data();
  b.dims = v.dims;
  for (StairStepParams p :
    { StairStepParams{}, StairStepParams{ 0, { 2, 3 }, 1, true }, StairStepParams{ 0, {}, 2, true },
      StairStepParams{ 1, {}, 1, false }, StairStepParams{ -1, {}, 1, true } })
  {
    const SurfaceMesh ref = stair_step_surface(v, p);
    const SurfaceMesh sa = stair_step_surface(a, p), sb = stair_step_surface(b, p);
    EXPECT_EQ(sa.faces, ref.faces);
    EXPECT_EQ(sa.materials, ref.materials);
    EXPECT_EQ(sa.points, ref.points);
    EXPECT_EQ(sb.faces, ref.faces);
    EXPECT_EQ(sb.materials, ref.materials);
  }
  // A background uint8 cannot hold (-1): outside reads as -1, so every label has faces there.
  StairStepParams neg;
  neg.background = -1;
  const SurfaceMesh s = stair_step_surface(a, neg);
  EXPECT_EQ(surface_labels(s).front(), -1);
  EXPECT_TRUE(surface_topology(s).closed_and_oriented());
}

// Anisotropic voxels: every voxel face cut into near-square pieces. The same partition (closed,
// oriented, no overlap, exact volumes: expect_partition), no intersection, no sliver, and no
// point off the voxel edges and faces; isotropic voxels are left whole.
TEST(StairStep, SquareFacesOfAnisotropicVoxels)
{
  const std::array<double, 3> spacings[] = { { 0.7, 0.7, 2.5 }, { 1.0, 2.1, 0.5 },
    { 3.0, 1.0, 1.0 } };
  for (const auto& h : spacings)
    for (uint32_t seed = 1; seed <= 4; ++seed)
    {
      SCOPED_TRACE(::testing::Message() << h[0] << "x" << h[1] << "x" << h[2] << " seed " << seed);
      LabelVolume v = random_volume(6, 2 + int(seed % 3), seed);
      v.spacing = h;
      v.origin = { -1.5, 2.0, 7.25 };
      expect_partition(v);
      StairStepParams sq, whole;
      sq.square_faces = SquareFaces::On;
      whole.square_faces = SquareFaces::Off;
      const SurfaceMesh s = stair_step_surface(v, sq);
      const SurfaceMesh plain = stair_step_surface(v, whole);
      EXPECT_GT(s.face_count(), plain.face_count());
      const std::array<int, 3> k = square_face_pieces(h);
      const double hmin = std::min({ h[0], h[1], h[2] });
      double minAngle = 180, maxEdge = 0;
      for (int64_t f = 0; f < s.face_count(); ++f)
      {
        const std::array<double, 3> a = point(s, s.faces[size_t(3 * f)]),
                                    b = point(s, s.faces[size_t(3 * f + 1)]),
                                    c = point(s, s.faces[size_t(3 * f + 2)]);
        minAngle = std::min(minAngle, geom::min_angle_deg(a, b, c));
        for (const auto& [x, y] : { std::pair{ a, b }, std::pair{ b, c }, std::pair{ c, a } })
          maxEdge = std::max(maxEdge, geom::norm(geom::sub(x, y)));
      }
      EXPECT_GE(minAngle, 30.0) << "no sliver";
      EXPECT_LE(maxEdge, 1.5 * std::sqrt(2.0) * hmin);
      // Every point on the voxel lattice along at least two axes (on a voxel edge), its third
      // coordinate a piece boundary.
      for (int64_t i = 0; i < s.point_count(); ++i)
      {
        int onLattice = 0;
        for (int a = 0; a < 3; ++a)
        {
          const double u = (s.points[size_t(3 * i + a)] - v.origin[size_t(a)]) / h[size_t(a)] + 0.5;
          const double w = u * k[size_t(a)];
          EXPECT_NEAR(w, std::round(w), 1e-9);
          onLattice += std::abs(u - std::round(u)) < 1e-9;
        }
        EXPECT_GE(onLattice, 1);
      }
      const SurfaceCheckReport r = check_surface(s, {});
      EXPECT_TRUE(r.intersecting_pairs.empty());
      EXPECT_TRUE(r.degenerate_faces.empty());
      EXPECT_TRUE(r.open_edges.empty());
    }
  // Isotropic (and nearly isotropic: 1.4 rounds to 1) voxels are not cut.
  for (const std::array<double, 3> h : { std::array<double, 3>{ 1, 1, 1 }, { 2, 2, 2.8 } })
  {
    LabelVolume v = random_volume(6, 3, 5);
    v.spacing = h;
    StairStepParams sq, whole;
    sq.square_faces = SquareFaces::On;
    whole.square_faces = SquareFaces::Off;
    const SurfaceMesh a = stair_step_surface(v, sq), b = stair_step_surface(v, whole);
    EXPECT_EQ(a.points, b.points);
    EXPECT_EQ(a.faces, b.faces);
    EXPECT_EQ(a.materials, b.materials);
  }
  EXPECT_EQ(square_face_pieces({ 0.7, 0.7, 2.5 }), (std::array<int, 3>{ 1, 1, 4 }));
  EXPECT_EQ(square_face_pieces({ 0.617, 0.617, 1.333 }), (std::array<int, 3>{ 1, 1, 2 }));
}

// Auto (the default) cuts only when the uncut faces' triangles have an angle below auto_angle:
// the paper's 0.7 x 0.7 x 2.5 mm (15.6 degrees) and 1 : 3 voxels are cut, a liver CT's
// 0.617 x 0.617 x 1.333 (24.8 degrees) and 1 : 2 voxels are not; the threshold follows
// auto_angle, and Off and On override it.
TEST(StairStep, SquareFacesAutoCutsOnlyThinFaces)
{
  StairStepParams p;
  EXPECT_EQ(p.square_faces, SquareFaces::Auto);
  using A = std::array<int, 3>;
  EXPECT_EQ(square_face_pieces(p, { 0.7, 0.7, 2.5 }), (A{ 1, 1, 4 }));
  EXPECT_EQ(square_face_pieces(p, { 3.0, 1.0, 1.0 }), (A{ 3, 1, 1 }));
  EXPECT_EQ(square_face_pieces(p, { 0.617, 0.617, 1.333 }), (A{ 1, 1, 1 }));
  EXPECT_EQ(square_face_pieces(p, { 1.0, 2.0, 1.0 }), (A{ 1, 1, 1 }));
  EXPECT_EQ(square_face_pieces(p, { 1, 1, 1 }), (A{ 1, 1, 1 }));
  p.auto_angle = 30; // 1 : 2 is 26.6 degrees
  EXPECT_EQ(square_face_pieces(p, { 1.0, 2.0, 1.0 }), (A{ 1, 2, 1 }));
  p.square_faces = SquareFaces::Off;
  EXPECT_EQ(square_face_pieces(p, { 0.7, 0.7, 2.5 }), (A{ 1, 1, 1 }));
  p.square_faces = SquareFaces::On;
  EXPECT_EQ(square_face_pieces(p, { 0.617, 0.617, 1.333 }), (A{ 1, 1, 2 }));
  // The surfaces themselves: auto on 1 : 3 voxels is the cut surface, on 1 : 2 the whole one.
  LabelVolume v = random_volume(6, 3, 2);
  StairStepParams on, off, automatic;
  on.square_faces = SquareFaces::On;
  off.square_faces = SquareFaces::Off;
  for (const auto& [h, cut] : { std::pair{ std::array<double, 3>{ 1, 1, 3 }, true },
         std::pair{ std::array<double, 3>{ 1, 1, 2 }, false } })
  {
    v.spacing = h;
    const SurfaceMesh a = stair_step_surface(v, automatic);
    const SurfaceMesh b = stair_step_surface(v, cut ? on : off);
    EXPECT_EQ(a.points, b.points);
    EXPECT_EQ(a.faces, b.faces);
  }
  StairStepParams bad;
  bad.square_faces = static_cast<SquareFaces>(3);
  EXPECT_THROW(bad.validate(), InvalidInputError);
}

// Material wedges around surface edges: the fan computation, the whole-surface scan, and the
// floors that fairing and decimation keep on thin structures (the real liver's 2-voxel label 84,
// squeezed between two others, was folded flat by both before the floor).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "decimate.h"
#include "fair.h"
#include "stair_step_surface.h"
#include "surface_check.h"
#include "surface_features.h"
#include "surface_wedges.h"
#include "test_helpers.h"

using namespace biomesh;

namespace
{
// A face (a, b, apex) around edge a-b: apex at angle `deg` in the plane x = 0 (edge along x),
// labels m0 | m1 with the normal by the vertex order.
FanFace fan_face(double deg, int32_t m0, int32_t m1, bool flip = false)
{
  const double t = deg * 3.14159265358979323846 / 180.0;
  FanFace f;
  f.apex[0] = 0.5;
  f.apex[1] = std::cos(t);
  f.apex[2] = std::sin(t);
  // Face (a, b, apex) with a = 0, b = (1, 0, 0): normal = b x apex.
  const double n[3] = { 0.0, -f.apex[2], f.apex[1] };
  for (int k = 0; k < 3; ++k)
    f.normal[k] = flip ? -n[k] : n[k];
  f.m0 = m0;
  f.m1 = m1;
  return f;
}

const double A[3] = { 0, 0, 0 }, B[3] = { 1, 0, 0 };

// Two materials meeting at the plane x = 7 (1 below, 3 above) and a small blob of label 2 on
// the 1 side of it, `nx` x `ny` x `nz` voxels: the real liver's 2-voxel label 84 between 85 and
// 255, which fairing shrank into a lens whose rim folded flat.
LabelVolume blob_at_interface(int nx, int ny, int nz)
{
  LabelVolume v = test::make_volume(14, 12, 12);
  for (int64_t k = 2; k < 10; ++k)
    for (int64_t j = 2; j < 10; ++j)
      for (int64_t i = 2; i < 12; ++i)
        test::set(v, i, j, k, i < 7 ? 1 : 3);
  for (int64_t k = 5; k < 5 + nz; ++k)
    for (int64_t j = 5; j < 5 + ny; ++j)
      for (int64_t i = 7 - nx; i < 7; ++i)
        test::set(v, i, j, k, 2);
  return v;
}

// Three labels in a row along x, the middle one `thick` voxels thick and only `height` voxels
// tall: a thin layer squeezed between two materials, all inside the background.
LabelVolume thin_layer(int thick, int height)
{
  LabelVolume v = test::make_volume(14, 12, 12);
  for (int64_t k = 2; k < 10; ++k)
    for (int64_t j = 2; j < 10; ++j)
      for (int64_t i = 2; i < 12; ++i)
      {
        const int64_t mid0 = 7 - thick / 2;
        int32_t l = i < mid0 ? 1 : i < mid0 + thick ? 2 : 3;
        if (l == 2 && (j < 5 || j >= 5 + height))
          l = 1;
        test::set(v, i, j, k, l);
      }
  return v;
}
// The shortest chord (sheet edge between two feature vertices) of `out` as a fraction of its
// length in `in` (same connectivity).
double shortest_chord_fraction(const SurfaceMesh& in, const SurfaceMesh& out)
{
  const SurfaceFeatures F = classify_surface(out);
  double worst = 1e300;
  for (size_t e = 0; e < F.edges.size(); ++e)
  {
    const int64_t a = F.edges[e][0], b = F.edges[e][1];
    if (F.edge_is_feature[e] || F.kind[size_t(a)] == VertexKind::Sheet ||
        F.kind[size_t(b)] == VertexKind::Sheet)
      continue;
    auto len = [&](const SurfaceMesh& s)
    { return geom::norm(geom::sub(test::surface_point(s, a), test::surface_point(s, b))); };
    worst = std::min(worst, len(out) / len(in));
  }
  return worst;
}
} // namespace

TEST(SurfaceWedges, FanSectorsAndTheirLabels)
{
  // Two faces 90 degrees apart: material 1 in the 90-degree sector, 2 in the 270-degree one.
  // Face at 0 degrees: its normal (0, 0, 1) points towards increasing angle, into m1.
  const FanFace f[2] = { fan_face(0, 2, 1), fan_face(90, 1, 2) };
  WedgeFloor floor;
  floor.material_deg = 45;
  floor.background = 0;
  EXPECT_NEAR(fan_wedge_ratio(A, B, f, 2, floor), 2.0, 1e-12);
  EXPECT_NEAR(fan_min_material_wedge(A, B, f, 2, 0), 90.0, 1e-9);
  // When the 90-degree sector is the background only the 270-degree material counts.
  const FanFace g[2] = { fan_face(0, 1, 0), fan_face(90, 0, 1) };
  EXPECT_NEAR(fan_min_material_wedge(A, B, g, 2, 0), 270.0, 1e-9);
  // A single face (open surface) is no wedge at all.
  EXPECT_TRUE(std::isinf(fan_wedge_ratio(A, B, f, 1, floor)));
}

TEST(SurfaceWedges, FoldAndJunction)
{
  // A fold: two faces at the same angle leave a zero sector.
  const FanFace fold[2] = { fan_face(30, 1, 2), fan_face(30, 1, 2, true) };
  EXPECT_EQ(fan_wedge_ratio(A, B, fold, 2, WedgeFloor()), 0.0);
  // A junction of three materials at 0, 120 and 125 degrees: the 5-degree sector is thin.
  const FanFace j[3] = { fan_face(0, 1, 3, true), fan_face(120, 1, 2), fan_face(125, 2, 3) };
  EXPECT_NEAR(fan_min_material_wedge(A, B, j, 3, 0), 5.0, 1e-9);
  WedgeFloor floor;
  floor.material_deg = 20;
  EXPECT_NEAR(fan_wedge_ratio(A, B, j, 3, floor), 0.25, 1e-9);
  // Faces in any order give the same answer.
  const FanFace k[3] = { j[2], j[0], j[1] };
  EXPECT_NEAR(fan_min_material_wedge(A, B, k, 3, 0), 5.0, 1e-9);
}

TEST(SurfaceWedges, StairStepSurfacesHaveRightAngles)
{
  for (const LabelVolume& v : { test::single_voxel(), test::three_at_corner(), thin_layer(1, 2),
         test::random_volume(10, 4, 7) })
  {
    const SurfaceMesh s = stair_step_surface(v, StairStepParams());
    const EdgeFans fans(s);
    const double w = fans.smallest_material_wedge(s, s.points.data(), 0);
    EXPECT_NEAR(w, 90.0, 1e-9);
    EXPECT_TRUE(fans.thin_edges(s, s.points.data(), WedgeFloor()).empty());
    const SurfaceCheckReport r = check_surface(s);
    EXPECT_TRUE(r.folded_edges.empty());
    EXPECT_NEAR(r.smallest_material_wedge, 90.0, 1e-9);
  }
}

TEST(SurfaceWedges, SurfaceCheckRefusesFolds)
{
  // A tet of material 1 flattened to a millionth of its size: no face is degenerate and none
  // intersects another, but the material's sectors at the base edges are a millionth of a
  // radian: a fold.
  for (double h : { 1e-6, 1e-3 })
  {
    SurfaceMesh s;
    s.points = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0.3, 0.3, h };
    const int64_t tri[4][4] = { { 0, 1, 2, 3 }, { 0, 1, 3, 2 }, { 1, 2, 3, 0 }, { 0, 2, 3, 1 } };
    for (const auto& t : tri)
    {
      // Normal from the background (0) into material 1: towards the opposite vertex.
      const geom::V3 a = test::surface_point(s, t[0]), b = test::surface_point(s, t[1]),
                     c = test::surface_point(s, t[2]), o = test::surface_point(s, t[3]);
      const bool in = geom::dot(geom::cross(geom::sub(b, a), geom::sub(c, a)), geom::sub(o, a)) > 0;
      s.faces.insert(s.faces.end(), { t[0], in ? t[1] : t[2], in ? t[2] : t[1] });
      s.materials.insert(s.materials.end(), { 0, 1 });
    }
    const SurfaceCheckReport r = check_surface(s);
    EXPECT_TRUE(r.degenerate_faces.empty());
    EXPECT_TRUE(r.intersecting_pairs.empty());
    EXPECT_TRUE(r.open_edges.empty());
    EXPECT_EQ(r.folded_edges.size(), 3u) << "h " << h;
    EXPECT_FALSE(r.tetgen_ready());
    EXPECT_LT(r.smallest_material_wedge, 1.0);
    EXPECT_GT(r.smallest_material_wedge, 0.0);
  }
}

TEST(SurfaceWedges, FairingAndDecimationKeepTheFloorOnThinLayers)
{
  // One- and two-voxel layers, short and tall: smoothing alone folds the short one-voxel layer.
  for (int thick : { 1, 2 })
    for (int height : { 1, 2, 4 })
    {
      SCOPED_TRACE("layer " + std::to_string(thick) + " x " + std::to_string(height));
      const LabelVolume v = thin_layer(thick, height);
      const SurfaceMesh s = stair_step_surface(v, StairStepParams());
      FairParams fp;
      const SurfaceMesh faired = fair(s, fp);
      const EdgeFans fans(faired);
      EXPECT_GE(fans.smallest_material_wedge(faired, faired.points.data(), 0),
        fp.wedge.material_deg - 1e-9);
      EXPECT_TRUE(check_surface(faired).tetgen_ready());
      EXPECT_GE(shortest_chord_fraction(s, faired), fp.min_chord - 1e-12);
      DecimateParams dp;
      dp.target_reduction = 0.8;
      DecimateReport dr;
      const SurfaceMesh dec = decimate(faired, dp, &dr);
      const EdgeFans dfans(dec);
      EXPECT_GE(
        dfans.smallest_material_wedge(dec, dec.points.data(), 0), dp.wedge.material_deg - 1e-9);
      EXPECT_TRUE(check_surface(dec).tetgen_ready());
      EXPECT_LT(dec.face_count(), s.face_count());
    }
}

TEST(SurfaceWedges, FairingKeepsSmallBlobsAtInterfacesOpen)
{
  // Without the floor, fairing folds the smallest blobs; with it, no wedge ends below the floor
  // and the surface stays TetGen-ready, for every blob size.
  int folded = 0, squeezed = 0;
  for (const auto& d : std::vector<std::array<int, 3>>{
         { 1, 1, 1 }, { 1, 2, 1 }, { 2, 1, 1 }, { 1, 1, 3 }, { 2, 2, 2 } })
  {
    SCOPED_TRACE(
      "blob " + std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]));
    const SurfaceMesh s =
      stair_step_surface(blob_at_interface(d[0], d[1], d[2]), StairStepParams());
    FairParams fp;
    const SurfaceMesh faired = fair(s, fp);
    const EdgeFans fans(faired);
    EXPECT_GE(
      fans.smallest_material_wedge(faired, faired.points.data(), 0), fp.wedge.material_deg - 1e-9);
    EXPECT_TRUE(check_surface(faired).tetgen_ready());
    // Junction curves one voxel apart do not slide together.
    EXPECT_GE(shortest_chord_fraction(s, faired), fp.min_chord - 1e-12);
    FairParams loose;
    loose.wedge.material_deg = 0;
    loose.wedge.background_deg = 0;
    loose.min_chord = 0;
    loose.preserve_volumes = false; // Taubin's filter alone (the volume balance inflates blobs)
    const SurfaceMesh f2 = fair(s, loose);
    const EdgeFans f2fans(f2);
    folded += f2fans.smallest_material_wedge(f2, f2.points.data(), 0) < fp.wedge.material_deg;
    squeezed += shortest_chord_fraction(s, f2) < fp.min_chord;
  }
  EXPECT_GT(folded, 0) << "no blob came below the floor without it: the fixture tests nothing";
  EXPECT_GT(squeezed, 0) << "no chord was squeezed without the bound: the fixture tests nothing";
}

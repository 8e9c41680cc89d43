#include <gtest/gtest.h>

#include <vtkSMPTools.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <set>

#include "decimate.h"
#include "errors.h"
#include "fair.h"
#include "phantom.h"
#include "stair_step_surface.h"
#include "surface_check.h"
#include "surface_features.h"
#include "surface_topology.h"
#include "test_helpers.h"
#include "tetrahedralize.h"
#include "triangle_geometry.h"

using namespace biomesh;
using namespace biomesh::test;

namespace
{
// Every invariant the issue asks of a decimated multi-material surface.
void expect_decimation_invariants(const SurfaceMesh& in, const SurfaceMesh& out,
  const DecimateParams& p, double hausdorffBound, double volumeTol, int64_t reportedSmall = 0)
{
  EXPECT_TRUE(surface_topology(out).closed_and_oriented()) << "every material closed and oriented";
  for (const auto& pr : pairs_of(in))
    EXPECT_EQ(
      euler_characteristic(out, pr.first, pr.second), euler_characteristic(in, pr.first, pr.second))
      << "sheet " << pr.first << "|" << pr.second << " keeps its Euler characteristic";
  EXPECT_EQ(pairs_of(out), pairs_of(in)) << "no sheet vanishes or appears";
  const SurfaceCheckReport c = check_surface(out);
  EXPECT_TRUE(c.intersecting_pairs.empty()) << c.intersecting_pairs.size() << " intersecting pairs";
  EXPECT_TRUE(c.tetgen_ready());
  // Triangles below the angle bound are only those the report owns up to.
  int64_t small = 0;
  for (double a : face_min_angles(out))
    small += a < p.min_angle - 1e-9;
  EXPECT_LE(small, reportedSmall) << "triangles below " << p.min_angle << " degrees";
  const double h = std::max(one_sided_hausdorff(in, out), one_sided_hausdorff(out, in));
  EXPECT_LE(h, hausdorffBound) << "symmetric Hausdorff distance";
  const std::vector<int32_t> labels = surface_labels(in);
  const auto v0 = material_volumes(in, labels), v1 = material_volumes(out, labels);
  for (size_t i = 0; i < labels.size(); ++i)
    if (labels[i] != 0)
      EXPECT_NEAR(v1[i], v0[i], volumeTol * v0[i]) << "material " << labels[i];
}
} // namespace

TEST(Decimate, TorsoKeepsThePartition)
{
  // The 90 % / 128^3 acceptance run is in Testing/Acceptance; this is its small sibling.
  PhantomParams pp;
  pp.dims = { 64, 64, 64 };
  const SurfaceMesh in = fair(stair_step_surface(make_phantom(pp), {}), {});
  DecimateParams p;
  p.target_reduction = 0.85;
  DecimateReport r;
  const SurfaceMesh out = decimate(in, p, &r);
  std::printf("decimate torso 64^3: %lld -> %lld triangles, %lld collapses, %lld flips, refused "
              "topology %lld normal %lld angle %lld intersection %lld\n",
    (long long)r.input_faces, (long long)r.output_faces, (long long)r.collapses, (long long)r.flips,
    (long long)r.rejected_topology, (long long)r.rejected_normal, (long long)r.rejected_angle,
    (long long)r.rejected_intersection);
  EXPECT_LE(double(out.face_count()), 0.15 * double(in.face_count()) + 1);
  expect_decimation_invariants(in, out, p, 1.0, 0.015, r.small_angle_faces);
  // Junction curves and corners survive: the output still has curve vertices and corners.
  const SurfaceFeatures F = classify_surface(out);
  EXPECT_GT(F.count(VertexKind::Curve), 0);
  // TetGen accepts it.
  TetrahedralizeParams tp;
  tp.keep_boundary = true;
  EXPECT_GT(tetrahedralize(out, tp).cell_count(), 0);
}

TEST(Decimate, BlocksAreCutAcrossTheAxisWithTheMostVoxels)
{
  // The slabs go across the axis with the most voxels (the longest in millimetres when the
  // spacing is unknown): across the slices of a CT (z at 2.5 mm against 0.7 mm in-plane, the
  // longest axis in mm but the fewest voxels) the blocks left four times the serial
  // decimation's triangles under the angle bound (a thorax, algorithms.md). Each case: dims,
  // spacing, and the axes allowed.
  struct Case
  {
    std::array<int64_t, 3> dims;
    std::array<double, 3> spacing;
    std::set<int> axes;
  };
  const Case cases[] = {
    { { 20, 20, 40 }, { 1, 1, 1 }, { 2 } },       // isotropic: the longest axis, z
    { { 24, 24, 16 }, { 1, 1, 4 }, { 0, 1 } },    // z longest in mm, but the fewest voxels
    { { 12, 30, 30 }, { 3, 1, 1 }, { 1, 2 } },    // x longest in mm, but the fewest voxels
    { { 30, 20, 24 }, { 1, 1.5, 1 }, { 0 } },     // x the most voxels
    { { 24, 24, 16 }, { 0, 0, 0 }, { 0, 1, 2 } }, // (unknown: the longest axis, below)
  };
  for (const Case& c : cases)
  {
    PhantomParams pp;
    pp.dims = c.dims;
    pp.spacing = c.spacing[0] > 0 ? c.spacing : std::array<double, 3>{ 1, 1, 4 };
    const SurfaceMesh in = fair(stair_step_surface(make_phantom(pp), {}), {});
    DecimateParams p;
    p.blocks = 2;
    p.voxel_spacing = c.spacing;
    DecimateReport r;
    const SurfaceMesh out = decimate(in, p, &r);
    SCOPED_TRACE("spacing " + std::to_string(pp.spacing[0]) + " " + std::to_string(pp.spacing[1]) +
                 " " + std::to_string(pp.spacing[2]) + (c.spacing[0] > 0 ? "" : " (unknown)"));
    EXPECT_EQ(r.blocks, 2);
    EXPECT_EQ(c.axes.count(r.block_axis), 1u) << "cut across axis " << r.block_axis;
    if (c.spacing[0] == 0)
      EXPECT_EQ(r.block_axis, 2) << "spacing unknown: across the longest axis of the box";
    expect_decimation_invariants(in, out, p,
      *std::max_element(pp.spacing.begin(), pp.spacing.end()), 0.02, r.small_angle_faces);
  }
}

TEST(Decimate, BlocksKeepThePartitionAndDoNotDependOnTheThreads)
{
  // Decimation in blocks (the default from 100,000 triangles) forced onto small inputs: the
  // seams between blocks must leave the same invariants as the serial decimation, and the
  // result may depend on the block count only.
  PhantomParams pp;
  pp.dims = { 48, 48, 48 };
  const SurfaceMesh in = fair(stair_step_surface(make_phantom(pp), {}), {});
  DecimateParams p;
  p.target_reduction = 0.85;
  for (int blocks : { 2, 5 })
  {
    p.blocks = blocks;
    vtkSMPTools::SetBackend("STDThread");
    vtkSMPTools::Initialize(1);
    DecimateReport r;
    const SurfaceMesh a = decimate(in, p, &r);
    vtkSMPTools::Initialize(2);
    const SurfaceMesh b = decimate(in, p);
    SCOPED_TRACE("blocks " + std::to_string(blocks));
    std::printf("decimate torso 48^3 in %d blocks: %lld -> %lld triangles\n", blocks,
      (long long)in.face_count(), (long long)a.face_count());
    EXPECT_EQ(r.blocks, blocks);
    EXPECT_EQ(a.points, b.points) << "same result for 1 and 2 threads";
    EXPECT_EQ(a.faces, b.faces);
    // The seams reach the target too (within 1 % of the input).
    EXPECT_LE(double(a.face_count()), 0.16 * double(in.face_count()));
    expect_decimation_invariants(in, a, p, 1.0, 0.015, r.small_angle_faces);
    TetrahedralizeParams tp;
    tp.keep_boundary = true;
    EXPECT_GT(tetrahedralize(a, tp).cell_count(), 0);
  }
  // Pinned points stay in blocks too, on a seam or not.
  p.blocks = 2;
  p.pinned.clear();
  for (int64_t i = 0; i < in.point_count(); i += in.point_count() / 7)
    p.pinned.push_back(i);
  const SurfaceMesh out = decimate(in, p);
  std::set<std::array<double, 3>> outPts;
  for (int64_t i = 0; i < out.point_count(); ++i)
    outPts.insert(
      { out.points[size_t(3 * i)], out.points[size_t(3 * i + 1)], out.points[size_t(3 * i + 2)] });
  for (int64_t id : p.pinned)
    EXPECT_TRUE(outPts.count(
      { in.points[size_t(3 * id)], in.points[size_t(3 * id + 1)], in.points[size_t(3 * id + 2)] }))
      << "pinned point " << id;
}

TEST(Decimate, RawStairStepAndThreeMaterialCorners)
{
  // Straight from the stair-step filter (non-manifold, flat faces, 90 degree edges).
  const SurfaceMesh in = stair_step_surface(nested_balls(24, 10, 5), {});
  DecimateParams p;
  p.target_reduction = 0.8;
  const SurfaceMesh out = decimate(in, p);
  EXPECT_LT(out.face_count(), in.face_count());
  DecimateReport rr;
  const SurfaceMesh again = decimate(in, p, &rr);
  expect_decimation_invariants(in, again, p, 1.5, 0.02, rr.small_angle_faces);

  const SurfaceMesh corner = stair_step_surface(three_at_corner(), {});
  const SurfaceFeatures F0 = classify_surface(corner);
  DecimateReport rc;
  const SurfaceMesh dc = decimate(corner, p, &rc);
  expect_decimation_invariants(corner, dc, p, 1.5, 0.05, rc.small_angle_faces);
  // Corners never move nor vanish: every input corner position is an output point.
  std::set<std::array<double, 3>> outPts;
  for (int64_t i = 0; i < dc.point_count(); ++i)
    outPts.insert(
      { dc.points[size_t(3 * i)], dc.points[size_t(3 * i + 1)], dc.points[size_t(3 * i + 2)] });
  for (int64_t i = 0; i < corner.point_count(); ++i)
    if (F0.kind[size_t(i)] == VertexKind::Corner)
      EXPECT_TRUE(outPts.count({ corner.points[size_t(3 * i)], corner.points[size_t(3 * i + 1)],
        corner.points[size_t(3 * i + 2)] }))
        << "corner " << i;
}

TEST(Decimate, PinnedPointsStayAndDiagonalContactsSurvive)
{
  const SurfaceMesh in = stair_step_surface(diagonal_edge_contact(), {});
  DecimateParams p;
  p.target_reduction = 0.5;
  p.pinned = { 0, 3 };
  const SurfaceMesh out = decimate(in, p);
  EXPECT_TRUE(surface_topology(out).closed_and_oriented());
  EXPECT_EQ(surface_topology(out).nonmanifold_edges, 1) << "the diagonal contact edge stays";
  std::set<std::array<double, 3>> outPts;
  for (int64_t i = 0; i < out.point_count(); ++i)
    outPts.insert(
      { out.points[size_t(3 * i)], out.points[size_t(3 * i + 1)], out.points[size_t(3 * i + 2)] });
  for (int64_t id : p.pinned)
    EXPECT_TRUE(outPts.count(
      { in.points[size_t(3 * id)], in.points[size_t(3 * id + 1)], in.points[size_t(3 * id + 2)] }));
}

TEST(Decimate, OpenSurfaceBoundaryIsKept)
{
  SurfaceMesh s = fair(stair_step_surface(nested_balls(20, 8, 3), {}), {});
  // Drop the faces with y above the centre: an open surface.
  SurfaceMesh open;
  open.points = s.points;
  for (int64_t f = 0; f < s.face_count(); ++f)
  {
    double y = 0;
    for (int i = 0; i < 3; ++i)
      y += s.points[size_t(3 * s.faces[size_t(3 * f + i)] + 1)] / 3;
    if (y < 9.5)
    {
      open.faces.insert(open.faces.end(), s.faces.begin() + 3 * f, s.faces.begin() + 3 * f + 3);
      open.materials.insert(
        open.materials.end(), s.materials.begin() + 2 * f, s.materials.begin() + 2 * f + 2);
    }
  }
  const int64_t boundaryBefore = surface_topology(open).boundary_edges;
  DecimateParams p;
  p.target_reduction = 0.7;
  const SurfaceMesh out = decimate(open, p);
  EXPECT_EQ(surface_topology(out).boundary_edges, boundaryBefore) << "boundary kept";
  EXPECT_TRUE(find_intersections(out).empty());
}

TEST(Decimate, DeterministicAndBadInput)
{
  const SurfaceMesh in = fair(stair_step_surface(three_at_corner(), {}), {});
  const SurfaceMesh a = decimate(in, {}), b = decimate(in, {});
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.materials, b.materials);
  StairStepParams quads;
  quads.triangles = false;
  EXPECT_THROW(decimate(stair_step_surface(block2(), quads), {}), InvalidInputError);
  SurfaceMesh nomat = in;
  nomat.materials.pop_back();
  EXPECT_THROW(decimate(nomat, {}), InvalidInputError);
  DecimateParams bad;
  bad.target_reduction = 1.0;
  EXPECT_THROW(decimate(in, bad), InvalidInputError);
  bad.target_reduction = 0.5;
  bad.min_angle = 70;
  EXPECT_THROW(decimate(in, bad), InvalidInputError);
  bad.min_angle = 15;
  bad.finish_angle = 60;
  EXPECT_THROW(decimate(in, bad), InvalidInputError);
  bad.finish_angle = 22;
  bad.max_edge = 0.5;
  EXPECT_THROW(decimate(in, bad), InvalidInputError);
  bad.max_edge = 0;
  for (double h :
    { -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity() })
  {
    bad.voxel_spacing = { 1, h, 1 };
    EXPECT_THROW(decimate(in, bad), InvalidInputError) << "voxel spacing " << h;
  }
  EXPECT_EQ(decimate(SurfaceMesh(), {}).face_count(), 0);
}

namespace
{
int64_t triangles_below(const SurfaceMesh& s, double degrees)
{
  int64_t n = 0;
  for (double a : face_min_angles(s))
    n += a < degrees;
  return n;
}

double longest_edge(const SurfaceMesh& s)
{
  double l = 0;
  for (int64_t f = 0; f < s.face_count(); ++f)
    for (int k = 0; k < 3; ++k)
      l = std::max(l, geom::norm(geom::sub(surface_point(s, s.faces[size_t(3 * f + k)]),
                        surface_point(s, s.faces[size_t(3 * f + (k + 1) % 3)]))));
  return l;
}
} // namespace

TEST(Decimate, FinishAngleAndMaximumEdge)
{
  PhantomParams pp;
  pp.dims = { 64, 64, 64 };
  const SurfaceMesh in = fair(stair_step_surface(make_phantom(pp), {}), {});
  DecimateParams p;
  p.finish_angle = 0;
  DecimateReport r0, r1, r2;
  const SurfaceMesh plain = decimate(in, p, &r0);
  p.finish_angle = 22;
  const SurfaceMesh finished = decimate(in, p, &r1);
  std::printf("torso 64^3: triangles under 20 degrees %lld without the finish, %lld with it "
              "(%lld -> %lld triangles); longest edge %.2f\n",
    (long long)triangles_below(plain, 20), (long long)triangles_below(finished, 20),
    (long long)plain.face_count(), (long long)finished.face_count(), longest_edge(finished));
  EXPECT_LT(double(triangles_below(finished, 20)), 0.7 * double(triangles_below(plain, 20)));
  EXPECT_LE(finished.face_count(), plain.face_count());
  expect_decimation_invariants(in, finished, p, 1.0, 0.015, r1.small_angle_faces);
  // Sheet vertices with three faces (a tet under one has three faces on the surface): the
  // finish removes them where the error bound allows (64^3 torso: 4 -> 1).
  auto valence3 = [](const SurfaceMesh& s)
  {
    const SurfaceFeatures F = classify_surface(s);
    int64_t n = 0;
    for (int64_t v = 0; v < s.point_count(); ++v)
      n += F.kind[size_t(v)] == VertexKind::Sheet &&
           F.vertex_face_offsets[size_t(v + 1)] - F.vertex_face_offsets[size_t(v)] == 3;
    return n;
  };
  std::printf(
    "sheet vertices with three faces: %lld without the finish, %lld with it (%lld removed)\n",
    (long long)valence3(plain), (long long)valence3(finished), (long long)r1.valence3_removed);
  EXPECT_GT(r1.valence3_removed, 0);
  EXPECT_LT(valence3(finished), valence3(plain));
  // An edge bound (x the median input edge, 1 voxel here): collapses stop creating longer
  // edges; relaxation and flips may stretch a few a little further.
  p.max_edge = 4;
  const SurfaceMesh bounded = decimate(in, p, &r2);
  EXPECT_GT(r2.rejected_length, 0);
  EXPECT_LT(longest_edge(bounded), longest_edge(finished));
  EXPECT_LE(longest_edge(bounded), 1.5 * 4);
  expect_decimation_invariants(in, bounded, p, 1.0, 0.015, r2.small_angle_faces);
}

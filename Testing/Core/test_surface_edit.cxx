#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "errors.h"
#include "stair_step_surface.h"
#include "surface_edit.h"
#include "surface_topology.h"
#include "test_helpers.h"

using namespace biomesh;
using namespace biomesh::test;

namespace
{
const SurfaceMesh& balls_surface()
{
  static const SurfaceMesh s = stair_step_surface(nested_balls(16, 7, 3), {});
  return s;
}

void reverse(SurfaceMesh& s, int64_t f)
{
  const int n = s.verts_per_face;
  std::reverse(s.faces.begin() + f * n + 1, s.faces.begin() + (f + 1) * n);
}

// Face f of a and face g of b have the same vertex cycle (same orientation, any rotation).
bool same_cycle(const SurfaceMesh& a, int64_t f, const SurfaceMesh& b, int64_t g)
{
  const int n = a.verts_per_face;
  for (int r = 0; r < n; ++r)
  {
    bool eq = true;
    for (int i = 0; i < n && eq; ++i)
      eq = a.faces[size_t(f * n + i)] == b.faces[size_t(g * n + (i + r) % n)];
    if (eq)
      return true;
  }
  return false;
}

// Every face of a, in order, equals b's (orientation included).
int64_t differing_faces(const SurfaceMesh& a, const SurfaceMesh& b)
{
  EXPECT_EQ(a.face_count(), b.face_count());
  int64_t d = 0;
  for (int64_t f = 0; f < std::min(a.face_count(), b.face_count()); ++f)
    d += !same_cycle(a, f, b, f);
  return d;
}

std::vector<double> label_volumes(const SurfaceMesh& s)
{
  return material_volumes(s, surface_labels(s));
}

// Pseudo-random subset of faces (about `fraction` of them), deterministic.
std::vector<int64_t> random_faces(int64_t nf, double fraction, uint32_t seed)
{
  std::vector<int64_t> ids;
  uint32_t x = seed * 2654435761u + 7u;
  for (int64_t f = 0; f < nf; ++f)
  {
    x = x * 1664525u + 1013904223u;
    if (double(x >> 8) / double(1u << 24) < fraction)
      ids.push_back(f);
  }
  return ids;
}

// The corner coordinates of face f.
std::vector<double> face_coords(const SurfaceMesh& s, int64_t f)
{
  std::vector<double> c;
  for (int i = 0; i < s.verts_per_face; ++i)
  {
    const int64_t v = s.faces[size_t(f * s.verts_per_face + i)];
    c.insert(c.end(), s.points.begin() + 3 * v, s.points.begin() + 3 * v + 3);
  }
  return c;
}

// Every face with its own three points (no sharing), in face order.
SurfaceMesh explode(const SurfaceMesh& s)
{
  SurfaceMesh e;
  e.verts_per_face = s.verts_per_face;
  e.materials = s.materials;
  for (int64_t f = 0; f < s.face_count(); ++f)
  {
    const auto c = face_coords(s, f);
    for (int i = 0; i < s.verts_per_face; ++i)
      e.faces.push_back(e.point_count() + i);
    e.points.insert(e.points.end(), c.begin(), c.end());
  }
  return e;
}
} // namespace

TEST(SurfaceEdit, DeleteThenAddRestoresTheClosedSurface)
{
  const SurfaceMesh& s = balls_surface();
  ASSERT_TRUE(surface_topology(s).closed_and_oriented());
  const int64_t nf = s.face_count();
  const std::vector<int64_t> ids = { 0, 5, 17, 100, nf / 2, nf - 1 };
  EditReport r;
  const SurfaceMesh d = delete_faces(s, ids, &r);
  EXPECT_EQ(r.faces_removed, 6);
  EXPECT_EQ(d.face_count(), nf - 6);
  EXPECT_EQ(d.points, s.points) << "points are kept";
  const SurfaceTopology open = surface_topology(d);
  EXPECT_EQ(open.boundary_edges, 18);
  EXPECT_GT(open.open_material_edges, 0);
  // Face order kept: the faces between deleted ids are the original ones.
  EXPECT_TRUE(same_cycle(d, 0, s, 1));
  EXPECT_TRUE(same_cycle(d, 4, s, 6));

  // Add them back; every other one given as (hi, lo) with the triangle reversed.
  std::vector<int64_t> triples;
  std::vector<int32_t> pairs;
  for (size_t k = 0; k < ids.size(); ++k)
  {
    const int64_t* v = s.faces.data() + 3 * ids[k];
    const int32_t lo = s.materials[size_t(2 * ids[k])], hi = s.materials[size_t(2 * ids[k] + 1)];
    if (k % 2)
    {
      triples.insert(triples.end(), { v[0], v[2], v[1] });
      pairs.insert(pairs.end(), { hi, lo });
    }
    else
    {
      triples.insert(triples.end(), { v[0], v[1], v[2] });
      pairs.insert(pairs.end(), { lo, hi });
    }
  }
  EditReport r2;
  const SurfaceMesh a = add_triangles(d, triples, pairs, &r2);
  EXPECT_EQ(r2.faces_added, 6);
  EXPECT_EQ(r2.faces_flipped, 3);
  EXPECT_EQ(a.face_count(), nf);
  const SurfaceTopology t = surface_topology(a);
  EXPECT_TRUE(t.closed_and_oriented());
  EXPECT_EQ(t.boundary_edges, 0);
  EXPECT_EQ(t.duplicate_faces, 0);
  for (int64_t f = nf - 6; f < nf; ++f)
    EXPECT_LT(a.materials[size_t(2 * f)], a.materials[size_t(2 * f + 1)]) << "stored lo first";
  EXPECT_EQ(euler_characteristic(a, 0, 1), 2);
  EXPECT_EQ(euler_characteristic(a, 1, 2), 2);
  const auto v0 = label_volumes(s), v1 = label_volumes(a);
  ASSERT_EQ(v0.size(), v1.size());
  for (size_t i = 0; i < v0.size(); ++i)
    EXPECT_NEAR(v1[i], v0[i], 1e-9 * std::abs(v0[i]));
}

TEST(SurfaceEdit, DeleteFacesIgnoresRepeatedIdsAndRejectsBadOnes)
{
  const SurfaceMesh s = stair_step_surface(single_voxel(), {});
  EditReport r;
  const SurfaceMesh d = delete_faces(s, { 3, 3, 0 }, &r);
  EXPECT_EQ(r.faces_removed, 2);
  EXPECT_EQ(d.face_count(), s.face_count() - 2);
  EXPECT_EQ(delete_faces(s, {}).faces, s.faces);
  EXPECT_THROW(delete_faces(s, { s.face_count() }), InvalidInputError);
  EXPECT_THROW(delete_faces(s, { -1 }), InvalidInputError);
}

TEST(SurfaceEdit, AddTrianglesValidatesItsInput)
{
  const SurfaceMesh s = stair_step_surface(single_voxel(), {});
  const int64_t np = s.point_count();
  EXPECT_THROW(add_triangles(s, { 0, 1, np }, { 0, 1 }), InvalidInputError) << "id out of range";
  EXPECT_THROW(add_triangles(s, { 0, -1, 2 }, { 0, 1 }), InvalidInputError) << "negative id";
  EXPECT_THROW(add_triangles(s, { 0, 1, 1 }, { 0, 1 }), InvalidInputError) << "repeated id";
  EXPECT_THROW(add_triangles(s, { 0, 1, 2 }, { 1, 1 }), InvalidInputError) << "lo == hi";
  EXPECT_THROW(add_triangles(s, { 0, 1, 2, 3 }, { 0, 1 }), InvalidInputError) << "not triples";
  EXPECT_THROW(add_triangles(s, { 0, 1, 2 }, { 0, 1, 2, 3 }), InvalidInputError) << "sizes";
  StairStepParams qp;
  qp.triangles = false;
  const SurfaceMesh q = stair_step_surface(single_voxel(), qp);
  EXPECT_THROW(add_triangles(q, { 0, 1, 2 }, { 0, 1 }), InvalidInputError) << "quad surface";

  // Into an empty mesh with points only.
  SurfaceMesh pts;
  pts.points = { 0, 0, 0, 1, 0, 0, 0, 1, 0 };
  EditReport r;
  const SurfaceMesh t = add_triangles(pts, { 0, 1, 2 }, { 5, 2 }, &r);
  ASSERT_EQ(t.face_count(), 1);
  EXPECT_EQ(t.verts_per_face, 3);
  EXPECT_EQ(t.materials, (std::vector<int32_t>{ 2, 5 }));
  EXPECT_EQ(t.faces, (std::vector<int64_t>{ 0, 2, 1 })) << "reversed: normal from 2 into 5";
  EXPECT_EQ(r.faces_flipped, 1);
}

TEST(SurfaceEdit, RemoveUnusedPointsKeepsOrderAndGeometry)
{
  const SurfaceMesh& s = balls_surface();
  const std::vector<int64_t> ids = random_faces(s.face_count(), 0.5, 3);
  const SurfaceMesh d = delete_faces(s, ids);
  std::vector<int64_t> map;
  EditReport r;
  const SurfaceMesh c = remove_unused_points(d, &r, &map);
  std::vector<char> used(size_t(d.point_count()), 0);
  for (int64_t v : d.faces)
    used[size_t(v)] = 1;
  const int64_t nused = int64_t(std::count(used.begin(), used.end(), char(1)));
  EXPECT_EQ(c.point_count(), nused);
  EXPECT_EQ(r.points_removed, d.point_count() - nused);
  ASSERT_EQ(c.face_count(), d.face_count());
  for (int64_t f = 0; f < c.face_count(); ++f)
    ASSERT_EQ(face_coords(c, f), face_coords(d, f));
  int64_t last = -1;
  for (int64_t i = 0; i < d.point_count(); ++i)
  {
    if (map[size_t(i)] < 0)
      continue;
    EXPECT_GT(map[size_t(i)], last) << "order kept";
    last = map[size_t(i)];
  }
  EXPECT_EQ(c.materials, d.materials);
}

TEST(SurfaceEdit, MergeDuplicatePointsRestoresAnExplodedSurface)
{
  const SurfaceMesh& s = balls_surface();
  const SurfaceMesh e = explode(s);
  ASSERT_EQ(e.point_count(), 3 * s.face_count());
  EXPECT_EQ(surface_topology(e).boundary_edges, 3 * s.face_count());
  EditReport r;
  std::vector<int64_t> map;
  const SurfaceMesh m = merge_duplicate_points(e, 1e-9, &r, &map);
  EXPECT_EQ(m.point_count(), s.point_count());
  EXPECT_EQ(r.points_merged, e.point_count() - s.point_count());
  EXPECT_EQ(r.points_removed, r.points_merged);
  EXPECT_EQ(r.degenerate_faces_removed, 0);
  ASSERT_EQ(m.face_count(), s.face_count());
  const SurfaceTopology t = surface_topology(m);
  EXPECT_TRUE(t.closed_and_oriented());
  EXPECT_EQ(t.boundary_edges, 0);
  EXPECT_EQ(t.nonmanifold_edges, surface_topology(s).nonmanifold_edges);
  EXPECT_EQ(euler_characteristic(m, 0, 1), 2);
  EXPECT_EQ(euler_characteristic(m, 1, 2), 2);
  for (int64_t f = 0; f < m.face_count(); ++f)
    ASSERT_EQ(face_coords(m, f), face_coords(s, f));
  // Merged to the lowest id: the first corner of the first face is point 0.
  EXPECT_EQ(map[0], 0);
  EXPECT_EQ(m.faces[0], 0);

  // Jittered copies: merged within a tolerance above the jitter, not below it.
  SurfaceMesh j = e;
  uint32_t x = 12345;
  for (double& c : j.points)
  {
    x = x * 1664525u + 1013904223u;
    c += 1e-7 * (double(x >> 8) / double(1u << 24) - 0.5);
  }
  EditReport rj;
  const SurfaceMesh mj = merge_duplicate_points(j, 1e-6, &rj);
  EXPECT_EQ(mj.point_count(), s.point_count());
  EXPECT_TRUE(surface_topology(mj).closed_and_oriented());
  EditReport rn;
  const SurfaceMesh mn = merge_duplicate_points(j, 1e-9, &rn);
  EXPECT_EQ(rn.points_merged, 0);
  EXPECT_EQ(mn.point_count(), j.point_count());
}

TEST(SurfaceEdit, MergeRemovesFacesThatCollapseAndHandlesLargeCoordinates)
{
  SurfaceMesh s;
  s.points = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5, 5 + 1e-8, 5, 5, 5, 5 + 1e-8, 5 };
  s.faces = { 0, 1, 2, 3, 4, 5 };
  s.materials = { 0, 1, 0, 1 };
  EditReport r;
  const SurfaceMesh m = merge_duplicate_points(s, 1e-6, &r);
  EXPECT_EQ(r.points_merged, 2);
  EXPECT_EQ(r.degenerate_faces_removed, 1);
  EXPECT_EQ(r.faces_removed, 1);
  EXPECT_EQ(m.face_count(), 1);
  EXPECT_EQ(m.point_count(), 4) << "the collapsed face's representative stays";

  // Exact duplicates far from the origin with a zero tolerance; a distinct neighbour 1 ulp-ish
  // away is kept.
  SurfaceMesh big;
  big.points = { 1e8, 2e8, -3e8, 1e8, 2e8, -3e8, 1e8 + 0.5, 2e8, -3e8 };
  const SurfaceMesh mb = merge_duplicate_points(big, 0.0);
  EXPECT_EQ(mb.point_count(), 2);
  EXPECT_THROW(merge_duplicate_points(big, -1.0), InvalidInputError);
  EXPECT_THROW(merge_duplicate_points(big, std::nan("")), InvalidInputError);
}

TEST(SurfaceEdit, RemoveDegenerateAndDuplicateFaces)
{
  SurfaceMesh s = stair_step_surface(single_voxel(), {});
  const int64_t nf = s.face_count();
  const int64_t a = s.faces[0], b = s.faces[1], c = s.faces[2];
  // A repeated id, a duplicate (reversed, rotated) with the same pair, the same vertices with
  // another pair (kept), and a collinear triangle on a new point.
  s.faces.insert(s.faces.end(), { a, a, b });
  s.materials.insert(s.materials.end(), { 0, 1 });
  s.faces.insert(s.faces.end(), { c, b, a });
  s.materials.insert(s.materials.end(), { s.materials[0], s.materials[1] });
  s.faces.insert(s.faces.end(), { b, c, a });
  s.materials.insert(s.materials.end(), { 1, 7 });
  const double* pa = s.points.data() + 3 * a;
  const double* pb = s.points.data() + 3 * b;
  s.points.insert(
    s.points.end(), { 0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1]), 0.5 * (pa[2] + pb[2]) });
  s.faces.insert(s.faces.end(), { a, b, s.point_count() - 1 });
  s.materials.insert(s.materials.end(), { 0, 1 });
  EditReport r;
  const SurfaceMesh d = remove_degenerate_faces(s, 1e-12, &r);
  EXPECT_EQ(r.degenerate_faces_removed, 2);
  EXPECT_EQ(r.duplicate_faces_removed, 1);
  EXPECT_EQ(r.faces_removed, 3);
  ASSERT_EQ(d.face_count(), nf + 1);
  EXPECT_TRUE(same_cycle(d, 0, s, 0)) << "the first of the duplicates is kept";
  EXPECT_EQ(d.materials[size_t(2 * nf)], 1);
  EXPECT_EQ(d.materials[size_t(2 * nf + 1)], 7);
  EXPECT_EQ(d.points, s.points);
  EXPECT_THROW(remove_degenerate_faces(s, -1.0), InvalidInputError);
  // The clean surface is unchanged.
  const SurfaceMesh& balls = balls_surface();
  EditReport r2;
  EXPECT_EQ(remove_degenerate_faces(balls, 1e-12, &r2).faces, balls.faces);
  EXPECT_EQ(r2.faces_removed, 0);
}

TEST(SurfaceEdit, OrientConsistentlyRepairsRandomFlips)
{
  StairStepParams quads;
  quads.triangles = false;
  struct Case
  {
    const char* name;
    SurfaceMesh s;
  };
  std::vector<Case> cases = {
    { "nested balls", balls_surface() },
    { "three at a corner", stair_step_surface(three_at_corner(), {}) },
    { "diagonal contact", stair_step_surface(diagonal_edge_contact(), {}) },
    { "random 8^3, 4 labels", stair_step_surface(random_volume(8, 4, 11), {}) },
    { "nested balls, quads", stair_step_surface(nested_balls(12, 5, 2), quads) },
  };
  for (const Case& c : cases)
  {
    SCOPED_TRACE(c.name);
    ASSERT_TRUE(surface_topology(c.s).closed_and_oriented());
    SurfaceMesh bad = c.s;
    const std::vector<int64_t> ids = random_faces(bad.face_count(), 0.3, 5);
    for (int64_t f : ids)
      reverse(bad, f);
    ASSERT_GT(surface_topology(bad).misoriented_material_edges, 0);
    EditReport r;
    const SurfaceMesh o = orient_consistently(bad, &r);
    const SurfaceTopology t = surface_topology(o);
    EXPECT_EQ(t.misoriented_material_edges, 0);
    EXPECT_TRUE(t.closed_and_oriented());
    EXPECT_EQ(differing_faces(o, c.s), 0) << "the original orientation, face by face";
    EXPECT_EQ(r.faces_flipped, int64_t(ids.size()));
    EXPECT_EQ(r.inconsistent_components, 0);
    EXPECT_EQ(r.conflicting_components, 0);
    EXPECT_EQ(r.unbounded_material, 0);
    EXPECT_GT(r.components, 0);
    const std::vector<int32_t> labels = surface_labels(c.s);
    const auto v0 = material_volumes(c.s, labels), v1 = material_volumes(o, labels);
    for (size_t i = 0; i < labels.size(); ++i)
    {
      EXPECT_NEAR(v1[i], v0[i], 1e-9 * std::abs(v0[i]) + 1e-12);
      if (labels[i] != 0)
      {
        EXPECT_GT(v1[i], 0) << "material " << labels[i];
      }
    }
    EXPECT_EQ(o.materials, c.s.materials);
  }
}

TEST(SurfaceEdit, OrientConsistentlyUndoesAGlobalReversal)
{
  SurfaceMesh bad = balls_surface();
  for (int64_t f = 0; f < bad.face_count(); ++f)
    reverse(bad, f);
  EditReport r;
  const SurfaceMesh o = orient_consistently(bad, &r);
  EXPECT_EQ(differing_faces(o, balls_surface()), 0);
  EXPECT_EQ(r.faces_flipped, bad.face_count());
  EXPECT_EQ(r.unbounded_material, 0) << "decided by enclosed volume, not by the input";
  // A background that is not the smallest label (here 9 outside 1 and 2).
  SurfaceMesh relabelled = balls_surface();
  for (int32_t& l : relabelled.materials)
    l = l == 0 ? 9 : l;
  for (int64_t f = 0; f < relabelled.face_count(); ++f)
    if (relabelled.materials[size_t(2 * f)] == 9)
    {
      std::swap(relabelled.materials[size_t(2 * f)], relabelled.materials[size_t(2 * f + 1)]);
      reverse(relabelled, f);
    }
  ASSERT_TRUE(surface_topology(relabelled).closed_and_oriented());
  SurfaceMesh bad9 = relabelled;
  for (int64_t f = 0; f < bad9.face_count(); ++f)
    reverse(bad9, f);
  EditReport r9;
  const SurfaceMesh o9 = orient_consistently(bad9, &r9);
  EXPECT_EQ(r9.unbounded_material, 9);
  EXPECT_EQ(differing_faces(o9, relabelled), 0);
}

TEST(SurfaceEdit, OrientConsistentlySortsPairsAndKeepsCorrectInput)
{
  const SurfaceMesh& s = balls_surface();
  EditReport r;
  EXPECT_EQ(orient_consistently(s, &r).faces, s.faces);
  EXPECT_EQ(r.faces_flipped, 0);
  // A pair stored (hi, lo) with the face reversed means the same face.
  SurfaceMesh u = s;
  std::swap(u.materials[0], u.materials[1]);
  reverse(u, 0);
  const SurfaceMesh o = orient_consistently(u);
  EXPECT_EQ(o.materials, s.materials);
  EXPECT_EQ(differing_faces(o, s), 0);
}

TEST(SurfaceEdit, OrientConsistentlyReportsAMobiusStripAndTerminates)
{
  // A strip of 12 quads (24 triangles) closed with a half twist.
  SurfaceMesh m;
  const int k = 12;
  for (int i = 0; i < k; ++i)
  {
    const double t = 2 * 3.14159265358979 * i / k;
    for (int side = -1; side <= 1; side += 2)
    {
      const double w = 0.3 * side;
      const double rr = 2 + w * std::cos(t / 2);
      m.points.insert(m.points.end(), { rr * std::cos(t), rr * std::sin(t), w * std::sin(t / 2) });
    }
  }
  for (int i = 0; i < k; ++i)
  {
    int64_t a = 2 * i, b = 2 * i + 1, c = 2 * ((i + 1) % k), d = 2 * ((i + 1) % k) + 1;
    if (i == k - 1)
      std::swap(c, d); // the twist
    m.faces.insert(m.faces.end(), { a, b, d, a, d, c });
    m.materials.insert(m.materials.end(), { 0, 1, 0, 1 });
  }
  EditReport r;
  const SurfaceMesh o = orient_consistently(m, &r);
  EXPECT_EQ(o.face_count(), m.face_count());
  EXPECT_GE(r.inconsistent_components, 1);
}

TEST(SurfaceEdit, EmptyInputAndInvalidSurfaces)
{
  const SurfaceMesh empty;
  EditReport r;
  EXPECT_EQ(delete_faces(empty, {}, &r).face_count(), 0);
  EXPECT_EQ(remove_unused_points(empty, &r).point_count(), 0);
  EXPECT_EQ(add_triangles(empty, {}, {}, &r).face_count(), 0);
  EXPECT_EQ(merge_duplicate_points(empty, 0.1, &r).point_count(), 0);
  EXPECT_EQ(remove_degenerate_faces(empty, 1e-12, &r).face_count(), 0);
  EXPECT_EQ(orient_consistently(empty, &r).face_count(), 0);
  EXPECT_EQ(r.faces_removed + r.faces_added + r.points_merged + r.faces_flipped, 0);
  EXPECT_EQ(r.unbounded_material, -1);

  SurfaceMesh badId = stair_step_surface(single_voxel(), {});
  badId.faces[4] = badId.point_count();
  SurfaceMesh badMaterials = stair_step_surface(single_voxel(), {});
  badMaterials.materials.pop_back();
  for (const SurfaceMesh* s : { &badId, &badMaterials })
  {
    EXPECT_THROW(delete_faces(*s, {}), InvalidInputError);
    EXPECT_THROW(remove_unused_points(*s), InvalidInputError);
    EXPECT_THROW(add_triangles(*s, {}, {}), InvalidInputError);
    EXPECT_THROW(merge_duplicate_points(*s, 0.0), InvalidInputError);
    EXPECT_THROW(remove_degenerate_faces(*s), InvalidInputError);
    EXPECT_THROW(orient_consistently(*s), InvalidInputError);
  }
}

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>

#include "surface_adjacency.h"
#include "union_find.h"

using namespace biomesh;

namespace
{
SurfaceMesh triangles(const std::vector<int64_t>& ids)
{
  SurfaceMesh s;
  s.faces = ids;
  int64_t np = 0;
  for (int64_t v : ids)
    np = std::max(np, v + 1);
  s.points.assign(size_t(3 * np), 0.0);
  s.materials.assign(size_t(2 * s.face_count()), 0);
  return s;
}

// A closed triangulated cube on points first..first+7 (12 triangles, 18 edges).
void add_cube(std::vector<int64_t>& ids, int64_t first)
{
  // Quads of the unit cube with corner index x + 2y + 4z, each split into two triangles.
  const int q[6][4] = { { 0, 2, 3, 1 }, { 4, 5, 7, 6 }, { 0, 1, 5, 4 }, { 2, 6, 7, 3 },
    { 0, 4, 6, 2 }, { 1, 3, 7, 5 } };
  for (const auto& f : q)
    ids.insert(ids.end(),
      { first + f[0], first + f[1], first + f[2], first + f[0], first + f[2], first + f[3] });
}

// An m x n torus grid, every quad split into two triangles: V = mn, E = 3mn, F = 2mn.
std::vector<int64_t> torus(int m, int n)
{
  std::vector<int64_t> ids;
  auto id = [&](int i, int j) { return int64_t((i % m) * n + (j % n)); };
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j)
      ids.insert(ids.end(),
        { id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j), id(i + 1, j + 1), id(i, j + 1) });
  return ids;
}

// The face components through shared edges and V - E + F, both from the adjacency alone.
struct Topo
{
  int64_t components, euler;
};
Topo topo(const SurfaceMesh& s, const SurfaceAdjacency& A)
{
  UnionFind uf(s.face_count());
  std::set<int64_t> verts;
  for (int64_t e = 0; e < A.edge_count(); ++e)
  {
    verts.insert(A.edges[size_t(e)][0]);
    verts.insert(A.edges[size_t(e)][1]);
    for (int64_t k = A.offsets[size_t(e)] + 1; k < A.offsets[size_t(e + 1)]; ++k)
      uf.unite(A.faces[size_t(A.offsets[size_t(e)])], A.faces[size_t(k)]);
  }
  return { uf.count(), int64_t(verts.size()) - A.edge_count() + s.face_count() };
}

// Straightforward reference: map (a, b) -> list of (face, local, forward) in scan order.
void expect_matches_reference(const SurfaceMesh& s, const SurfaceAdjacency& A)
{
  std::map<std::array<int64_t, 2>, std::vector<std::pair<int64_t, int>>> ref;
  for (int64_t f = 0; f < s.face_count(); ++f)
    for (int i = 0; i < 3; ++i)
    {
      const int64_t p = s.faces[size_t(3 * f + i)], q = s.faces[size_t(3 * f + (i + 1) % 3)];
      if (p != q)
        ref[{ std::min(p, q), std::max(p, q) }].push_back({ f, p < q ? 1 : 0 });
    }
  ASSERT_EQ(A.edge_count(), int64_t(ref.size()));
  ASSERT_EQ(A.offsets.size(), ref.size() + 1);
  size_t e = 0;
  for (const auto& [edge, uses] : ref)
  {
    EXPECT_EQ(A.edges[e], edge);
    ASSERT_EQ(A.use_count(int64_t(e)), int64_t(uses.size()));
    for (size_t k = 0; k < uses.size(); ++k)
    {
      EXPECT_EQ(A.faces[size_t(A.offsets[e]) + k], uses[k].first);
      EXPECT_EQ(A.forward[size_t(A.offsets[e]) + k], uses[k].second);
    }
    EXPECT_EQ(A.find(edge[1], edge[0]), int64_t(e));
    ++e;
  }
}
} // namespace

TEST(SurfaceAdjacency, JunctionEdgeWithThreeFacesAndBoundaryEdges)
{
  // Three triangles on the edge (0, 1): a non-manifold junction; every other edge is a
  // boundary edge with one face.
  const SurfaceMesh s = triangles({ 0, 1, 2, 1, 0, 3, 0, 1, 4 });
  const SurfaceAdjacency A = surface_adjacency(s);
  ASSERT_EQ(A.edge_count(), 7);
  const int64_t e = A.find(1, 0);
  ASSERT_EQ(e, 0) << "(0, 1) sorts first";
  ASSERT_EQ(A.use_count(e), 3);
  EXPECT_EQ(A.faces[0], 0);
  EXPECT_EQ(A.faces[1], 1);
  EXPECT_EQ(A.faces[2], 2);
  EXPECT_EQ(A.forward[0], 1) << "face 0 runs 0 -> 1";
  EXPECT_EQ(A.forward[1], 0) << "face 1 runs 1 -> 0";
  EXPECT_EQ(A.forward[2], 1);
  int64_t boundary = 0;
  for (int64_t k = 0; k < A.edge_count(); ++k)
    boundary += A.use_count(k) == 1;
  EXPECT_EQ(boundary, 6);
  const int64_t b = A.find(2, 1);
  ASSERT_GE(b, 0);
  EXPECT_EQ(A.use_count(b), 1);
  EXPECT_EQ(A.faces[size_t(A.offsets[size_t(b)])], 0);
  EXPECT_EQ(A.find(2, 3), -1);
  expect_matches_reference(s, A);
}

TEST(SurfaceAdjacency, OrderIsSortedAndDeterministic)
{
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int64_t> id(0, 40);
  std::vector<int64_t> ids;
  for (int f = 0; f < 500; ++f)
    ids.insert(ids.end(), { id(rng), id(rng), id(rng) });
  const SurfaceMesh s = triangles(ids); // random, with repeated ids and duplicate faces
  const SurfaceAdjacency A = surface_adjacency(s);
  expect_matches_reference(s, A);
  for (int64_t e = 0; e < A.edge_count(); ++e)
  {
    EXPECT_LT(A.edges[size_t(e)][0], A.edges[size_t(e)][1]);
    if (e > 0)
      EXPECT_LT(A.edges[size_t(e - 1)], A.edges[size_t(e)]);
    for (int64_t k = A.offsets[size_t(e)] + 1; k < A.offsets[size_t(e + 1)]; ++k)
      EXPECT_LE(A.faces[size_t(k - 1)], A.faces[size_t(k)]);
  }
  const SurfaceAdjacency B = surface_adjacency(s);
  EXPECT_EQ(A.edges, B.edges);
  EXPECT_EQ(A.offsets, B.offsets);
  EXPECT_EQ(A.faces, B.faces);
  EXPECT_EQ(A.forward, B.forward);

  // Ids beyond 2^32 take the comparison sort: the same structure, shifted.
  std::vector<int64_t> big(ids);
  const int64_t shift = int64_t(1) << 33;
  for (int64_t& v : big)
    v += shift;
  const SurfaceAdjacency C = surface_adjacency(big.data(), s.face_count(), 3);
  ASSERT_EQ(C.edge_count(), A.edge_count());
  for (size_t e = 0; e < A.edges.size(); ++e)
    EXPECT_EQ(C.edges[e], (std::array<int64_t, 2>{ A.edges[e][0] + shift, A.edges[e][1] + shift }));
  EXPECT_EQ(C.offsets, A.offsets);
  EXPECT_EQ(C.faces, A.faces);
  EXPECT_EQ(C.forward, A.forward);
}

TEST(SurfaceAdjacency, DegenerateAndSkippedFaces)
{
  // Face 1 repeats point 0: by default its zero-length edge is dropped and (0, 2) is used
  // twice by it; with skip_degenerate_faces it gives nothing.
  const SurfaceMesh s = triangles({ 0, 1, 2, 0, 0, 2, 2, 1, 3 });
  const SurfaceAdjacency A = surface_adjacency(s);
  const int64_t e = A.find(0, 2);
  ASSERT_GE(e, 0);
  ASSERT_EQ(A.use_count(e), 3);
  EXPECT_EQ(A.faces[size_t(A.offsets[size_t(e)]) + 1], 1);
  EXPECT_EQ(A.faces[size_t(A.offsets[size_t(e)]) + 2], 1);
  EXPECT_EQ(A.find(0, 0), -1);

  SurfaceAdjacencyOptions o;
  o.skip_degenerate_faces = true;
  const SurfaceAdjacency D = surface_adjacency(s, o);
  EXPECT_EQ(D.use_count(D.find(0, 2)), 1);
  EXPECT_EQ(D.edge_count(), 5);

  const std::vector<uint8_t> skip{ 0, 1, 1 };
  o.skip = &skip;
  const SurfaceAdjacency K = surface_adjacency(s, o);
  EXPECT_EQ(K.edge_count(), 3);
  EXPECT_EQ(K.faces, (std::vector<int64_t>{ 0, 0, 0 }));

  const std::vector<uint8_t> wrong{ 0 };
  o.skip = &wrong;
  EXPECT_ANY_THROW(surface_adjacency(s, o));
  const SurfaceAdjacency none = surface_adjacency(SurfaceMesh{});
  EXPECT_EQ(none.edge_count(), 0);
  EXPECT_EQ(none.offsets, std::vector<int64_t>{ 0 });
}

TEST(SurfaceAdjacency, TwoCubesAndATorus)
{
  std::vector<int64_t> ids;
  add_cube(ids, 0);
  add_cube(ids, 8);
  const SurfaceMesh cubes = triangles(ids);
  const SurfaceAdjacency A = surface_adjacency(cubes);
  EXPECT_EQ(A.edge_count(), 36);
  for (int64_t e = 0; e < A.edge_count(); ++e)
  {
    ASSERT_EQ(A.use_count(e), 2) << "closed";
    const int64_t k = A.offsets[size_t(e)];
    EXPECT_NE(A.forward[size_t(k)], A.forward[size_t(k + 1)]) << "consistently oriented";
  }
  const Topo tc = topo(cubes, A);
  EXPECT_EQ(tc.components, 2);
  EXPECT_EQ(tc.euler, 4);

  const SurfaceMesh t = triangles(torus(5, 7));
  const SurfaceAdjacency T = surface_adjacency(t);
  EXPECT_EQ(T.edge_count(), 3 * 35);
  const Topo tt = topo(t, T);
  EXPECT_EQ(tt.components, 1);
  EXPECT_EQ(tt.euler, 0);
  expect_matches_reference(t, T);
}

TEST(SurfaceAdjacency, Quads)
{
  // Two quads sharing the edge (1, 2); local edge i runs from vertex i to i + 1.
  SurfaceMesh q;
  q.verts_per_face = 4;
  q.faces = { 0, 1, 2, 3, 1, 4, 5, 2 };
  const SurfaceAdjacency A = surface_adjacency(q);
  EXPECT_EQ(A.edge_count(), 7);
  const int64_t e = A.find(1, 2);
  ASSERT_EQ(A.use_count(e), 2);
  EXPECT_EQ(A.forward[size_t(A.offsets[size_t(e)])], 1);
  EXPECT_EQ(A.forward[size_t(A.offsets[size_t(e)]) + 1], 0);
  EXPECT_GE(A.find(3, 0), 0) << "the closing edge of the quad";
}

#include "surface_features.h"

#include <string>

#include <algorithm>
#include <numeric>

#include "errors.h"
#include "parallel.h"
#include "surface_adjacency.h"

namespace biomesh
{
int64_t SurfaceFeatures::count(VertexKind k) const
{
  return int64_t(std::count(kind.begin(), kind.end(), k));
}

int64_t SurfaceFeatures::feature_edge_count() const
{
  return int64_t(std::count(edge_is_feature.begin(), edge_is_feature.end(), uint8_t(1)));
}

int64_t SurfaceFeatures::find_edge(int64_t a, int64_t b) const
{
  if (a > b)
    std::swap(a, b);
  if (a < 0 || size_t(a) + 1 >= edge_offsets.size())
    return -1;
  // Within a's few edges (the whole sorted list took a binary search over every edge).
  const auto first = edges.begin() + edge_offsets[size_t(a)],
             last = edges.begin() + edge_offsets[size_t(a) + 1];
  const std::array<int64_t, 2> key{ a, b };
  auto it = std::lower_bound(first, last, key);
  return it != last && *it == key ? int64_t(it - edges.begin()) : -1;
}

SurfaceFeatures classify_surface(const SurfaceMesh& s)
{
  if (s.verts_per_face != 3)
  {
    throw InvalidInputError("surface classification needs triangles");
  }
  for (int64_t v : s.faces)
    if (v < 0 || v >= s.point_count())
      throw InvalidInputError("a face uses point " + std::to_string(v) + ", which does not exist");
  if (s.materials.size() != size_t(2 * s.face_count()))
    throw InvalidInputError("the surface needs two material labels per face (`Materials`)");
  SurfaceFeatures F;
  const int64_t nf = s.face_count(), nv = s.point_count();

  // Edges sorted by (a, b), each edge's faces by face (then local edge), from the shared
  // adjacency (a radix sort: the fairing and decimation classify the 300 k-triangle liver
  // surface five times).
  {
    SurfaceAdjacency A = surface_adjacency(s);
    F.edges = std::move(A.edges);
    F.edge_face_offsets = std::move(A.offsets);
    F.edge_faces = std::move(A.faces);
    F.edge_is_feature.resize(F.edges.size());
    for (size_t e = 0; e < F.edges.size(); ++e)
    {
      const int64_t i = F.edge_face_offsets[e];
      bool sheet = F.edge_face_offsets[e + 1] - i == 2;
      if (sheet)
      {
        const int64_t f0 = F.edge_faces[size_t(i)], f1 = F.edge_faces[size_t(i + 1)];
        sheet = s.materials[size_t(2 * f0)] == s.materials[size_t(2 * f1)] &&
                s.materials[size_t(2 * f0 + 1)] == s.materials[size_t(2 * f1 + 1)] &&
                A.forward[size_t(i)] != A.forward[size_t(i + 1)];
      }
      F.edge_is_feature[e] = sheet ? 0 : 1;
    }
  }

  F.edge_offsets.assign(size_t(nv) + 1, 0);
  for (const auto& e : F.edges)
    F.edge_offsets[size_t(e[0]) + 1]++;
  std::partial_sum(F.edge_offsets.begin(), F.edge_offsets.end(), F.edge_offsets.begin());

  // Vertex -> faces and vertex -> neighbours.
  std::vector<int64_t> deg(size_t(nv) + 1, 0);
  for (int64_t f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i)
      deg[size_t(s.faces[size_t(3 * f + i)]) + 1]++;
  F.vertex_face_offsets.assign(deg.begin(), deg.end());
  std::partial_sum(
    F.vertex_face_offsets.begin(), F.vertex_face_offsets.end(), F.vertex_face_offsets.begin());
  F.vertex_faces.resize(size_t(F.vertex_face_offsets.back()));
  {
    std::vector<int64_t> fill(F.vertex_face_offsets.begin(), F.vertex_face_offsets.end() - 1);
    for (int64_t f = 0; f < nf; ++f)
      for (int i = 0; i < 3; ++i)
      {
        const int64_t v = s.faces[size_t(3 * f + i)];
        F.vertex_faces[size_t(fill[size_t(v)]++)] = f;
      }
  }
  std::vector<int64_t> ndeg(size_t(nv) + 1, 0);
  for (const auto& e : F.edges)
  {
    ndeg[size_t(e[0]) + 1]++;
    ndeg[size_t(e[1]) + 1]++;
  }
  F.neighbour_offsets.assign(ndeg.begin(), ndeg.end());
  std::partial_sum(
    F.neighbour_offsets.begin(), F.neighbour_offsets.end(), F.neighbour_offsets.begin());
  F.neighbours.resize(size_t(F.neighbour_offsets.back()));
  std::vector<int64_t> featureCount(size_t(nv), 0);
  F.curve_neighbours.assign(size_t(nv), { -1, -1 });
  {
    std::vector<int64_t> fill(F.neighbour_offsets.begin(), F.neighbour_offsets.end() - 1);
    for (size_t e = 0; e < F.edges.size(); ++e)
    {
      const int64_t a = F.edges[e][0], b = F.edges[e][1];
      F.neighbours[size_t(fill[size_t(a)]++)] = b;
      F.neighbours[size_t(fill[size_t(b)]++)] = a;
      if (F.edge_is_feature[e])
      {
        for (int side = 0; side < 2; ++side)
        {
          const int64_t v = side ? b : a, o = side ? a : b;
          if (featureCount[size_t(v)] < 2)
            F.curve_neighbours[size_t(v)][size_t(featureCount[size_t(v)])] = o;
          featureCount[size_t(v)]++;
        }
      }
    }
  }
  // Edges were sorted by (a, b): each vertex's neighbour list is sorted for its larger
  // neighbours but not overall; sort every list.
  for (int64_t v = 0; v < nv; ++v)
    std::sort(F.neighbours.begin() + F.neighbour_offsets[size_t(v)],
      F.neighbours.begin() + F.neighbour_offsets[size_t(v + 1)]);

  F.kind.assign(size_t(nv), VertexKind::Corner);
  parallel_for(nv, 4096,
    [&](int64_t b, int64_t e)
    {
      for (int64_t v = b; v < e; ++v)
      {
        const int64_t nfaces =
          F.vertex_face_offsets[size_t(v + 1)] - F.vertex_face_offsets[size_t(v)];
        const int64_t nnb = F.neighbour_offsets[size_t(v + 1)] - F.neighbour_offsets[size_t(v)];
        if (nfaces == 0)
          continue; // unused: corner
        if (featureCount[size_t(v)] == 0)
        {
          // All edges are sheet edges (2 faces each): the faces form cycles around v; one disk
          // iff #faces == #neighbours and the fan is connected (a pinch has two cycles).
          if (nfaces != nnb)
            continue;
          // Walk the fan: from face f, cross the edge (v, w) to the other face.
          const int64_t* fb = F.vertex_faces.data() + F.vertex_face_offsets[size_t(v)];
          int64_t f = fb[0], prev = -1, steps = 0;
          int64_t w = -1;
          {
            const int64_t* t = s.faces.data() + 3 * f;
            for (int i = 0; i < 3; ++i)
              if (t[i] == v)
                w = t[(i + 1) % 3];
          }
          const int64_t start = f;
          do
          {
            const int64_t ei = F.find_edge(v, w);
            const int64_t o0 = F.edge_face_offsets[size_t(ei)];
            const int64_t g = F.edge_faces[size_t(o0)] == f ? F.edge_faces[size_t(o0 + 1)]
                                                            : F.edge_faces[size_t(o0)];
            // Next edge: the third vertex of g other than v and w.
            const int64_t* t = s.faces.data() + 3 * g;
            int64_t next = -1;
            for (int i = 0; i < 3; ++i)
              if (t[i] != v && t[i] != w)
                next = t[i];
            prev = f;
            f = g;
            w = next;
            ++steps;
          } while (f != start && steps <= nfaces);
          (void)prev;
          if (f == start && steps == nfaces)
            F.kind[size_t(v)] = VertexKind::Sheet;
        }
        else if (featureCount[size_t(v)] == 2)
        {
          // A curve vertex only if both feature edges carry the same material pairs: where a
          // curve changes character (a fourth material starts) the vertex is a corner.
          auto pairs_of = [&](int64_t w)
          {
            const int64_t ei = F.find_edge(v, w);
            std::vector<std::pair<int32_t, int32_t>> p;
            for (int64_t k = F.edge_face_offsets[size_t(ei)];
                 k < F.edge_face_offsets[size_t(ei + 1)]; ++k)
            {
              const int64_t f = F.edge_faces[size_t(k)];
              p.emplace_back(s.materials[size_t(2 * f)], s.materials[size_t(2 * f + 1)]);
            }
            std::sort(p.begin(), p.end());
            return p;
          };
          if (pairs_of(F.curve_neighbours[size_t(v)][0]) ==
              pairs_of(F.curve_neighbours[size_t(v)][1]))
            F.kind[size_t(v)] = VertexKind::Curve;
        }
      }
    });
  for (int64_t v = 0; v < nv; ++v)
    if (F.kind[size_t(v)] != VertexKind::Curve)
      F.curve_neighbours[size_t(v)] = { -1, -1 };
  return F;
}
} // namespace biomesh

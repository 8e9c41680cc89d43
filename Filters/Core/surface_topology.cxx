#include "surface_topology.h"

#include <algorithm>
#include <array>
#include <map>

#include "errors.h"
#include "surface_adjacency.h"

namespace biomesh
{
SurfaceTopology surface_topology(const SurfaceMesh& s)
{
  SurfaceTopology t;
  const int n = s.verts_per_face;
  const int64_t nf = s.face_count();
  std::vector<std::array<int64_t, 4>> keys;
  keys.reserve(size_t(nf));
  for (int64_t f = 0; f < nf; ++f)
  {
    const int64_t* v = s.faces.data() + f * n;
    std::array<int64_t, 4> key{ -1, -1, -1, -1 };
    std::copy(v, v + n, key.begin());
    std::sort(key.begin(), key.begin() + n);
    bool degenerate = false;
    for (int i = 1; i < n; ++i)
    {
      degenerate |= key[size_t(i)] == key[size_t(i - 1)];
    }
    keys.push_back(key);
    if (degenerate)
    {
      ++t.degenerate_faces;
      continue;
    }
    const int32_t lo = s.materials[size_t(2 * f)], hi = s.materials[size_t(2 * f + 1)];
    if (!(lo < hi))
    {
      ++t.bad_material_pairs;
    }
  }
  std::sort(keys.begin(), keys.end());
  for (size_t i = 1; i < keys.size(); ++i)
  {
    if (keys[i] == keys[i - 1])
    {
      ++t.duplicate_faces;
    }
  }
  // Degenerate faces (counted above) contribute no edge.
  SurfaceAdjacencyOptions options;
  options.skip_degenerate_faces = true;
  const SurfaceAdjacency adj = surface_adjacency(s, options);
  // Per edge, one (material, sign) per side of each face: lo's outward boundary is the face as
  // given, hi's the reversed face; sign +1 when that boundary traverses a -> b.
  std::vector<std::pair<int32_t, int32_t>> sides;
  for (int64_t e = 0; e < adj.edge_count(); ++e)
  {
    ++t.edges;
    const int64_t faces = adj.use_count(e);
    if (faces == 1)
    {
      ++t.boundary_edges;
    }
    if (faces > 2)
    {
      ++t.nonmanifold_edges;
    }
    sides.clear();
    for (int64_t k = adj.offsets[size_t(e)]; k < adj.offsets[size_t(e + 1)]; ++k)
    {
      const int64_t f = adj.faces[size_t(k)];
      const int32_t dir = adj.forward[size_t(k)] ? 1 : -1;
      sides.emplace_back(s.materials[size_t(2 * f)], dir);
      sides.emplace_back(s.materials[size_t(2 * f + 1)], -dir);
    }
    std::sort(sides.begin(), sides.end());
    int materials = 0;
    size_t m = 0;
    while (m < sides.size())
    {
      size_t x = m;
      int64_t count = 0, balance = 0;
      while (x < sides.size() && sides[x].first == sides[m].first)
      {
        ++count;
        balance += sides[x].second;
        ++x;
      }
      ++materials;
      const bool open = count % 2 != 0;
      const bool misoriented = !open && balance != 0;
      t.open_material_edges += open;
      t.misoriented_material_edges += misoriented;
      if ((open || misoriented) && t.first_bad_edge[0] < 0)
      {
        t.first_bad_edge[0] = adj.edges[size_t(e)][0];
        t.first_bad_edge[1] = adj.edges[size_t(e)][1];
        t.first_bad_material = sides[m].first;
      }
      m = x;
    }
    if (materials >= 3)
    {
      ++t.junction_edges;
    }
  }
  return t;
}

int64_t euler_characteristic(const SurfaceMesh& s, int32_t a, int32_t b)
{
  const int n = s.verts_per_face;
  const int64_t nf = s.face_count();
  std::vector<int64_t> verts;
  std::vector<std::pair<int64_t, int64_t>> edges;
  int64_t faces = 0;
  for (int64_t f = 0; f < nf; ++f)
  {
    if (a != -1 || b != -1)
    {
      if (s.materials[size_t(2 * f)] != a || s.materials[size_t(2 * f + 1)] != b)
      {
        continue;
      }
    }
    ++faces;
    const int64_t* v = s.faces.data() + f * n;
    for (int i = 0; i < n; ++i)
    {
      verts.push_back(v[i]);
      const int64_t p = v[i], q = v[(i + 1) % n];
      edges.emplace_back(std::min(p, q), std::max(p, q));
    }
  }
  std::sort(verts.begin(), verts.end());
  std::sort(edges.begin(), edges.end());
  const int64_t V = std::unique(verts.begin(), verts.end()) - verts.begin();
  const int64_t E = std::unique(edges.begin(), edges.end()) - edges.begin();
  return V - E + faces;
}

SurfaceMesh triangulate(const SurfaceMesh& s)
{
  if (s.verts_per_face == 3)
  {
    return s;
  }
  if (s.verts_per_face != 4)
  {
    throw InvalidInputError("surface faces must be triangles or quads");
  }
  SurfaceMesh t;
  t.points = s.points;
  t.verts_per_face = 3;
  const int64_t nf = s.face_count();
  t.faces.resize(size_t(nf * 6));
  t.materials.resize(size_t(nf * 4));
  for (int64_t f = 0; f < nf; ++f)
  {
    const int64_t* q = s.faces.data() + 4 * f;
    int64_t* o = t.faces.data() + 6 * f;
    o[0] = q[0];
    o[1] = q[1];
    o[2] = q[2];
    o[3] = q[0];
    o[4] = q[2];
    o[5] = q[3];
    for (int r = 0; r < 2; ++r)
    {
      t.materials[size_t(4 * f + 2 * r)] = s.materials[size_t(2 * f)];
      t.materials[size_t(4 * f + 2 * r + 1)] = s.materials[size_t(2 * f + 1)];
    }
  }
  return t;
}

std::vector<double> material_volumes(const SurfaceMesh& s, const std::vector<int32_t>& labels)
{
  const double origin[3] = { 0, 0, 0 };
  const std::map<int32_t, double> all = material_volumes(s, s.points, origin);
  std::vector<double> vol(labels.size(), 0.0);
  for (size_t i = 0; i < labels.size(); ++i)
  {
    const auto it = all.find(labels[i]);
    if (it != all.end())
      vol[i] = it->second;
  }
  return vol;
}

std::map<int32_t, double> material_volumes(
  const SurfaceMesh& s, const std::vector<double>& x, const double ref[3])
{
  std::map<int32_t, double> vol;
  const int n = s.verts_per_face;
  const int64_t nf = s.face_count();
  for (int64_t f = 0; f < nf; ++f)
  {
    const int64_t* v = s.faces.data() + f * n;
    double sum = 0;
    // Fan triangulation from v[0]; each triangle contributes det(p0,p1,p2)/6.
    double p0[3], p1[3], p2[3];
    for (int k = 0; k < 3; ++k)
      p0[k] = x[size_t(3 * v[0] + k)] - ref[k];
    for (int i = 1; i + 1 < n; ++i)
    {
      for (int k = 0; k < 3; ++k)
      {
        p1[k] = x[size_t(3 * v[i] + k)] - ref[k];
        p2[k] = x[size_t(3 * v[i + 1] + k)] - ref[k];
      }
      sum += (p0[0] * (p1[1] * p2[2] - p1[2] * p2[1]) - p0[1] * (p1[0] * p2[2] - p1[2] * p2[0]) +
               p0[2] * (p1[0] * p2[1] - p1[1] * p2[0])) /
             6.0;
    }
    vol[s.materials[size_t(2 * f)]] += sum;
    vol[s.materials[size_t(2 * f + 1)]] -= sum;
  }
  return vol;
}

std::vector<int32_t> surface_labels(const SurfaceMesh& s)
{
  std::vector<int32_t> l(s.materials);
  std::sort(l.begin(), l.end());
  l.erase(std::unique(l.begin(), l.end()), l.end());
  return l;
}
} // namespace biomesh

#include "surface_adjacency.h"

#include <algorithm>
#include <utility>

#include "errors.h"
#include "radix_sort.h"

namespace biomesh
{
int64_t SurfaceAdjacency::find(int64_t a, int64_t b) const
{
  if (a > b)
    std::swap(a, b);
  const std::array<int64_t, 2> key{ a, b };
  const auto it = std::lower_bound(edges.begin(), edges.end(), key);
  return it != edges.end() && *it == key ? int64_t(it - edges.begin()) : -1;
}

SurfaceAdjacency surface_adjacency(
  const int64_t* faces, int64_t face_count, int verts_per_face, const SurfaceAdjacencyOptions& o)
{
  SurfaceAdjacency A;
  A.offsets.push_back(0);
  if (face_count <= 0)
    return A;
  const int n = verts_per_face;
  if (n < 3)
    throw InvalidInputError("surface_adjacency: faces need at least three vertices");
  if (o.skip && int64_t(o.skip->size()) != face_count)
    throw InvalidInputError("surface_adjacency: the skip mask needs one entry per face");
  // (key, use) with use = face * n + local edge: pushed in use order, so a stable sort by the
  // key alone orders the uses of an edge by (face, local edge).
  std::vector<std::pair<uint64_t, int64_t>> keyed;
  keyed.reserve(size_t(face_count) * size_t(n));
  int64_t lo = 0, hi = 0;
  for (int64_t f = 0; f < face_count; ++f)
  {
    if (o.skip && (*o.skip)[size_t(f)])
      continue;
    const int64_t* v = faces + f * n;
    if (o.skip_degenerate_faces)
    {
      bool degenerate = false;
      for (int i = 0; i < n && !degenerate; ++i)
        for (int j = i + 1; j < n; ++j)
          degenerate |= v[i] == v[j];
      if (degenerate)
        continue;
    }
    for (int i = 0; i < n; ++i)
    {
      const int64_t p = v[i], q = v[i + 1 < n ? i + 1 : 0];
      if (p == q)
        continue;
      const int64_t a = std::min(p, q), b = std::max(p, q);
      lo = std::min(lo, a);
      hi = std::max(hi, b);
      keyed.emplace_back(uint64_t(a) << 32 | uint64_t(b), f * n + i);
    }
  }
  auto ends = [&](int64_t use)
  {
    const int64_t* v = faces + (use / n) * n;
    const int i = int(use % n);
    const int64_t p = v[i], q = v[i + 1 < n ? i + 1 : 0];
    return std::array<int64_t, 2>{ std::min(p, q), std::max(p, q) };
  };
  const bool packed = lo >= 0 && hi < (int64_t(1) << 32);
  if (packed)
    radix_sort_by_first(keyed);
  else
    std::sort(keyed.begin(), keyed.end(),
      [&](const std::pair<uint64_t, int64_t>& x, const std::pair<uint64_t, int64_t>& y)
      {
        const auto ex = ends(x.second), ey = ends(y.second);
        return ex != ey ? ex < ey : x.second < y.second;
      });

  const size_t nu = keyed.size();
  A.faces.resize(nu);
  A.forward.resize(nu);
  for (size_t k = 0; k < nu; ++k)
  {
    const int64_t use = keyed[k].second;
    const int64_t f = use / n;
    const int i = int(use % n);
    const int64_t* v = faces + f * n;
    const bool fwd = v[i] < v[i + 1 < n ? i + 1 : 0];
    const bool same = k > 0 && (packed ? keyed[k].first == keyed[k - 1].first
                                       : ends(use) == ends(keyed[k - 1].second));
    if (!same)
    {
      if (k > 0)
        A.offsets.push_back(int64_t(k));
      A.edges.push_back(ends(use));
    }
    A.faces[k] = f;
    A.forward[k] = fwd ? 1 : 0;
  }
  if (nu > 0)
    A.offsets.push_back(int64_t(nu));
  return A;
}

SurfaceAdjacency surface_adjacency(const SurfaceMesh& s, const SurfaceAdjacencyOptions& o)
{
  return surface_adjacency(s.faces.data(), s.face_count(), s.verts_per_face, o);
}
} // namespace biomesh

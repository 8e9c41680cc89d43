// Pinches of a closed surface (non-manifold edges and vertices) and the projection of hex layer
// insertion that opens a neck of band side through them: see hex_layer_internal.h.
#include <algorithm>
#include <cmath>

#include "hex_layer_internal.h"
#include "union_find.h"

namespace biomesh
{
namespace hex_layers
{
namespace
{
using PinchCell = std::array<int64_t, 3>;

PinchCell pinch_cell_of(const V3& x, double cell)
{
  return PinchCell{ int64_t(std::floor(x[0] / cell)), int64_t(std::floor(x[1] / cell)),
    int64_t(std::floor(x[2] / cell)) };
}
} // namespace

std::vector<EdgeUse> sorted_edge_uses(const SurfaceMesh& s)
{
  const int64_t nf = s.face_count();
  std::vector<EdgeUse> ef;
  ef.reserve(size_t(3 * nf));
  for (int64_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
    {
      const int64_t a = s.faces[size_t(3 * f + k)], b = s.faces[size_t(3 * f + (k + 1) % 3)];
      ef.push_back({ std::min(a, b), std::max(a, b), f });
    }
  std::sort(ef.begin(), ef.end());
  return ef;
}

Pinches find_pinches(const SurfaceMesh& s)
{
  Pinches p;
  const int64_t nf = s.face_count();
  const std::vector<EdgeUse> ef = sorted_edge_uses(s);
  std::vector<int64_t> onEdge; // vertices of non-manifold edges
  // Triangle corners joined across manifold edges: one root per fan of a vertex.
  UnionFind corners(3 * nf);
  auto corner = [&](int64_t f, int64_t v)
  {
    for (int k = 0; k < 3; ++k)
      if (s.faces[size_t(3 * f + k)] == v)
        return 3 * f + k;
    return int64_t(-1);
  };
  for (size_t i = 0; i < ef.size();)
  {
    size_t j = i + 1;
    while (j < ef.size() && ef[j].a == ef[i].a && ef[j].b == ef[i].b)
      ++j;
    if (j - i == 2)
    {
      corners.unite(corner(ef[i].f, ef[i].a), corner(ef[i + 1].f, ef[i].a));
      corners.unite(corner(ef[i].f, ef[i].b), corner(ef[i + 1].f, ef[i].b));
    }
    else if (j - i > 2)
    {
      p.a.push_back(point(s.points, ef[i].a));
      p.b.push_back(point(s.points, ef[i].b));
      onEdge.push_back(ef[i].a);
      onEdge.push_back(ef[i].b);
      ++p.edges;
    }
    i = j;
  }
  std::vector<std::pair<int64_t, int64_t>> vr; // (vertex, fan root)
  vr.reserve(size_t(3 * nf));
  for (int64_t c = 0; c < 3 * nf; ++c)
    vr.push_back({ s.faces[size_t(c)], corners.find(c) });
  std::sort(vr.begin(), vr.end());
  vr.erase(std::unique(vr.begin(), vr.end()), vr.end());
  std::sort(onEdge.begin(), onEdge.end());
  for (size_t i = 0; i < vr.size();)
  {
    size_t j = i + 1;
    while (j < vr.size() && vr[j].first == vr[i].first)
      ++j;
    if (j - i > 1 && !std::binary_search(onEdge.begin(), onEdge.end(), vr[i].first))
    {
      const V3 x = point(s.points, vr[i].first);
      p.a.push_back(x);
      p.b.push_back(x);
      ++p.vertices;
    }
    i = j;
  }
  return p;
}

void Pinches::finish(double r)
{
  radius = r;
  Cell = std::max(r, 1e-300);
  Buckets.clear();
  for (size_t i = 0; i < a.size(); ++i)
  {
    V3 lo, hi;
    for (int k = 0; k < 3; ++k)
    {
      lo[size_t(k)] = std::min(a[i][size_t(k)], b[i][size_t(k)]);
      hi[size_t(k)] = std::max(a[i][size_t(k)], b[i][size_t(k)]);
    }
    const PinchCell l = pinch_cell_of(lo, Cell), h = pinch_cell_of(hi, Cell);
    for (int64_t z = l[2]; z <= h[2]; ++z)
      for (int64_t y = l[1]; y <= h[1]; ++y)
        for (int64_t x = l[0]; x <= h[0]; ++x)
          Buckets.push_back({ PinchCell{ x, y, z }, int64_t(i) });
  }
  std::sort(Buckets.begin(), Buckets.end());
}

double Pinches::nearest(const V3& x, double reach, V3* at, V3* normal) const
{
  double best = kInfinity;
  auto consider = [&](int64_t i)
  {
    const V3& p = a[size_t(i)];
    const V3 e = geom::sub(b[size_t(i)], p);
    const double ll = geom::dot(e, e);
    const double t = ll > 0 ? geom::dot(geom::sub(x, p), e) / ll : 0.0;
    const V3 foot = geom::add(p, geom::mul(e, std::clamp(t, 0.0, 1.0)));
    const V3 w = geom::sub(x, foot);
    const double d = geom::norm(w);
    if (d <= reach && d < best)
    {
      best = d;
      if (at)
        *at = d > 0 ? geom::add(foot, geom::mul(w, radius / d)) : foot;
      if (normal)
        *normal = d > 0 ? geom::mul(w, 1.0 / d) : V3{ 0, 0, 0 };
    }
  };
  if (a.empty() || !(reach >= 0))
    return best;
  const PinchCell l = pinch_cell_of(geom::sub(x, V3{ reach, reach, reach }), Cell),
                  h = pinch_cell_of(geom::add(x, V3{ reach, reach, reach }), Cell);
  const double cells = double(h[0] - l[0] + 1) * double(h[1] - l[1] + 1) * double(h[2] - l[2] + 1);
  if (cells > double(Buckets.size()))
  {
    for (size_t i = 0; i < a.size(); ++i)
      consider(int64_t(i));
    return best;
  }
  for (int64_t z = l[2]; z <= h[2]; ++z)
    for (int64_t y = l[1]; y <= h[1]; ++y)
      for (int64_t xx = l[0]; xx <= h[0]; ++xx)
      {
        const PinchCell k{ xx, y, z };
        auto it = std::lower_bound(Buckets.begin(), Buckets.end(), std::make_pair(k, int64_t(0)));
        for (; it != Buckets.end() && it->first == k; ++it)
          consider(it->second);
      }
  return best;
}

ProjectFn neck_projection(const TriangleLocator& loc, const Pinches& p,
  std::function<bool(const V3&)> bandSide, double normalSign)
{
  if (p.empty())
    return [&loc](const V3& x, V3* n)
    {
      int64_t f;
      return loc.closest(x, &f, n);
    };
  return [&loc, &p, bandSide, normalSign](const V3& x, V3* n)
  {
    int64_t f;
    V3 nq;
    const V3 q = loc.closest(x, &f, &nq);
    const double r = p.radius;
    const double dx = geom::norm(geom::sub(x, q));
    V3 t, u;
    const double dc = p.nearest(x, dx + r, &t, &u);
    if (dc < kInfinity)
    {
      // The surface point counts when it lies outside every tube; the tube point (in x's
      // direction from the pinch) when it lies on the other side of the surface and outside
      // the other tubes.
      const bool surfaceOk = !(p.nearest(q, r) < r * (1 - 1e-9));
      if (dc > 1e-9 * r)
      {
        const bool tubeOk = !bandSide(t) && !(p.nearest(t, r) < r * (1 - 1e-6));
        if (tubeOk && (!surfaceOk || geom::norm(geom::sub(x, t)) < dx))
        {
          if (n)
            *n = geom::mul(u, normalSign);
          return t;
        }
      }
    }
    if (n)
      *n = nq;
    return q;
  };
}
} // namespace hex_layers
} // namespace biomesh

#include "triangle_locator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <string>

#include "errors.h"
#include "triangle_geometry.h"

namespace biomesh
{
namespace
{
using geom::kPi;
using geom::point;
using geom::V3;

// Does the closed segment pq touch triangle abc? Exact-sign predicates; touching counts.
bool segment_triangle(const V3& p, const V3& q, const V3& a, const V3& b, const V3& c)
{
  const int sp = geom::orient3d(a, b, c, p), sq = geom::orient3d(a, b, c, q);
  if (sp != 0 && sp == sq)
    return false;
  if (sp == 0 && sq == 0)
  {
    // Coplanar: touching if either end is inside or the segment crosses an edge (2D tests).
    const V3 n = geom::cross(geom::sub(b, a), geom::sub(c, a));
    int drop = 0;
    if (std::abs(n[1]) > std::abs(n[drop]))
      drop = 1;
    if (std::abs(n[2]) > std::abs(n[drop]))
      drop = 2;
    auto inside = [&](const V3& x)
    {
      const int s1 = geom::orient2d(a, b, x, drop), s2 = geom::orient2d(b, c, x, drop),
                s3 = geom::orient2d(c, a, x, drop);
      return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
    };
    if (inside(p) || inside(q))
      return true;
    const V3* t[3] = { &a, &b, &c };
    for (int e = 0; e < 3; ++e)
    {
      const V3& u = *t[e];
      const V3& v = *t[(e + 1) % 3];
      const int o1 = geom::orient2d(p, q, u, drop), o2 = geom::orient2d(p, q, v, drop);
      const int o3 = geom::orient2d(u, v, p, drop), o4 = geom::orient2d(u, v, q, drop);
      if (o1 != o2 && o3 != o4)
        return true;
    }
    return false;
  }
  // The line through pq passes the triangle's edges on consistent sides.
  const int s1 = geom::orient3d(p, q, a, b), s2 = geom::orient3d(p, q, b, c),
            s3 = geom::orient3d(p, q, c, a);
  return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
}
} // namespace

TriangleLocator::TriangleLocator(const SurfaceMesh& s)
  : S(s)
{
  const int64_t nf = s.face_count();
  if (s.verts_per_face != 3 || nf == 0)
    throw InvalidInputError("the surface must be a non-empty triangle surface");
  Lo = { std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
    std::numeric_limits<double>::infinity() };
  Hi = { -Lo[0], -Lo[1], -Lo[2] };
  for (int64_t i = 0; i < s.point_count(); ++i)
    for (int a = 0; a < 3; ++a)
    {
      const double x = s.points[size_t(3 * i + a)];
      if (!std::isfinite(x))
        throw InvalidInputError("surface point " + std::to_string(i) + " is not finite");
      Lo[size_t(a)] = std::min(Lo[size_t(a)], x);
      Hi[size_t(a)] = std::max(Hi[size_t(a)], x);
    }
  double edge = 0;
  for (int64_t f = 0; f < nf; ++f)
    edge += geom::norm(geom::sub(
      point(s.points, s.faces[size_t(3 * f)]), point(s.points, s.faces[size_t(3 * f + 1)])));
  edge /= double(nf);
  const double diag = geom::norm(geom::sub(Hi, Lo));
  Cell = std::max({ 2.0 * edge, diag / 256.0, 1e-12 * (diag + 1.0) });
  for (int a = 0; a < 3; ++a)
  {
    Origin[size_t(a)] = Lo[size_t(a)] - 0.5 * Cell;
    N[size_t(a)] =
      std::max<int64_t>(1, int64_t(std::ceil((Hi[size_t(a)] - Origin[size_t(a)]) / Cell)) + 1);
  }
  const int64_t ncell = N[0] * N[1] * N[2];
  Off.assign(size_t(ncell + 1), 0);
  std::vector<std::pair<int64_t, int64_t>> pairs; // (cell, face)
  for (int64_t f = 0; f < nf; ++f)
  {
    V3 lo = point(s.points, s.faces[size_t(3 * f)]), hi = lo;
    for (int i = 1; i < 3; ++i)
    {
      const V3 p = point(s.points, s.faces[size_t(3 * f + i)]);
      for (int a = 0; a < 3; ++a)
      {
        lo[size_t(a)] = std::min(lo[size_t(a)], p[size_t(a)]);
        hi[size_t(a)] = std::max(hi[size_t(a)], p[size_t(a)]);
      }
    }
    std::array<int64_t, 3> a, b;
    cell_range(lo, hi, a, b);
    for (int64_t k = a[2]; k <= b[2]; ++k)
      for (int64_t j = a[1]; j <= b[1]; ++j)
        for (int64_t i = a[0]; i <= b[0]; ++i)
          pairs.emplace_back(i + N[0] * (j + N[1] * k), f);
  }
  std::sort(pairs.begin(), pairs.end());
  Ids.resize(pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i)
  {
    ++Off[size_t(pairs[i].first + 1)];
    Ids[i] = pairs[i].second;
  }
  std::partial_sum(Off.begin(), Off.end(), Off.begin());
  // Normals: faces; angle-weighted at vertices; summed at edges.
  FaceNormal.resize(size_t(nf));
  VertexNormal.assign(size_t(s.point_count()), { 0, 0, 0 });
  std::map<std::pair<int64_t, int64_t>, V3> en;
  for (int64_t f = 0; f < nf; ++f)
  {
    const int64_t id[3] = { s.faces[size_t(3 * f)], s.faces[size_t(3 * f + 1)],
      s.faces[size_t(3 * f + 2)] };
    const V3 p[3] = { point(s.points, id[0]), point(s.points, id[1]), point(s.points, id[2]) };
    V3 n = geom::cross(geom::sub(p[1], p[0]), geom::sub(p[2], p[0]));
    const double l = geom::norm(n);
    n = l > 0 ? geom::mul(n, 1.0 / l) : V3{ 0, 0, 0 };
    FaceNormal[size_t(f)] = n;
    for (int i = 0; i < 3; ++i)
    {
      const V3 u = geom::sub(p[(i + 1) % 3], p[i]), w = geom::sub(p[(i + 2) % 3], p[i]);
      const double lu = geom::norm(u), lw = geom::norm(w);
      const double ang = lu > 0 && lw > 0
                           ? std::acos(std::max(-1.0, std::min(1.0, geom::dot(u, w) / (lu * lw))))
                           : 0;
      VertexNormal[size_t(id[i])] = geom::add(VertexNormal[size_t(id[i])], geom::mul(n, ang));
      const auto key =
        std::make_pair(std::min(id[i], id[(i + 1) % 3]), std::max(id[i], id[(i + 1) % 3]));
      V3& e = en[key];
      e = geom::add(e, n);
    }
  }
  EdgeNormal.assign(en.begin(), en.end());
}

void TriangleLocator::cell_range(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
  std::array<int64_t, 3>& a, std::array<int64_t, 3>& b) const
{
  for (int k = 0; k < 3; ++k)
  {
    a[size_t(k)] =
      std::max<int64_t>(0, std::min<int64_t>(N[size_t(k)] - 1,
                             int64_t(std::floor((lo[size_t(k)] - Origin[size_t(k)]) / Cell))));
    b[size_t(k)] =
      std::max<int64_t>(0, std::min<int64_t>(N[size_t(k)] - 1,
                             int64_t(std::floor((hi[size_t(k)] - Origin[size_t(k)]) / Cell))));
  }
}

std::array<double, 3> TriangleLocator::closest(
  const std::array<double, 3>& x, int64_t* faceOut, std::array<double, 3>* normal) const
{
  std::array<int64_t, 3> s, dummy;
  cell_range(x, x, s, dummy);
  double best = std::numeric_limits<double>::infinity();
  V3 bestP = x;
  int64_t bestF = -1;
  int bestFeature = 0;
  const int64_t maxRing = std::max({ N[0], N[1], N[2] });
  for (int64_t r = 0; r <= maxRing; ++r)
  {
    for (int64_t k = s[2] - r; k <= s[2] + r; ++k)
    {
      if (k < 0 || k >= N[2])
        continue;
      for (int64_t j = s[1] - r; j <= s[1] + r; ++j)
      {
        if (j < 0 || j >= N[1])
          continue;
        for (int64_t i = s[0] - r; i <= s[0] + r; ++i)
        {
          if (i < 0 || i >= N[0])
            continue;
          if (std::max({ std::abs(i - s[0]), std::abs(j - s[1]), std::abs(k - s[2]) }) != r)
            continue;
          const int64_t c = i + N[0] * (j + N[1] * k);
          for (int64_t q = Off[size_t(c)]; q < Off[size_t(c + 1)]; ++q)
          {
            const int64_t f = Ids[size_t(q)];
            int feature;
            const V3 p = geom::closest_point_on_triangle(x, point(S.points, S.faces[size_t(3 * f)]),
              point(S.points, S.faces[size_t(3 * f + 1)]),
              point(S.points, S.faces[size_t(3 * f + 2)]), &feature);
            const double dd = geom::norm(geom::sub(p, x));
            if (dd < best || (dd == best && f < bestF))
            {
              best = dd;
              bestP = p;
              bestF = f;
              bestFeature = feature;
            }
          }
        }
      }
    }
    // Every face not yet seen lies in a cell outside the block of cells within Chebyshev
    // distance r of x's (clamped) cell, hence at least as far from x as the block's nearest
    // side that has cells beyond it (strictly less: a tie in a farther cell is still seen).
    double bound = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a)
    {
      if (s[size_t(a)] - r > 0)
        bound =
          std::min(bound, x[size_t(a)] - (Origin[size_t(a)] + double(s[size_t(a)] - r) * Cell));
      if (s[size_t(a)] + r < N[size_t(a)] - 1)
        bound =
          std::min(bound, Origin[size_t(a)] + double(s[size_t(a)] + r + 1) * Cell - x[size_t(a)]);
    }
    if (bestF >= 0 && best < bound)
      break;
    if (bound == std::numeric_limits<double>::infinity())
      break; // every cell seen
  }
  if (faceOut)
    *faceOut = bestF;
  if (normal && bestF >= 0)
  {
    const int64_t* id = &S.faces[size_t(3 * bestF)];
    V3 n = FaceNormal[size_t(bestF)];
    if (bestFeature >= 1 && bestFeature <= 3)
      n = VertexNormal[size_t(id[bestFeature - 1])];
    else if (bestFeature >= 4)
    {
      const int64_t a = bestFeature == 4 ? id[0] : bestFeature == 5 ? id[0] : id[1];
      const int64_t b = bestFeature == 4 ? id[1] : bestFeature == 5 ? id[2] : id[2];
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = std::lower_bound(EdgeNormal.begin(), EdgeNormal.end(), key,
        [](const std::pair<std::pair<int64_t, int64_t>, V3>& e,
          const std::pair<int64_t, int64_t>& k) { return e.first < k; });
      if (it != EdgeNormal.end() && it->first == key)
        n = it->second;
    }
    const double l = geom::norm(n);
    *normal = l > 0 ? geom::mul(n, 1.0 / l) : FaceNormal[size_t(bestF)];
  }
  return bestP;
}

bool TriangleLocator::segment_hits(
  const std::array<double, 3>& a, const std::array<double, 3>& b) const
{
  V3 lo, hi;
  for (int k = 0; k < 3; ++k)
  {
    lo[size_t(k)] = std::min(a[size_t(k)], b[size_t(k)]);
    hi[size_t(k)] = std::max(a[size_t(k)], b[size_t(k)]);
    if (hi[size_t(k)] < Lo[size_t(k)] || lo[size_t(k)] > Hi[size_t(k)])
      return false;
  }
  std::array<int64_t, 3> ca, cb;
  cell_range(lo, hi, ca, cb);
  for (int64_t k = ca[2]; k <= cb[2]; ++k)
    for (int64_t j = ca[1]; j <= cb[1]; ++j)
      for (int64_t i = ca[0]; i <= cb[0]; ++i)
      {
        const int64_t c = i + N[0] * (j + N[1] * k);
        for (int64_t q = Off[size_t(c)]; q < Off[size_t(c + 1)]; ++q)
        {
          const int64_t f = Ids[size_t(q)];
          const V3 p0 = point(S.points, S.faces[size_t(3 * f)]),
                   p1 = point(S.points, S.faces[size_t(3 * f + 1)]),
                   p2 = point(S.points, S.faces[size_t(3 * f + 2)]);
          bool out = false;
          for (int ax = 0; ax < 3 && !out; ++ax)
            out = std::max({ p0[size_t(ax)], p1[size_t(ax)], p2[size_t(ax)] }) < lo[size_t(ax)] ||
                  std::min({ p0[size_t(ax)], p1[size_t(ax)], p2[size_t(ax)] }) > hi[size_t(ax)];
          if (!out && segment_triangle(a, b, p0, p1, p2))
            return true;
        }
      }
  return false;
}

bool TriangleLocator::vertex_in_box(
  const std::array<double, 3>& lo, const std::array<double, 3>& hi) const
{
  for (int k = 0; k < 3; ++k)
    if (hi[size_t(k)] < Lo[size_t(k)] || lo[size_t(k)] > Hi[size_t(k)])
      return false;
  std::array<int64_t, 3> ca, cb;
  cell_range(lo, hi, ca, cb);
  for (int64_t k = ca[2]; k <= cb[2]; ++k)
    for (int64_t j = ca[1]; j <= cb[1]; ++j)
      for (int64_t i = ca[0]; i <= cb[0]; ++i)
      {
        const int64_t c = i + N[0] * (j + N[1] * k);
        for (int64_t q = Off[size_t(c)]; q < Off[size_t(c + 1)]; ++q)
        {
          const int64_t f = Ids[size_t(q)];
          for (int v = 0; v < 3; ++v)
          {
            const V3 p = point(S.points, S.faces[size_t(3 * f + v)]);
            if (p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1] && p[2] >= lo[2] &&
                p[2] <= hi[2])
              return true;
          }
        }
      }
  return false;
}

double winding_number(
  const SurfaceMesh& s, const std::vector<int64_t>& faces, const std::array<double, 3>& x)
{
  // Van Oosterom and Strackee's solid angle per triangle.
  long double sum = 0;
  for (int64_t f : faces)
  {
    const V3 a = geom::sub(point(s.points, s.faces[size_t(3 * f)]), x);
    const V3 b = geom::sub(point(s.points, s.faces[size_t(3 * f + 1)]), x);
    const V3 c = geom::sub(point(s.points, s.faces[size_t(3 * f + 2)]), x);
    const double la = geom::norm(a), lb = geom::norm(b), lc = geom::norm(c);
    const double num = geom::dot(a, geom::cross(b, c));
    const double den =
      la * lb * lc + geom::dot(a, b) * lc + geom::dot(a, c) * lb + geom::dot(b, c) * la;
    sum += 2.0L * std::atan2((long double)num, (long double)den);
  }
  return double(sum / (4.0L * kPi));
}

double TriangleLocator::winding_number(const std::array<double, 3>& x) const
{
  std::vector<int64_t> all(size_t(S.face_count()));
  for (int64_t f = 0; f < S.face_count(); ++f)
    all[size_t(f)] = f;
  return biomesh::winding_number(S, all, x);
}
} // namespace biomesh

#include "triangle_geometry.h"

#include <algorithm>

namespace biomesh
{
namespace geom
{
int orient3d(const V3& a, const V3& b, const V3& c, const V3& d)
{
  // Fast path in double with a forward error bound (after Shewchuk's o3derrboundA); the rare
  // near-zero cases are re-evaluated in long double.
  {
    const double ax = a[0] - d[0], ay = a[1] - d[1], az = a[2] - d[2];
    const double bx = b[0] - d[0], by = b[1] - d[1], bz = b[2] - d[2];
    const double cx = c[0] - d[0], cy = c[1] - d[1], cz = c[2] - d[2];
    const double det =
      ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
    const double perm = std::fabs(ax) * (std::fabs(by * cz) + std::fabs(bz * cy)) +
                        std::fabs(ay) * (std::fabs(bx * cz) + std::fabs(bz * cx)) +
                        std::fabs(az) * (std::fabs(bx * cy) + std::fabs(by * cx));
    // Well above the rounding error of the double evaluation and the coplanarity tolerance.
    if (std::fabs(det) > 1e-12 * perm)
      return det < 0 ? 1 : -1;
  }
  using L = long double;
  const L ax = L(a[0]) - d[0], ay = L(a[1]) - d[1], az = L(a[2]) - d[2];
  const L bx = L(b[0]) - d[0], by = L(b[1]) - d[1], bz = L(b[2]) - d[2];
  const L cx = L(c[0]) - d[0], cy = L(c[1]) - d[1], cz = L(c[2]) - d[2];
  const L det = ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
  // Scale of the terms, for a relative zero test.
  const L perm = std::fabs(ax) * (std::fabs(by * cz) + std::fabs(bz * cy)) +
                 std::fabs(ay) * (std::fabs(bx * cz) + std::fabs(bz * cx)) +
                 std::fabs(az) * (std::fabs(bx * cy) + std::fabs(by * cx));
  const L eps = perm * L(1e-15);
  // d on the positive side of abc's normal (right-hand rule) means det(a-d, b-d, c-d) < 0.
  if (det < -eps)
    return 1;
  if (det > eps)
    return -1;
  return 0;
}

int orient2d(const V3& a, const V3& b, const V3& c, int drop)
{
  using L = long double;
  const int x = drop == 0 ? 1 : 0, y = drop == 2 ? 1 : 2;
  const L det = (L(b[x]) - a[x]) * (L(c[y]) - a[y]) - (L(b[y]) - a[y]) * (L(c[x]) - a[x]);
  const L perm =
    std::fabs((L(b[x]) - a[x]) * (L(c[y]) - a[y])) + std::fabs((L(b[y]) - a[y]) * (L(c[x]) - a[x]));
  const L eps = perm * L(1e-15);
  return det > eps ? 1 : det < -eps ? -1 : 0;
}

namespace
{
int dominant_axis(const V3& a, const V3& b, const V3& c)
{
  const V3 n = cross(sub(b, a), sub(c, a));
  const double x = std::abs(n[0]), y = std::abs(n[1]), z = std::abs(n[2]);
  return x >= y && x >= z ? 0 : (y >= z ? 1 : 2);
}

// Closed segment pq against closed triangle abc, not coplanar: do they meet?
bool segment_hits_triangle(const V3& p, const V3& q, const V3& a, const V3& b, const V3& c)
{
  const int sp = orient3d(a, b, c, p), sq = orient3d(a, b, c, q);
  if (sp == sq && sp != 0)
    return false;
  if (sp == 0 && sq == 0)
    return false; // coplanar: handled by the 2D test
  const int s1 = orient3d(p, q, a, b), s2 = orient3d(p, q, b, c), s3 = orient3d(p, q, c, a);
  const bool neg = s1 <= 0 && s2 <= 0 && s3 <= 0, pos = s1 >= 0 && s2 >= 0 && s3 >= 0;
  return neg || pos;
}

// 2D: closed segments ab and cd intersect (drop axis).
bool segments_intersect_2d(const V3& a, const V3& b, const V3& c, const V3& d, int drop)
{
  const int o1 = orient2d(a, b, c, drop), o2 = orient2d(a, b, d, drop);
  const int o3 = orient2d(c, d, a, drop), o4 = orient2d(c, d, b, drop);
  if (o1 * o2 > 0 || o3 * o4 > 0)
    return false;
  if (o1 == 0 && o2 == 0)
  {
    // Collinear: do the projections overlap?
    const int x = drop == 0 ? 1 : 0, y = drop == 2 ? 1 : 2;
    auto within = [&](const V3& p, const V3& q, const V3& r)
    {
      return std::min(p[x], q[x]) <= r[x] && r[x] <= std::max(p[x], q[x]) &&
             std::min(p[y], q[y]) <= r[y] && r[y] <= std::max(p[y], q[y]);
    };
    return within(a, b, c) || within(a, b, d) || within(c, d, a) || within(c, d, b);
  }
  return true;
}

// 2D: point strictly inside triangle (drop axis).
bool inside_2d(const V3& p, const V3& a, const V3& b, const V3& c, int drop)
{
  const int o = orient2d(a, b, c, drop);
  if (o == 0)
    return false;
  return orient2d(a, b, p, drop) == o && orient2d(b, c, p, drop) == o &&
         orient2d(c, a, p, drop) == o;
}
} // namespace

bool triangles_intersect(const V3 t1[3], const V3 t2[3], int shared)
{
  if (shared >= 3)
    return true; // a duplicate face
  // Sides of t2's vertices against t1's plane (a shared vertex, first, lies on it exactly).
  int o[3];
  for (int i = 0; i < 3; ++i)
    o[i] = i < shared ? 0 : orient3d(t1[0], t1[1], t1[2], t2[i]);
  const bool coplanar = o[0] == 0 && o[1] == 0 && o[2] == 0;
  // Each triangle's unshared vertices strictly on one side of the other's plane: every segment
  // test below starts with exactly these orientations and would say no, so decide here (four
  // or six orientation tests instead of up to thirteen). Either side alone is not enough to
  // give the same answer as the segment tests near touching configurations.
  if (!coplanar && shared < 2)
  {
    auto one_side = [shared](const int* q)
    {
      for (int i = shared + 1; i < 3; ++i)
        if (q[i] != q[shared])
          return false;
      return q[shared] != 0;
    };
    if (one_side(o))
    {
      int p[3];
      for (int i = 0; i < 3; ++i)
        p[i] = i < shared ? 0 : orient3d(t2[0], t2[1], t2[2], t1[i]);
      if (one_side(p))
        return false;
    }
  }
  if (shared == 2)
  {
    // Shared edge t[0]t[1]: a fold-over when coplanar with both apexes on one side.
    if (!coplanar)
      return false;
    const int drop = dominant_axis(t1[0], t1[1], t1[2]);
    return orient2d(t1[0], t1[1], t1[2], drop) == orient2d(t1[0], t1[1], t2[2], drop);
  }
  if (shared == 1)
  {
    // Shared vertex t[0]: the opposite edges must not meet the other triangle.
    if (!coplanar)
    {
      return segment_hits_triangle(t1[1], t1[2], t2[0], t2[1], t2[2]) ||
             segment_hits_triangle(t2[1], t2[2], t1[0], t1[1], t1[2]);
    }
    const int drop = dominant_axis(t1[0], t1[1], t1[2]);
    // Coplanar fans around the shared vertex: any edge crossing beyond it, or containment.
    const V3& v = t1[0];
    for (int i = 1; i < 3; ++i)
    {
      if (inside_2d(t2[i], t1[0], t1[1], t1[2], drop) ||
          inside_2d(t1[i], t2[0], t2[1], t2[2], drop))
        return true;
    }
    if (segments_intersect_2d(t1[1], t1[2], t2[1], t2[2], drop) ||
        segments_intersect_2d(t1[1], t1[2], v, t2[1], drop) ||
        segments_intersect_2d(t1[1], t1[2], v, t2[2], drop) ||
        segments_intersect_2d(t2[1], t2[2], v, t1[1], drop) ||
        segments_intersect_2d(t2[1], t2[2], v, t1[2], drop))
      return true;
    // Overlapping wedges: a direction from v strictly between the other triangle's edges.
    auto between = [&](const V3& d, const V3 t[3])
    {
      const int o = orient2d(v, t[1], t[2], drop);
      return o != 0 && orient2d(v, t[1], d, drop) == o && orient2d(v, d, t[2], drop) == o;
    };
    return between(t2[1], t1) || between(t2[2], t1) || between(t1[1], t2) || between(t1[2], t2);
  }
  // No shared vertex.
  if (!coplanar)
  {
    for (int i = 0; i < 3; ++i)
    {
      if (segment_hits_triangle(t1[i], t1[(i + 1) % 3], t2[0], t2[1], t2[2]) ||
          segment_hits_triangle(t2[i], t2[(i + 1) % 3], t1[0], t1[1], t1[2]))
        return true;
    }
    return false;
  }
  const int drop = dominant_axis(t1[0], t1[1], t1[2]);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (segments_intersect_2d(t1[i], t1[(i + 1) % 3], t2[j], t2[(j + 1) % 3], drop))
        return true;
  return inside_2d(t2[0], t1[0], t1[1], t1[2], drop) || inside_2d(t1[0], t2[0], t2[1], t2[2], drop);
}

double min_angle_deg(const V3& a, const V3& b, const V3& c)
{
  const V3 ab = sub(b, a), ac = sub(c, a), bc = sub(c, b);
  const double la = norm(bc), lb = norm(ac), lc = norm(ab);
  if (!(la > 0 && lb > 0 && lc > 0))
    return 0;
  const double area2 = norm(cross(ab, ac));
  // Smallest angle is opposite the shortest edge: sin = area2 / (product of the other two).
  double s;
  if (la <= lb && la <= lc)
    s = area2 / (lb * lc);
  else if (lb <= la && lb <= lc)
    s = area2 / (la * lc);
  else
    s = area2 / (la * lb);
  return std::asin(std::min(1.0, s)) * 180.0 / 3.14159265358979323846;
}

V3 closest_point_on_triangle(const V3& p, const V3& a, const V3& b, const V3& c, int* feature)
{
  int unused;
  int& f = feature ? *feature : unused;
  const V3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0)
    return f = 1, a;
  const V3 bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3)
    return f = 2, b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0)
    return f = 4, add(a, mul(ab, d1 / (d1 - d3)));
  const V3 cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6)
    return f = 3, c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0)
    return f = 5, add(a, mul(ac, d2 / (d2 - d6)));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return f = 6, add(b, mul(sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6))));
  const double denom = 1.0 / (va + vb + vc);
  f = 0;
  return add(a, add(mul(ab, vb * denom), mul(ac, vc * denom)));
}

double point_triangle_distance(const V3& p, const V3& a, const V3& b, const V3& c, V3* closest)
{
  const V3 q = closest_point_on_triangle(p, a, b, c);
  if (closest)
    *closest = q;
  return norm(sub(p, q));
}
} // namespace geom
} // namespace biomesh

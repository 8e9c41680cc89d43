#pragma once
// Small geometric predicates for triangles in 3D, evaluated in long double (80-bit on x86)
// so that the near-degenerate configurations of voxel surfaces (coplanar neighbours, points
// on planes) come out with the right sign far more often than in double.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace biomesh
{
namespace geom
{
using V3 = std::array<double, 3>;
constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Point i of a flat x, y, z array (no range check).
inline V3 point(const std::vector<double>& pts, int64_t i)
{
  return { pts[size_t(3 * i)], pts[size_t(3 * i + 1)], pts[size_t(3 * i + 2)] };
}

inline V3 sub(const V3& a, const V3& b)
{
  return { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
}
inline V3 add(const V3& a, const V3& b)
{
  return { a[0] + b[0], a[1] + b[1], a[2] + b[2] };
}
inline V3 mul(const V3& a, double s)
{
  return { a[0] * s, a[1] * s, a[2] * s };
}
inline double dot(const V3& a, const V3& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline V3 cross(const V3& a, const V3& b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}
inline double norm(const V3& a)
{
  return std::sqrt(dot(a, a));
}

/// The point of segment ab closest to p.
inline V3 closest_point_on_segment(const V3& p, const V3& a, const V3& b)
{
  const V3 d = sub(b, a);
  const double l2 = dot(d, d);
  double t = l2 > 0 ? dot(sub(p, a), d) / l2 : 0;
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  return add(a, mul(d, t));
}

/// Sign of the volume of (a, b, c, d): > 0 when d is on the side of abc's right-hand normal.
/// Values within a relative tolerance of zero are returned as 0 (coplanar).
int orient3d(const V3& a, const V3& b, const V3& c, const V3& d);

/// Sign of the orientation of (a, b, c) projected on the plane dropping axis `drop`.
int orient2d(const V3& a, const V3& b, const V3& c, int drop);

/// Do two triangles intersect other than where they are meant to touch? Shared vertices
/// (given by index equality in the caller through `shared`) are handled as follows: no shared
/// vertex: any contact counts; one shared vertex: contact elsewhere counts; a shared edge: a
/// coplanar fold-over counts. `shared` is the number of vertices the caller found in common;
/// the triangles must be given with the shared vertices first, in the same order.
bool triangles_intersect(const V3 t1[3], const V3 t2[3], int shared);

/// Smallest angle of a triangle, in degrees (0 for degenerate triangles).
double min_angle_deg(const V3& a, const V3& b, const V3& c);

/// Twice the area.
inline double double_area(const V3& a, const V3& b, const V3& c)
{
  return norm(cross(sub(b, a), sub(c, a)));
}

/// The point of triangle abc closest to p (Ericson, Real-Time Collision Detection 5.1.5) and, when
/// `feature` is given, the feature it lies on: 0 interior, 1/2/3 vertex a/b/c, 4 edge ab, 5 edge
/// ac, 6 edge bc.
V3 closest_point_on_triangle(
  const V3& p, const V3& a, const V3& b, const V3& c, int* feature = nullptr);

/// Distance from p to triangle abc, and the closest point (closest_point_on_triangle).
double point_triangle_distance(
  const V3& p, const V3& a, const V3& b, const V3& c, V3* closest = nullptr);
} // namespace geom
} // namespace biomesh

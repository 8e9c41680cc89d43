#include "ellipsoid.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "errors.h"
#include "memory_budget.h"
#include "triangle_geometry.h"

namespace biomesh
{
namespace
{
using geom::V3;
} // namespace

SurfaceMesh bumpy_ellipsoid(const std::array<double, 3>& c, const std::array<double, 3>& r,
  double amplitude, double frequency, int subdivisions, int32_t inside, int32_t outside)
{
  EllipsoidParams{ c, r, amplitude, frequency, subdivisions, inside, outside }.validate();
  if (subdivisions < 0 || subdivisions > 9)
    throw InvalidInputError("subdivisions must be between 0 and 9");
  check_memory(
    "an ellipsoid of " + std::to_string(20.0 * std::pow(4.0, subdivisions)) + " triangles",
    20.0 * std::pow(4.0, subdivisions) * 120.0);
  if (!(r[0] > 0 && r[1] > 0 && r[2] > 0))
    throw InvalidInputError("the radii must be positive");
  if (!(std::abs(amplitude) < 0.9))
    throw InvalidInputError("the bump amplitude must be below 0.9");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<V3> v = { { -1, t, 0 }, { 1, t, 0 }, { -1, -t, 0 }, { 1, -t, 0 }, { 0, -1, t },
    { 0, 1, t }, { 0, -1, -t }, { 0, 1, -t }, { t, 0, -1 }, { t, 0, 1 }, { -t, 0, -1 },
    { -t, 0, 1 } };
  std::vector<std::array<int64_t, 3>> f = { { 0, 11, 5 }, { 0, 5, 1 }, { 0, 1, 7 }, { 0, 7, 10 },
    { 0, 10, 11 }, { 1, 5, 9 }, { 5, 11, 4 }, { 11, 10, 2 }, { 10, 7, 6 }, { 7, 1, 8 }, { 3, 9, 4 },
    { 3, 4, 2 }, { 3, 2, 6 }, { 3, 6, 8 }, { 3, 8, 9 }, { 4, 9, 5 }, { 2, 4, 11 }, { 6, 2, 10 },
    { 8, 6, 7 }, { 9, 8, 1 } };
  for (V3& p : v)
    p = geom::mul(p, 1.0 / geom::norm(p));
  for (int s = 0; s < subdivisions; ++s)
  {
    std::map<std::pair<int64_t, int64_t>, int64_t> mid;
    auto midpoint = [&](int64_t a, int64_t b)
    {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end())
        return it->second;
      V3 m = geom::mul(geom::add(v[size_t(a)], v[size_t(b)]), 0.5);
      m = geom::mul(m, 1.0 / geom::norm(m));
      v.push_back(m);
      mid[key] = int64_t(v.size()) - 1;
      return int64_t(v.size()) - 1;
    };
    std::vector<std::array<int64_t, 3>> g;
    g.reserve(f.size() * 4);
    for (const auto& tri : f)
    {
      const int64_t a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]),
                    cc = midpoint(tri[2], tri[0]);
      g.push_back({ tri[0], a, cc });
      g.push_back({ tri[1], b, a });
      g.push_back({ tri[2], cc, b });
      g.push_back({ a, b, cc });
    }
    f.swap(g);
  }
  SurfaceMesh s;
  s.verts_per_face = 3;
  for (const V3& u : v)
  {
    const double k = 1.0 + amplitude * std::sin(frequency * u[0]) * std::sin(frequency * u[1]) *
                             std::sin(frequency * u[2]);
    for (int a = 0; a < 3; ++a)
      s.points.push_back(c[size_t(a)] + r[size_t(a)] * k * u[size_t(a)]);
  }
  // Icosahedron faces above are outward; the normal points from `inside` to `outside`, so
  // with the SurfaceMesh convention (normal from materials[0] to materials[1]) store the
  // smaller label first and flip if needed.
  const bool flip = inside > outside;
  for (const auto& tri : f)
  {
    if (!flip)
      s.faces.insert(s.faces.end(), { tri[0], tri[1], tri[2] });
    else
      s.faces.insert(s.faces.end(), { tri[0], tri[2], tri[1] });
    s.materials.push_back(std::min(inside, outside));
    s.materials.push_back(std::max(inside, outside));
  }
  return s;
}
} // namespace biomesh

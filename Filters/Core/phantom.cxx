#include "phantom.h"

#include <cstdlib>

#include <vector>

#include <string>

#include <sstream>

#include <algorithm>
#include <cmath>

#include "errors.h"
#include "memory_budget.h"
#include "parallel.h"

namespace biomesh
{
namespace
{
struct Ellipsoid
{
  double c[3];
  double r[3];
  bool contains(const double u[3]) const
  {
    double s = 0;
    for (int a = 0; a < 3; ++a)
    {
      const double d = (u[a] - c[a]) / r[a];
      s += d * d;
    }
    return s <= 1.0;
  }
};

// Distance from p to segment ab, all in physical coordinates.
double segment_distance(const double p[3], const double a[3], const double b[3])
{
  double ab[3], ap[3];
  double abab = 0, apab = 0;
  for (int i = 0; i < 3; ++i)
  {
    ab[i] = b[i] - a[i];
    ap[i] = p[i] - a[i];
    abab += ab[i] * ab[i];
    apab += ap[i] * ab[i];
  }
  const double t = abab > 0 ? std::clamp(apab / abab, 0.0, 1.0) : 0.0;
  double d2 = 0;
  for (int i = 0; i < 3; ++i)
  {
    const double d = ap[i] - t * ab[i];
    d2 += d * d;
  }
  return std::sqrt(d2);
}

int32_t torso_label(const double u[3])
{
  // Soft tissue: elliptic cylinder with flat caps (sharp rims make corners for the mesher).
  const double ex = u[0] / 0.9, ey = u[1] / 0.62;
  if (ex * ex + ey * ey > 1.0 || std::abs(u[2]) > 0.9)
  {
    return 0;
  }
  int32_t l = 1;
  static const Ellipsoid lungL{ { -0.40, 0.02, 0.12 }, { 0.30, 0.40, 0.55 } };
  static const Ellipsoid lungR{ { 0.40, 0.02, 0.12 }, { 0.30, 0.40, 0.55 } };
  static const Ellipsoid heart{ { 0.0, -0.12, -0.05 }, { 0.26, 0.24, 0.30 } };
  static const Ellipsoid blood{ { 0.0, -0.12, -0.05 }, { 0.13, 0.12, 0.15 } };
  if (lungL.contains(u) || lungR.contains(u))
  {
    l = 2;
  }
  // The heart is drawn over the lungs, so it shares an interface with each of them.
  if (heart.contains(u))
  {
    l = 3;
  }
  if (blood.contains(u))
  {
    l = 5;
  }
  const double sx = u[0] / 0.08, sy = (u[1] - 0.45) / 0.08;
  if (sx * sx + sy * sy <= 1.0 && std::abs(u[2]) <= 0.85)
  {
    l = 4;
  }
  return l;
}

int32_t spheres_label(const double p[3], const double c[3], const std::array<double, 3>& r)
{
  double d2 = 0;
  for (int a = 0; a < 3; ++a)
  {
    d2 += (p[a] - c[a]) * (p[a] - c[a]);
  }
  if (d2 <= r[2] * r[2])
  {
    return 3;
  }
  if (d2 <= r[1] * r[1])
  {
    return 2;
  }
  if (d2 <= r[0] * r[0])
  {
    return 1;
  }
  return 0;
}

uint32_t lcg(uint32_t& s)
{
  s = s * 1664525u + 1013904223u;
  return s >> 8;
}
} // namespace

std::array<double, 3> phantom_centre(const PhantomParams& p)
{
  std::array<double, 3> c;
  for (int a = 0; a < 3; ++a)
  {
    c[a] = p.origin[a] + 0.5 * (p.dims[a] - 1) * p.spacing[a];
  }
  return c;
}

std::array<double, 3> nested_sphere_radii(const PhantomParams& p)
{
  double h = 1e300;
  for (int a = 0; a < 3; ++a)
  {
    h = std::min(h, 0.5 * p.dims[a] * p.spacing[a]);
  }
  return { 0.85 * h, 0.55 * h, 0.3 * h };
}

BallsGeometry balls_geometry(const PhantomParams& p)
{
  double h = 1e300;
  for (int a = 0; a < 3; ++a)
    h = std::min(h, 0.5 * p.dims[a] * p.spacing[a]);
  return { phantom_centre(p), 0.9 * h, 0.4 * h, 0.25 * h };
}

namespace
{
// "A" or "AxBxC" as three numbers; every part must be a whole number token.
bool parse_triple(const std::string& s, double v[3])
{
  std::vector<double> parts;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, 'x'))
  {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size())
      return false;
    parts.push_back(x);
  }
  // getline drops a trailing empty item ("10x10x10x"): count the separators too.
  if (size_t(std::count(s.begin(), s.end(), 'x')) + 1 != parts.size())
    return false;
  if (parts.size() == 1)
    parts = { parts[0], parts[0], parts[0] };
  if (parts.size() != 3)
    return false;
  std::copy(parts.begin(), parts.end(), v);
  return true;
}
} // namespace

bool parse_phantom_spec(const std::string& spec, PhantomParams& params, std::string& error)
{
  if (spec.rfind("phantom:", 0) != 0)
  {
    error = "a phantom spec starts with 'phantom:'";
    return false;
  }
  std::vector<std::string> parts;
  std::stringstream in(spec.substr(8));
  std::string item;
  while (std::getline(in, item, ':'))
    parts.push_back(item);
  if (parts.empty() || parts.size() > 3 ||
      size_t(std::count(spec.begin() + 8, spec.end(), ':')) + 1 != parts.size())
  {
    error = "phantom spec is phantom:NAME[:DIMS[:SPACING]], e.g. phantom:torso:96 or "
            "phantom:liver:438x353x165:0.8x0.8x1.5";
    return false;
  }
  PhantomParams p;
  const std::string& name = parts[0];
  if (name == "torso")
    p.type = PhantomType::Torso;
  else if (name == "spheres")
    p.type = PhantomType::NestedSpheres;
  else if (name == "liver")
    p.type = PhantomType::Liver;
  else if (name == "balls")
    p.type = PhantomType::Balls;
  else
  {
    error = "unknown phantom '" + name + "' (torso, spheres, liver or balls)";
    return false;
  }
  double d[3] = { 64, 64, 64 }, s[3] = { 1, 1, 1 };
  if (parts.size() > 1 && !parse_triple(parts[1], d))
  {
    error = "phantom dimensions '" + parts[1] + "' are not N or NXxNYxNZ";
    return false;
  }
  if (parts.size() > 2 && !parse_triple(parts[2], s))
  {
    error = "phantom spacing '" + parts[2] + "' is not S or SXxSYxSZ";
    return false;
  }
  for (int i = 0; i < 3; ++i)
  {
    if (!(d[i] >= 1 && d[i] <= 100000) || d[i] != std::floor(d[i]) || !(s[i] > 0) ||
        !std::isfinite(s[i]))
    {
      error = "phantom dimensions must be whole numbers 1..100000 and spacing positive and finite";
      return false;
    }
    p.dims[size_t(i)] = int64_t(d[i]);
    p.spacing[size_t(i)] = s[i];
  }
  params = p;
  return true;
}

LabelVolume make_phantom(const PhantomParams& p)
{
  LabelVolume v;
  v.dims = p.dims;
  v.spacing = p.spacing;
  v.origin = p.origin;
  for (int a = 0; a < 3; ++a)
  {
    if (p.dims[a] <= 0 || !(p.spacing[a] > 0))
    {
      throw InvalidInputError("phantom dimensions and spacing must be positive");
    }
  }
  const int64_t n = v.voxel_count();
  if (n > (int64_t(1) << 34))
  {
    throw MemoryLimitError("phantom of " + std::to_string(n) + " voxels is too large");
  }
  check_memory("a phantom of " + std::to_string(n) + " voxels", 4.0 * double(n));
  v.labels.assign(size_t(n), 0);
  const auto c = phantom_centre(p);
  double h[3];
  for (int a = 0; a < 3; ++a)
  {
    h[a] = 0.5 * p.dims[a] * p.spacing[a];
  }
  const auto radii = nested_sphere_radii(p);
  const BallsGeometry balls = balls_geometry(p);

  // Liver vessel: two segments in physical coordinates, radius 2.5 % of the smallest extent.
  const double hmin = std::min({ h[0], h[1], h[2] });
  const double vr = 0.05 * hmin;
  double va[3], vb[3], vc[3];
  const double ua[3] = { -0.75, -0.2, 0.3 }, ub[3] = { 0.0, 0.15, -0.05 },
               uc[3] = { 0.6, -0.1, -0.35 };
  for (int a = 0; a < 3; ++a)
  {
    va[a] = c[a] + ua[a] * h[a];
    vb[a] = c[a] + ub[a] * h[a];
    vc[a] = c[a] + uc[a] * h[a];
  }
  // The vessel's bounding box, widened by a little more than its radius: voxels outside it are
  // farther than the radius from both segments (the closest point of a segment lies in the
  // segment's box), so their two distances need not be computed (they were ~60 % of the liver
  // phantom's label computation in a profile; the labels are the same byte for byte).
  double vlo[3], vhi[3];
  for (int a = 0; a < 3; ++a)
  {
    const double margin = 1.001 * vr + 1e-9 * (2.0 * h[a] + std::abs(c[a]));
    vlo[a] = std::min({ va[a], vb[a], vc[a] }) - margin;
    vhi[a] = std::max({ va[a], vb[a], vc[a] }) + margin;
  }
  static const Ellipsoid liverA{ { -0.1, 0.0, 0.0 }, { 0.6, 0.45, 0.5 } };
  static const Ellipsoid liverB{ { 0.35, 0.1, -0.1 }, { 0.35, 0.3, 0.35 } };

  const int64_t nx = p.dims[0], ny = p.dims[1], nz = p.dims[2];
  parallel_for(nz, 1,
    [&](int64_t k0, int64_t k1)
    {
      for (int64_t k = k0; k < k1; ++k)
      {
        for (int64_t j = 0; j < ny; ++j)
        {
          int32_t* row = v.labels.data() + v.index(0, j, k);
          for (int64_t i = 0; i < nx; ++i)
          {
            const double pt[3] = { p.origin[0] + i * p.spacing[0], p.origin[1] + j * p.spacing[1],
              p.origin[2] + k * p.spacing[2] };
            const double u[3] = { (pt[0] - c[0]) / h[0], (pt[1] - c[1]) / h[1],
              (pt[2] - c[2]) / h[2] };
            switch (p.type)
            {
              case PhantomType::NestedSpheres:
                row[i] = spheres_label(pt, c.data(), radii);
                break;
              case PhantomType::Torso:
                row[i] = torso_label(u);
                break;
              case PhantomType::Balls:
              {
                double d0 = 0, d2 = 0, d3 = 0;
                for (int a = 0; a < 3; ++a)
                {
                  const double x = pt[a] - c[a];
                  const double s2 = a == 0 ? x + balls.offset : x;
                  const double s3 = a == 0 ? x - balls.offset : x;
                  d0 += x * x;
                  d2 += s2 * s2;
                  d3 += s3 * s3;
                }
                const double r2 = balls.inner_radius * balls.inner_radius;
                int32_t l = d0 <= balls.outer_radius * balls.outer_radius ? 1 : 0;
                if (d2 <= r2 || d3 <= r2)
                  l = pt[0] < c[0] ? 2 : 3; // the overlap is split by the plane x = centre
                row[i] = l;
                break;
              }
              case PhantomType::Liver:
              {
                int32_t l = (liverA.contains(u) || liverB.contains(u)) ? 1 : 0;
                const bool nearVessel = pt[0] >= vlo[0] && pt[0] <= vhi[0] && pt[1] >= vlo[1] &&
                                        pt[1] <= vhi[1] && pt[2] >= vlo[2] && pt[2] <= vhi[2];
                if (nearVessel &&
                    std::min(segment_distance(pt, va, vb), segment_distance(pt, vb, vc)) <= vr)
                {
                  l = 2;
                }
                row[i] = l;
                break;
              }
            }
          }
        }
      }
    });

  if (p.type == PhantomType::Liver)
  {
    // Stray voxels in the background, away from everything else (all 26 neighbours are 0).
    uint32_t s = p.seed ? p.seed : 1u;
    int placed = 0;
    for (int attempt = 0; attempt < 10000 && placed < liver_stray_voxel_count; ++attempt)
    {
      const int64_t i = 1 + int64_t(lcg(s) % uint32_t(std::max<int64_t>(nx - 2, 1)));
      const int64_t j = 1 + int64_t(lcg(s) % uint32_t(std::max<int64_t>(ny - 2, 1)));
      const int64_t k = 1 + int64_t(lcg(s) % uint32_t(std::max<int64_t>(nz - 2, 1)));
      if (i >= nx - 1 || j >= ny - 1 || k >= nz - 1)
      {
        continue;
      }
      bool clear = true;
      for (int dk = -2; dk <= 2 && clear; ++dk)
        for (int dj = -2; dj <= 2 && clear; ++dj)
          for (int di = -2; di <= 2 && clear; ++di)
          {
            const int64_t a = i + di, b = j + dj, cc = k + dk;
            if (a >= 0 && b >= 0 && cc >= 0 && a < nx && b < ny && cc < nz && v.at(a, b, cc) != 0)
            {
              clear = false;
            }
          }
      if (clear)
      {
        v.labels[size_t(v.index(i, j, k))] = 3;
        ++placed;
      }
    }
  }
  return v;
}
} // namespace biomesh

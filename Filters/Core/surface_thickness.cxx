// Face thickness by ray casting through a uniform grid of face buckets (Amanatides and Woo's
// voxel traversal, "A fast voxel traversal algorithm for ray tracing", Eurographics 1987) with
// Moller and Trumbore's ray-triangle test.
#include "surface_thickness.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "errors.h"
#include "parallel.h"
#include "triangle_geometry.h"

namespace biomesh
{
namespace
{
using V3 = std::array<double, 3>;
using geom::kInf;

struct FaceGrid
{
  V3 lo{};
  double cell = 1;
  std::array<int64_t, 3> n{ 1, 1, 1 };
  std::vector<int64_t> off, ids;

  int64_t index(int64_t i, int64_t j, int64_t k) const { return (k * n[1] + j) * n[0] + i; }
  int64_t coord(double x, int a) const
  {
    const double c = std::floor((x - lo[size_t(a)]) / cell);
    return std::clamp(int64_t(std::isfinite(c) ? c : 0.0), int64_t(0), n[size_t(a)] - 1);
  }
};

// Distance t > tmin along o + t d to triangle (a, b, c), or +infinity.
double ray_triangle(const V3& o, const V3& d, const V3& a, const V3& b, const V3& c, double tmin)
{
  const V3 e1 = geom::sub(b, a), e2 = geom::sub(c, a);
  const V3 pv = geom::cross(d, e2);
  const double det = geom::dot(e1, pv);
  if (!(std::abs(det) > 1e-300))
    return kInf;
  const double inv = 1.0 / det;
  const V3 tv = geom::sub(o, a);
  const double u = geom::dot(tv, pv) * inv;
  if (u < 0 || u > 1)
    return kInf;
  const V3 qv = geom::cross(tv, e1);
  const double v = geom::dot(d, qv) * inv;
  if (v < 0 || u + v > 1)
    return kInf;
  const double t = geom::dot(e2, qv) * inv;
  return t > tmin ? t : kInf;
}
} // namespace

std::vector<double> face_thickness(const SurfaceMesh& s, const ThicknessParams& p)
{
  p.validate();
  if (s.verts_per_face != 3)
    throw InvalidInputError("face thickness needs triangles");
  const int64_t nf = s.face_count();
  std::vector<double> out(size_t(nf), kInf);
  if (nf == 0)
    return out;
  for (int64_t id : s.faces)
    if (id < 0 || id >= s.point_count())
      throw InvalidInputError("a face refers to a point that does not exist");
  // Buckets about as large as the mean edge (at least 1/200 of the box per axis).
  FaceGrid g;
  V3 hi{ -kInf, -kInf, -kInf };
  g.lo = { kInf, kInf, kInf };
  double edgeSum = 0;
  for (int64_t f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i)
    {
      const V3 x = point(s, s.faces[size_t(3 * f + i)]);
      const V3 y = point(s, s.faces[size_t(3 * f + (i + 1) % 3)]);
      edgeSum += geom::norm(geom::sub(x, y));
      for (int a = 0; a < 3; ++a)
      {
        g.lo[size_t(a)] = std::min(g.lo[size_t(a)], x[size_t(a)]);
        hi[size_t(a)] = std::max(hi[size_t(a)], x[size_t(a)]);
      }
    }
  const double meanEdge = edgeSum / double(3 * nf);
  double side = 0;
  for (int a = 0; a < 3; ++a)
    side = std::max(side, hi[size_t(a)] - g.lo[size_t(a)]);
  g.cell = std::max({ 2.0 * meanEdge, side / 200.0, 1e-12 });
  for (int a = 0; a < 3; ++a)
    g.n[size_t(a)] =
      std::max<int64_t>(1, int64_t(std::ceil((hi[size_t(a)] - g.lo[size_t(a)]) / g.cell)) + 1);
  const int64_t ncell = g.n[0] * g.n[1] * g.n[2];
  // Two passes (count, fill) of each face's bounding-box cells.
  std::vector<std::array<int64_t, 6>> range(static_cast<size_t>(nf));
  for (int64_t f = 0; f < nf; ++f)
  {
    std::array<int64_t, 6> r{};
    for (int a = 0; a < 3; ++a)
    {
      double mn = kInf, mx = -kInf;
      for (int i = 0; i < 3; ++i)
      {
        const double x = s.points[size_t(3 * s.faces[size_t(3 * f + i)] + a)];
        mn = std::min(mn, x);
        mx = std::max(mx, x);
      }
      r[size_t(a)] = g.coord(mn, a);
      r[size_t(a + 3)] = g.coord(mx, a);
    }
    range[size_t(f)] = r;
  }
  g.off.assign(size_t(ncell + 1), 0);
  for (const auto& r : range)
    for (int64_t k = r[2]; k <= r[5]; ++k)
      for (int64_t j = r[1]; j <= r[4]; ++j)
        for (int64_t i = r[0]; i <= r[3]; ++i)
          ++g.off[size_t(g.index(i, j, k) + 1)];
  for (int64_t c = 0; c < ncell; ++c)
    g.off[size_t(c + 1)] += g.off[size_t(c)];
  g.ids.resize(size_t(g.off[size_t(ncell)]));
  {
    std::vector<int64_t> fill(g.off.begin(), g.off.end() - 1);
    for (int64_t f = 0; f < nf; ++f)
    {
      const auto& r = range[size_t(f)];
      for (int64_t k = r[2]; k <= r[5]; ++k)
        for (int64_t j = r[1]; j <= r[4]; ++j)
          for (int64_t i = r[0]; i <= r[3]; ++i)
            g.ids[size_t(fill[size_t(g.index(i, j, k))]++)] = f;
    }
  }
  const double cosFacing = std::cos(p.facing_angle * 3.14159265358979323846 / 180.0);
  const double tmin = 1e-9 * std::max(side, 1e-300);
  parallel_for(nf, 256,
    [&](int64_t b, int64_t e)
    {
      std::vector<int64_t> seen; // faces tested for this ray (a face spans several cells)
      for (int64_t f = b; f < e; ++f)
      {
        const int64_t* fv = s.faces.data() + 3 * f;
        const V3 a0 = point(s, fv[0]), a1 = point(s, fv[1]), a2 = point(s, fv[2]);
        V3 nrm = geom::cross(geom::sub(a1, a0), geom::sub(a2, a0));
        const double nl = geom::norm(nrm);
        if (!(nl > 0))
          continue; // a degenerate face has no normal to follow
        nrm = geom::mul(nrm, 1.0 / nl);
        const V3 o = geom::mul(geom::add(geom::add(a0, a1), a2), 1.0 / 3.0);
        double best = kInf;
        for (double sgn : { 1.0, -1.0 })
        {
          const V3 d = geom::mul(nrm, sgn);
          const double reach = std::min(best, p.max_distance);
          // Voxel traversal from o along d up to `reach`.
          int64_t c[3];
          int64_t step[3];
          double tMax[3], tDelta[3];
          for (int a = 0; a < 3; ++a)
          {
            c[a] = g.coord(o[size_t(a)], a);
            if (d[size_t(a)] > 0)
            {
              step[a] = 1;
              tMax[a] = (g.lo[size_t(a)] + double(c[a] + 1) * g.cell - o[size_t(a)]) / d[size_t(a)];
              tDelta[a] = g.cell / d[size_t(a)];
            }
            else if (d[size_t(a)] < 0)
            {
              step[a] = -1;
              tMax[a] = (g.lo[size_t(a)] + double(c[a]) * g.cell - o[size_t(a)]) / d[size_t(a)];
              tDelta[a] = -g.cell / d[size_t(a)];
            }
            else
            {
              step[a] = 0;
              tMax[a] = tDelta[a] = kInf;
            }
          }
          seen.clear();
          double hit = kInf;
          double tCell = 0; // where the ray enters the current cell
          while (tCell <= reach && hit > tCell)
          {
            const int64_t cell = g.index(c[0], c[1], c[2]);
            for (int64_t k = g.off[size_t(cell)]; k < g.off[size_t(cell + 1)]; ++k)
            {
              const int64_t h = g.ids[size_t(k)];
              if (h == f || std::find(seen.begin(), seen.end(), h) != seen.end())
                continue;
              seen.push_back(h);
              const int64_t* hv = s.faces.data() + 3 * h;
              bool shares = false;
              for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j)
                  shares |= hv[i] == fv[j];
              if (shares)
                continue;
              const V3 b0 = point(s, hv[0]), b1 = point(s, hv[1]), b2 = point(s, hv[2]);
              const double t = ray_triangle(o, d, b0, b1, b2, tmin);
              if (!(t < hit))
                continue;
              const V3 hn = geom::cross(geom::sub(b1, b0), geom::sub(b2, b0));
              const double hl = geom::norm(hn);
              if (hl > 0 && std::abs(geom::dot(hn, d)) >= cosFacing * hl)
                hit = t;
            }
            // Next cell.
            const int a =
              tMax[0] < tMax[1] ? (tMax[0] < tMax[2] ? 0 : 2) : (tMax[1] < tMax[2] ? 1 : 2);
            if (!std::isfinite(tMax[a]))
              break;
            tCell = tMax[a];
            c[a] += step[a];
            if (c[a] < 0 || c[a] >= g.n[size_t(a)])
              break;
            tMax[a] += tDelta[a];
          }
          if (hit <= reach)
            best = std::min(best, hit);
        }
        out[size_t(f)] = best;
      }
    });
  return out;
}

std::vector<double> point_thickness(const SurfaceMesh& s, const std::vector<double>& faceThickness)
{
  std::vector<double> out(size_t(s.point_count()), kInf);
  const int64_t nf = std::min<int64_t>(s.face_count(), int64_t(faceThickness.size()));
  for (int64_t f = 0; f < nf; ++f)
    for (int i = 0; i < s.verts_per_face; ++i)
    {
      double& t = out[size_t(s.faces[size_t(s.verts_per_face * f + i)])];
      t = std::min(t, faceThickness[size_t(f)]);
    }
  return out;
}
} // namespace biomesh

#include "surface_wedges.h"
#include "triangle_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "errors.h"
#include "parallel.h"
#include "radix_sort.h"

namespace biomesh
{
namespace
{
using geom::kPi;

// Sector angles around (a, b): calls sector(angle, label) for each sector between consecutive
// faces; returns false for a degenerate edge or face (zero length, apex on the edge's line).
template <class Sector>
bool for_each_sector(
  const double a[3], const double b[3], const FanFace* faces, int count, const Sector& sector)
{
  const double e[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double ee = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
  if (!(ee > 0))
    return false;
  double u[3] = { 0, 0, 0 }, w[3] = { 0, 0, 0 };
  // Up to a few faces per edge on any real surface; more go to the heap.
  constexpr int kLocal = 16;
  double thetaLocal[kLocal];
  int32_t labelLocal[kLocal];
  int orderLocal[kLocal];
  std::vector<double> thetaHeap;
  std::vector<int32_t> labelHeap;
  std::vector<int> orderHeap;
  double* theta = thetaLocal;
  int32_t* label = labelLocal;
  int* order = orderLocal;
  if (count > kLocal)
  {
    thetaHeap.resize(size_t(count));
    labelHeap.resize(size_t(count));
    orderHeap.resize(size_t(count));
    theta = thetaHeap.data();
    label = labelHeap.data();
    order = orderHeap.data();
  }
  for (int i = 0; i < count; ++i)
  {
    const FanFace& f = faces[i];
    double d[3] = { f.apex[0] - a[0], f.apex[1] - a[1], f.apex[2] - a[2] };
    const double t = (d[0] * e[0] + d[1] * e[1] + d[2] * e[2]) / ee;
    for (int k = 0; k < 3; ++k)
      d[k] -= t * e[k];
    const double dl = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(dl > 1e-14 * std::sqrt(ee)))
      return false;
    if (i == 0)
    {
      const double el = std::sqrt(ee);
      for (int k = 0; k < 3; ++k)
        u[k] = d[k] / dl;
      // w = (e / |e|) x u
      w[0] = (e[1] * u[2] - e[2] * u[1]) / el;
      w[1] = (e[2] * u[0] - e[0] * u[2]) / el;
      w[2] = (e[0] * u[1] - e[1] * u[0]) / el;
    }
    double th =
      std::atan2(d[0] * w[0] + d[1] * w[1] + d[2] * w[2], d[0] * u[0] + d[1] * u[1] + d[2] * u[2]);
    if (th < 0)
      th += 2 * kPi;
    theta[i] = i == 0 ? 0.0 : th;
    // The side of the face towards increasing angle is e x d; the normal points into m1.
    const double s[3] = { e[1] * d[2] - e[2] * d[1], e[2] * d[0] - e[0] * d[2],
      e[0] * d[1] - e[1] * d[0] };
    const double side = s[0] * f.normal[0] + s[1] * f.normal[1] + s[2] * f.normal[2];
    label[i] = side > 0 ? f.m1 : f.m0;
    order[i] = i;
  }
  std::sort(order, order + count,
    [&](int x, int y) { return theta[x] < theta[y] || (theta[x] == theta[y] && x < y); });
  for (int k = 0; k < count; ++k)
  {
    const int i = order[k], j = order[(k + 1) % count];
    double gap = theta[j] - theta[i];
    if (k + 1 == count)
      gap += 2 * kPi;
    sector(gap, label[i]);
  }
  return true;
}
} // namespace

double fan_wedge_ratio(
  const double a[3], const double b[3], const FanFace* faces, int count, const WedgeFloor& floor)
{
  if (count < 2)
    return std::numeric_limits<double>::infinity();
  const double mat = floor.material_deg * kPi / 180.0, bg = floor.background_deg * kPi / 180.0;
  double r = std::numeric_limits<double>::infinity();
  const bool ok = for_each_sector(a, b, faces, count,
    [&](double gap, int32_t label)
    {
      const double need = label == floor.background ? bg : mat;
      if (need > 0)
        r = std::min(r, gap / need);
    });
  return ok ? r : 0.0;
}

double fan_min_material_wedge(
  const double a[3], const double b[3], const FanFace* faces, int count, int32_t background)
{
  double m = 360.0;
  if (count < 2)
    return m;
  const bool ok = for_each_sector(a, b, faces, count,
    [&](double gap, int32_t label)
    {
      if (label != background)
        m = std::min(m, gap * 180.0 / kPi);
    });
  return ok ? m : 0.0;
}

EdgeFans::EdgeFans(const SurfaceMesh& s)
{
  if (s.verts_per_face != 3)
    throw InvalidInputError("material wedges need a triangle surface");
  struct Use
  {
    int64_t a, b, f;
  };
  const int64_t nf = s.face_count();
  std::vector<Use> uses;
  uses.reserve(size_t(3 * nf));
  for (int64_t f = 0; f < nf; ++f)
    for (int i = 0; i < 3; ++i)
    {
      int64_t a = s.faces[size_t(3 * f + i)], b = s.faces[size_t(3 * f + (i + 1) % 3)];
      if (a > b)
        std::swap(a, b);
      uses.push_back({ a, b, f });
    }
  // Point ids below 2^32 (the surfaces here have far fewer points): pack (a, b) for the sort.
  stable_radix_sort_by(uses, [](const Use& x) { return uint64_t(x.a) << 32 | uint64_t(x.b); });
  Offsets.push_back(0);
  Faces.reserve(uses.size());
  for (size_t i = 0; i < uses.size(); ++i)
  {
    if (i == 0 || uses[i].a != uses[i - 1].a || uses[i].b != uses[i - 1].b)
    {
      if (i)
        Offsets.push_back(int64_t(Faces.size()));
      Edges.push_back({ uses[i].a, uses[i].b });
    }
    Faces.push_back(uses[i].f);
  }
  if (!uses.empty())
    Offsets.push_back(int64_t(Faces.size()));
}

EdgeFans::EdgeFans(std::vector<std::array<int64_t, 2>> edges, std::vector<int64_t> offsets,
  std::vector<int64_t> faces)
  : Edges(std::move(edges))
  , Offsets(std::move(offsets))
  , Faces(std::move(faces))
{
  if (Offsets.size() != Edges.size() + 1)
    throw InvalidInputError("edge fans: one offset per edge and one more are needed");
}

int EdgeFans::fill(
  int64_t e, const SurfaceMesh& s, const double* points, std::vector<FanFace>& fan) const
{
  fan.clear();
  const int64_t ea = Edges[size_t(e)][0], eb = Edges[size_t(e)][1];
  for (const int64_t* it = faces_begin(e); it != faces_end(e); ++it)
  {
    const int64_t* t = s.faces.data() + 3 * *it;
    const double* p0 = points + 3 * t[0];
    const double* p1 = points + 3 * t[1];
    const double* p2 = points + 3 * t[2];
    FanFace f;
    const double u[3] = { p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2] };
    const double v[3] = { p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2] };
    f.normal[0] = u[1] * v[2] - u[2] * v[1];
    f.normal[1] = u[2] * v[0] - u[0] * v[2];
    f.normal[2] = u[0] * v[1] - u[1] * v[0];
    const int64_t apex = t[0] != ea && t[0] != eb ? t[0] : t[1] != ea && t[1] != eb ? t[1] : t[2];
    std::copy(points + 3 * apex, points + 3 * apex + 3, f.apex);
    f.m0 = s.materials[size_t(2 * *it)];
    f.m1 = s.materials[size_t(2 * *it + 1)];
    fan.push_back(f);
  }
  return int(fan.size());
}

double EdgeFans::ratio(
  int64_t e, const SurfaceMesh& s, const double* points, const WedgeFloor& f) const
{
  thread_local std::vector<FanFace> fan;
  const int n = fill(e, s, points, fan);
  return fan_wedge_ratio(
    points + 3 * Edges[size_t(e)][0], points + 3 * Edges[size_t(e)][1], fan.data(), n, f);
}

double EdgeFans::min_material_wedge(
  int64_t e, const SurfaceMesh& s, const double* points, int32_t background) const
{
  thread_local std::vector<FanFace> fan;
  const int n = fill(e, s, points, fan);
  return fan_min_material_wedge(
    points + 3 * Edges[size_t(e)][0], points + 3 * Edges[size_t(e)][1], fan.data(), n, background);
}

std::vector<double> EdgeFans::ratios(
  const SurfaceMesh& s, const double* points, const WedgeFloor& f) const
{
  std::vector<double> r(Edges.size());
  parallel_for(edge_count(), 16384,
    [&](int64_t b, int64_t end)
    {
      for (int64_t e = b; e < end; ++e)
        r[size_t(e)] = ratio(e, s, points, f);
    });
  return r;
}

std::vector<int64_t> EdgeFans::thin_edges(
  const SurfaceMesh& s, const double* points, const WedgeFloor& f) const
{
  const std::vector<double> r = ratios(s, points, f);
  std::vector<int64_t> thin;
  for (int64_t e = 0; e < edge_count(); ++e)
    if (r[size_t(e)] < 1.0)
      thin.push_back(e);
  return thin;
}

double EdgeFans::smallest_material_wedge(
  const SurfaceMesh& s, const double* points, int32_t background, int64_t* where) const
{
  std::vector<double> m(Edges.size());
  parallel_for(edge_count(), 16384,
    [&](int64_t b, int64_t end)
    {
      for (int64_t e = b; e < end; ++e)
        m[size_t(e)] = min_material_wedge(e, s, points, background);
    });
  double best = 360.0;
  int64_t at = -1;
  for (int64_t e = 0; e < edge_count(); ++e)
    if (m[size_t(e)] < best)
    {
      best = m[size_t(e)];
      at = e;
    }
  if (where)
    *where = at;
  return best;
}

} // namespace biomesh

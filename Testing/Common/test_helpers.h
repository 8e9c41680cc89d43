#pragma once
// Fixtures and invariant checks shared by the GoogleTest suites.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "label_volume.h"
#include "phantom.h"
#include "quality.h"
#include "stair_step_surface.h"
#include "surface_mesh.h"
#include "volume_mesh.h"

namespace biomesh
{
namespace test
{
/// Runs `f` and expects an InvalidInputError whose message contains `needle`; `what` says what
/// should have been refused.
inline void expect_invalid_input(
  const std::function<void()>& f, const std::string& needle, const std::string& what)
{
  try
  {
    f();
    ADD_FAILURE() << what << " was accepted";
  }
  catch (const InvalidInputError& e)
  {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

/// A volume of the given size filled with `fill`.
inline LabelVolume make_volume(int64_t nx, int64_t ny, int64_t nz, int32_t fill = 0,
  std::array<double, 3> spacing = { 1, 1, 1 }, std::array<double, 3> origin = { 0, 0, 0 })
{
  LabelVolume v;
  v.dims = { nx, ny, nz };
  v.spacing = spacing;
  v.origin = origin;
  v.labels.assign(size_t(nx * ny * nz), fill);
  return v;
}

inline void set(LabelVolume& v, int64_t i, int64_t j, int64_t k, int32_t l)
{
  v.labels[size_t(v.index(i, j, k))] = l;
}

/// One voxel of label 1 in a 3^3 background.
inline LabelVolume single_voxel()
{
  LabelVolume v = make_volume(3, 3, 3);
  set(v, 1, 1, 1, 1);
  return v;
}

/// A 2x2x2 block of label 1 in a 4^3 background.
inline LabelVolume block2()
{
  LabelVolume v = make_volume(4, 4, 4);
  for (int k = 1; k < 3; ++k)
    for (int j = 1; j < 3; ++j)
      for (int i = 1; i < 3; ++i)
        set(v, i, j, k, 1);
  return v;
}

/// Three materials meeting at a corner: an octant split of a 4^3 block (labels 1, 2, 3)
/// inside background, so junction curves meet at corner points.
inline LabelVolume three_at_corner()
{
  LabelVolume v = make_volume(6, 6, 6);
  for (int k = 1; k < 5; ++k)
    for (int j = 1; j < 5; ++j)
      for (int i = 1; i < 5; ++i)
        set(v, i, j, k, i < 3 ? 1 : (j < 3 ? 2 : 3));
  return v;
}

/// Two voxels of label 1 touching only along an edge (diagonal contact).
inline LabelVolume diagonal_edge_contact()
{
  LabelVolume v = make_volume(4, 4, 3);
  set(v, 1, 1, 1, 1);
  set(v, 2, 2, 1, 1);
  return v;
}

/// Nested balls: label 1 ball of radius r1 containing a label 2 ball of radius r2 (voxels).
inline LabelVolume nested_balls(int n, double r1, double r2, int32_t l1 = 1, int32_t l2 = 2)
{
  LabelVolume v = make_volume(n, n, n);
  const double c = 0.5 * (n - 1);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const double d = std::sqrt((i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c));
        if (d <= r2)
          set(v, i, j, k, l2);
        else if (d <= r1)
          set(v, i, j, k, l1);
      }
  return v;
}

/// A pseudo-random volume of `labels` labels (including 0) from a seed.
inline LabelVolume random_volume(int n, int labels, uint32_t seed)
{
  LabelVolume v = make_volume(n, n, n);
  uint32_t s = seed * 2654435761u + 1u;
  for (auto& l : v.labels)
  {
    s = s * 1664525u + 1013904223u;
    l = int32_t((s >> 16) % uint32_t(labels));
  }
  return v;
}

/// Voxel count per label.
inline std::map<int32_t, int64_t> voxel_counts(const LabelVolume& v)
{
  std::map<int32_t, int64_t> m;
  for (int32_t l : v.labels)
    m[l]++;
  return m;
}

/// Rounds a coordinate to 1e-7 so that positions computed in different orders compare equal.
inline double quantize(double x)
{
  return std::round(x * 1e7) / 1e7;
}

/// Every voxel face between different labels (outside = background), as (quad centre,
/// low, high), computed by brute force for comparison with the stair-step filter.
inline std::multiset<std::tuple<double, double, double, int32_t, int32_t>> brute_force_faces(
  const LabelVolume& v, int32_t bg = 0)
{
  std::multiset<std::tuple<double, double, double, int32_t, int32_t>> out;
  auto L = [&](int64_t i, int64_t j, int64_t k)
  {
    if (i < 0 || j < 0 || k < 0 || i >= v.dims[0] || j >= v.dims[1] || k >= v.dims[2])
      return bg;
    return v.at(i, j, k);
  };
  const auto& o = v.origin;
  const auto& s = v.spacing;
  for (int64_t k = -1; k < v.dims[2]; ++k)
    for (int64_t j = -1; j < v.dims[1]; ++j)
      for (int64_t i = -1; i < v.dims[0]; ++i)
      {
        const int32_t a = L(i, j, k);
        const int64_t nb[3][3] = { { i + 1, j, k }, { i, j + 1, k }, { i, j, k + 1 } };
        for (int d = 0; d < 3; ++d)
        {
          const int64_t* q = nb[d];
          // Only faces touching the volume.
          const bool inside = (i >= 0 && j >= 0 && k >= 0) ||
                              (q[0] >= 0 && q[1] >= 0 && q[2] >= 0 && q[0] < v.dims[0] &&
                                q[1] < v.dims[1] && q[2] < v.dims[2]);
          if (!inside)
            continue;
          const int32_t b = L(q[0], q[1], q[2]);
          if (a == b)
            continue;
          double c[3] = { o[0] + i * s[0], o[1] + j * s[1], o[2] + k * s[2] };
          c[d] += 0.5 * s[size_t(d)];
          out.emplace(
            quantize(c[0]), quantize(c[1]), quantize(c[2]), std::min(a, b), std::max(a, b));
        }
      }
  return out;
}

/// Label of the voxel containing point p (outside the volume: bg).
inline int32_t label_at(const LabelVolume& v, const double p[3], int32_t bg = 0)
{
  int64_t idx[3];
  for (int a = 0; a < 3; ++a)
  {
    idx[a] = int64_t(std::floor((p[a] - v.origin[size_t(a)]) / v.spacing[size_t(a)] + 0.5));
    if (idx[a] < 0 || idx[a] >= v.dims[size_t(a)])
      return bg;
  }
  return v.at(idx[0], idx[1], idx[2]);
}

/// Summary of how a tet mesh agrees with the label volume it came from.
struct TetMeshCheck
{
  int64_t non_positive = 0;         ///< tets with volume <= 0
  int64_t overshared_faces = 0;     ///< faces shared by more than two tets (overlap)
  int64_t bad_interface_faces = 0;  ///< material-changing faces not on a matching voxel face
  int64_t bad_boundary_faces = 0;   ///< outer faces not between the tet's label and background
  std::map<int32_t, double> volume; ///< tet volume per material
  int64_t voxels_checked = 0, voxels_agree = 0;
};

/// Checks conformity and labels of a tet mesh of a stair-step surface of `v`.
inline TetMeshCheck check_tet_mesh(const VolumeMesh& m, const LabelVolume& v, int32_t bg = 0)
{
  TetMeshCheck r;
  const int64_t nt = m.cell_count();
  std::map<std::array<int64_t, 3>, std::vector<int64_t>> faces;
  static const int fv[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
  for (int64_t t = 0; t < nt; ++t)
  {
    const int64_t* c = m.cells.data() + 4 * t;
    const double* p[4];
    for (int i = 0; i < 4; ++i)
      p[i] = m.points.data() + 3 * c[i];
    const double vol = tet_signed_volume(p[0], p[1], p[2], p[3]);
    if (!(vol > 0))
      r.non_positive++;
    r.volume[m.material[size_t(t)]] += vol;
    for (const auto& f : fv)
    {
      std::array<int64_t, 3> key = { c[f[0]], c[f[1]], c[f[2]] };
      std::sort(key.begin(), key.end());
      faces[key].push_back(t);
    }
  }
  const double eps = 0.25 * std::min({ v.spacing[0], v.spacing[1], v.spacing[2] });
  for (const auto& kv : faces)
  {
    if (kv.second.size() > 2)
    {
      r.overshared_faces++;
      continue;
    }
    const double* a = m.points.data() + 3 * kv.first[0];
    const double* b = m.points.data() + 3 * kv.first[1];
    const double* c = m.points.data() + 3 * kv.first[2];
    double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
    double w[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
    double n[3] = { u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
      u[0] * w[1] - u[1] * w[0] };
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    double cen[3], p1[3], p2[3];
    for (int i = 0; i < 3; ++i)
    {
      n[i] /= len;
      cen[i] = (a[i] + b[i] + c[i]) / 3.0;
      p1[i] = cen[i] + eps * n[i];
      p2[i] = cen[i] - eps * n[i];
    }
    const int32_t l1 = label_at(v, p1, bg), l2 = label_at(v, p2, bg);
    if (kv.second.size() == 1)
    {
      const int32_t mine = m.material[size_t(kv.second[0])];
      if (!((l1 == mine && l2 == bg) || (l2 == mine && l1 == bg)))
        r.bad_boundary_faces++;
    }
    else
    {
      const int32_t m0 = m.material[size_t(kv.second[0])], m1 = m.material[size_t(kv.second[1])];
      if (m0 != m1 && !((l1 == m0 && l2 == m1) || (l1 == m1 && l2 == m0)))
        r.bad_interface_faces++;
    }
  }
  // Label of the tet containing each voxel centre.
  std::vector<int32_t> found(v.labels.size(), std::numeric_limits<int32_t>::min());
  for (int64_t t = 0; t < nt; ++t)
  {
    const int64_t* c = m.cells.data() + 4 * t;
    double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
    const double* p[4];
    for (int i = 0; i < 4; ++i)
    {
      p[i] = m.points.data() + 3 * c[i];
      for (int a = 0; a < 3; ++a)
      {
        lo[a] = std::min(lo[a], p[i][a]);
        hi[a] = std::max(hi[a], p[i][a]);
      }
    }
    int64_t i0[3], i1[3];
    for (int a = 0; a < 3; ++a)
    {
      i0[a] = std::max<int64_t>(
        0, int64_t(std::ceil((lo[a] - v.origin[size_t(a)]) / v.spacing[size_t(a)])));
      i1[a] = std::min<int64_t>(v.dims[size_t(a)] - 1,
        int64_t(std::floor((hi[a] - v.origin[size_t(a)]) / v.spacing[size_t(a)])));
    }
    const double vol = tet_signed_volume(p[0], p[1], p[2], p[3]);
    for (int64_t k = i0[2]; k <= i1[2]; ++k)
      for (int64_t j = i0[1]; j <= i1[1]; ++j)
        for (int64_t i = i0[0]; i <= i1[0]; ++i)
        {
          const double x[3] = { v.origin[0] + i * v.spacing[0], v.origin[1] + j * v.spacing[1],
            v.origin[2] + k * v.spacing[2] };
          const double tol = -1e-12 * std::abs(vol);
          if (tet_signed_volume(x, p[1], p[2], p[3]) >= tol &&
              tet_signed_volume(p[0], x, p[2], p[3]) >= tol &&
              tet_signed_volume(p[0], p[1], x, p[3]) >= tol &&
              tet_signed_volume(p[0], p[1], p[2], x) >= tol)
            found[size_t(v.index(i, j, k))] = m.material[size_t(t)];
        }
  }
  for (size_t i = 0; i < v.labels.size(); ++i)
  {
    const int32_t want = v.labels[i];
    const int32_t got = found[i] == std::numeric_limits<int32_t>::min() ? bg : found[i];
    r.voxels_checked++;
    r.voxels_agree += got == want;
  }
  return r;
}
} // namespace test
} // namespace biomesh

#include "triangle_geometry.h"

namespace biomesh
{
namespace test
{
/// Largest distance from the vertices and face centroids of `a` to the surface `b` (a one-sided
/// Hausdorff distance sampled at those points), with a uniform grid over b's triangles.
inline double one_sided_hausdorff(const SurfaceMesh& a, const SurfaceMesh& b)
{
  using geom::V3;
  auto P = [](const SurfaceMesh& s, int64_t id)
  {
    return V3{ s.points[size_t(3 * id)], s.points[size_t(3 * id + 1)],
      s.points[size_t(3 * id + 2)] };
  };
  double lo[3] = { 1e300, 1e300, 1e300 }, hi[3] = { -1e300, -1e300, -1e300 };
  for (int64_t i = 0; i < b.point_count(); ++i)
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], b.points[size_t(3 * i + k)]);
      hi[k] = std::max(hi[k], b.points[size_t(3 * i + k)]);
    }
  const double h = 2.0;
  int64_t n[3];
  for (int k = 0; k < 3; ++k)
    n[k] = int64_t((hi[k] - lo[k]) / h) + 1;
  std::vector<std::vector<int64_t>> cells(size_t(n[0] * n[1] * n[2]));
  auto cell = [&](double x, int k)
  { return std::clamp(int64_t((x - lo[k]) / h), int64_t(0), n[k] - 1); };
  for (int64_t f = 0; f < b.face_count(); ++f)
  {
    int64_t r[6];
    for (int k = 0; k < 3; ++k)
    {
      double mn = 1e300, mx = -1e300;
      for (int i = 0; i < 3; ++i)
      {
        const double x = b.points[size_t(3 * b.faces[size_t(3 * f + i)] + k)];
        mn = std::min(mn, x);
        mx = std::max(mx, x);
      }
      r[2 * k] = cell(mn, k);
      r[2 * k + 1] = cell(mx, k);
    }
    for (int64_t z = r[4]; z <= r[5]; ++z)
      for (int64_t y = r[2]; y <= r[3]; ++y)
        for (int64_t x = r[0]; x <= r[1]; ++x)
          cells[size_t(x + n[0] * (y + n[1] * z))].push_back(f);
  }
  auto dist = [&](const V3& p)
  {
    const int64_t c[3] = { cell(p[0], 0), cell(p[1], 1), cell(p[2], 2) };
    double best = 1e300;
    for (int64_t ring = 0; ring < std::max({ n[0], n[1], n[2] }); ++ring)
    {
      for (int64_t z = c[2] - ring; z <= c[2] + ring; ++z)
        for (int64_t y = c[1] - ring; y <= c[1] + ring; ++y)
          for (int64_t x = c[0] - ring; x <= c[0] + ring; ++x)
          {
            if (x < 0 || y < 0 || z < 0 || x >= n[0] || y >= n[1] || z >= n[2])
              continue;
            if (std::max({ std::abs(x - c[0]), std::abs(y - c[1]), std::abs(z - c[2]) }) != ring)
              continue;
            for (int64_t f : cells[size_t(x + n[0] * (y + n[1] * z))])
              best = std::min(
                best, geom::point_triangle_distance(p, P(b, b.faces[size_t(3 * f)]),
                        P(b, b.faces[size_t(3 * f + 1)]), P(b, b.faces[size_t(3 * f + 2)])));
          }
      if (best <= ring * h)
        break;
    }
    return best;
  };
  double worst = 0;
  for (int64_t i = 0; i < a.point_count(); ++i)
    worst = std::max(worst, dist(P(a, i)));
  for (int64_t f = 0; f < a.face_count(); ++f)
  {
    const V3 p0 = P(a, a.faces[size_t(3 * f)]), p1 = P(a, a.faces[size_t(3 * f + 1)]),
             p2 = P(a, a.faces[size_t(3 * f + 2)]);
    worst = std::max(worst, dist(geom::mul(geom::add(geom::add(p0, p1), p2), 1.0 / 3.0)));
  }
  return worst;
}

/// Point v of a surface.
/// Summed tet volume per material of a tet mesh.
inline std::map<int32_t, double> material_volumes(const VolumeMesh& m)
{
  std::map<int32_t, double> v;
  for (int64_t c = 0; c < m.cell_count(); ++c)
  {
    const int64_t* t = m.cells.data() + 4 * c;
    v[m.material[size_t(c)]] += tet_signed_volume(m.points.data() + 3 * t[0],
      m.points.data() + 3 * t[1], m.points.data() + 3 * t[2], m.points.data() + 3 * t[3]);
  }
  return v;
}

inline geom::V3 surface_point(const SurfaceMesh& s, int64_t v)
{
  return { s.points[size_t(3 * v)], s.points[size_t(3 * v + 1)], s.points[size_t(3 * v + 2)] };
}

/// Smallest angle of each triangle of a surface, degrees.
inline std::vector<double> face_min_angles(const SurfaceMesh& s)
{
  std::vector<double> a(static_cast<size_t>(s.face_count()));
  for (int64_t f = 0; f < s.face_count(); ++f)
    a[size_t(f)] = geom::min_angle_deg(surface_point(s, s.faces[size_t(3 * f)]),
      surface_point(s, s.faces[size_t(3 * f + 1)]), surface_point(s, s.faces[size_t(3 * f + 2)]));
  return a;
}

/// Smallest triangle angle of a surface, degrees.
inline double smallest_angle(const SurfaceMesh& s)
{
  double mn = 180;
  for (double a : face_min_angles(s))
    mn = std::min(mn, a);
  return mn;
}
// The (lo, hi) material pairs a surface's faces carry.
inline std::set<std::pair<int32_t, int32_t>> pairs_of(const SurfaceMesh& s)
{
  std::set<std::pair<int32_t, int32_t>> p;
  for (int64_t f = 0; f < s.face_count(); ++f)
    p.insert({ s.materials[size_t(2 * f)], s.materials[size_t(2 * f + 1)] });
  return p;
}

// The Balls phantom at 80^3 with its stair-step surface and the analytic distance of a
// vertex to the surface of the material pair it lies on.
struct BallsFixture
{
  PhantomParams params;
  BallsGeometry g;
  LabelVolume volume;
  SurfaceMesh surface;
  BallsFixture()
  {
    params.type = PhantomType::Balls;
    params.dims = { 80, 80, 80 };
    g = balls_geometry(params);
    volume = make_phantom(params);
    surface = stair_step_surface(volume, {});
  }
  // Distance of point p to the analytic surface of a material pair.
  double distance(const double* p, int32_t lo, int32_t hi) const
  {
    auto dist = [&](double ox)
    {
      const double d[3] = { p[0] - g.centre[0] - ox, p[1] - g.centre[1], p[2] - g.centre[2] };
      return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    };
    if (lo == 0 && hi == 1)
      return std::abs(dist(0) - g.outer_radius);
    if (lo == 1 && hi == 2)
      return std::abs(dist(-g.offset) - g.inner_radius);
    if (lo == 1 && hi == 3)
      return std::abs(dist(g.offset) - g.inner_radius);
    if (lo == 2 && hi == 3)
      return std::abs(p[0] - g.centre[0]);
    return 1e9; // a pair the phantom does not have: fails any tolerance
  }
  // RMS and max over vertices of the distance to every analytic surface the vertex lies on.
  std::pair<double, double> error(const SurfaceMesh& s) const
  {
    std::vector<double> err(size_t(s.point_count()), 0.0);
    for (int64_t f = 0; f < s.face_count(); ++f)
      for (int i = 0; i < 3; ++i)
      {
        const int64_t v = s.faces[size_t(3 * f + i)];
        err[size_t(v)] =
          std::max(err[size_t(v)], distance(s.points.data() + 3 * v, s.materials[size_t(2 * f)],
                                     s.materials[size_t(2 * f + 1)]));
      }
    double sum = 0, mx = 0;
    for (double e : err)
    {
      sum += e * e;
      mx = std::max(mx, e);
    }
    return { std::sqrt(sum / double(err.size())), mx };
  }
};

inline const BallsFixture& balls()
{
  static const BallsFixture f;
  return f;
}
// Smallest scaled Jacobian and dihedral angle of the tets with a node marked in `seamNode`
// (the seam fields) and of the others (the rest; all tets when `seamNode` is empty).
struct SplitQuality
{
  double sj_seam = 1, dih_seam = 180, sj_rest = 1, dih_rest = 180;
  int64_t seam_tets = 0;
};
inline SplitQuality split_quality(const VolumeMesh& m, const std::vector<char>& seamNode)
{
  SplitQuality q;
  for (int64_t t = 0; t < m.cell_count(); ++t)
  {
    const int64_t* c = m.cells.data() + 4 * t;
    double p[4][3];
    bool seam = false;
    for (int i = 0; i < 4; ++i)
    {
      for (int a = 0; a < 3; ++a)
        p[i][a] = m.points[size_t(3 * c[i] + a)];
      seam |= size_t(c[i]) < seamNode.size() && seamNode[size_t(c[i])];
    }
    const double sj = tet_scaled_jacobian(p);
    double dih = 0, hi = 0;
    tet_dihedral_range(p, dih, hi);
    if (seam)
    {
      ++q.seam_tets;
      q.sj_seam = std::min(q.sj_seam, sj);
      q.dih_seam = std::min(q.dih_seam, dih);
    }
    else
    {
      q.sj_rest = std::min(q.sj_rest, sj);
      q.dih_rest = std::min(q.dih_rest, dih);
    }
  }
  return q;
}

} // namespace test
} // namespace biomesh

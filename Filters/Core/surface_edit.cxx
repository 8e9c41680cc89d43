#include "surface_edit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <string>
#include <unordered_map>

#include "errors.h"
#include "memory_budget.h"
#include "triangle_geometry.h"

namespace biomesh
{
namespace
{
using geom::V3;

// Checks the array sizes and point ids of a surface; `what` names the caller in messages.
void validate(const SurfaceMesh& s, const char* what)
{
  const std::string w(what);
  if (s.points.size() % 3 != 0)
    throw InvalidInputError(w + ": the point array does not hold x,y,z triples");
  if (s.faces.empty() && s.materials.empty())
    return;
  if (s.verts_per_face != 3 && s.verts_per_face != 4)
    throw InvalidInputError(w + ": faces must be triangles or quads");
  if (s.faces.size() % size_t(s.verts_per_face) != 0)
    throw InvalidInputError(w + ": the face array is not a whole number of faces");
  const int64_t nf = s.face_count();
  if (s.materials.size() != size_t(2 * nf))
    throw InvalidInputError(w + ": the surface needs two material labels per face");
  const int64_t np = s.point_count();
  for (size_t i = 0; i < s.faces.size(); ++i)
    if (s.faces[i] < 0 || s.faces[i] >= np)
      throw InvalidInputError(w + ": face " + std::to_string(int64_t(i) / s.verts_per_face) +
                              " uses point id " + std::to_string(s.faces[i]) + ", out of range");
}

bool has_repeated_vertex(const int64_t* v, int n)
{
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (v[i] == v[j])
        return true;
  return false;
}

// Twice the area vector of a polygon (Newell), i.e. the cross product for a triangle.
V3 polygon_normal(const SurfaceMesh& s, const int64_t* v, int n)
{
  V3 sum{ 0, 0, 0 };
  const V3 p0 = point(s, v[0]);
  for (int i = 1; i + 1 < n; ++i)
    sum =
      geom::add(sum, geom::cross(geom::sub(point(s, v[i]), p0), geom::sub(point(s, v[i + 1]), p0)));
  return sum;
}

// Six times the signed volume of the cone from the origin over a polygon (fan from v[0]).
double polygon_volume6(const SurfaceMesh& s, const int64_t* v, int n)
{
  double sum = 0;
  const V3 p0 = point(s, v[0]);
  for (int i = 1; i + 1 < n; ++i)
    sum += geom::dot(p0, geom::cross(point(s, v[i]), point(s, v[i + 1])));
  return sum;
}

// Reverses a face in place, keeping its first vertex: (a,b,c) -> (a,c,b), (a,b,c,d) -> (a,d,c,b).
void reverse_face(int64_t* v, int n)
{
  std::reverse(v + 1, v + n);
}

// Keeps the faces whose flag is set.
SurfaceMesh keep_faces(const SurfaceMesh& s, const std::vector<char>& keep)
{
  SurfaceMesh out;
  out.points = s.points;
  out.verts_per_face = s.verts_per_face;
  const int n = s.verts_per_face;
  for (int64_t f = 0; f < s.face_count(); ++f)
  {
    if (!keep[size_t(f)])
      continue;
    out.faces.insert(out.faces.end(), s.faces.begin() + f * n, s.faces.begin() + (f + 1) * n);
    out.materials.push_back(s.materials[size_t(2 * f)]);
    out.materials.push_back(s.materials[size_t(2 * f + 1)]);
  }
  return out;
}

struct CellHash
{
  size_t operator()(const std::array<int64_t, 3>& c) const
  {
    uint64_t h = uint64_t(c[0]) * 0x9E3779B97F4A7C15ull;
    h ^= uint64_t(c[1]) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= uint64_t(c[2]) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return size_t(h);
  }
};
} // namespace

SurfaceMesh delete_faces(const SurfaceMesh& s, const std::vector<int64_t>& ids, EditReport* report)
{
  check_memory("editing " + std::to_string(s.face_count()) + " faces",
    200.0 * double(s.face_count()) + 100.0 * double(s.point_count()));
  validate(s, "delete_faces");
  const int64_t nf = s.face_count();
  std::vector<char> keep(size_t(nf), 1);
  int64_t removed = 0;
  for (int64_t id : ids)
  {
    if (id < 0 || id >= nf)
      throw InvalidInputError("delete_faces: face id " + std::to_string(id) +
                              " is out of range (the surface has " + std::to_string(nf) +
                              " faces)");
    removed += keep[size_t(id)];
    keep[size_t(id)] = 0;
  }
  if (report)
    report->faces_removed += removed;
  return keep_faces(s, keep);
}

SurfaceMesh remove_unused_points(
  const SurfaceMesh& s, EditReport* report, std::vector<int64_t>* old_to_new)
{
  check_memory("editing " + std::to_string(s.face_count()) + " faces",
    200.0 * double(s.face_count()) + 100.0 * double(s.point_count()));
  validate(s, "remove_unused_points");
  const int64_t np = s.point_count();
  std::vector<int64_t> map(size_t(np), -1);
  for (int64_t id : s.faces)
    map[size_t(id)] = 0;
  SurfaceMesh out;
  out.verts_per_face = s.verts_per_face;
  out.materials = s.materials;
  int64_t next = 0;
  for (int64_t i = 0; i < np; ++i)
  {
    if (map[size_t(i)] < 0)
      continue;
    map[size_t(i)] = next++;
    out.points.insert(out.points.end(), s.points.begin() + 3 * i, s.points.begin() + 3 * i + 3);
  }
  out.faces.resize(s.faces.size());
  for (size_t k = 0; k < s.faces.size(); ++k)
    out.faces[k] = map[size_t(s.faces[k])];
  if (report)
    report->points_removed += np - next;
  if (old_to_new)
    *old_to_new = std::move(map);
  return out;
}

SurfaceMesh add_triangles(const SurfaceMesh& s, const std::vector<int64_t>& triples,
  const std::vector<int32_t>& material_pairs, EditReport* report)
{
  check_memory("editing " + std::to_string(s.face_count()) + " faces",
    200.0 * double(s.face_count()) + 100.0 * double(s.point_count()));
  validate(s, "add_triangles");
  if (s.face_count() > 0 && s.verts_per_face != 3)
    throw InvalidInputError("add_triangles: the surface has quads; triangulate() it first");
  if (triples.size() % 3 != 0)
    throw InvalidInputError("add_triangles: the id array does not hold triples");
  const size_t nt = triples.size() / 3;
  if (material_pairs.size() != 2 * nt)
    throw InvalidInputError("add_triangles: " + std::to_string(nt) + " triangles need " +
                            std::to_string(2 * nt) + " labels, got " +
                            std::to_string(material_pairs.size()));
  const int64_t np = s.point_count();
  for (size_t t = 0; t < nt; ++t)
  {
    const int64_t* v = triples.data() + 3 * t;
    for (int i = 0; i < 3; ++i)
      if (v[i] < 0 || v[i] >= np)
        throw InvalidInputError("add_triangles: triangle " + std::to_string(t) + " uses point id " +
                                std::to_string(v[i]) + ", out of range");
    if (has_repeated_vertex(v, 3))
      throw InvalidInputError(
        "add_triangles: triangle " + std::to_string(t) + " repeats a point id");
    if (material_pairs[2 * t] == material_pairs[2 * t + 1])
      throw InvalidInputError(
        "add_triangles: triangle " + std::to_string(t) + " has the same label on both sides");
  }
  SurfaceMesh out = s;
  out.verts_per_face = 3;
  int64_t flipped = 0;
  for (size_t t = 0; t < nt; ++t)
  {
    int64_t v[3] = { triples[3 * t], triples[3 * t + 1], triples[3 * t + 2] };
    int32_t a = material_pairs[2 * t], b = material_pairs[2 * t + 1];
    if (a > b)
    {
      std::swap(a, b);
      reverse_face(v, 3);
      ++flipped;
    }
    out.faces.insert(out.faces.end(), v, v + 3);
    out.materials.push_back(a);
    out.materials.push_back(b);
  }
  if (report)
  {
    report->faces_added += int64_t(nt);
    report->faces_flipped += flipped;
  }
  return out;
}

SurfaceMesh merge_duplicate_points(
  const SurfaceMesh& s, double tolerance, EditReport* report, std::vector<int64_t>* old_to_new)
{
  check_range("Edit surface", kMergeTolerance, tolerance);
  check_memory("editing " + std::to_string(s.face_count()) + " faces",
    200.0 * double(s.face_count()) + 100.0 * double(s.point_count()));
  validate(s, "merge_duplicate_points");
  if (!(tolerance >= 0) || !std::isfinite(tolerance))
    throw InvalidInputError("merge_duplicate_points: the tolerance must be finite and >= 0");
  const int64_t np = s.point_count();
  double maxabs = 0;
  for (double x : s.points)
    if (std::isfinite(x))
      maxabs = std::max(maxabs, std::abs(x));
  // A cell of at least the tolerance finds every partner in the 27 cells around a point; the
  // lower bound keeps cell indices well inside int64 for tiny tolerances.
  double cell = std::max(tolerance, maxabs * std::ldexp(1.0, -40));
  if (!(cell > 0))
    cell = 1.0;
  const double tol2 = tolerance * tolerance;
  std::unordered_map<std::array<int64_t, 3>, int64_t, CellHash> head;
  head.reserve(size_t(np));
  std::vector<int64_t> next_in_cell(size_t(np), -1), rep(size_t(np), -1);
  int64_t merged = 0;
  for (int64_t i = 0; i < np; ++i)
  {
    const V3 p = point(s, i);
    if (!(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])))
    {
      rep[size_t(i)] = i;
      continue;
    }
    const std::array<int64_t, 3> c = { int64_t(std::floor(p[0] / cell)),
      int64_t(std::floor(p[1] / cell)), int64_t(std::floor(p[2] / cell)) };
    int64_t best = -1;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
        {
          auto it = head.find({ c[0] + dx, c[1] + dy, c[2] + dz });
          if (it == head.end())
            continue;
          for (int64_t r = it->second; r >= 0; r = next_in_cell[size_t(r)])
          {
            if (best >= 0 && r >= best)
              continue;
            const V3 d = geom::sub(point(s, r), p);
            if (geom::dot(d, d) <= tol2)
              best = r;
          }
        }
    if (best >= 0)
    {
      rep[size_t(i)] = best;
      ++merged;
      continue;
    }
    rep[size_t(i)] = i;
    auto ins = head.emplace(c, i);
    if (!ins.second)
    {
      next_in_cell[size_t(i)] = ins.first->second;
      ins.first->second = i;
    }
  }
  // Compact: kept points in order; merged points take their representative's new id.
  std::vector<int64_t> map(size_t(np), -1);
  SurfaceMesh out;
  out.verts_per_face = s.verts_per_face;
  int64_t next = 0;
  for (int64_t i = 0; i < np; ++i)
    if (rep[size_t(i)] == i)
    {
      map[size_t(i)] = next++;
      out.points.insert(out.points.end(), s.points.begin() + 3 * i, s.points.begin() + 3 * i + 3);
    }
  for (int64_t i = 0; i < np; ++i)
    map[size_t(i)] = map[size_t(rep[size_t(i)])];
  const int n = s.verts_per_face;
  int64_t degenerate = 0;
  for (int64_t f = 0; f < s.face_count(); ++f)
  {
    int64_t v[4];
    for (int k = 0; k < n; ++k)
      v[k] = map[size_t(s.faces[size_t(f * n + k)])];
    if (has_repeated_vertex(v, n))
    {
      ++degenerate;
      continue;
    }
    out.faces.insert(out.faces.end(), v, v + n);
    out.materials.push_back(s.materials[size_t(2 * f)]);
    out.materials.push_back(s.materials[size_t(2 * f + 1)]);
  }
  if (report)
  {
    report->points_merged += merged;
    report->points_removed += merged;
    report->degenerate_faces_removed += degenerate;
    report->faces_removed += degenerate;
  }
  if (old_to_new)
    *old_to_new = std::move(map);
  return out;
}

SurfaceMesh remove_degenerate_faces(const SurfaceMesh& s, double area_ratio, EditReport* report)
{
  check_memory("editing " + std::to_string(s.face_count()) + " faces",
    200.0 * double(s.face_count()) + 100.0 * double(s.point_count()));
  validate(s, "remove_degenerate_faces");
  if (!(area_ratio >= 0) || !std::isfinite(area_ratio))
    throw InvalidInputError("remove_degenerate_faces: the area ratio must be finite and >= 0");
  const int n = s.verts_per_face;
  const int64_t nf = s.face_count();
  std::vector<char> keep(size_t(nf), 1);
  int64_t degenerate = 0, duplicate = 0;
  // (sorted vertex ids, lo, hi), face id.
  std::vector<std::pair<std::array<int64_t, 6>, int64_t>> keys;
  keys.reserve(size_t(nf));
  for (int64_t f = 0; f < nf; ++f)
  {
    const int64_t* v = s.faces.data() + f * n;
    bool bad = has_repeated_vertex(v, n);
    if (!bad)
    {
      double longest = 0;
      for (int i = 0; i < n; ++i)
        longest =
          std::max(longest, geom::norm(geom::sub(point(s, v[(i + 1) % n]), point(s, v[i]))));
      bad = !(geom::norm(polygon_normal(s, v, n)) > area_ratio * longest * longest);
    }
    if (bad)
    {
      keep[size_t(f)] = 0;
      ++degenerate;
      continue;
    }
    std::array<int64_t, 6> key{ -1, -1, -1, -1, s.materials[size_t(2 * f)],
      s.materials[size_t(2 * f + 1)] };
    std::copy(v, v + n, key.begin());
    for (int i = 1; i < n; ++i) // insertion sort of at most four ids
      for (int j = i; j > 0 && key[size_t(j - 1)] > key[size_t(j)]; --j)
        std::swap(key[size_t(j - 1)], key[size_t(j)]);
    keys.push_back({ key, f });
  }
  std::sort(keys.begin(), keys.end());
  for (size_t i = 1; i < keys.size(); ++i)
    if (keys[i].first == keys[i - 1].first)
    {
      keep[size_t(keys[i].second)] = 0; // sorted by face id within equal keys: first kept
      ++duplicate;
    }
  if (report)
  {
    report->degenerate_faces_removed += degenerate;
    report->duplicate_faces_removed += duplicate;
    report->faces_removed += degenerate + duplicate;
  }
  return keep_faces(s, keep);
}

namespace
{
// One connected component of a material's boundary, with each face's orientation relative to
// the component's first face (rel = 1: reversed relative to it).
struct Component
{
  std::vector<int64_t> faces;
  std::vector<uint8_t> rel;
  uint8_t flip = 0; ///< reverse the whole component (relative orientation) to point away from m
  bool inconsistent = false;
  double volume6 = 0; ///< six times the enclosed signed volume once `flip` is applied
};

// A material's faces binned on a 2D grid across one axis (by their bounding boxes), to find
// the faces an axis-parallel ray may cross.
struct RayGrid
{
  int axis = -1, u = 0, v = 0;
  double lo[2] = { 0, 0 }, cell[2] = { 1, 1 };
  int64_t nc[2] = { 1, 1 };
  std::vector<int64_t> offsets, items;

  int64_t index(int k, double x) const
  {
    const double c = std::floor((x - lo[k]) / cell[k]);
    return c < 0 ? 0 : c >= double(nc[k]) ? nc[k] - 1 : int64_t(c);
  }
  void build(
    const std::vector<int64_t>& faces, const std::vector<std::array<double, 6>>& boxes, int a)
  {
    axis = a;
    u = (a + 1) % 3;
    v = (a + 2) % 3;
    double hi[2] = { -1e300, -1e300 };
    lo[0] = lo[1] = 1e300;
    for (int64_t f : faces)
      for (int k = 0; k < 2; ++k)
      {
        const int ax = k == 0 ? u : v;
        lo[k] = std::min(lo[k], boxes[size_t(f)][size_t(2 * ax)]);
        hi[k] = std::max(hi[k], boxes[size_t(f)][size_t(2 * ax + 1)]);
      }
    const int64_t side =
      std::max<int64_t>(1, std::min<int64_t>(1024, int64_t(std::sqrt(double(faces.size()) / 2.0))));
    for (int k = 0; k < 2; ++k)
    {
      nc[k] = side;
      cell[k] = std::max((hi[k] - lo[k]) / double(side), 1e-300);
    }
    offsets.assign(size_t(nc[0] * nc[1] + 1), 0);
    auto range = [&](int64_t f, int64_t r[4])
    {
      const auto& b = boxes[size_t(f)];
      r[0] = index(0, b[size_t(2 * u)]);
      r[1] = index(0, b[size_t(2 * u + 1)]);
      r[2] = index(1, b[size_t(2 * v)]);
      r[3] = index(1, b[size_t(2 * v + 1)]);
    };
    int64_t r[4];
    for (int64_t f : faces)
    {
      range(f, r);
      for (int64_t j = r[2]; j <= r[3]; ++j)
        for (int64_t i = r[0]; i <= r[1]; ++i)
          offsets[size_t(j * nc[0] + i + 1)]++;
    }
    for (size_t c = 1; c < offsets.size(); ++c)
      offsets[c] += offsets[c - 1];
    items.resize(size_t(offsets.back()));
    std::vector<int64_t> fill(offsets.begin(), offsets.end() - 1);
    for (int64_t f : faces)
    {
      range(f, r);
      for (int64_t j = r[2]; j <= r[3]; ++j)
        for (int64_t i = r[0]; i <= r[1]; ++i)
          items[size_t(fill[size_t(j * nc[0] + i)]++)] = f;
    }
  }
};

// Parity of the crossings of the ray from p along +-axis (sign) with the grid's faces
// (skipping `skip`); -1 when the ray passes too close to an edge or a vertex, or runs in the
// plane of a face, to tell.
int crossing_parity(const SurfaceMesh& s, const RayGrid& g, int64_t skip,
  const std::vector<std::array<double, 6>>& boxes, const V3& p, int sign, double far)
{
  const int n = s.verts_per_face;
  const int a = g.axis;
  V3 q = p;
  q[size_t(a)] = far;
  const double pu = p[size_t(g.u)], pv = p[size_t(g.v)];
  const int64_t c = g.index(1, pv) * g.nc[0] + g.index(0, pu);
  int parity = 0;
  for (int64_t k = g.offsets[size_t(c)]; k < g.offsets[size_t(c + 1)]; ++k)
  {
    const int64_t f = g.items[size_t(k)];
    if (f == skip)
      continue;
    const auto& b = boxes[size_t(f)];
    if (b[size_t(2 * g.u)] > pu || b[size_t(2 * g.u + 1)] < pu || b[size_t(2 * g.v)] > pv ||
        b[size_t(2 * g.v + 1)] < pv)
      continue;
    if (sign > 0 ? b[size_t(2 * a + 1)] < p[size_t(a)] : b[size_t(2 * a)] > p[size_t(a)])
      continue;
    const int64_t* v = s.faces.data() + f * n;
    const V3 A = point(s, v[0]);
    for (int t = 1; t + 1 < n; ++t)
    {
      const V3 B = point(s, v[t]), C = point(s, v[t + 1]);
      const int sp = geom::orient3d(A, B, C, p), sq = geom::orient3d(A, B, C, q);
      if (sp != 0 && sp == sq)
        continue;
      const int s1 = geom::orient3d(p, q, A, B), s2 = geom::orient3d(p, q, B, C),
                s3 = geom::orient3d(p, q, C, A);
      const bool pos = s1 >= 0 && s2 >= 0 && s3 >= 0, neg = s1 <= 0 && s2 <= 0 && s3 <= 0;
      if (!pos && !neg)
        continue; // the line misses the triangle
      if (sp == 0 || sq == 0 || s1 == 0 || s2 == 0 || s3 == 0)
        return -1; // through an edge or vertex, or in the plane of this triangle
      parity ^= 1;
    }
  }
  return parity;
}
} // namespace

SurfaceMesh orient_consistently(const SurfaceMesh& s, EditReport* report)
{
  check_memory("editing " + std::to_string(s.face_count()) + " faces",
    200.0 * double(s.face_count()) + 100.0 * double(s.point_count()));
  validate(s, "orient_consistently");
  SurfaceMesh out = s;
  const int n = s.verts_per_face;
  const int64_t nf = s.face_count();
  EditReport r;
  if (nf == 0)
  {
    if (report)
      report->unbounded_material = -1;
    return out;
  }
  // Pairs stored as (hi, lo): swap them and reverse the face (same meaning).
  for (int64_t f = 0; f < nf; ++f)
    if (out.materials[size_t(2 * f)] > out.materials[size_t(2 * f + 1)])
    {
      std::swap(out.materials[size_t(2 * f)], out.materials[size_t(2 * f + 1)]);
      reverse_face(out.faces.data() + f * n, n);
    }
  std::vector<char> skip(size_t(nf), 0);
  std::vector<std::pair<int32_t, int64_t>> byMaterial; // (label, face)
  byMaterial.reserve(size_t(2 * nf));
  std::vector<std::array<double, 6>> boxes(static_cast<size_t>(nf));
  V3 lo{ 1e300, 1e300, 1e300 }, hi{ -1e300, -1e300, -1e300 };
  for (int64_t f = 0; f < nf; ++f)
  {
    const int64_t* v = out.faces.data() + f * n;
    const int32_t a = out.materials[size_t(2 * f)], b = out.materials[size_t(2 * f + 1)];
    if (a == b || has_repeated_vertex(v, n))
    {
      skip[size_t(f)] = 1;
      ++r.skipped_faces;
      continue;
    }
    byMaterial.push_back({ a, f });
    byMaterial.push_back({ b, f });
    auto& bx = boxes[size_t(f)];
    bx = { 1e300, -1e300, 1e300, -1e300, 1e300, -1e300 };
    for (int i = 0; i < n; ++i)
    {
      const V3 p = point(out, v[i]);
      for (int k = 0; k < 3; ++k)
      {
        bx[size_t(2 * k)] = std::min(bx[size_t(2 * k)], p[size_t(k)]);
        bx[size_t(2 * k + 1)] = std::max(bx[size_t(2 * k + 1)], p[size_t(k)]);
        lo[size_t(k)] = std::min(lo[size_t(k)], p[size_t(k)]);
        hi[size_t(k)] = std::max(hi[size_t(k)], p[size_t(k)]);
      }
    }
  }
  std::sort(byMaterial.begin(), byMaterial.end());
  std::vector<double> vol6(size_t(nf), 0.0);
  std::vector<V3> normal(size_t(nf), V3{ 0, 0, 0 });
  for (int64_t f = 0; f < nf; ++f)
    if (!skip[size_t(f)])
    {
      vol6[size_t(f)] = polygon_volume6(out, out.faces.data() + f * n, n);
      normal[size_t(f)] = polygon_normal(out, out.faces.data() + f * n, n);
    }

  // Phase 1: components of every material, propagated and oriented by ray parity as if the
  // material were bounded.
  struct MaterialComponents
  {
    int32_t label;
    std::vector<int64_t> faces; // all of the material's faces
    std::vector<Component> comps;
    double volume6 = 0; // enclosed volume (x6) with every component oriented as bounded
  };
  std::vector<MaterialComponents> mats;
  std::vector<int64_t> local(size_t(nf), -1);
  // Ray origins: generic barycentric points of a face's first triangle.
  static const double bary[6][2] = { { 0.2113, 0.3247 }, { 0.4171, 0.1893 }, { 0.1307, 0.6011 },
    { 0.3541, 0.3033 }, { 0.2719, 0.1181 }, { 0.1583, 0.2437 } };
  size_t i0 = 0;
  while (i0 < byMaterial.size())
  {
    size_t i1 = i0;
    while (i1 < byMaterial.size() && byMaterial[i1].first == byMaterial[i0].first)
      ++i1;
    MaterialComponents M;
    RayGrid grids[3]; // built on first use, per axis
    M.label = byMaterial[i0].first;
    for (size_t i = i0; i < i1; ++i)
      M.faces.push_back(byMaterial[i].second);
    const int64_t m = int64_t(M.faces.size());
    for (int64_t k = 0; k < m; ++k)
      local[size_t(M.faces[size_t(k)])] = k;
    // Sign of the material's outward orientation relative to the stored face.
    auto side = [&](int64_t f) { return out.materials[size_t(2 * f)] == M.label ? 1 : -1; };
    struct Rec
    {
      int64_t a, b, face;
      int dir; // direction of the material's outward boundary along a->b (a < b)
    };
    std::vector<Rec> recs;
    recs.reserve(size_t(m * n));
    for (int64_t f : M.faces)
    {
      const int64_t* v = out.faces.data() + f * n;
      for (int i = 0; i < n; ++i)
      {
        const int64_t p = v[i], q = v[(i + 1) % n];
        recs.push_back({ std::min(p, q), std::max(p, q), f, (p < q ? 1 : -1) * side(f) });
      }
    }
    std::sort(recs.begin(), recs.end(),
      [](const Rec& x, const Rec& y) {
        return x.a != y.a ? x.a < y.a : x.b != y.b ? x.b < y.b : x.face < y.face;
      });
    // Adjacency: (neighbour local index, relation: 1 when the two must differ in flip).
    std::vector<int64_t> deg(size_t(m + 1), 0);
    std::vector<std::array<int64_t, 3>> links; // (local f, local g, relation)
    size_t e0 = 0;
    while (e0 < recs.size())
    {
      size_t e1 = e0;
      while (e1 < recs.size() && recs[e1].a == recs[e0].a && recs[e1].b == recs[e0].b)
        ++e1;
      if (e1 - e0 == 2 && recs[e0].face != recs[e0 + 1].face)
      {
        const int64_t f = local[size_t(recs[e0].face)], g = local[size_t(recs[e0 + 1].face)];
        const int64_t rel = recs[e0].dir == recs[e0 + 1].dir ? 1 : 0;
        links.push_back({ f, g, rel });
        deg[size_t(f + 1)]++;
        deg[size_t(g + 1)]++;
      }
      else if (e1 - e0 > 2)
        ++r.nonmanifold_edges;
      e0 = e1;
    }
    for (int64_t k = 0; k < m; ++k)
      deg[size_t(k + 1)] += deg[size_t(k)];
    std::vector<std::pair<int64_t, uint8_t>> adj(static_cast<size_t>(deg[size_t(m)]));
    {
      std::vector<int64_t> fill(deg.begin(), deg.end() - 1);
      for (const auto& l : links)
      {
        adj[size_t(fill[size_t(l[0])]++)] = { l[1], uint8_t(l[2]) };
        adj[size_t(fill[size_t(l[1])]++)] = { l[0], uint8_t(l[2]) };
      }
    }
    std::vector<int8_t> rel(size_t(m), -1);
    std::deque<int64_t> queue;
    for (int64_t seed = 0; seed < m; ++seed)
    {
      if (rel[size_t(seed)] >= 0)
        continue;
      Component C;
      rel[size_t(seed)] = 0;
      queue.push_back(seed);
      while (!queue.empty())
      {
        const int64_t f = queue.front();
        queue.pop_front();
        C.faces.push_back(M.faces[size_t(f)]);
        C.rel.push_back(uint8_t(rel[size_t(f)]));
        for (int64_t k = deg[size_t(f)]; k < deg[size_t(f + 1)]; ++k)
        {
          const int64_t g = adj[size_t(k)].first;
          const int8_t want = int8_t(rel[size_t(f)] ^ adj[size_t(k)].second);
          if (rel[size_t(g)] < 0)
          {
            rel[size_t(g)] = want;
            queue.push_back(g);
          }
          else if (rel[size_t(g)] != want)
            C.inconsistent = true;
        }
      }
      // Inside/outside: an axis-parallel ray from a generic point inside one of the largest
      // faces, along the axis its normal is closest to, on the side it points to.
      std::vector<size_t> order(C.faces.size());
      for (size_t k = 0; k < order.size(); ++k)
        order[k] = k;
      const size_t tries = std::min<size_t>(order.size(), 4);
      std::partial_sort(order.begin(), order.begin() + int64_t(tries), order.end(),
        [&](size_t x, size_t y)
        {
          const double ax = geom::norm(normal[size_t(C.faces[x])]),
                       ay = geom::norm(normal[size_t(C.faces[y])]);
          return ax != ay ? ax > ay : C.faces[x] < C.faces[y];
        });
      int parity = -1;
      for (size_t o = 0; o < tries && parity < 0; ++o)
      {
        const int64_t f = C.faces[order[o]];
        const V3 nrm = geom::mul(normal[size_t(f)], double(side(f) * (C.rel[order[o]] ? -1 : 1)));
        if (!(geom::norm(nrm) > 0))
          break;
        int axis = 0;
        for (int k = 1; k < 3; ++k)
          if (std::abs(nrm[size_t(k)]) > std::abs(nrm[size_t(axis)]))
            axis = k;
        if (grids[size_t(axis)].axis < 0)
          grids[size_t(axis)].build(M.faces, boxes, axis);
        const int sign = nrm[size_t(axis)] > 0 ? 1 : -1;
        const double far = sign > 0 ? hi[size_t(axis)] + 1.0 : lo[size_t(axis)] - 1.0;
        const int64_t* v = out.faces.data() + f * n;
        const V3 A = point(out, v[0]), B = point(out, v[1]), Cc = point(out, v[2]);
        for (int t = 0; t < 6 && parity < 0; ++t)
        {
          const V3 p = geom::add(A, geom::add(geom::mul(geom::sub(B, A), bary[t][0]),
                                      geom::mul(geom::sub(Cc, A), bary[t][1])));
          parity = crossing_parity(out, grids[size_t(axis)], f, boxes, p, sign, far);
        }
      }
      C.flip = parity == 1 ? 1 : 0; // odd: the propagated normal points into the material
      for (size_t k = 0; k < C.faces.size(); ++k)
      {
        const int64_t f = C.faces[k];
        C.volume6 += vol6[size_t(f)] * side(f) * ((C.rel[k] ^ C.flip) ? -1 : 1);
      }
      M.volume6 += C.volume6;
      M.comps.push_back(std::move(C));
    }
    for (int64_t f : M.faces)
      local[size_t(f)] = -1;
    mats.push_back(std::move(M));
    i0 = i1;
  }

  // Phase 2: the unbounded material encloses the most (the union of the others).
  int32_t unbounded = -1;
  {
    double best = 0;
    for (const auto& M : mats)
      best = std::max(best, M.volume6);
    std::vector<size_t> candidates;
    for (size_t k = 0; k < mats.size(); ++k)
      if (best > 0 && mats[k].volume6 >= best * (1 - 1e-9))
        candidates.push_back(k);
    int64_t bestVotes = std::numeric_limits<int64_t>::min();
    for (size_t k : candidates)
    {
      // Faces that already point as they would if this material were unbounded, minus those
      // that point as they would if it were bounded.
      int64_t votes = 0;
      for (const auto& C : mats[k].comps)
        for (size_t i = 0; i < C.faces.size(); ++i)
          votes += (C.rel[i] ^ C.flip) ? 1 : -1;
      if (votes > bestVotes)
      {
        bestVotes = votes;
        unbounded = mats[k].label;
      }
    }
  }

  // Phase 3: fix faces material by material.
  std::vector<int8_t> flip(size_t(nf), -1);
  for (auto& M : mats)
  {
    const uint8_t extra = M.label == unbounded ? 1 : 0;
    for (auto& C : M.comps)
    {
      ++r.components;
      const uint8_t own = uint8_t(C.flip ^ extra);
      int first = -1;
      bool disagree = false;
      for (size_t i = 0; i < C.faces.size(); ++i)
      {
        const int8_t fx = flip[size_t(C.faces[i])];
        if (fx < 0)
          continue;
        const int implied = fx ^ C.rel[i];
        if (first < 0)
          first = implied; // BFS order is not id order: take the lowest id below
        else if (implied != first)
          disagree = true;
      }
      uint8_t use = own;
      if (first >= 0)
      {
        int64_t lowest = std::numeric_limits<int64_t>::max();
        for (size_t i = 0; i < C.faces.size(); ++i)
          if (flip[size_t(C.faces[i])] >= 0 && C.faces[i] < lowest)
          {
            lowest = C.faces[i];
            use = uint8_t(flip[size_t(C.faces[i])] ^ C.rel[i]);
          }
        if (use != own)
          ++r.conflicting_components;
      }
      if (C.inconsistent || disagree)
        ++r.inconsistent_components;
      for (size_t i = 0; i < C.faces.size(); ++i)
        if (flip[size_t(C.faces[i])] < 0)
          flip[size_t(C.faces[i])] = int8_t(C.rel[i] ^ use);
    }
  }
  for (int64_t f = 0; f < nf; ++f)
    if (flip[size_t(f)] == 1)
    {
      reverse_face(out.faces.data() + f * n, n);
      ++r.faces_flipped;
    }
  r.unbounded_material = unbounded;
  if (report)
  {
    report->faces_flipped += r.faces_flipped;
    report->components += r.components;
    report->inconsistent_components += r.inconsistent_components;
    report->conflicting_components += r.conflicting_components;
    report->nonmanifold_edges += r.nonmanifold_edges;
    report->skipped_faces += r.skipped_faces;
    report->unbounded_material = r.unbounded_material;
  }
  return out;
}
} // namespace biomesh

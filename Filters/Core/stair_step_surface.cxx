#include "stair_step_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "errors.h"
#include "memory_budget.h"
#include "parallel.h"
#include "surface_nets.h"

namespace biomesh
{
namespace
{
// Voxel rows, with rows outside the volume reading as background.
template <typename T>
struct Rows
{
  const T* L;
  int64_t nx, ny, nz;
  T bg;
  std::vector<T> bgRow; // nx background labels

  const T* row(int64_t j, int64_t k) const
  {
    if (j < 0 || k < 0 || j >= ny || k >= nz)
    {
      return bgRow.data();
    }
    return L + nx * (j + ny * k);
  }
  bool same(const T* a, const T* b) const { return a == b || std::equal(a, a + nx, b); }
};

// Compact ids of the used voxel corners: a bit per corner plus per-word ranks, so that
// id = rowStart + wordRank + popcount(bits below) in O(1) with ~1.6 bits per corner.
struct CornerIndex
{
  int64_t cx = 0, cy = 0, cz = 0, wpr = 0;
  std::vector<uint64_t> bits;
  std::vector<uint32_t> wordRank;
  std::vector<int64_t> rowStart;

  int64_t id(int64_t i, int64_t j, int64_t k) const
  {
    const int64_t row = j + cy * k;
    const int64_t w = row * wpr + (i >> 6);
    const uint64_t below = (uint64_t(1) << (i & 63)) - 1;
    return rowStart[size_t(row)] + wordRank[size_t(w)] +
           int64_t(__builtin_popcountll(bits[size_t(w)] & below));
  }
};

// Marks the used corners of corner row (j, k): those where the 2x2x2 voxels around do not all
// carry one label. Rows that are equal (the common case inside organs and air) reduce the
// test to a change along x.
template <typename T>
void mark_corner_row(const Rows<T>& R, int64_t j, int64_t k, uint64_t* w)
{
  const int64_t nx = R.nx;
  const T* r[4] = { R.row(j - 1, k - 1), R.row(j, k - 1), R.row(j - 1, k), R.row(j, k) };
  const T bg = R.bg;
  auto set = [&](int64_t i) { w[i >> 6] |= uint64_t(1) << (i & 63); };
  const bool allSame = R.same(r[0], r[1]) && R.same(r[0], r[2]) && R.same(r[0], r[3]);
  // i = 0 and i = nx see the background outside.
  for (int64_t i : { int64_t(0), nx })
  {
    const int64_t v = i == 0 ? 0 : nx - 1;
    bool used = r[0][v] != bg || r[1][v] != bg || r[2][v] != bg || r[3][v] != bg;
    if (used)
      set(i);
  }
  if (allSame)
  {
    const T* a = r[0];
    for (int64_t i = 1; i < nx; ++i)
      if (a[i - 1] != a[i])
        set(i);
    return;
  }
  for (int64_t i = 1; i < nx; ++i)
  {
    const T l0 = r[0][i - 1];
    const bool used = r[0][i] != l0 || r[1][i - 1] != l0 || r[1][i] != l0 || r[2][i - 1] != l0 ||
                      r[2][i] != l0 || r[3][i - 1] != l0 || r[3][i] != l0;
    if (used)
      set(i);
  }
}

// Calls emit(a, b, c, d, lo, hi) for each boundary face of slab k in a fixed order; corners a..d
// are given so that the quad's normal points from label lo to label hi.
template <typename T, typename Emit>
void slab_faces(const Rows<T>& R, const CornerIndex& C, int64_t k, Emit&& emit)
{
  const int64_t nx = R.nx, ny = R.ny, nz = R.nz;
  const T bg = R.bg;
  // z-faces on plane k: between voxel (i,j,k-1) below and (i,j,k) above; +z normal order.
  for (int64_t j = 0; j < ny; ++j)
  {
    const T* lower = R.row(j, k - 1);
    const T* upper = R.row(j, k);
    if (R.same(lower, upper))
      continue;
    for (int64_t i = 0; i < nx; ++i)
    {
      const int32_t below = lower[i], above = upper[i];
      if (below != above)
      {
        const int64_t a = C.id(i, j, k), b = C.id(i + 1, j, k), c = C.id(i + 1, j + 1, k),
                      d = C.id(i, j + 1, k);
        if (below < above)
          emit(a, b, c, d, below, above);
        else
          emit(a, d, c, b, above, below);
      }
    }
  }
  if (k >= nz)
  {
    return;
  }
  // x-faces of voxel layer k: between (i-1,j,k) and (i,j,k); +x normal order.
  for (int64_t j = 0; j < ny; ++j)
  {
    const T* row = R.row(j, k);
    for (int64_t i = 0; i <= nx; ++i)
    {
      const int32_t left = i > 0 ? row[i - 1] : bg, right = i < nx ? row[i] : bg;
      if (left != right)
      {
        const int64_t a = C.id(i, j, k), b = C.id(i, j + 1, k), c = C.id(i, j + 1, k + 1),
                      d = C.id(i, j, k + 1);
        if (left < right)
          emit(a, b, c, d, left, right);
        else
          emit(a, d, c, b, right, left);
      }
    }
  }
  // y-faces of voxel layer k: between (i,j-1,k) and (i,j,k); +y normal order.
  for (int64_t j = 0; j <= ny; ++j)
  {
    const T* frontRow = R.row(j - 1, k);
    const T* backRow = R.row(j, k);
    if (R.same(frontRow, backRow))
      continue;
    for (int64_t i = 0; i < nx; ++i)
    {
      const int32_t front = frontRow[i], back = backRow[i];
      if (front != back)
      {
        const int64_t a = C.id(i, j, k), b = C.id(i, j, k + 1), c = C.id(i + 1, j, k + 1),
                      d = C.id(i + 1, j, k);
        if (front < back)
          emit(a, b, c, d, front, back);
        else
          emit(a, d, c, b, back, front);
      }
    }
  }
}
// The extraction proper, on labels read in place.
// The axis along which the segment p-q runs (the coordinate that differs), or -1.
int segment_axis(const double* p, const double* q)
{
  int axis = -1;
  for (int a = 0; a < 3; ++a)
    if (p[a] != q[a])
    {
      if (axis >= 0)
        return -1;
      axis = a;
    }
  return axis;
}

template <typename T>
SurfaceMesh extract(const LabelView<T>& view, const StairStepParams& params, ProgressRange& report)
{
  const std::array<int, 3> pieces = square_face_pieces(params, view.spacing);
  if (pieces[0] > 1 || pieces[1] > 1 || pieces[2] > 1)
  {
    StairStepParams q = params;
    q.square_faces = SquareFaces::Off;
    q.triangles = false;
    ProgressRange sub(report.sub(0.0, 0.7));
    SurfaceMesh quads = split_anisotropic_faces(extract(view, q, sub), pieces);
    report(0.85);
    return params.triangles ? triangulate_quads(quads) : quads;
  }
  const LabelView<T>* vol = &view;
  const int64_t nx = vol->dims[0], ny = vol->dims[1], nz = vol->dims[2];
  const T bg = T(params.background);
  Rows<T> L{ vol->labels, nx, ny, nz, bg, std::vector<T>(size_t(nx), bg) };

  CornerIndex C;
  C.cx = nx + 1;
  C.cy = ny + 1;
  C.cz = nz + 1;
  C.wpr = (C.cx + 63) / 64;
  const int64_t rows = C.cy * C.cz;
  check_memory(
    "the stair-step point index", 16.0 * double(rows) * double(C.wpr) + 8.0 * double(rows));
  C.bits.assign(size_t(rows * C.wpr), 0);
  C.wordRank.assign(size_t(rows * C.wpr), 0);
  C.rowStart.assign(size_t(rows + 1), 0);

  // Pass 1: a corner is used when the 2x2x2 voxels around it do not all carry one label.
  parallel_for(C.cz, 1,
    [&](int64_t k0, int64_t k1)
    {
      for (int64_t k = k0; k < k1; ++k)
      {
        for (int64_t j = 0; j < C.cy; ++j)
        {
          const int64_t row = j + C.cy * k;
          uint64_t* w = C.bits.data() + row * C.wpr;
          int64_t count = 0;
          mark_corner_row(L, j, k, w);
          uint32_t* r = C.wordRank.data() + row * C.wpr;
          for (int64_t q = 0; q < C.wpr; ++q)
          {
            r[q] = uint32_t(count);
            count += __builtin_popcountll(w[q]);
          }
          C.rowStart[size_t(row + 1)] = count;
        }
      }
    });
  for (int64_t row = 0; row < rows; ++row)
  {
    C.rowStart[size_t(row + 1)] += C.rowStart[size_t(row)];
  }
  const int64_t npoints = C.rowStart[size_t(rows)];
  report(0.3);

  SurfaceMesh out;
  out.verts_per_face = params.triangles ? 3 : 4;
  check_memory(
    "the stair-step surface's " + std::to_string(npoints) + " points", 24.0 * double(npoints));
  out.points.resize(size_t(npoints * 3));
  const auto& sp = vol->spacing;
  const auto& org = vol->origin;
  parallel_for(C.cz, 1,
    [&](int64_t k0, int64_t k1)
    {
      for (int64_t k = k0; k < k1; ++k)
      {
        for (int64_t j = 0; j < C.cy; ++j)
        {
          const int64_t row = j + C.cy * k;
          int64_t id = C.rowStart[size_t(row)];
          for (int64_t q = 0; q < C.wpr; ++q)
          {
            uint64_t w = C.bits[size_t(row * C.wpr + q)];
            while (w)
            {
              const int64_t i = q * 64 + __builtin_ctzll(w);
              w &= w - 1;
              double* p = out.points.data() + 3 * id++;
              p[0] = org[0] + (double(i) - 0.5) * sp[0];
              p[1] = org[1] + (double(j) - 0.5) * sp[1];
              p[2] = org[2] + (double(k) - 0.5) * sp[2];
            }
          }
        }
      }
    });
  report(0.45);

  // Pass 2: count faces per slab; pass 3: write them at their slab's offset.
  const int64_t slabs = nz + 1;
  std::vector<int64_t> offset(size_t(slabs + 1), 0);
  parallel_for(slabs, 1,
    [&](int64_t k0, int64_t k1)
    {
      for (int64_t k = k0; k < k1; ++k)
      {
        int64_t n = 0;
        slab_faces(L, C, k, [&](int64_t, int64_t, int64_t, int64_t, int32_t, int32_t) { ++n; });
        offset[size_t(k + 1)] = n;
      }
    });
  for (int64_t k = 0; k < slabs; ++k)
  {
    offset[size_t(k + 1)] += offset[size_t(k)];
  }
  const int64_t nquads = offset[size_t(slabs)];
  report(0.6);

  // A quad is written as two triangles (a,b,c), (a,c,d) with the quad's orientation.
  const int per = params.triangles ? 2 : 1;
  const int idsPerQuad = params.triangles ? 6 : 4;
  check_memory("the stair-step surface's " + std::to_string(nquads) + " voxel faces",
    double(nquads) * (8.0 * idsPerQuad + 8.0 * per) + 24.0 * double(npoints));
  out.faces.resize(size_t(nquads * idsPerQuad));
  out.materials.resize(size_t(nquads * per * 2));
  parallel_for(slabs, 1,
    [&](int64_t k0, int64_t k1)
    {
      for (int64_t k = k0; k < k1; ++k)
      {
        int64_t q = offset[size_t(k)];
        slab_faces(L, C, k,
          [&](int64_t a, int64_t b, int64_t c, int64_t d, int32_t lo, int32_t hi)
          {
            int64_t* f = out.faces.data() + idsPerQuad * q;
            int32_t* m = out.materials.data() + 2 * per * q;
            if (per == 2)
            {
              const int64_t ids[6] = { a, b, c, a, c, d };
              std::copy(ids, ids + 6, f);
              m[0] = m[2] = lo;
              m[1] = m[3] = hi;
            }
            else
            {
              f[0] = a;
              f[1] = b;
              f[2] = c;
              f[3] = d;
              m[0] = lo;
              m[1] = hi;
            }
            ++q;
          });
      }
    });
  report(1.0);
  return out;
}

bool fits(int32_t v, int64_t lo, int64_t hi)
{
  return v >= lo && v <= hi;
}
} // namespace

template <typename T>
SurfaceMesh stair_step_surface(
  const LabelView<T>& input, const StairStepParams& params, const ProgressFn& progress)
{
  params.validate();
  validate_geometry(input.dims, input.spacing, input.origin);
  if (!input.labels)
  {
    throw InvalidInputError("label volume has no labels");
  }
  if (params.resample < 1)
  {
    throw InvalidInputError("resample factor must be at least 1");
  }
  ProgressRange report(progress);
  const bool bgFits = fits(params.background, int64_t(std::numeric_limits<T>::min()),
    int64_t(std::numeric_limits<T>::max()));
  // Label filtering (or a background this type cannot hold) needs an int32 working copy;
  // resampling makes a smaller one; otherwise the labels are read where they are.
  if (!params.keep.empty() || (!bgFits && !std::is_same<T, int32_t>::value))
  {
    LabelVolume work = to_volume(input);
    keep_labels(work, params.keep, params.background);
    StairStepParams rest = params;
    rest.keep.clear();
    return stair_step_surface(view_of(work), rest, progress);
  }
  if (params.resample > 1)
  {
    ResampleParams rp;
    rp.factor = params.resample;
    rp.background = params.background;
    const LabelVolume small = resample_majority(input, rp);
    report(0.1);
    return extract(view_of(small), params, report);
  }
  return extract(input, params, report);
}

std::array<int, 3> square_face_pieces(const std::array<double, 3>& spacing)
{
  const double h = std::min({ spacing[0], spacing[1], spacing[2] });
  std::array<int, 3> k{ 1, 1, 1 };
  if (!(h > 0) || !std::isfinite(h))
    return k;
  for (int a = 0; a < 3; ++a)
  {
    const double r = std::round(spacing[size_t(a)] / h);
    k[size_t(a)] = std::isfinite(r) ? int(std::clamp(r, 1.0, 64.0)) : 1;
  }
  return k;
}

std::array<int, 3> square_face_pieces(
  const StairStepParams& params, const std::array<double, 3>& spacing)
{
  const std::array<int, 3> none{ 1, 1, 1 };
  if (params.square_faces == SquareFaces::Off)
    return none;
  if (params.square_faces == SquareFaces::Auto)
  {
    const double lo = std::min({ spacing[0], spacing[1], spacing[2] });
    const double hi = std::max({ spacing[0], spacing[1], spacing[2] });
    if (!(lo > 0) || !std::isfinite(hi) ||
        std::atan(lo / hi) * 180.0 / 3.14159265358979323846 >= params.auto_angle)
      return none;
  }
  return square_face_pieces(spacing);
}

SurfaceMesh split_anisotropic_faces(const SurfaceMesh& in, const std::array<int, 3>& pieces)
{
  if (in.verts_per_face != 4)
    throw InvalidInputError("splitting anisotropic faces needs a quad surface");
  for (int k : pieces)
    if (k < 1 || k > 64)
      throw InvalidInputError("faces can be cut into 1 to 64 pieces per axis");
  const int64_t nf = in.face_count();
  const double* P = in.points.data();
  auto pieces_of = [&](int64_t u, int64_t v)
  {
    const int a = segment_axis(P + 3 * u, P + 3 * v);
    return a < 0 ? 1 : pieces[size_t(a)];
  };
  // The edges to cut, once each (by their smaller point id first), and their first new point.
  std::vector<std::array<int64_t, 2>> edges;
  for (int64_t f = 0; f < nf; ++f)
    for (int i = 0; i < 4; ++i)
    {
      const int64_t u = in.faces[size_t(4 * f + i)], v = in.faces[size_t(4 * f + (i + 1) % 4)];
      if (pieces_of(u, v) > 1)
        edges.push_back({ std::min(u, v), std::max(u, v) });
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  SurfaceMesh out;
  out.verts_per_face = 4;
  out.points = in.points;
  std::vector<int64_t> first(edges.size());
  for (size_t e = 0; e < edges.size(); ++e)
  {
    const int64_t u = edges[e][0], v = edges[e][1];
    const int a = segment_axis(P + 3 * u, P + 3 * v), k = pieces[size_t(a)];
    first[e] = out.point_count();
    for (int s = 1; s < k; ++s)
    {
      double x[3] = { P[3 * u], P[3 * u + 1], P[3 * u + 2] };
      x[a] = P[3 * u + a] + (P[3 * v + a] - P[3 * u + a]) * double(s) / double(k);
      out.points.insert(out.points.end(), x, x + 3);
    }
  }
  // Point s (0..k) along the edge from u to v.
  auto along = [&](int64_t u, int64_t v, int k, int s) -> int64_t
  {
    if (s == 0)
      return u;
    if (s == k)
      return v;
    const std::array<int64_t, 2> key{ std::min(u, v), std::max(u, v) };
    const size_t e = size_t(std::lower_bound(edges.begin(), edges.end(), key) - edges.begin());
    return first[e] + (u < v ? s : k - s) - 1;
  };
  out.faces.reserve(in.faces.size());
  out.materials.reserve(in.materials.size());
  std::vector<int64_t> grid;
  for (int64_t f = 0; f < nf; ++f)
  {
    const int64_t* q = &in.faces[size_t(4 * f)];
    const int k1 = pieces_of(q[0], q[1]), k2 = pieces_of(q[1], q[2]);
    if (k1 == 1 && k2 == 1)
    {
      out.faces.insert(out.faces.end(), q, q + 4);
      out.materials.insert(
        out.materials.end(), { in.materials[size_t(2 * f)], in.materials[size_t(2 * f + 1)] });
      continue;
    }
    // Grid point (s, t): s along q0 -> q1 (k1 pieces), t along q0 -> q3 (k2 pieces).
    grid.assign(size_t((k1 + 1) * (k2 + 1)), -1);
    auto g = [&](int s, int t) -> int64_t& { return grid[size_t(t * (k1 + 1) + s)]; };
    for (int s = 0; s <= k1; ++s)
    {
      g(s, 0) = along(q[0], q[1], k1, s);
      g(s, k2) = along(q[3], q[2], k1, s);
    }
    for (int t = 0; t <= k2; ++t)
    {
      g(0, t) = along(q[0], q[3], k2, t);
      g(k1, t) = along(q[1], q[2], k2, t);
    }
    const int a2 = segment_axis(P + 3 * q[0], P + 3 * q[3]);
    for (int t = 1; t < k2; ++t)
      for (int s = 1; s < k1; ++s)
      {
        // Coordinate a1 from the bottom edge's point s, a2 from the left edge's point t.
        const double* bottom = out.points.data() + 3 * g(s, 0);
        const double* left = out.points.data() + 3 * g(0, t);
        double x[3] = { bottom[0], bottom[1], bottom[2] };
        x[a2] = left[a2];
        g(s, t) = out.point_count();
        out.points.insert(out.points.end(), x, x + 3);
      }
    for (int t = 0; t < k2; ++t)
      for (int s = 0; s < k1; ++s)
      {
        out.faces.insert(out.faces.end(), { g(s, t), g(s + 1, t), g(s + 1, t + 1), g(s, t + 1) });
        out.materials.insert(
          out.materials.end(), { in.materials[size_t(2 * f)], in.materials[size_t(2 * f + 1)] });
      }
  }
  return out;
}

SurfaceMesh stair_step_surface(
  const LabelVolume& input, const StairStepParams& params, const ProgressFn& progress)
{
  params.validate();
  validate(input);
  return stair_step_surface(view_of(input), params, progress);
}

template SurfaceMesh stair_step_surface<int8_t>(
  const LabelView<int8_t>&, const StairStepParams&, const ProgressFn&);
template SurfaceMesh stair_step_surface<uint8_t>(
  const LabelView<uint8_t>&, const StairStepParams&, const ProgressFn&);
template SurfaceMesh stair_step_surface<int16_t>(
  const LabelView<int16_t>&, const StairStepParams&, const ProgressFn&);
template SurfaceMesh stair_step_surface<uint16_t>(
  const LabelView<uint16_t>&, const StairStepParams&, const ProgressFn&);
template SurfaceMesh stair_step_surface<int32_t>(
  const LabelView<int32_t>&, const StairStepParams&, const ProgressFn&);
} // namespace biomesh

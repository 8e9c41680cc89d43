#include "surface_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "errors.h"
#include "memory_budget.h"
#include "parallel.h"
#include "surface_adjacency.h"
#include "surface_wedges.h"
#include "triangle_geometry.h"
#include "union_find.h"

namespace biomesh
{
namespace
{
using geom::V3;

// Uniform grid over the surface's bounding box; faces binned by their bounding boxes.
struct Grid
{
  double lo[3], h;
  int64_t n[3];
  std::vector<std::array<int64_t, 6>> range; // per face: cell index ranges i0,i1,j0,j1,k0,k1
  std::vector<int64_t> offsets, items;       // CSR: cell -> faces (only non-empty via sort)
  std::vector<int64_t> cells;                // sorted distinct cell ids with items

  int64_t cell_id(int64_t i, int64_t j, int64_t k) const { return i + n[0] * (j + n[1] * k); }
};

// Grid cell of a coordinate already divided by the cell size, clamped to
// [0, n) without converting an out-of-range or NaN double to an integer.
int64_t cell_index(double c, int64_t n)
{
  if (!(c > 0))
    return 0;
  const double f = std::floor(c);
  return f >= double(n - 1) ? n - 1 : int64_t(f);
}

Grid build_grid(const SurfaceMesh& s, const std::vector<char>* active)
{
  Grid g;
  const int64_t nf = s.face_count();
  double hi[3] = { -1e300, -1e300, -1e300 };
  g.lo[0] = g.lo[1] = g.lo[2] = 1e300;
  double edgeSum = 0;
  int64_t edgeCount = 0;
  for (int64_t f = 0; f < nf; ++f)
  {
    for (int i = 0; i < 3; ++i)
    {
      const V3 p = point(s, s.faces[size_t(3 * f + i)]);
      const V3 q = point(s, s.faces[size_t(3 * f + (i + 1) % 3)]);
      for (int a = 0; a < 3; ++a)
      {
        g.lo[a] = std::min(g.lo[a], p[size_t(a)]);
        hi[a] = std::max(hi[a], p[size_t(a)]);
      }
      edgeSum += geom::norm(geom::sub(p, q));
      ++edgeCount;
    }
  }
  double h = edgeCount ? 1.5 * edgeSum / double(edgeCount) : 1.0;
  if (!(h > 0))
    h = 1.0;
  // Non-finite coordinates (refused by the callers' validation, but this
  // function must not overflow on them) collapse to a one-cell grid.
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(g.lo[a]) || !std::isfinite(hi[a]) || hi[a] < g.lo[a])
      g.lo[a] = hi[a] = 0;
  // Cells along one axis, computed in double so nothing overflows.
  auto cells = [&](int a, double step)
  {
    const double c = std::floor((hi[a] - g.lo[a]) / step) + 1;
    return std::isfinite(c) ? std::min(c, 1e12) : 1.0;
  };
  // Keep the grid within ~16 M cells.
  while (cells(0, h) * cells(1, h) * cells(2, h) > double(int64_t(1) << 24))
    h *= 1.5;
  g.h = h;
  for (int a = 0; a < 3; ++a)
    g.n[a] = int64_t(cells(a, h));
  g.range.resize(size_t(nf));
  std::vector<int64_t> count(size_t(nf), 0);
  for (int64_t f = 0; f < nf; ++f)
  {
    if (active && !(*active)[size_t(f)])
      continue;
    double b0[3] = { 1e300, 1e300, 1e300 }, b1[3] = { -1e300, -1e300, -1e300 };
    for (int i = 0; i < 3; ++i)
    {
      const V3 p = point(s, s.faces[size_t(3 * f + i)]);
      for (int a = 0; a < 3; ++a)
      {
        b0[a] = std::min(b0[a], p[size_t(a)]);
        b1[a] = std::max(b1[a], p[size_t(a)]);
      }
    }
    auto& r = g.range[size_t(f)];
    for (int a = 0; a < 3; ++a)
    {
      // A small margin so that touching faces land in a common cell.
      r[size_t(2 * a)] = cell_index((b0[a] - g.lo[a]) / h - 1e-9, g.n[a]);
      r[size_t(2 * a + 1)] = cell_index((b1[a] - g.lo[a]) / h + 1e-9, g.n[a]);
    }
    count[size_t(f)] = (r[1] - r[0] + 1) * (r[3] - r[2] + 1) * (r[5] - r[4] + 1);
  }
  std::vector<int64_t> start(size_t(nf) + 1, 0);
  for (int64_t f = 0; f < nf; ++f)
    start[size_t(f + 1)] = start[size_t(f)] + count[size_t(f)];
  std::vector<std::pair<int64_t, int64_t>> pairs(static_cast<size_t>(start.back()));
  parallel_for(nf, 8192,
    [&](int64_t b, int64_t e)
    {
      for (int64_t f = b; f < e; ++f)
      {
        if (!count[size_t(f)])
          continue;
        const auto& r = g.range[size_t(f)];
        int64_t k = start[size_t(f)];
        for (int64_t z = r[4]; z <= r[5]; ++z)
          for (int64_t y = r[2]; y <= r[3]; ++y)
            for (int64_t x = r[0]; x <= r[1]; ++x)
              pairs[size_t(k++)] = { g.cell_id(x, y, z), f };
      }
    });
  std::sort(pairs.begin(), pairs.end());
  g.items.resize(pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i)
  {
    if (i == 0 || pairs[i].first != pairs[i - 1].first)
    {
      g.cells.push_back(pairs[i].first);
      g.offsets.push_back(int64_t(i));
    }
    g.items[i] = pairs[i].second;
  }
  g.offsets.push_back(int64_t(pairs.size()));
  return g;
}

int shared_vertices(const int64_t* a, const int64_t* b, V3 ta[3], V3 tb[3], const SurfaceMesh& s)
{
  // Order the shared vertices first, in the same order in both triangles.
  int sa[3], sb[3], ns = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (a[i] == b[j])
      {
        sa[ns] = i;
        sb[ns] = j;
        ++ns;
      }
  int oa[3], ob[3];
  int k = 0;
  for (int i = 0; i < ns; ++i)
    oa[k++] = sa[i];
  for (int i = 0; i < 3; ++i)
    if (std::find(sa, sa + ns, i) == sa + ns)
      oa[k++] = i;
  k = 0;
  for (int i = 0; i < ns; ++i)
    ob[k++] = sb[i];
  for (int i = 0; i < 3; ++i)
    if (std::find(sb, sb + ns, i) == sb + ns)
      ob[k++] = i;
  for (int i = 0; i < 3; ++i)
  {
    ta[i] = point(s, a[oa[i]]);
    tb[i] = point(s, b[ob[i]]);
  }
  return ns;
}

bool boxes_overlap(const SurfaceMesh& s, int64_t f, int64_t g)
{
  for (int a = 0; a < 3; ++a)
  {
    double f0 = 1e300, f1 = -1e300, g0 = 1e300, g1 = -1e300;
    for (int i = 0; i < 3; ++i)
    {
      const double x = s.points[size_t(3 * s.faces[size_t(3 * f + i)] + a)];
      const double y = s.points[size_t(3 * s.faces[size_t(3 * g + i)] + a)];
      f0 = std::min(f0, x);
      f1 = std::max(f1, x);
      g0 = std::min(g0, y);
      g1 = std::max(g1, y);
    }
    if (f1 < g0 || g1 < f0)
      return false;
  }
  return true;
}

bool faces_intersect(const SurfaceMesh& s, int64_t f, int64_t g)
{
  const int64_t* a = s.faces.data() + 3 * f;
  const int64_t* b = s.faces.data() + 3 * g;
  // A face with a repeated vertex id is degenerate (reported as such, not as an
  // intersection); its shared-vertex bookkeeping would not be a permutation.
  if (a[0] == a[1] || a[1] == a[2] || a[0] == a[2] || b[0] == b[1] || b[1] == b[2] || b[0] == b[2])
    return false;
  V3 ta[3], tb[3];
  const int ns = shared_vertices(a, b, ta, tb, s);
  return geom::triangles_intersect(ta, tb, ns);
}

// All intersecting pairs, testing each pair once in the first grid cell both faces share.
std::vector<std::pair<int64_t, int64_t>> grid_pairs(
  const SurfaceMesh& s, const Grid& g, const std::vector<char>* query)
{
  const int64_t ncells = int64_t(g.cells.size());
  const int64_t grain = 256;
  const int64_t chunks = (ncells + grain - 1) / grain;
  std::vector<std::vector<std::pair<int64_t, int64_t>>> found(size_t(std::max<int64_t>(chunks, 1)));
  parallel_for(ncells, grain,
    [&](int64_t cb, int64_t ce)
    {
      auto& out = found[size_t(cb / grain)];
      for (int64_t c = cb; c < ce; ++c)
      {
        const int64_t id = g.cells[size_t(c)];
        const int64_t x = id % g.n[0], y = (id / g.n[0]) % g.n[1], z = id / (g.n[0] * g.n[1]);
        const int64_t b = g.offsets[size_t(c)], e = g.offsets[size_t(c + 1)];
        for (int64_t i = b; i < e; ++i)
        {
          const int64_t f = g.items[size_t(i)];
          const auto& rf = g.range[size_t(f)];
          for (int64_t j = i + 1; j < e; ++j)
          {
            const int64_t h = g.items[size_t(j)];
            if (query && !(*query)[size_t(f)] && !(*query)[size_t(h)])
              continue;
            const auto& rh = g.range[size_t(h)];
            // First common cell of the two ranges; test the pair only there.
            if (std::max(rf[0], rh[0]) != x || std::max(rf[2], rh[2]) != y ||
                std::max(rf[4], rh[4]) != z)
              continue;
            if (!boxes_overlap(s, f, h))
              continue;
            if (faces_intersect(s, f, h))
              out.emplace_back(std::min(f, h), std::max(f, h));
          }
        }
      }
    });
  std::vector<std::pair<int64_t, int64_t>> all;
  for (auto& v : found)
    all.insert(all.end(), v.begin(), v.end());
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  return all;
}
} // namespace

std::vector<std::pair<int64_t, int64_t>> find_intersections(
  const SurfaceMesh& s, const std::vector<int64_t>& query)
{
  if (s.verts_per_face != 3)
    throw InvalidInputError("intersection tests need triangles");
  if (query.empty())
    return grid_pairs(s, build_grid(s, nullptr), nullptr);
  // Only the faces in grid cells that a query face touches can pair with one: bin the query
  // faces first, then build the grid of those candidates alone (cheap for small queries).
  const int64_t nf = s.face_count();
  std::vector<char> q(size_t(nf), 0);
  for (int64_t f : query)
    if (f >= 0 && f < nf)
      q[size_t(f)] = 1;
  const Grid gq = build_grid(s, &q);
  std::vector<char> candidate(q);
  parallel_for(nf, 8192,
    [&](int64_t b, int64_t e)
    {
      for (int64_t f = b; f < e; ++f)
      {
        if (candidate[size_t(f)])
          continue;
        double b0[3] = { 1e300, 1e300, 1e300 }, b1[3] = { -1e300, -1e300, -1e300 };
        for (int i = 0; i < 3; ++i)
        {
          const V3 p = point(s, s.faces[size_t(3 * f + i)]);
          for (int a = 0; a < 3; ++a)
          {
            b0[a] = std::min(b0[a], p[size_t(a)]);
            b1[a] = std::max(b1[a], p[size_t(a)]);
          }
        }
        int64_t r[6];
        for (int a = 0; a < 3; ++a)
        {
          r[2 * a] = cell_index((b0[a] - gq.lo[a]) / gq.h - 1e-9, gq.n[a]);
          r[2 * a + 1] = cell_index((b1[a] - gq.lo[a]) / gq.h + 1e-9, gq.n[a]);
        }
        bool hit = false;
        for (int64_t z = r[4]; z <= r[5] && !hit; ++z)
          for (int64_t y = r[2]; y <= r[3] && !hit; ++y)
            for (int64_t x = r[0]; x <= r[1] && !hit; ++x)
              hit = std::binary_search(gq.cells.begin(), gq.cells.end(), gq.cell_id(x, y, z));
        candidate[size_t(f)] = hit ? 1 : 0;
      }
    });
  return grid_pairs(s, build_grid(s, &candidate), &q);
}

std::vector<SurfaceCheckRow> summary_rows(const SurfaceCheckReport& r)
{
  const std::pair<const char*, int64_t> blocking[] = {
    { "Intersecting triangle pairs", int64_t(r.intersecting_pairs.size()) },
    { "Degenerate triangles", int64_t(r.degenerate_faces.size()) },
    { "Duplicate triangles", int64_t(r.duplicate_faces.size()) },
    { "Open material edges (holes)", int64_t(r.open_edges.size()) },
    { "Boundary loops", r.boundary_loops },
    { "Bad non-manifold edges", int64_t(r.bad_nonmanifold_edges.size()) },
    { "Folded edges (sectors under 1 degree)", int64_t(r.folded_edges.size()) },
  };
  std::vector<SurfaceCheckRow> rows;
  for (const auto& b : blocking)
    rows.push_back({ b.first, b.second, b.second > 0 });
  rows.push_back({ "Diagonal-contact edges", int64_t(r.diagonal_edges.size()), false });
  rows.push_back({ "Junction-curve edges", r.junction_edges, false });
  return rows;
}

SurfaceCheckReport check_surface(
  const SurfaceMesh& s, const SurfaceCheckParams& params, const ProgressFn& progress)
{
  params.validate();
  ProgressRange report(progress);
  if (s.verts_per_face != 3)
    throw InvalidInputError("the surface check needs triangles (triangulate quads first)");
  if (s.materials.size() != size_t(2 * s.face_count()))
    throw InvalidInputError("the surface needs two material labels per face (`Materials`)");
  // Edge lists and the intersection grid (cell/face pairs): ~250 bytes per face.
  check_memory(
    "checking " + std::to_string(s.face_count()) + " triangles", 250.0 * double(s.face_count()));
  for (int64_t id : s.faces)
    if (id < 0 || id >= s.point_count())
      throw InvalidInputError("a face uses point id " + std::to_string(id) + ", out of range");
  SurfaceCheckReport r;
  const int64_t nf = s.face_count();

  // Degenerate and duplicate faces.
  std::vector<std::pair<std::array<int64_t, 3>, int64_t>> keys(static_cast<size_t>(nf));
  for (int64_t f = 0; f < nf; ++f)
  {
    const int64_t* v = s.faces.data() + 3 * f;
    std::array<int64_t, 3> k{ v[0], v[1], v[2] };
    std::sort(k.begin(), k.end());
    keys[size_t(f)] = { k, f };
    bool degenerate = k[0] == k[1] || k[1] == k[2];
    if (!degenerate)
    {
      const V3 a = point(s, v[0]), b = point(s, v[1]), c = point(s, v[2]);
      const double longest = std::max(
        { geom::norm(geom::sub(b, a)), geom::norm(geom::sub(c, b)), geom::norm(geom::sub(a, c)) });
      degenerate = !(geom::double_area(a, b, c) > params.degenerate_area_ratio * longest * longest);
    }
    if (degenerate)
      r.degenerate_faces.push_back(f);
  }
  std::sort(keys.begin(), keys.end());
  for (size_t i = 1; i < keys.size(); ++i)
    if (keys[i].first == keys[i - 1].first)
      r.duplicate_faces.push_back(keys[i].second);
  std::sort(r.duplicate_faces.begin(), r.duplicate_faces.end());
  report(0.1);

  // Edges: per material, count faces; open if odd.
  const SurfaceAdjacency adj = surface_adjacency(s);
  std::vector<std::pair<int64_t, int64_t>> boundary;
  std::vector<int32_t> labels;
  for (int64_t e = 0; e < adj.edge_count(); ++e)
  {
    const int64_t faces = adj.use_count(e);
    labels.clear();
    for (int64_t k = adj.offsets[size_t(e)]; k < adj.offsets[size_t(e + 1)]; ++k)
    {
      const int64_t f = adj.faces[size_t(k)];
      labels.push_back(s.materials[size_t(2 * f)]);
      labels.push_back(s.materials[size_t(2 * f + 1)]);
    }
    std::sort(labels.begin(), labels.end());
    int materials = 0;
    bool open = false;
    for (size_t k = 0; k < labels.size();)
    {
      size_t x = k;
      while (x < labels.size() && labels[x] == labels[k])
        ++x;
      ++materials;
      open |= (x - k) % 2 != 0;
      k = x;
    }
    const std::pair<int64_t, int64_t> edge(adj.edges[size_t(e)][0], adj.edges[size_t(e)][1]);
    if (open)
      r.open_edges.push_back(edge);
    if (faces == 1)
      boundary.push_back(edge);
    if (faces > 2)
    {
      if (open)
        r.bad_nonmanifold_edges.push_back(edge);
      else if (materials < 3)
        r.diagonal_edges.push_back(edge);
      else
        r.junction_edges++;
    }
    else if (faces == 2 && materials >= 3)
    {
      r.junction_edges++; // two faces of different pairs meeting: a sheet boundary
    }
  }
  r.boundary_edges = int64_t(boundary.size());
  // Boundary loops: connected components of boundary edges (union-find over their points).
  if (!boundary.empty())
  {
    std::vector<int64_t> pts;
    for (const auto& e : boundary)
    {
      pts.push_back(e.first);
      pts.push_back(e.second);
    }
    std::sort(pts.begin(), pts.end());
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    UnionFind loops(int64_t(pts.size()));
    auto idx = [&](int64_t p)
    { return int64_t(std::lower_bound(pts.begin(), pts.end(), p) - pts.begin()); };
    for (const auto& e : boundary)
      loops.unite(idx(e.first), idx(e.second));
    r.boundary_loops = loops.count();
  }
  report(0.3);

  // Folds: sectors thinner than the fold angle around an edge (only on a surface without
  // degenerate faces, which make every wedge at them 0 and are reported already).
  if (r.degenerate_faces.empty() && nf > 0)
  {
    const EdgeFans fans(s);
    WedgeFloor fold;
    fold.material_deg = fold.background_deg = params.fold_angle;
    fold.background = params.background;
    for (int64_t e : fans.thin_edges(s, s.points.data(), fold))
      r.folded_edges.push_back({ fans.edges()[size_t(e)][0], fans.edges()[size_t(e)][1] });
    r.smallest_material_wedge = fans.smallest_material_wedge(s, s.points.data(), params.background);
  }
  report(0.35);

  if (params.intersections && nf > 1)
  {
    const Grid g = build_grid(s, nullptr);
    report(0.4);
    r.intersecting_pairs = grid_pairs(s, g, nullptr);
  }
  report(1.0);
  return r;
}
} // namespace biomesh

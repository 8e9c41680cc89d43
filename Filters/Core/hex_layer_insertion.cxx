#include "hex_layer_insertion.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <string>

#include "errors.h"
#include "hex_layer_internal.h"
#include "memory_budget.h"
#include "mesh_adjacency.h"
#include "parallel.h"
#include "quality.h"
#include "surface_check.h"
#include "triangle_geometry.h"
#include "triangle_locator.h"
#include "union_find.h"

namespace biomesh
{
namespace
{
using namespace hex_layers;

std::string where(const V3& p)
{
  std::ostringstream s;
  s << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return s.str();
}

void validate_hexes(const VolumeMesh& m)
{
  if (m.cell_count() == 0)
    throw InvalidInputError("the hex mesh has no cells");
  if (m.verts_per_cell != 8)
    throw InvalidInputError("layer insertion needs a mesh of hexahedra");
  validate_cells(m, true);
}
} // namespace

namespace
{
struct Quad
{
  std::array<int64_t, 4> v; // ordered outward from the side-1 hex
  int64_t cell1, cell2;
};

// The interface quads between the two sides (faces of a side-1 hex whose neighbour is side 2).
std::vector<Quad> interface_quads(
  const VolumeMesh& m, const std::vector<int64_t>& nbr, const std::vector<uint8_t>& side)
{
  std::vector<Quad> q;
  for (int64_t c = 0; c < m.cell_count(); ++c)
  {
    if (side[size_t(c)] != 1)
      continue;
    for (int f = 0; f < 6; ++f)
    {
      const int64_t n = nbr[size_t(6 * c + f)];
      if (n < 0 || side[size_t(n)] != 2)
        continue;
      Quad r;
      for (int i = 0; i < 4; ++i)
        r.v[size_t(i)] = m.cells[size_t(8 * c + kHexFace[f][i])];
      r.cell1 = c;
      r.cell2 = n;
      q.push_back(r);
    }
  }
  return q;
}

// Non-manifold interface edges and vertices; returns the nodes / edges found (for repair).
void nonmanifold(const std::vector<Quad>& quads, std::vector<std::pair<int64_t, int64_t>>& badEdges,
  std::vector<int64_t>& badVertices)
{
  badEdges.clear();
  badVertices.clear();
  std::vector<std::pair<std::pair<int64_t, int64_t>, int64_t>> edges; // (edge, quad)
  edges.reserve(quads.size() * 4);
  for (size_t i = 0; i < quads.size(); ++i)
    for (int e = 0; e < 4; ++e)
    {
      const int64_t a = quads[i].v[size_t(e)], b = quads[i].v[size_t((e + 1) % 4)];
      edges.push_back({ { std::min(a, b), std::max(a, b) }, int64_t(i) });
    }
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size();)
  {
    size_t j = i + 1;
    while (j < edges.size() && edges[j].first == edges[i].first)
      ++j;
    if (j - i > 2)
      badEdges.push_back(edges[i].first);
    i = j;
  }
  // Vertices: the quads around each vertex must form one fan (linked through edges at v).
  std::vector<std::pair<int64_t, int64_t>> vq; // (vertex, quad)
  for (size_t i = 0; i < quads.size(); ++i)
    for (int k = 0; k < 4; ++k)
      vq.push_back({ quads[i].v[size_t(k)], int64_t(i) });
  std::sort(vq.begin(), vq.end());
  for (size_t i = 0; i < vq.size();)
  {
    size_t j = i + 1;
    while (j < vq.size() && vq[j].first == vq[i].first)
      ++j;
    const int64_t v = vq[i].first;
    const size_t n = j - i;
    if (n > 1)
    {
      // Union-find over the quads at v: two quads join when they share an edge at v.
      UnionFind fans(static_cast<int64_t>(n));
      auto others = [&](const Quad& q, int64_t out[2])
      {
        for (int k = 0; k < 4; ++k)
          if (q.v[size_t(k)] == v)
          {
            out[0] = q.v[size_t((k + 1) % 4)];
            out[1] = q.v[size_t((k + 3) % 4)];
          }
      };
      for (size_t a = 0; a < n; ++a)
        for (size_t b = a + 1; b < n; ++b)
        {
          int64_t ea[2], eb[2];
          others(quads[size_t(vq[i + a].second)], ea);
          others(quads[size_t(vq[i + b].second)], eb);
          if (ea[0] == eb[0] || ea[0] == eb[1] || ea[1] == eb[0] || ea[1] == eb[1])
            fans.unite(int64_t(a), int64_t(b));
        }
      if (fans.count() > 1)
        badVertices.push_back(v);
    }
    i = j;
  }
}

struct Topo
{
  int64_t components = 0, euler = 0, boundary_edges = 0;
};

Topo quad_topology(const std::vector<Quad>& quads)
{
  Topo t;
  std::vector<int64_t> verts;
  std::vector<std::pair<int64_t, int64_t>> edges;
  for (const Quad& q : quads)
    for (int k = 0; k < 4; ++k)
    {
      verts.push_back(q.v[size_t(k)]);
      const int64_t a = q.v[size_t(k)], b = q.v[size_t((k + 1) % 4)];
      edges.push_back({ std::min(a, b), std::max(a, b) });
    }
  std::sort(verts.begin(), verts.end());
  verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
  std::sort(edges.begin(), edges.end());
  std::vector<std::pair<int64_t, int64_t>> ue;
  for (size_t i = 0; i < edges.size();)
  {
    size_t j = i + 1;
    while (j < edges.size() && edges[j] == edges[i])
      ++j;
    if (j - i == 1)
      ++t.boundary_edges;
    ue.push_back(edges[i]);
    i = j;
  }
  t.euler = int64_t(verts.size()) - int64_t(ue.size()) + int64_t(quads.size());
  auto idx = [&](int64_t v)
  { return int64_t(std::lower_bound(verts.begin(), verts.end(), v) - verts.begin()); };
  UnionFind uf(int64_t(verts.size()));
  for (const auto& e : ue)
    uf.unite(idx(e.first), idx(e.second));
  t.components = uf.count();
  return t;
}

Topo triangle_topology(const SurfaceMesh& s)
{
  Topo t;
  std::vector<int64_t> verts(s.faces.begin(), s.faces.end());
  std::sort(verts.begin(), verts.end());
  verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
  std::vector<std::pair<int64_t, int64_t>> edges;
  for (int64_t f = 0; f < s.face_count(); ++f)
    for (int k = 0; k < 3; ++k)
    {
      const int64_t a = s.faces[size_t(3 * f + k)], b = s.faces[size_t(3 * f + (k + 1) % 3)];
      edges.push_back({ std::min(a, b), std::max(a, b) });
    }
  std::sort(edges.begin(), edges.end());
  std::vector<std::pair<int64_t, int64_t>> ue;
  for (size_t i = 0; i < edges.size();)
  {
    size_t j = i + 1;
    while (j < edges.size() && edges[j] == edges[i])
      ++j;
    if (j - i == 1)
      ++t.boundary_edges;
    ue.push_back(edges[i]);
    i = j;
  }
  t.euler = int64_t(verts.size()) - int64_t(ue.size()) + s.face_count();
  auto idx = [&](int64_t v)
  { return int64_t(std::lower_bound(verts.begin(), verts.end(), v) - verts.begin()); };
  UnionFind uf(int64_t(verts.size()));
  for (const auto& e : ue)
    uf.unite(idx(e.first), idx(e.second));
  t.components = uf.count();
  return t;
}

// The topology of a closed surface with non-manifold edges (2k triangles) and vertices (several
// fans), as the hex interface sees it: the interface bounds the band side (the side the cut
// hexes join), so at a non-manifold place the band side stays connected and the other side's
// pieces are separated. Each vertex is split into one copy per loop of its link that bounds
// one region of the other side (corners joined across manifold edges, and across a
// non-manifold edge where the wedge between two neighbouring triangles is on the other side);
// where several loops bound the same other-side region (two cones meeting at their apex with
// the other side around both), the surface there is that region (a sphere with r holes, Euler
// characteristic 2 - r) instead of r cones: Euler characteristic 2 - 2r more, the copies one
// component. `sites` gets the number of non-manifold vertices. False when an edge has an odd
// number of triangles (no volume is bounded; the plain topology applies).
bool resolved_topology(const SurfaceMesh& s, bool bandInside, Topo& t, int64_t& sites)
{
  const int64_t nf = s.face_count();
  sites = 0;
  double vol = 0;
  std::vector<V3> fn(static_cast<size_t>(nf));
  for (int64_t f = 0; f < nf; ++f)
  {
    const V3 a = point(s.points, s.faces[size_t(3 * f)]),
             b = point(s.points, s.faces[size_t(3 * f + 1)]),
             c = point(s.points, s.faces[size_t(3 * f + 2)]);
    vol += geom::dot(a, geom::cross(b, c));
    const V3 n = geom::cross(geom::sub(b, a), geom::sub(c, a));
    const double l = geom::norm(n);
    fn[size_t(f)] = l > 0 ? geom::mul(n, 1.0 / l) : V3{ 0, 0, 0 };
  }
  // The other side is the normals' side when they point out of the band side.
  const bool otherIsNormalSide = bandInside == (vol > 0);
  auto corner = [&](int64_t f, int64_t v)
  {
    for (int k = 0; k < 3; ++k)
      if (s.faces[size_t(3 * f + k)] == v)
        return 3 * f + k;
    return int64_t(-1);
  };
  UnionFind corners(3 * nf);
  const std::vector<EdgeUse> ef = sorted_edge_uses(s);
  // Edge slots (face, edge k from corner k): joined where two triangles meet across an edge
  // of the resolved surface (a non-manifold edge becomes one edge per other-side wedge).
  UnionFind slots(3 * nf);
  auto slot = [&](int64_t f, int64_t a, int64_t b)
  {
    for (int k = 0; k < 3; ++k)
    {
      const int64_t u = s.faces[size_t(3 * f + k)], w = s.faces[size_t(3 * f + (k + 1) % 3)];
      if ((u == a && w == b) || (u == b && w == a))
        return 3 * f + k;
    }
    return int64_t(-1);
  };
  auto join = [&](int64_t f, int64_t g, int64_t a, int64_t b)
  {
    corners.unite(corner(f, a), corner(g, a));
    corners.unite(corner(f, b), corner(g, b));
    slots.unite(slot(f, a, b), slot(g, a, b));
  };
  for (size_t i = 0; i < ef.size();)
  {
    size_t j = i + 1;
    while (j < ef.size() && ef[j].a == ef[i].a && ef[j].b == ef[i].b)
      ++j;
    const size_t n = j - i;
    const int64_t a = ef[i].a, b = ef[i].b;
    if (n % 2 == 1)
      return false;
    if (n == 2)
      join(ef[i].f, ef[i + 1].f, a, b);
    else
    {
      // Triangles around the edge by angle; the wedge between neighbours f, g is on the side
      // f's normal points into when dot(n_f, e x u_f) > 0.
      const V3 pa = point(s.points, a);
      V3 e = geom::sub(point(s.points, b), pa);
      e = geom::mul(e, 1.0 / std::max(1e-300, geom::norm(e)));
      const V3 ref = std::abs(e[0]) < 0.9 ? V3{ 1, 0, 0 } : V3{ 0, 1, 0 };
      V3 b1 = geom::cross(e, ref);
      b1 = geom::mul(b1, 1.0 / geom::norm(b1));
      const V3 b2 = geom::cross(e, b1);
      std::vector<std::pair<double, int64_t>> around;
      for (size_t k = i; k < j; ++k)
      {
        const int64_t f = ef[k].f;
        int64_t o = -1;
        for (int q = 0; q < 3; ++q)
        {
          const int64_t v = s.faces[size_t(3 * f + q)];
          if (v != a && v != b)
            o = v;
        }
        const V3 u = geom::sub(point(s.points, o), pa);
        around.push_back({ std::atan2(geom::dot(u, b2), geom::dot(u, b1)), f });
      }
      std::sort(around.begin(), around.end());
      for (size_t k = 0; k < n; ++k)
      {
        const int64_t f = around[k].second, g = around[(k + 1) % n].second;
        const double ang = around[k].first;
        const V3 u = geom::add(geom::mul(b1, std::cos(ang)), geom::mul(b2, std::sin(ang)));
        const bool intoNext = geom::dot(fn[size_t(f)], geom::cross(e, u)) > 0;
        if (intoNext == otherIsNormalSide)
          join(f, g, a, b);
      }
    }
    i = j;
  }
  // Vertex copies: one per corner root.
  std::vector<int64_t> copyOf(size_t(3 * nf), -1);
  int64_t nv = 0;
  for (int64_t c = 0; c < 3 * nf; ++c)
  {
    const int64_t r = corners.find(c);
    if (copyOf[size_t(r)] < 0)
      copyOf[size_t(r)] = nv++;
    copyOf[size_t(c)] = copyOf[size_t(r)];
  }
  UnionFind comps(nv);
  for (int64_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k)
      comps.unite(copyOf[size_t(3 * f + k)], copyOf[size_t(3 * f + (k + 1) % 3)]);
  int64_t euler = nv - slots.count() + nf;
  // Vertices with several copies: which loops bound the same other-side region.
  std::vector<std::pair<int64_t, int64_t>> vc; // (vertex, corner)
  for (int64_t c = 0; c < 3 * nf; ++c)
    vc.push_back({ s.faces[size_t(c)], c });
  std::sort(vc.begin(), vc.end());
  for (size_t i = 0; i < vc.size();)
  {
    size_t j = i + 1;
    while (j < vc.size() && vc[j].first == vc[i].first)
      ++j;
    const int64_t v = vc[i].first;
    std::vector<int64_t> ids;
    for (size_t k = i; k < j; ++k)
      ids.push_back(copyOf[size_t(vc[k].second)]);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    const size_t m = ids.size();
    if (m > 1)
    {
      ++sites;
      // Each loop's triangles, one triangle's direction from v, the shortest edge at v.
      std::vector<std::vector<int64_t>> loopFaces(m);
      double shortest = std::numeric_limits<double>::infinity();
      const V3 pv = point(s.points, v);
      for (size_t k = i; k < j; ++k)
      {
        const int64_t f = vc[k].second / 3;
        const size_t l = size_t(
          std::lower_bound(ids.begin(), ids.end(), copyOf[size_t(vc[k].second)]) - ids.begin());
        loopFaces[l].push_back(f);
        for (int q = 0; q < 3; ++q)
        {
          const double d = geom::norm(geom::sub(point(s.points, s.faces[size_t(3 * f + q)]), pv));
          if (d > 0)
            shortest = std::min(shortest, d);
        }
      }
      const double tt = 1e-4 * shortest;
      auto dir = [&](int64_t f)
      {
        V3 c{ 0, 0, 0 };
        for (int q = 0; q < 3; ++q)
          c = geom::add(c, geom::mul(point(s.points, s.faces[size_t(3 * f + q)]), 1.0 / 3));
        const V3 d = geom::sub(c, pv);
        return geom::add(pv, geom::mul(d, tt / std::max(1e-300, geom::norm(d))));
      };
      // other[k][l]: loop l lies on loop k's other side (winding number of loop k's cone near v
      // compared with points just off one of its own triangles).
      std::vector<std::vector<uint8_t>> other(m, std::vector<uint8_t>(m, 0));
      for (size_t k = 0; k < m; ++k)
      {
        const int64_t f = loopFaces[k][0];
        const V3 y = dir(f);
        const double wn =
          winding_number(s, loopFaces[k], geom::add(y, geom::mul(fn[size_t(f)], 1e-2 * tt)));
        const double wa =
          winding_number(s, loopFaces[k], geom::sub(y, geom::mul(fn[size_t(f)], 1e-2 * tt)));
        for (size_t l = 0; l < m; ++l)
        {
          if (l == k)
            continue;
          const double w = winding_number(s, loopFaces[k], dir(loopFaces[l][0]));
          const bool normalSide = std::abs(w - wn) < std::abs(w - wa);
          other[k][l] = normalSide == otherIsNormalSide;
        }
      }
      UnionFind regions(static_cast<int64_t>(m));
      for (size_t k = 0; k < m; ++k)
        for (size_t l = k + 1; l < m; ++l)
        {
          bool same = other[k][l] && other[l][k];
          for (size_t q = 0; q < m && same; ++q)
            if (q != k && q != l)
              same = other[q][k] == other[q][l];
          if (same)
            regions.unite(int64_t(k), int64_t(l));
        }
      std::vector<int64_t> size(m, 0);
      for (size_t k = 0; k < m; ++k)
      {
        ++size[size_t(regions.find(int64_t(k)))];
        comps.unite(ids[k], ids[size_t(regions.find(int64_t(k)))]);
      }
      for (size_t k = 0; k < m; ++k)
        if (size[k] > 1)
          euler += 2 - 2 * size[k];
    }
    i = j;
  }
  t.components = comps.count();
  t.euler = euler;
  t.boundary_edges = 0;
  return true;
}

// The surface vertex farthest from the interface nodes' closest surface points: where a grid
// too coarse for the surface loses a thin part or closes a narrow gap.
V3 least_covered_point(const VolumeMesh& in, const std::vector<Quad>& quads,
  const SurfaceMesh& surface, const TriangleLocator& loc)
{
  std::vector<int64_t> nodes;
  double len = 0;
  for (const Quad& q : quads)
  {
    for (int k = 0; k < 4; ++k)
      nodes.push_back(q.v[size_t(k)]);
    len += geom::norm(geom::sub(point(in.points, q.v[0]), point(in.points, q.v[1])));
  }
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  const double h = std::max(1e-12, len / double(std::max<size_t>(1, quads.size())));
  std::vector<V3> proj(nodes.size());
  parallel_for(int64_t(nodes.size()), 256,
    [&](int64_t b, int64_t e)
    {
      for (int64_t i = b; i < e; ++i)
        proj[size_t(i)] = loc.closest(point(in.points, nodes[size_t(i)]));
    });
  using Key = std::array<int64_t, 3>;
  auto key = [h](const V3& x)
  {
    return Key{ int64_t(std::floor(x[0] / h)), int64_t(std::floor(x[1] / h)),
      int64_t(std::floor(x[2] / h)) };
  };
  std::vector<std::pair<Key, size_t>> cells;
  for (size_t i = 0; i < proj.size(); ++i)
    cells.push_back({ key(proj[i]), i });
  std::sort(cells.begin(), cells.end());
  double worst = -1;
  V3 at = point(surface.points, surface.faces[0]);
  const int reach = 4;
  for (int64_t v = 0; v < surface.point_count(); ++v)
  {
    const V3 x = point(surface.points, v);
    const Key c = key(x);
    double best = (reach + 1) * h;
    for (int64_t dz = -reach; dz <= reach; ++dz)
      for (int64_t dy = -reach; dy <= reach; ++dy)
        for (int64_t dx = -reach; dx <= reach; ++dx)
        {
          const Key k{ c[0] + dx, c[1] + dy, c[2] + dz };
          auto it = std::lower_bound(cells.begin(), cells.end(), std::make_pair(k, size_t(0)));
          for (; it != cells.end() && it->first == k; ++it)
            best = std::min(best, geom::norm(geom::sub(proj[it->second], x)));
        }
    if (best > worst)
    {
      worst = best;
      at = x;
    }
  }
  return at;
}

// LayerMaterials::Regions: each material's home is the side holding most of its hexes; hexes
// on the other side take the material of the nearest hex of their side whose material is at
// home there (breadth-first over faces within the side, from every such hex at once, in id
// order, so the result is deterministic); a side without any keeps its materials. Returns
// the number of hexes relabelled.
int64_t relabel_by_region(
  const std::vector<int64_t>& nbr, const std::vector<uint8_t>& side, std::vector<int32_t>& mat)
{
  const int64_t nc = int64_t(mat.size());
  std::vector<std::pair<int32_t, std::array<int64_t, 2>>> counts; // (material, on side 1 / 2)
  {
    std::vector<std::pair<int32_t, uint8_t>> ms(static_cast<size_t>(nc));
    for (int64_t c = 0; c < nc; ++c)
      ms[size_t(c)] = { mat[size_t(c)], side[size_t(c)] };
    std::sort(ms.begin(), ms.end());
    for (const auto& x : ms)
    {
      if (counts.empty() || counts.back().first != x.first)
        counts.push_back({ x.first, { 0, 0 } });
      ++counts.back().second[x.second == 1 ? 0 : 1];
    }
  }
  auto home = [&](int32_t l)
  {
    const auto it = std::lower_bound(counts.begin(), counts.end(), l,
      [](const std::pair<int32_t, std::array<int64_t, 2>>& a, int32_t b) { return a.first < b; });
    return uint8_t(it->second[0] > it->second[1] ? 1 : 2);
  };
  std::vector<uint8_t> done(static_cast<size_t>(nc), 0);
  std::vector<int64_t> queue;
  for (int64_t c = 0; c < nc; ++c)
    if (home(mat[size_t(c)]) == side[size_t(c)])
    {
      done[size_t(c)] = 1;
      queue.push_back(c);
    }
  int64_t relabelled = 0;
  for (size_t head = 0; head < queue.size(); ++head)
  {
    const int64_t c = queue[head];
    for (int f = 0; f < 6; ++f)
    {
      const int64_t n = nbr[size_t(6 * c + f)];
      if (n < 0 || done[size_t(n)] || side[size_t(n)] != side[size_t(c)])
        continue;
      done[size_t(n)] = 1;
      mat[size_t(n)] = mat[size_t(c)];
      ++relabelled;
      queue.push_back(n);
    }
  }
  return relabelled; // hexes that no home hex of their side reaches keep their material
}

} // namespace

LayerInsertionResult insert_hex_layers(const VolumeMesh& in, const SurfaceMesh& surface,
  const LayerInsertionParams& P, LayerInsertionReport* reportOut, const ProgressFn& progress)
{
  P.validate();
  ProgressRange prog(progress);
  auto clock = std::chrono::steady_clock::now();
  auto lap = [&clock](double& into)
  {
    const auto now = std::chrono::steady_clock::now();
    into = std::chrono::duration<double>(now - clock).count();
    clock = now;
  };
  LayerInsertionReport localReport;
  LayerInsertionReport& R = reportOut ? *reportOut : localReport;
  R = LayerInsertionReport();
  validate_hexes(in);
  // The grid's copy with the layers, the node-cell and face tables of the grid, and the
  // improvement state of the band along the surface: measured 492 bytes per grid hex at peak
  // on a 1.08 M-hex grid with an 82 k-triangle surface, 552 on 0.55 M with 20 k (the band is
  // a larger share of a coarser grid), with the caller's grid; ~1 kB before the improvement
  // worked on a copy of the band.
  check_memory("hex layer insertion into " + std::to_string(in.cell_count()) + " hexes",
    600.0 * double(in.cell_count()));
  if (surface.verts_per_face != 3)
    throw InvalidInputError("the surface must be made of triangles");
  if (surface.face_count() == 0)
    throw InvalidInputError("the surface has no triangles");
  if (!(P.offset > 0 && P.offset < 0.5))
    throw InvalidInputError("the layer offset must be between 0 and 0.5 of the hex size");
  for (int64_t v : surface.faces)
    if (v < 0 || v >= surface.point_count())
      throw InvalidInputError(
        "a surface triangle uses point id " + std::to_string(v) + ", out of range");
  const TriangleLocator loc(surface);
  // The surface must reach into the grid.
  V3 glo = point(in.points, 0), ghi = glo;
  for (int64_t i = 1; i < in.point_count(); ++i)
    for (int a = 0; a < 3; ++a)
    {
      glo[size_t(a)] = std::min(glo[size_t(a)], in.points[size_t(3 * i + a)]);
      ghi[size_t(a)] = std::max(ghi[size_t(a)], in.points[size_t(3 * i + a)]);
    }
  for (int a = 0; a < 3; ++a)
    if (loc.upper()[size_t(a)] < glo[size_t(a)] || loc.lower()[size_t(a)] > ghi[size_t(a)])
      throw InvalidInputError("the surface (box " + where(loc.lower()) + " - " +
                              where(loc.upper()) + ") lies outside the hex grid (box " +
                              where(glo) + " - " + where(ghi) + ")");
  if (P.check_intersections)
  {
    SurfaceCheckParams cp;
    SurfaceMesh probe = surface;
    if (probe.materials.size() != size_t(2 * probe.face_count()))
      probe.materials.assign(size_t(2 * probe.face_count()), 0);
    const SurfaceCheckReport cr = check_surface(probe, cp);
    if (!cr.intersecting_pairs.empty())
    {
      const auto& pr = cr.intersecting_pairs.front();
      throw InvalidInputError(
        "the surface intersects itself: " + std::to_string(cr.intersecting_pairs.size()) +
        " pairs of triangles, e.g. triangles " + std::to_string(pr.first) + " and " +
        std::to_string(pr.second) + " near " +
        where(point(surface.points, surface.faces[size_t(3 * pr.first)])));
    }
  }
  prog(0.05);
  Topo stopo = triangle_topology(surface);
  lap(R.seconds_check);
  R.closed_surface = stopo.boundary_edges == 0;
  // A closed surface with non-manifold edges or vertices (a stair-step surface where voxels
  // touch along an edge or at a corner): compare the interface with the surface resolved the
  // way the interface resolves it.
  int64_t nonmanifoldSites = 0;
  if (R.closed_surface)
  {
    Topo resolved;
    if (resolved_topology(surface, P.intersected == HexSide::Side1, resolved, nonmanifoldSites))
      stopo = resolved;
  }

  // (1) Mark the hexes the surface cuts: an edge touches a triangle, or a surface vertex
  // lies in the hex's box.
  const int64_t nc = in.cell_count();
  std::vector<uint8_t> cut(size_t(nc), 0);
  parallel_for(nc, 1024,
    [&](int64_t b, int64_t e)
    {
      for (int64_t c = b; c < e; ++c)
      {
        V3 p[8];
        V3 lo, hi;
        for (int i = 0; i < 8; ++i)
          p[i] = point(in.points, in.cells[size_t(8 * c + i)]);
        lo = hi = p[0];
        for (int i = 1; i < 8; ++i)
          for (int a = 0; a < 3; ++a)
          {
            lo[size_t(a)] = std::min(lo[size_t(a)], p[i][size_t(a)]);
            hi[size_t(a)] = std::max(hi[size_t(a)], p[i][size_t(a)]);
          }
        bool hit = false;
        bool near = true;
        for (int a = 0; a < 3; ++a)
          near &=
            !(hi[size_t(a)] < loc.lower()[size_t(a)] || lo[size_t(a)] > loc.upper()[size_t(a)]);
        if (near)
        {
          for (int k = 0; k < 12 && !hit; ++k)
            hit = loc.segment_hits(p[kHexEdge[k][0]], p[kHexEdge[k][1]]);
          if (!hit)
            hit = loc.vertex_in_box(lo, hi);
        }
        cut[size_t(c)] = hit ? 1 : 0;
      }
    });
  for (uint8_t c : cut)
    R.intersected += c;
  if (R.intersected == 0)
    throw InvalidInputError("the surface does not cross any hex of the grid (it lies outside "
                            "the grid or entirely inside one hex)");
  prog(0.15);
  lap(R.seconds_mark);

  // (2) Flood fill the uncut hexes into connected groups; each group's side from one node.
  // The cells around each node (for the face neighbours and the manifold repair; released
  // after it) and the face neighbours (released once the interface is known).
  NodeCells inCells = node_cells(in);
  std::vector<int64_t> nbr = hex_face_neighbours(in, inCells);
  std::vector<uint8_t> side(size_t(nc), 0);
  {
    std::vector<int64_t> comp(size_t(nc), -1);
    int64_t ncomp = 0;
    std::vector<int64_t> stack;
    for (int64_t s = 0; s < nc; ++s)
    {
      if (cut[size_t(s)] || comp[size_t(s)] >= 0)
        continue;
      stack.push_back(s);
      comp[size_t(s)] = ncomp;
      std::vector<int64_t> members;
      while (!stack.empty())
      {
        const int64_t c = stack.back();
        stack.pop_back();
        members.push_back(c);
        for (int f = 0; f < 6; ++f)
        {
          const int64_t n = nbr[size_t(6 * c + f)];
          if (n >= 0 && !cut[size_t(n)] && comp[size_t(n)] < 0)
          {
            comp[size_t(n)] = ncomp;
            stack.push_back(n);
          }
        }
      }
      // Side of the group: a majority over up to five of its hexes (spread over the group) of
      // the winding number at the hex's centre (closed surfaces, either orientation; also
      // right for non-manifold ones) or of the side of the closest point's pseudo-normal (open
      // surfaces). One sample used to decide; a node next to a hole or a sliver could tip it.
      int votes1 = 0, votes = 0;
      const size_t nm = members.size();
      for (size_t k = 0; k < 5 && k < nm; ++k)
      {
        const size_t idx = nm <= 5 ? k : (k * (nm - 1)) / 4;
        const int64_t c = members[idx];
        V3 x{ 0, 0, 0 };
        for (int q = 0; q < 8; ++q)
          x = geom::add(x, geom::mul(point(in.points, in.cells[size_t(8 * c + q)]), 0.125));
        bool inside;
        if (R.closed_surface)
          inside = std::abs(loc.winding_number(x)) > 0.5;
        else
        {
          V3 n;
          const V3 q = loc.closest(x, nullptr, &n);
          inside = geom::dot(geom::sub(x, q), n) < 0;
        }
        votes1 += inside ? 1 : 0;
        ++votes;
      }
      const uint8_t sd = 2 * votes1 > votes ? 1 : 2;
      for (int64_t c : members)
        side[size_t(c)] = sd;
      ++ncomp;
    }
  }
  // (3) The cut hexes join the chosen side.
  const uint8_t band = P.intersected == HexSide::Side1 ? 1 : 2;
  const uint8_t other = band == 1 ? 2 : 1;
  for (int64_t c = 0; c < nc; ++c)
    if (cut[size_t(c)])
      side[size_t(c)] = band;
  cut = std::vector<uint8_t>();
  auto count_side = [&](uint8_t s) { return int64_t(std::count(side.begin(), side.end(), s)); };
  if (count_side(other) == 0)
    throw InvalidInputError(
      std::string("the grid is too coarse to resolve the surface: no hex lies "
                  "entirely on side ") +
      (other == 1 ? "1 (inside)" : "2 (outside)") + " of it; use smaller hexes or a larger grid");

  lap(R.seconds_sides);
  // Make the interface a manifold: where quads meet 3+ at an edge, or in several fans at a
  // vertex, move one hex from the other side to the band side, and repeat.
  const std::vector<int64_t>& ncOff = inCells.off;
  const std::vector<int64_t>& ncIds = inCells.ids;
  for (int round = 0; round < 1000; ++round)
  {
    const std::vector<Quad> quads = interface_quads(in, nbr, side);
    std::vector<std::pair<int64_t, int64_t>> badE;
    std::vector<int64_t> badV;
    nonmanifold(quads, badE, badV);
    if (badE.empty() && badV.empty())
      break;
    std::set<int64_t> flip;
    for (const auto& e : badE)
    {
      // Hexes around the edge: cells of both nodes.
      for (int64_t i = ncOff[size_t(e.first)]; i < ncOff[size_t(e.first + 1)]; ++i)
      {
        const int64_t c = ncIds[size_t(i)];
        if (side[size_t(c)] != other)
          continue;
        bool has = false;
        for (int k = 0; k < 8; ++k)
          has |= in.cells[size_t(8 * c + k)] == e.second;
        if (has)
        {
          flip.insert(c);
          break;
        }
      }
    }
    for (int64_t v : badV)
      for (int64_t i = ncOff[size_t(v)]; i < ncOff[size_t(v + 1)]; ++i)
      {
        const int64_t c = ncIds[size_t(i)];
        if (side[size_t(c)] == other)
        {
          flip.insert(c);
          break;
        }
      }
    if (flip.empty())
      break;
    for (int64_t c : flip)
      side[size_t(c)] = band;
    R.manifold_fixes += int64_t(flip.size());
    if (count_side(other) == 0)
      throw InvalidInputError(
        "the grid is too coarse to resolve the surface: making the hex interface a "
        "manifold consumed one side; use smaller hexes");
  }
  R.side1 = count_side(1);
  R.side2 = count_side(2);
  inCells = NodeCells();
  lap(R.seconds_manifold);
  const std::vector<Quad> quads = interface_quads(in, nbr, side);
  // The input hexes' materials in the output: relabelled by side (Labels), or by region.
  std::vector<int32_t> mat = in.material;
  if (mat.size() != size_t(nc))
    mat.assign(size_t(nc), 0);
  if (P.materials == LayerMaterials::Labels)
  {
    for (int64_t c = 0; c < nc; ++c)
    {
      if (side[size_t(c)] == 1 && P.side1_label >= 0)
        mat[size_t(c)] = P.side1_label;
      if (side[size_t(c)] == 2 && P.side2_label >= 0)
        mat[size_t(c)] = P.side2_label;
    }
  }
  else
    R.relabelled = relabel_by_region(nbr, side, mat);
  // Nodes that stay put in the improvement (with their side-1 copies): with Labels, the nodes
  // on the input's own interfaces (faces between different materials); with Regions, none of
  // these: the interfaces the surface replaces are released, and `held` gets the nodes on the
  // interfaces that remain (faces between two hexes of one side and different output
  // materials), which slide within them in the improvement (its classification: creases,
  // junctions and corners stay) and stay in the worst-cell pass (it moves nodes in any
  // direction). Pinning them instead left 71 hexes inverted in the head phantom at 56^3 (the
  // scalp's outer staircase and the brain's lie within the improvement's rings of the layers).
  std::vector<int64_t> earlier, held;
  for (int64_t c = 0; c < nc; ++c)
    for (int f = 0; f < 6; ++f)
    {
      const int64_t n = nbr[size_t(6 * c + f)];
      if (n <= c)
        continue;
      if (P.materials == LayerMaterials::Labels && in.material[size_t(n)] != in.material[size_t(c)])
        for (int k = 0; k < 4; ++k)
          earlier.push_back(in.cells[size_t(8 * c + kHexFace[f][k])]);
      if (P.materials == LayerMaterials::Regions && side[size_t(n)] == side[size_t(c)] &&
          mat[size_t(n)] != mat[size_t(c)])
        for (int k = 0; k < 4; ++k)
          held.push_back(in.cells[size_t(8 * c + kHexFace[f][k])]);
    }
  for (int64_t v : P.earlier_surface_nodes)
  {
    if (v < 0 || v >= in.point_count())
      throw InvalidInputError(
        "an earlier surface node id, " + std::to_string(v) + ", is not a node of the hex mesh");
    earlier.push_back(v);
  }
  nbr = std::vector<int64_t>();
  R.interface_quads = int64_t(quads.size());
  if (quads.empty())
    throw InvalidInputError("the two sides do not touch: no interface to insert layers along");
  {
    std::vector<std::pair<int64_t, int64_t>> badE;
    std::vector<int64_t> badV;
    nonmanifold(quads, badE, badV);
    if (!badE.empty() || !badV.empty())
      throw InvalidInputError(
        "the grid is too coarse to resolve the surface: the hex interface stays "
        "non-manifold near " +
        where(point(in.points, badE.empty() ? badV[0] : badE[0].first)));
    const Topo qt = quad_topology(quads);
    if (R.closed_surface &&
        (qt.boundary_edges != 0 || qt.components != stopo.components || qt.euler != stopo.euler))
    {
      std::ostringstream s;
      s << "the grid is too coarse to resolve the surface: the hex interface has " << qt.components
        << " component(s) and Euler characteristic " << qt.euler
        << (qt.boundary_edges ? " (open)" : "") << ", the surface " << stopo.components << " and "
        << stopo.euler;
      if (nonmanifoldSites > 0)
        s << " (its " << nonmanifoldSites
          << " non-manifold vertices resolved as the interface resolves them)";
      s << "; the surface is farthest from the interface near "
        << where(least_covered_point(in, quads, surface, loc))
        << "; use smaller hexes (thin parts or narrow gaps are lost at this size)";
      throw InvalidInputError(s.str());
    }
  }
  prog(0.3);

  // (4) Pull the sides apart and build two layers. Side-2 hexes keep the original node ids,
  // side-1 hexes get copies; a third copy goes onto the surface.
  const int64_t np0 = in.point_count();
  std::vector<int64_t> copy1(size_t(np0), -1), onS(size_t(np0), -1);
  std::vector<V3> nrm(size_t(np0), V3{ 0, 0, 0 });
  std::vector<double> edgeLen(size_t(np0), 0.0);
  std::vector<int> edgeCount(size_t(np0), 0);
  for (const Quad& q : quads)
  {
    V3 p[4];
    for (int k = 0; k < 4; ++k)
      p[k] = point(in.points, q.v[size_t(k)]);
    const V3 n = geom::cross(geom::sub(p[2], p[0]), geom::sub(p[3], p[1])); // 2 x area vector
    for (int k = 0; k < 4; ++k)
    {
      const int64_t v = q.v[size_t(k)];
      nrm[size_t(v)] = geom::add(nrm[size_t(v)], n);
      edgeLen[size_t(v)] +=
        geom::norm(geom::sub(p[(k + 1) % 4], p[k])) + geom::norm(geom::sub(p[(k + 3) % 4], p[k]));
      edgeCount[size_t(v)] += 2;
    }
  }
  LayerInsertionResult out;
  VolumeMesh& m = out.mesh;
  m.verts_per_cell = 8;
  m.points = in.points;
  std::vector<int64_t> ifaceNodes;
  for (int64_t v = 0; v < np0; ++v)
    if (edgeCount[size_t(v)] > 0)
      ifaceNodes.push_back(v);
  const int64_t ni = int64_t(ifaceNodes.size());
  m.points.resize(size_t(3 * (np0 + 2 * ni)));
  std::vector<V3> projected(static_cast<size_t>(ni)), place1(static_cast<size_t>(ni)),
    place2(static_cast<size_t>(ni));
  std::vector<double> moved(static_cast<size_t>(ni));
  // Which side of the surface a point is on, from its closest point's pseudo-normal: side 1
  // lies behind the normals, or in front of them for a closed surface oriented inwards.
  double orientation = 0;
  for (int64_t f = 0; f < surface.face_count(); ++f)
    orientation += geom::dot(point(surface.points, surface.faces[size_t(3 * f)]),
      geom::cross(point(surface.points, surface.faces[size_t(3 * f + 1)]),
        point(surface.points, surface.faces[size_t(3 * f + 2)])));
  const double side1Sign = R.closed_surface && orientation < 0 ? 1.0 : -1.0;
  // Pinches (non-manifold edges and vertices of a closed surface): the layers follow the band
  // side united with tubes of half a cell around them, a neck one cell wide (hex_layer_internal.h).
  Pinches pinches;
  if (R.closed_surface)
    pinches = find_pinches(surface);
  {
    double sum = 0, count = 0;
    for (int64_t v = 0; v < np0; ++v)
    {
      sum += edgeLen[size_t(v)];
      count += edgeCount[size_t(v)];
    }
    pinches.finish(kHexLayerNeckRadius * (count > 0 ? sum / count : 1.0));
  }
  R.pinch_edges = pinches.edges;
  R.pinch_vertices = pinches.vertices;
  R.neck_radius = pinches.empty() ? 0.0 : pinches.radius;
  // The side of the surface y is on (the pseudo-normal at y's closest point; the winding number
  // where that point is a pinch, whose pseudo-normal means nothing).
  auto surface_side = [&](const V3& y)
  {
    V3 nq;
    const V3 q = loc.closest(y, nullptr, &nq);
    if (!pinches.empty() && pinches.nearest(q, 1e-6 * pinches.radius) < kInfinity)
      return std::abs(loc.winding_number(y)) > 0.5 ? 1 : 2;
    return side1Sign * geom::dot(geom::sub(y, q), nq) > 0 ? 1 : 2;
  };
  // The same for the band side with the necks (a point within a tube is on the band side).
  auto on_side = [&](const V3& y, int want)
  {
    if (!pinches.empty() && pinches.nearest(y, pinches.radius) < pinches.radius)
      return want == band;
    return surface_side(y) == want;
  };
  const ProjectFn project = neck_projection(
    loc, pinches, [&](const V3& y) { return surface_side(y) == band; },
    band == 1 ? -side1Sign : side1Sign);
  std::vector<uint8_t> redirected(static_cast<size_t>(ni), 0);
  parallel_for(ni, 512,
    [&](int64_t b, int64_t e)
    {
      for (int64_t i = b; i < e; ++i)
      {
        const int64_t v = ifaceNodes[size_t(i)];
        const V3 x = point(in.points, v);
        V3 ns;
        const V3 p = project(x, &ns);
        const double h = edgeLen[size_t(v)] / double(edgeCount[size_t(v)]);
        projected[size_t(i)] = p;
        moved[size_t(i)] = geom::norm(geom::sub(p, x)) / h;
        // Each copy sits on its own side, d from the surface along the interface's normal; a
        // copy already that far on its side stays where it was. Where the interface's normal
        // leaves the copy's side (at a sharp edge of the surface, or across a thin part, the
        // staircase's normal can be up to ~55 degrees off the surface's), the copy goes along
        // the surface's normal instead, and nearer, until it lies on its own side: a copy on
        // the other side makes hexes that the improvement cannot untangle (it keeps the new
        // surface nodes on the surface).
        V3 n = nrm[size_t(v)];
        const double nl = geom::norm(n);
        n = nl > 0 ? geom::mul(n, 1.0 / nl) : V3{ 0, 0, 0 };
        const double nsl = geom::norm(ns);
        ns = nsl > 0 ? geom::mul(ns, -side1Sign / nsl) : n; // towards side 2
        const double along = geom::dot(geom::sub(x, p), n);
        for (int sd = 1; sd <= 2; ++sd)
        {
          const double sign = sd == 1 ? -1.0 : 1.0;
          V3& y = sd == 1 ? place1[size_t(i)] : place2[size_t(i)];
          const double d = P.offset * h;
          if (sign * along >= d)
          {
            y = x;
            continue;
          }
          y = geom::add(p, geom::mul(n, sign * d));
          if (on_side(y, sd))
            continue;
          redirected[size_t(i)] = 1;
          double t = d;
          for (int k = 0; k < 6; ++k, t *= 0.5)
          {
            y = geom::add(p, geom::mul(ns, sign * t));
            if (on_side(y, sd))
              break;
          }
        }
      }
    });
  for (uint8_t r : redirected)
    R.redirected_copies += r;
  for (int64_t i = 0; i < ni; ++i)
  {
    const int64_t v = ifaceNodes[size_t(i)];
    R.max_projection = std::max(R.max_projection, moved[size_t(i)]);
    const int64_t c1 = np0 + 2 * i, ps = np0 + 2 * i + 1;
    copy1[size_t(v)] = c1;
    onS[size_t(v)] = ps;
    const V3 p = projected[size_t(i)];
    const V3 x1 = place1[size_t(i)], x2 = place2[size_t(i)];
    for (int a = 0; a < 3; ++a)
    {
      m.points[size_t(3 * c1 + a)] = x1[size_t(a)];
      m.points[size_t(3 * ps + a)] = p[size_t(a)];
      m.points[size_t(3 * v + a)] = x2[size_t(a)];
    }
  }
  R.surface_nodes = ni;
  for (int64_t v : P.earlier_surface_nodes)
    if (copy1[size_t(v)] >= 0)
      throw InvalidInputError("the grid is too coarse to resolve the surface: it lies closer to "
                              "an earlier surface than the hexes resolve, near " +
                              where(point(in.points, v)) + "; use smaller hexes");
  // Materials: the sides' (above), then the layers take their side's hex's label. The arrays
  // are reserved for the layers (appending to a copy of the grid's cells doubled their
  // capacity: 64 bytes per grid hex for nothing).
  const size_t ncOut = size_t(nc) + 2 * quads.size();
  m.material.reserve(ncOut);
  m.material.assign(mat.begin(), mat.end());
  mat = std::vector<int32_t>();
  m.cells.reserve(8 * ncOut);
  m.cells.assign(in.cells.begin(), in.cells.end());
  for (int64_t c = 0; c < nc; ++c)
    if (side[size_t(c)] == 1)
      for (int k = 0; k < 8; ++k)
      {
        int64_t& v = m.cells[size_t(8 * c + k)];
        if (copy1[size_t(v)] >= 0)
          v = copy1[size_t(v)];
      }
  out.side.reserve(ncOut);
  out.side.assign(side.begin(), side.end());
  side = std::vector<uint8_t>();
  for (const Quad& q : quads)
  {
    // Side-1 layer: (side-1 copies, surface nodes); side-2 layer: (surface nodes, side-2 nodes).
    for (int k = 0; k < 4; ++k)
      m.cells.push_back(copy1[size_t(q.v[size_t(k)])]);
    for (int k = 0; k < 4; ++k)
      m.cells.push_back(onS[size_t(q.v[size_t(k)])]);
    const int32_t mat1 = m.material[size_t(q.cell1)], mat2 = m.material[size_t(q.cell2)];
    m.material.push_back(mat1);
    out.side.push_back(1);
    for (int k = 0; k < 4; ++k)
      m.cells.push_back(onS[size_t(q.v[size_t(k)])]);
    for (int k = 0; k < 4; ++k)
      m.cells.push_back(q.v[size_t(k)]);
    m.material.push_back(mat2);
    out.side.push_back(2);
  }
  out.on_surface.assign(size_t(m.point_count()), 0);
  for (int64_t i = 0; i < ni; ++i)
    out.on_surface[size_t(np0 + 2 * i + 1)] = 1;
  for (int64_t v : P.earlier_surface_nodes)
    out.on_surface[size_t(v)] = 1;
  R.inverted_before_improvement = count_inverted(m);
  prog(0.4);
  lap(R.seconds_layers);

  // (5) Improve around the new layers: untangle, then shape; the new surface nodes slide on
  // the surface; nodes on the input's own material interfaces stay put.
  if (P.improve)
  {
    ImproveParams ip;
    ip.method = ImproveMethod::Full;
    ip.iterations = P.iterations;
    ip.surface_nodes = SurfaceNodes::Slide;
    ip.project = project;
    // A mark per node of `list` and of its layer copy; the list is released.
    auto mark_with_copies = [&](std::vector<int64_t>& list)
    {
      std::vector<uint8_t> mark(static_cast<size_t>(m.point_count()), 0);
      for (int64_t v : list)
      {
        mark[size_t(v)] = 1;
        if (copy1[size_t(v)] >= 0)
          mark[size_t(copy1[size_t(v)])] = 1;
      }
      list = std::vector<int64_t>();
      return mark;
    };
    // Earlier interfaces: nodes on faces between different input materials.
    std::vector<uint8_t> pin = mark_with_copies(earlier);
    std::vector<uint8_t> hold = mark_with_copies(held);
    // The cells within `rings` node-rings of the layers, and the nodes that also belong to a
    // cell outside them (they stay, as nodes of cells outside the improved ones do).
    std::vector<uint8_t> inSet(static_cast<size_t>(m.cell_count()), 0);
    {
      const NodeCells around = node_cells(m);
      const std::vector<int64_t>& off = around.off;
      const std::vector<int64_t>& ids = around.ids;
      std::vector<int64_t> frontier;
      for (int64_t c = nc; c < m.cell_count(); ++c)
      {
        inSet[size_t(c)] = 1;
        frontier.push_back(c);
      }
      for (int r = 0; r < P.rings; ++r)
      {
        std::vector<int64_t> next;
        for (int64_t c : frontier)
          for (int k = 0; k < 8; ++k)
          {
            const int64_t v = m.cells[size_t(8 * c + k)];
            for (int64_t i = off[size_t(v)]; i < off[size_t(v + 1)]; ++i)
            {
              const int64_t d = ids[size_t(i)];
              if (!inSet[size_t(d)])
              {
                inSet[size_t(d)] = 1;
                next.push_back(d);
              }
            }
          }
        frontier.swap(next);
      }
      parallel_for(m.point_count(), 4096,
        [&](int64_t b, int64_t e)
        {
          for (int64_t v = b; v < e; ++v)
          {
            bool inside = false, outside = false;
            for (int64_t i = off[size_t(v)]; i < off[size_t(v + 1)]; ++i)
              (inSet[size_t(ids[size_t(i)])] ? inside : outside) = true;
            if (inside && outside)
              pin[size_t(v)] = 1;
          }
        });
    }
    // The improvement and the worst-cell pass work on these cells alone, copied out with their
    // nodes (both in their order in the mesh, so the node colouring is the one the whole mesh
    // would give) and copied back: their state is then that of the band along the surface,
    // not of the whole grid (the improver's node-cell and neighbour lists, face records and
    // caches were most of the ~1 kB per grid hex at the peak).
    std::vector<int64_t> subOf(static_cast<size_t>(m.point_count()), -1);
    VolumeMesh sub;
    sub.verts_per_cell = 8;
    std::vector<int64_t> nodeOf; // sub-mesh node -> node of m
    {
      int64_t ncSub = 0;
      for (uint8_t x : inSet)
        ncSub += x;
      sub.cells.reserve(size_t(8 * ncSub));
      sub.material.reserve(size_t(ncSub));
      for (int64_t c = 0; c < m.cell_count(); ++c)
        if (inSet[size_t(c)])
          for (int k = 0; k < 8; ++k)
            subOf[size_t(m.cells[size_t(8 * c + k)])] = -2; // used
      for (int64_t v = 0; v < m.point_count(); ++v)
        if (subOf[size_t(v)] == -2)
        {
          subOf[size_t(v)] = int64_t(nodeOf.size());
          nodeOf.push_back(v);
        }
      for (int64_t c = 0; c < m.cell_count(); ++c)
        if (inSet[size_t(c)])
        {
          for (int k = 0; k < 8; ++k)
            sub.cells.push_back(subOf[size_t(m.cells[size_t(8 * c + k)])]);
          sub.material.push_back(m.material[size_t(c)]);
        }
      sub.points.resize(3 * nodeOf.size());
      for (size_t k = 0; k < nodeOf.size(); ++k)
        for (int a = 0; a < 3; ++a)
          sub.points[3 * k + size_t(a)] = m.points[size_t(3 * nodeOf[k] + a)];
    }
    inSet = std::vector<uint8_t>();
    std::vector<uint8_t> subOnSurface(nodeOf.size(), 0);
    for (size_t k = 0; k < nodeOf.size(); ++k)
    {
      const int64_t v = nodeOf[k];
      if (pin[size_t(v)])
        ip.pinned.push_back(int64_t(k));
      if (out.on_surface[size_t(v)])
      {
        ip.projected.push_back(int64_t(k));
        subOnSurface[k] = 1;
      }
    }
    std::vector<int64_t> stay = ip.pinned;
    for (size_t k = 0; k < nodeOf.size(); ++k)
      if (hold[size_t(nodeOf[k])] && !pin[size_t(nodeOf[k])] && !subOnSurface[k])
        stay.push_back(int64_t(k));
    std::sort(stay.begin(), stay.end());
    pin = std::vector<uint8_t>();
    hold = std::vector<uint8_t>();
    subOf = std::vector<int64_t>();
    sub = improve_mesh(sub, ip, &R.improve, prog.sub(0.4, 0.95));
    lap(R.seconds_improve);
    std::vector<int64_t> all(static_cast<size_t>(sub.cell_count()));
    for (int64_t c = 0; c < sub.cell_count(); ++c)
      all[size_t(c)] = c;
    R.min_scaled_jacobian = worst_cell_pass(
      sub, all, stay, subOnSurface, project, P.target_scaled_jacobian, R.worst_cell_moves);
    for (size_t k = 0; k < nodeOf.size(); ++k)
      for (int a = 0; a < 3; ++a)
        m.points[size_t(3 * nodeOf[k] + a)] = sub.points[3 * k + size_t(a)];
    lap(R.seconds_worst_cells);
  }
  // Surface nodes on a neck (off the surface): marked 2 in on_surface, counted, the farthest
  // measured.
  {
    const double tol = 1e-9 * geom::norm(geom::sub(loc.upper(), loc.lower()));
    for (int64_t i = 0; i < ni && !pinches.empty(); ++i)
    {
      const int64_t v = np0 + 2 * i + 1;
      const V3 y = point(m.points, v);
      const double d = geom::norm(geom::sub(y, loc.closest(y)));
      if (d > tol)
      {
        out.on_surface[size_t(v)] = 2;
        ++R.neck_nodes;
        R.max_neck_offset = std::max(R.max_neck_offset, d);
      }
    }
  }
  // Hexes that stay inverted mean the grid cannot follow the surface there.
  {
    // Per chunk of cells (in parallel): how many, and the first.
    const int64_t grain = 8192;
    std::vector<std::pair<int64_t, int64_t>> per(
      size_t((m.cell_count() + grain - 1) / grain), { 0, -1 });
    parallel_for(m.cell_count(), grain,
      [&](int64_t b, int64_t e)
      {
        auto& r = per[size_t(b / grain)];
        for (int64_t c = b; c < e; ++c)
        {
          double p[8][3];
          for (int k = 0; k < 8; ++k)
            for (int a = 0; a < 3; ++a)
              p[k][a] = m.points[size_t(3 * m.cells[size_t(8 * c + k)] + a)];
          if (!(hex_mean_ratio(p) > 0))
          {
            ++r.first;
            if (r.second < 0)
              r.second = c;
          }
        }
      });
    int64_t bad = -1, count = 0;
    for (const auto& r : per)
    {
      count += r.first;
      if (bad < 0)
        bad = r.second;
    }
    R.inverted_after = count;
    if (count > 0 && P.improve)
    {
      V3 ctr{ 0, 0, 0 };
      for (int k = 0; k < 8; ++k)
        ctr = geom::add(ctr, geom::mul(point(m.points, m.cells[size_t(8 * bad + k)]), 0.125));
      throw InvalidInputError(
        "the grid is too coarse to follow the surface: " + std::to_string(count) +
        " hexes stay inverted after improvement, e.g. near " + where(ctr) + "; use smaller hexes");
    }
  }
  // (6) Keep one side or both.
  if (P.keep != KeepSides::Both)
  {
    const uint8_t want = P.keep == KeepSides::Side1 ? 1 : 2;
    VolumeMesh k;
    k.verts_per_cell = 8;
    std::vector<int64_t> remap(static_cast<size_t>(m.point_count()), -1);
    std::vector<uint8_t> side2, onS2;
    for (int64_t c = 0; c < m.cell_count(); ++c)
    {
      if (out.side[size_t(c)] != want)
        continue;
      for (int i = 0; i < 8; ++i)
      {
        const int64_t v = m.cells[size_t(8 * c + i)];
        if (remap[size_t(v)] < 0)
        {
          remap[size_t(v)] = k.point_count();
          k.points.insert(k.points.end(), m.points.begin() + 3 * v, m.points.begin() + 3 * v + 3);
          onS2.push_back(out.on_surface[size_t(v)]);
        }
        k.cells.push_back(remap[size_t(v)]);
      }
      k.material.push_back(m.material[size_t(c)]);
      side2.push_back(want);
    }
    m = std::move(k);
    out.side.swap(side2);
    out.on_surface.swap(onS2);
  }
  prog(1.0);
  return out;
}
} // namespace biomesh

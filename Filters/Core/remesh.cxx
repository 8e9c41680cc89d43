#include "remesh.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "errors.h"
#include "memory_budget.h"
#include "parallel.h"
#include "surface_adjacency.h"
#include "surface_check.h"
#include "surface_features.h"
#include "surface_topology.h"
#include "triangle_geometry.h"
#include "triangle_locator.h"

namespace biomesh
{
namespace
{
using V3 = std::array<double, 3>;
using Pair = std::pair<int32_t, int32_t>;

using geom::add;
using geom::cross;
using geom::dot;
using geom::mul;
using geom::norm;
using geom::sub;

// The working mesh: faces die (first id -1) and vertices are appended within a pass; both are
// compacted between passes.
struct Work
{
  std::vector<V3> P;
  std::vector<uint8_t> fixed;  // input corners and pinned vertices: never removed or moved
  std::vector<uint8_t> frozen; // operations there made triangles intersect
  std::vector<double> target;  // local target edge length
  std::vector<std::array<int64_t, 2>> parent; // for vertices made by a split in this pass
  std::vector<std::array<int64_t, 3>> T;
  std::vector<Pair> M;

  int64_t nv() const { return int64_t(P.size()); }
  int64_t nf() const { return int64_t(T.size()); }
  bool alive(int64_t f) const { return T[size_t(f)][0] >= 0; }
};

SurfaceMesh to_surface(const Work& w, std::vector<int64_t>* faceOf = nullptr)
{
  SurfaceMesh s;
  s.verts_per_face = 3;
  s.points.resize(3 * w.P.size());
  for (size_t i = 0; i < w.P.size(); ++i)
    for (int a = 0; a < 3; ++a)
      s.points[3 * i + size_t(a)] = w.P[i][size_t(a)];
  for (int64_t f = 0; f < w.nf(); ++f)
  {
    if (!w.alive(f))
      continue;
    for (int i = 0; i < 3; ++i)
      s.faces.push_back(w.T[size_t(f)][size_t(i)]);
    s.materials.push_back(w.M[size_t(f)].first);
    s.materials.push_back(w.M[size_t(f)].second);
    if (faceOf)
      faceOf->push_back(f);
  }
  return s;
}

// Drops dead faces and unused vertices.
void compact(Work& w)
{
  std::vector<int64_t> map(w.P.size(), -1);
  Work c;
  for (int64_t f = 0; f < w.nf(); ++f)
  {
    if (!w.alive(f))
      continue;
    std::array<int64_t, 3> t{};
    for (int i = 0; i < 3; ++i)
    {
      const int64_t v = w.T[size_t(f)][size_t(i)];
      if (map[size_t(v)] < 0)
      {
        map[size_t(v)] = c.nv();
        c.P.push_back(w.P[size_t(v)]);
        c.fixed.push_back(w.fixed[size_t(v)]);
        c.frozen.push_back(w.frozen[size_t(v)]);
        c.target.push_back(w.target[size_t(v)]);
      }
      t[size_t(i)] = map[size_t(v)];
    }
    c.T.push_back(t);
    c.M.push_back(w.M[size_t(f)]);
  }
  c.parent.assign(c.P.size(), { -1, -1 });
  w = std::move(c);
}

// Adjacency of the live faces: faces per vertex, neighbours per vertex (sorted), faces per
// edge, all in flat CSR arrays (rebuilt every pass).
struct Span
{
  const int64_t* b = nullptr;
  const int64_t* e = nullptr;
  const int64_t* begin() const { return b; }
  const int64_t* end() const { return e; }
  size_t size() const { return size_t(e - b); }
  bool empty() const { return b == e; }
  int64_t operator[](size_t i) const { return b[i]; }
};

struct CSR
{
  std::vector<int64_t> off, ids;
  Span operator[](size_t i) const { return { ids.data() + off[i], ids.data() + off[i + 1] }; }
};

// The live faces' edges (surface_adjacency) iterated as ((a, b), faces).
struct EdgeFaces
{
  SurfaceAdjacency adj;
  Span faces(size_t e) const
  {
    return { adj.faces.data() + adj.offsets[e], adj.faces.data() + adj.offsets[e + 1] };
  }
  struct Iterator
  {
    const EdgeFaces* E;
    size_t i;
    std::pair<std::pair<int64_t, int64_t>, Span> operator*() const
    {
      return { { E->adj.edges[i][0], E->adj.edges[i][1] }, E->faces(i) };
    }
    Iterator& operator++()
    {
      ++i;
      return *this;
    }
    bool operator!=(const Iterator& o) const { return i != o.i; }
  };
  Iterator begin() const { return { this, 0 }; }
  Iterator end() const { return { this, adj.edges.size() }; }
  Span at(const std::pair<int64_t, int64_t>& e) const
  {
    const int64_t k = adj.find(e.first, e.second);
    return k < 0 ? Span{} : faces(size_t(k));
  }
};

struct Adjacency
{
  CSR vf, vv;
  EdgeFaces ef;
  explicit Adjacency(const Work& w)
  {
    const size_t nv = w.P.size();
    vf.off.assign(nv + 1, 0);
    std::vector<uint8_t> dead(size_t(w.nf()), 0);
    for (int64_t f = 0; f < w.nf(); ++f)
    {
      if (!w.alive(f))
      {
        dead[size_t(f)] = 1;
        continue;
      }
      for (int i = 0; i < 3; ++i)
        ++vf.off[size_t(w.T[size_t(f)][size_t(i)] + 1)];
    }
    for (size_t v = 0; v < nv; ++v)
      vf.off[v + 1] += vf.off[v];
    vf.ids.resize(size_t(vf.off.back()));
    {
      std::vector<int64_t> fill(vf.off.begin(), vf.off.end() - 1);
      for (int64_t f = 0; f < w.nf(); ++f)
        if (w.alive(f))
          for (int i = 0; i < 3; ++i)
          {
            const int64_t a = w.T[size_t(f)][size_t(i)];
            vf.ids[size_t(fill[size_t(a)]++)] = f;
          }
    }
    // The live faces have no repeated vertex (the input is checked, splits, collapses and
    // flips make none), so the adjacency's dropping of zero-length edges changes nothing.
    static_assert(sizeof(std::array<int64_t, 3>) == 3 * sizeof(int64_t), "faces as runs of ids");
    SurfaceAdjacencyOptions o;
    o.skip = &dead;
    ef.adj = surface_adjacency(w.T.empty() ? nullptr : w.T[0].data(), w.nf(), 3, o);
    // Neighbours: edges are sorted by (a, b), so each vertex's list comes out sorted.
    vv.off.assign(nv + 1, 0);
    for (const auto& e : ef.adj.edges)
    {
      ++vv.off[size_t(e[0] + 1)];
      ++vv.off[size_t(e[1] + 1)];
    }
    for (size_t v = 0; v < nv; ++v)
      vv.off[v + 1] += vv.off[v];
    vv.ids.resize(size_t(vv.off.back()));
    std::vector<int64_t> fill(vv.off.begin(), vv.off.end() - 1);
    for (const auto& e : ef.adj.edges)
    {
      vv.ids[size_t(fill[size_t(e[0])]++)] = e[1];
      vv.ids[size_t(fill[size_t(e[1])]++)] = e[0];
    }
  }
  bool has_edge(int64_t a, int64_t b) const
  {
    const Span n = vv[size_t(a)];
    return std::binary_search(n.begin(), n.end(), b);
  }
};

// A sheet edge: exactly two faces, the same pair, used in opposite directions.
template <typename Faces>
bool sheet_edge(const Work& w, const Faces& faces, int64_t a, int64_t b)
{
  if (faces.size() != 2 || w.M[size_t(faces[0])] != w.M[size_t(faces[1])])
    return false;
  auto dir = [&](int64_t f)
  {
    const auto& t = w.T[size_t(f)];
    for (int i = 0; i < 3; ++i)
      if (t[size_t(i)] == a && t[size_t((i + 1) % 3)] == b)
        return 1;
    return -1;
  };
  return dir(faces[0]) != dir(faces[1]);
}

int64_t opposite(const Work& w, int64_t f, int64_t a, int64_t b)
{
  for (int64_t v : w.T[size_t(f)])
    if (v != a && v != b)
      return v;
  return -1;
}

V3 face_normal(const V3& a, const V3& b, const V3& c)
{
  return cross(sub(b, a), sub(c, a));
}

double min_angle_deg(const V3& a, const V3& b, const V3& c)
{
  const V3 p[3] = { a, b, c };
  double best = 180;
  for (int i = 0; i < 3; ++i)
  {
    const V3 u = sub(p[(i + 1) % 3], p[i]), v = sub(p[(i + 2) % 3], p[i]);
    best = std::min(best, std::atan2(norm(cross(u, v)), dot(u, v)) * 180.0 / M_PI);
  }
  return best;
}

// Reference geometry: the input's sheets (one locator per material pair) and junction
// curves (segments per signature: the sorted set of pairs around the curve's edges).
struct Reference
{
  std::map<Pair, std::unique_ptr<SurfaceMesh>> sheetMesh;
  std::map<Pair, std::unique_ptr<TriangleLocator>> sheet;
  std::map<std::vector<Pair>, std::vector<std::array<V3, 2>>> curve;

  V3 project_sheet(const Pair& p, const V3& x) const
  {
    auto it = sheet.find(p);
    return it == sheet.end() ? x : it->second->closest(x);
  }
  V3 project_curve(const std::vector<Pair>& sig, const V3& x) const
  {
    auto it = curve.find(sig);
    if (it == curve.end())
      return x;
    double best = std::numeric_limits<double>::infinity();
    V3 bp = x;
    for (const auto& s : it->second)
    {
      const V3 q = geom::closest_point_on_segment(x, s[0], s[1]);
      const double dd = dot(sub(q, x), sub(q, x));
      if (dd < best)
      {
        best = dd;
        bp = q;
      }
    }
    return bp;
  }
};

template <typename Faces>
std::vector<Pair> signature(const Work& w, const Faces& faces)
{
  std::vector<Pair> s;
  for (int64_t f : faces)
    s.push_back(w.M[size_t(f)]);
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  return s;
}

struct VertexInfo
{
  std::vector<VertexKind> kind;
  std::vector<Pair> pair;                       // sheet vertices
  std::vector<std::vector<Pair>> sig;           // curve vertices
  std::vector<std::array<int64_t, 2>> curveNbr; // curve vertices
  std::vector<int64_t> tipNbr; // the other end of a tip's only feature edge, else -1
};

VertexInfo classify(const Work& w, const Adjacency& A)
{
  VertexInfo I;
  const size_t n = w.P.size();
  I.kind.assign(n, VertexKind::Sheet);
  I.pair.assign(n, { 0, 0 });
  I.sig.assign(n, {});
  I.curveNbr.assign(n, { -1, -1 });
  I.tipNbr.assign(n, -1);
  std::vector<int> features(n, 0);
  std::vector<std::vector<int64_t>> featureNbr(n);
  for (const auto& [e, faces] : A.ef)
  {
    if (sheet_edge(w, faces, e.first, e.second))
      continue;
    for (int64_t v : { e.first, e.second })
    {
      ++features[size_t(v)];
      featureNbr[size_t(v)].push_back(v == e.first ? e.second : e.first);
      if (I.sig[size_t(v)].empty())
        I.sig[size_t(v)] = signature(w, faces);
    }
  }
  for (size_t v = 0; v < n; ++v)
  {
    if (A.vf[v].empty())
    {
      I.kind[v] = VertexKind::Corner;
      continue;
    }
    if (features[v] == 0)
    {
      // One disk of faces of one pair: the faces' edges around v form one cycle.
      I.pair[v] = w.M[size_t(A.vf[v][0])];
      bool one = true;
      for (int64_t f : A.vf[v])
        one &= w.M[size_t(f)] == I.pair[v];
      if (!one || A.vv[v].size() != A.vf[v].size())
        I.kind[v] = VertexKind::Corner;
    }
    else if (features[v] == 2)
    {
      I.kind[v] = VertexKind::Curve;
      I.curveNbr[v] = { featureNbr[v][0], featureNbr[v][1] };
    }
    else
    {
      I.kind[v] = VertexKind::Corner;
      if (features[v] == 1)
        I.tipNbr[v] = featureNbr[v][0];
    }
    if (w.fixed[v])
      I.kind[v] = VertexKind::Corner;
  }
  return I;
}

double edge_target(const Work& w, int64_t a, int64_t b)
{
  return 0.5 * (w.target[size_t(a)] + w.target[size_t(b)]);
}

double length(const Work& w, int64_t a, int64_t b)
{
  return norm(sub(w.P[size_t(a)], w.P[size_t(b)]));
}

V3 vertex_normal(const Work& w, const Adjacency& A, int64_t v)
{
  V3 n{ 0, 0, 0 };
  for (int64_t f : A.vf[size_t(v)])
  {
    const auto& t = w.T[size_t(f)];
    n = add(n, face_normal(w.P[size_t(t[0])], w.P[size_t(t[1])], w.P[size_t(t[2])]));
  }
  const double l = norm(n);
  return l > 0 ? mul(n, 1.0 / l) : n;
}

// ---- passes -------------------------------------------------------------------------------
int64_t split_pass(Work& w, const Reference& ref)
{
  const Adjacency A(w);
  std::vector<std::tuple<double, int64_t, int64_t>> longEdges;
  for (const auto& [e, faces] : A.ef)
  {
    if (w.frozen[size_t(e.first)] || w.frozen[size_t(e.second)])
      continue;
    const double l = length(w, e.first, e.second);
    if (l > 4.0 / 3.0 * edge_target(w, e.first, e.second))
      longEdges.emplace_back(-l, e.first, e.second);
  }
  std::sort(longEdges.begin(), longEdges.end());
  std::vector<char> used(size_t(w.nf()), 0);
  int64_t splits = 0;
  for (const auto& [negl, a, b] : longEdges)
  {
    const Span faces = A.ef.at({ a, b });
    bool free = true;
    for (int64_t f : faces)
      free &= !used[size_t(f)];
    if (!free)
      continue;
    V3 m = mul(add(w.P[size_t(a)], w.P[size_t(b)]), 0.5);
    if (sheet_edge(w, faces, a, b))
      m = ref.project_sheet(w.M[size_t(faces[0])], m);
    else
      m = ref.project_curve(signature(w, faces), m);
    const int64_t mv = w.nv();
    w.P.push_back(m);
    w.fixed.push_back(0);
    w.frozen.push_back(0);
    w.target.push_back(edge_target(w, a, b));
    w.parent.push_back({ a, b });
    for (int64_t f : faces)
    {
      auto t = w.T[size_t(f)];
      int i = 0;
      while (!((t[size_t(i)] == a && t[size_t((i + 1) % 3)] == b) ||
               (t[size_t(i)] == b && t[size_t((i + 1) % 3)] == a)))
        ++i;
      const int64_t u = t[size_t(i)], x = t[size_t((i + 1) % 3)], c = t[size_t((i + 2) % 3)];
      w.T[size_t(f)] = { u, mv, c };
      w.T.push_back({ mv, x, c });
      w.M.push_back(w.M[size_t(f)]);
      used[size_t(f)] = 1;
      used.push_back(1);
    }
    ++splits;
  }
  return splits;
}

int64_t collapse_pass(Work& w, const Reference& ref)
{
  const Adjacency A(w);
  const VertexInfo I = classify(w, A);
  std::vector<std::tuple<double, int64_t, int64_t>> shortEdges;
  for (const auto& [e, faces] : A.ef)
  {
    const double l = length(w, e.first, e.second);
    if (l < 0.8 * edge_target(w, e.first, e.second))
      shortEdges.emplace_back(l, e.first, e.second);
  }
  std::sort(shortEdges.begin(), shortEdges.end());
  std::vector<char> touched(size_t(w.nv()), 0);
  int64_t collapses = 0;
  for (const auto& [l, a, b] : shortEdges)
  {
    if (touched[size_t(a)] || touched[size_t(b)] || w.frozen[size_t(a)] || w.frozen[size_t(b)])
      continue;
    const Span faces = A.ef.at({ a, b });
    const bool sheetEdge = sheet_edge(w, faces, a, b);
    const VertexKind ka = I.kind[size_t(a)], kb = I.kind[size_t(b)];
    int64_t r = -1, k = -1; // removed, kept
    V3 pos{};
    if (sheetEdge)
    {
      if (ka == VertexKind::Sheet && kb == VertexKind::Sheet)
      {
        r = b;
        k = a;
        pos = ref.project_sheet(I.pair[size_t(a)], mul(add(w.P[size_t(a)], w.P[size_t(b)]), 0.5));
      }
      else if (kb == VertexKind::Sheet)
      {
        r = b;
        k = a;
        pos = w.P[size_t(a)];
      }
      else if (ka == VertexKind::Sheet)
      {
        r = a;
        k = b;
        pos = w.P[size_t(b)];
      }
      else
        continue; // a chord between two curves: collapsing it would pinch the sheet
    }
    else
    {
      // Along a junction curve: the removed vertex must be a curve vertex of this edge.
      if (kb == VertexKind::Curve &&
          (I.curveNbr[size_t(b)][0] == a || I.curveNbr[size_t(b)][1] == a))
      {
        r = b;
        k = a;
      }
      else if (ka == VertexKind::Curve &&
               (I.curveNbr[size_t(a)][0] == b || I.curveNbr[size_t(a)][1] == b))
      {
        r = a;
        k = b;
      }
      // The tip of a junction curve (its only feature edge is this one; e.g. where two sheets
      // touch along a voxel edge beyond the end of a third) may retract into its neighbour:
      // a short dangling curve edge would stay as a needle of the tet mesh.
      else if (I.tipNbr[size_t(b)] == a && !w.fixed[size_t(b)])
      {
        r = b;
        k = a;
      }
      else if (I.tipNbr[size_t(a)] == b && !w.fixed[size_t(a)])
      {
        r = a;
        k = b;
      }
      else
        continue;
      if (I.tipNbr[size_t(r)] >= 0)
        pos = w.P[size_t(k)];
      else if (I.kind[size_t(k)] == VertexKind::Curve && !w.fixed[size_t(k)])
        pos = ref.project_curve(I.sig[size_t(r)], mul(add(w.P[size_t(a)], w.P[size_t(b)]), 0.5));
      else
        pos = w.P[size_t(k)];
    }
    // Link condition: the common neighbours are exactly the opposite vertices of the edge.
    std::vector<int64_t> opp, common;
    for (int64_t f : faces)
      opp.push_back(opposite(w, f, a, b));
    std::sort(opp.begin(), opp.end());
    opp.erase(std::unique(opp.begin(), opp.end()), opp.end());
    std::set_intersection(A.vv[size_t(a)].begin(), A.vv[size_t(a)].end(), A.vv[size_t(b)].begin(),
      A.vv[size_t(b)].end(), std::back_inserter(common));
    if (common != opp || opp.size() != faces.size())
      continue;
    // No new long edges, no flipped or needle triangles.
    bool ok = true;
    for (int64_t v : { a, b })
      for (int64_t n : A.vv[size_t(v)])
        if (n != a && n != b && norm(sub(pos, w.P[size_t(n)])) > 4.0 / 3.0 * edge_target(w, k, n))
          ok = false;
    for (int64_t v : { a, b })
      for (int64_t f : A.vf[size_t(v)])
      {
        if (!ok)
          break;
        const auto& t = w.T[size_t(f)];
        if ((t[0] == a || t[1] == a || t[2] == a) && (t[0] == b || t[1] == b || t[2] == b))
          continue;
        V3 p[3], q[3];
        for (int i = 0; i < 3; ++i)
        {
          p[i] = w.P[size_t(t[size_t(i)])];
          q[i] = (t[size_t(i)] == a || t[size_t(i)] == b) ? pos : p[i];
        }
        const V3 n0 = face_normal(p[0], p[1], p[2]), n1 = face_normal(q[0], q[1], q[2]);
        const double l0 = norm(n0), l1 = norm(n1);
        if (!(l1 > 0) || dot(n0, n1) < 0.7 * l0 * l1 || min_angle_deg(q[0], q[1], q[2]) < 10.0)
          ok = false;
      }
    if (!ok)
      continue;
    for (int64_t f : faces)
      w.T[size_t(f)][0] = -1;
    for (int64_t f : A.vf[size_t(r)])
    {
      if (!w.alive(f))
        continue;
      for (auto& v : w.T[size_t(f)])
        if (v == r)
          v = k;
    }
    w.P[size_t(k)] = pos;
    touched[size_t(a)] = touched[size_t(b)] = 1;
    for (int64_t v : { a, b })
      for (int64_t n : A.vv[size_t(v)])
        touched[size_t(n)] = 1;
    ++collapses;
  }
  return collapses;
}

// A flippable sheet edge ab: its faces f1 (using a->b) and f2, their opposite vertices c and
// d; false when the edge is not a sheet edge, cd exists already, or a vertex is touched or
// frozen.
struct FlipCandidate
{
  int64_t f1, f2, c, d;
};

bool flip_candidate(const Work& w, const Adjacency& A, const Span& faces, int64_t a, int64_t b,
  const std::vector<char>& touched, FlipCandidate& k)
{
  if (!sheet_edge(w, faces, a, b))
    return false;
  k.f1 = faces[0];
  k.f2 = faces[1];
  const auto& t = w.T[size_t(k.f1)];
  bool ab = false;
  for (int i = 0; i < 3; ++i)
    ab |= t[size_t(i)] == a && t[size_t((i + 1) % 3)] == b;
  if (!ab)
    std::swap(k.f1, k.f2);
  k.c = opposite(w, k.f1, a, b);
  k.d = opposite(w, k.f2, a, b);
  if (k.c == k.d || A.has_edge(k.c, k.d))
    return false;
  for (int64_t v : { a, b, k.c, k.d })
    if (touched[size_t(v)] || w.frozen[size_t(v)])
      return false;
  return true;
}

// The two new triangles (c,a,d), (d,b,c) stay within ~37 degrees of the old pair's mean normal.
bool flip_keeps_shape(const V3& pa, const V3& pb, const V3& pc, const V3& pd)
{
  const V3 n1 = face_normal(pa, pb, pc), n2 = face_normal(pb, pa, pd);
  const V3 m1 = face_normal(pc, pa, pd), m2 = face_normal(pd, pb, pc);
  const V3 navg =
    add(mul(n1, 1.0 / std::max(norm(n1), 1e-300)), mul(n2, 1.0 / std::max(norm(n2), 1e-300)));
  const double nl = norm(navg);
  return nl > 0 && dot(m1, navg) >= 0.8 * norm(m1) * nl && dot(m2, navg) >= 0.8 * norm(m2) * nl;
}

int64_t flip_pass(Work& w)
{
  const Adjacency A(w);
  const VertexInfo I = classify(w, A);
  std::vector<int> valence(size_t(w.nv()));
  for (int64_t v = 0; v < w.nv(); ++v)
    valence[size_t(v)] = int(A.vv[size_t(v)].size());
  auto dev = [&](int64_t v, int val)
  { return I.kind[size_t(v)] == VertexKind::Sheet ? std::abs(val - 6) : 0; };
  std::vector<char> touched(size_t(w.nv()), 0);
  int64_t flips = 0;
  for (const auto& [e, faces] : A.ef)
  {
    const int64_t a = e.first, b = e.second;
    FlipCandidate k;
    if (!flip_candidate(w, A, faces, a, b, touched, k))
      continue;
    const int64_t f1 = k.f1, f2 = k.f2, c = k.c, d = k.d;
    const int before = dev(a, valence[size_t(a)]) + dev(b, valence[size_t(b)]) +
                       dev(c, valence[size_t(c)]) + dev(d, valence[size_t(d)]);
    const int after = dev(a, valence[size_t(a)] - 1) + dev(b, valence[size_t(b)] - 1) +
                      dev(c, valence[size_t(c)] + 1) + dev(d, valence[size_t(d)] + 1);
    if (after >= before)
      continue;
    const V3 &pa = w.P[size_t(a)], &pb = w.P[size_t(b)], &pc = w.P[size_t(c)], &pd = w.P[size_t(d)];
    if (!flip_keeps_shape(pa, pb, pc, pd))
      continue; // the edge bends too much: a flip would change the shape
    const double oldMin = std::min(min_angle_deg(pa, pb, pc), min_angle_deg(pb, pa, pd));
    const double newMin = std::min(min_angle_deg(pc, pa, pd), min_angle_deg(pd, pb, pc));
    if (newMin < std::min(oldMin, 20.0))
      continue;
    w.T[size_t(f1)] = { c, a, d };
    w.T[size_t(f2)] = { d, b, c };
    --valence[size_t(a)];
    --valence[size_t(b)];
    ++valence[size_t(c)];
    ++valence[size_t(d)];
    touched[size_t(a)] = touched[size_t(b)] = touched[size_t(c)] = touched[size_t(d)] = 1;
    ++flips;
  }
  return flips;
}

// Flips sheet edges where that raises the smaller minimum angle of the two triangles (the
// Delaunay criterion on the surface), with the same bend guard as the valence flips.
int64_t angle_flip_pass(Work& w)
{
  const Adjacency A(w);
  std::vector<char> touched(size_t(w.nv()), 0);
  int64_t flips = 0;
  for (const auto& [e, faces] : A.ef)
  {
    const int64_t a = e.first, b = e.second;
    FlipCandidate k;
    if (!flip_candidate(w, A, faces, a, b, touched, k))
      continue;
    const int64_t f1 = k.f1, f2 = k.f2, c = k.c, d = k.d;
    const V3 &pa = w.P[size_t(a)], &pb = w.P[size_t(b)], &pc = w.P[size_t(c)], &pd = w.P[size_t(d)];
    const double oldMin = std::min(min_angle_deg(pa, pb, pc), min_angle_deg(pb, pa, pd));
    const double newMin = std::min(min_angle_deg(pc, pa, pd), min_angle_deg(pd, pb, pc));
    if (newMin <= oldMin + 1.0 || !flip_keeps_shape(pa, pb, pc, pd))
      continue;
    w.T[size_t(f1)] = { c, a, d };
    w.T[size_t(f2)] = { d, b, c };
    touched[size_t(a)] = touched[size_t(b)] = touched[size_t(c)] = touched[size_t(d)] = 1;
    ++flips;
  }
  return flips;
}

void relax_pass(Work& w, const Reference& ref)
{
  const Adjacency A(w);
  const VertexInfo I = classify(w, A);
  std::vector<V3> next = w.P;
  parallel_for(w.nv(), 2048,
    [&](int64_t b, int64_t e)
    {
      for (int64_t v = b; v < e; ++v)
      {
        if (w.frozen[size_t(v)] || w.fixed[size_t(v)] || A.vf[size_t(v)].empty())
          continue;
        const VertexKind k = I.kind[size_t(v)];
        if (k == VertexKind::Sheet)
        {
          // Area-weighted centroid of the 1-ring's face centroids, moved tangentially.
          V3 q{ 0, 0, 0 };
          double area = 0;
          for (int64_t f : A.vf[size_t(v)])
          {
            const auto& t = w.T[size_t(f)];
            const V3 &p0 = w.P[size_t(t[0])], &p1 = w.P[size_t(t[1])], &p2 = w.P[size_t(t[2])];
            const double ar = 0.5 * norm(face_normal(p0, p1, p2));
            q = add(q, mul(add(add(p0, p1), p2), ar / 3.0));
            area += ar;
          }
          if (!(area > 0))
            continue;
          q = mul(q, 1.0 / area);
          const V3 n = vertex_normal(w, A, v);
          const V3 p = w.P[size_t(v)];
          const V3 t = add(q, mul(n, dot(n, sub(p, q))));
          next[size_t(v)] = ref.project_sheet(I.pair[size_t(v)], t);
        }
        else if (k == VertexKind::Curve)
        {
          const auto& c = I.curveNbr[size_t(v)];
          const V3 q = mul(add(w.P[size_t(c[0])], w.P[size_t(c[1])]), 0.5);
          next[size_t(v)] = ref.project_curve(I.sig[size_t(v)], q);
        }
      }
    });
  // Guard: a triangle whose smallest angle fell below min(20 degrees, its old smallest
  // angle) puts its vertices back; repeated until none does (Jacobi moves have no quality
  // control of their own: on the 128^3 torso they left a 2.3-degree triangle).
  // The bound per face depends only on the positions before the move: compute it once.
  std::vector<double> bound(size_t(w.nf()), 0.0);
  for (int64_t f = 0; f < w.nf(); ++f)
    if (w.alive(f))
    {
      const auto& t = w.T[size_t(f)];
      bound[size_t(f)] =
        std::min(25.0, min_angle_deg(w.P[size_t(t[0])], w.P[size_t(t[1])], w.P[size_t(t[2])])) -
        1e-9;
    }
  for (int round = 0; round < 10; ++round)
  {
    std::vector<int64_t> back;
    for (int64_t f = 0; f < w.nf(); ++f)
    {
      if (!w.alive(f))
        continue;
      const auto& t = w.T[size_t(f)];
      const double after =
        min_angle_deg(next[size_t(t[0])], next[size_t(t[1])], next[size_t(t[2])]);
      if (after < bound[size_t(f)])
        for (int64_t v : t)
          if (next[size_t(v)] != w.P[size_t(v)])
            back.push_back(v);
    }
    if (back.empty())
      break;
    for (int64_t v : back)
      next[size_t(v)] = w.P[size_t(v)];
  }
  w.P.swap(next);
}

// Local targets (Dunyach et al.): L = sqrt(6 e / k - 3 e^2), k the largest normal change per
// unit length over the vertex's edges.
void update_targets(Work& w, const RemeshParams& p, double lo, double hi)
{
  if (!(p.adaptivity > 0))
  {
    std::fill(w.target.begin(), w.target.end(), p.target_edge);
    return;
  }
  const Adjacency A(w);
  const double eps = p.adaptivity * p.target_edge;
  std::vector<V3> n(w.P.size());
  for (int64_t v = 0; v < w.nv(); ++v)
    n[size_t(v)] = vertex_normal(w, A, v);
  for (int64_t v = 0; v < w.nv(); ++v)
  {
    double k = 0;
    for (int64_t u : A.vv[size_t(v)])
    {
      const double l = length(w, u, v);
      if (l > 0)
        k = std::max(k, std::acos(std::clamp(dot(n[size_t(u)], n[size_t(v)]), -1.0, 1.0)) / l);
    }
    double L = hi;
    if (k > 0)
    {
      const double s = 6.0 * eps / k - 3.0 * eps * eps;
      L = s > 0 ? std::sqrt(s) : lo;
    }
    w.target[size_t(v)] = std::clamp(L, lo, hi);
  }
}
} // namespace

SurfaceMesh remesh(
  const SurfaceMesh& in, const RemeshParams& p, RemeshReport* report, const ProgressFn& progress)
{
  p.validate();
  if (in.verts_per_face != 3)
    throw InvalidInputError("remesh needs a triangle surface");
  if (in.materials.size() != size_t(2 * in.face_count()))
    throw InvalidInputError("remesh needs the Materials pair of every face");
  if (in.face_count() == 0)
    throw InvalidInputError("remesh: the surface has no faces");
  // Working mesh, snapshot, adjacency, per-sheet locators: ~600 bytes per face.
  check_memory(
    "remeshing " + std::to_string(in.face_count()) + " triangles", 600.0 * double(in.face_count()));
  for (double x : in.points)
    if (!std::isfinite(x))
      throw InvalidInputError("remesh: the surface has non-finite points");
  for (int64_t v : in.faces)
    if (v < 0 || v >= in.point_count())
      throw InvalidInputError(
        "remesh: a face refers to point " + std::to_string(v) + ", which does not exist");
  // The bounds as RemeshParams documents them (validate() refused lo > hi).
  const double lo = p.min_edge > 0 ? p.min_edge : 0.25 * p.target_edge;
  const double hi = p.max_edge > 0 ? p.max_edge : 4.0 * p.target_edge;
  const SurfaceTopology topo = surface_topology(in);
  if (!topo.closed_and_oriented() || topo.duplicate_faces || topo.bad_material_pairs)
    throw InvalidInputError(
      "remesh: the input is not a partition (open or misoriented material boundaries, "
      "duplicate faces or bad Materials pairs); repair it with BioMesh Surface Check first");
  const ProgressRange prog(progress);
  const auto t0 = std::chrono::steady_clock::now();
  RemeshReport R;
  R.faces_in = in.face_count();

  Work w;
  w.P.resize(size_t(in.point_count()));
  for (int64_t i = 0; i < in.point_count(); ++i)
    w.P[size_t(i)] = { in.points[size_t(3 * i)], in.points[size_t(3 * i + 1)],
      in.points[size_t(3 * i + 2)] };
  w.fixed.assign(w.P.size(), 0);
  w.frozen.assign(w.P.size(), 0);
  w.target.assign(w.P.size(), p.target_edge);
  w.parent.assign(w.P.size(), { -1, -1 });
  for (int64_t f = 0; f < in.face_count(); ++f)
  {
    w.T.push_back(
      { in.faces[size_t(3 * f)], in.faces[size_t(3 * f + 1)], in.faces[size_t(3 * f + 2)] });
    w.M.push_back({ in.materials[size_t(2 * f)], in.materials[size_t(2 * f + 1)] });
  }
  for (int64_t v : p.pinned)
  {
    if (v < 0 || v >= in.point_count())
      throw InvalidInputError("remesh: pinned point " + std::to_string(v) + " does not exist");
    w.fixed[size_t(v)] = 1;
  }
  // Reference geometry and the input's corners (fixed for good).
  Reference ref;
  {
    const Adjacency A(w);
    const VertexInfo I = classify(w, A);
    // Tips of junction curves are corners that may only retract along their curve (collapse).
    for (int64_t v = 0; v < w.nv(); ++v)
      if (I.kind[size_t(v)] == VertexKind::Corner && I.tipNbr[size_t(v)] < 0)
        w.fixed[size_t(v)] = 1;
    std::map<Pair, SurfaceMesh> sheets;
    for (int64_t f = 0; f < w.nf(); ++f)
    {
      SurfaceMesh& s = sheets[w.M[size_t(f)]];
      s.verts_per_face = 3;
      for (int i = 0; i < 3; ++i)
      {
        const V3& x = w.P[size_t(w.T[size_t(f)][size_t(i)])];
        s.faces.push_back(s.point_count());
        s.points.insert(s.points.end(), x.begin(), x.end());
      }
      s.materials.push_back(w.M[size_t(f)].first);
      s.materials.push_back(w.M[size_t(f)].second);
    }
    for (auto& [pr, s] : sheets)
    {
      ref.sheetMesh[pr] = std::make_unique<SurfaceMesh>(std::move(s));
      ref.sheet[pr] = std::make_unique<TriangleLocator>(*ref.sheetMesh[pr]);
    }
    for (const auto& [e, faces] : A.ef)
      if (!sheet_edge(w, faces, e.first, e.second))
        ref.curve[signature(w, faces)].push_back({ w.P[size_t(e.first)], w.P[size_t(e.second)] });
  }

  // One pass with the intersection guard: redo from the snapshot with the offending vertices
  // frozen until the pass makes no intersections.
  auto guarded = [&](auto&& pass)
  {
    compact(w);
    const Work snapshot = w;
    for (int attempt = 0;; ++attempt)
    {
      const int64_t done = pass(w);
      // Faces whose vertices moved or that are new.
      std::vector<int64_t> faceOf;
      const SurfaceMesh s = to_surface(w, &faceOf);
      std::vector<int64_t> query;
      for (size_t i = 0; i < faceOf.size(); ++i)
      {
        const int64_t f = faceOf[i];
        bool changed = f >= snapshot.nf() || w.T[size_t(f)] != snapshot.T[size_t(f)];
        for (int k = 0; k < 3 && !changed; ++k)
        {
          const int64_t v = w.T[size_t(f)][size_t(k)];
          changed = v >= snapshot.nv() || w.P[size_t(v)] != snapshot.P[size_t(v)];
        }
        if (changed)
          query.push_back(int64_t(i));
      }
      std::vector<std::pair<int64_t, int64_t>> hits;
      if (!query.empty())
        hits = find_intersections(s, query);
      if (hits.empty())
        return done;
      // Freeze the vertices of the intersecting faces (parents of new ones) in the snapshot.
      Work again = snapshot;
      int64_t newlyFrozen = 0;
      for (const auto& h : hits)
        for (int64_t sf : { h.first, h.second })
          for (int k = 0; k < 3; ++k)
          {
            const int64_t v = s.faces[size_t(3 * sf + k)];
            std::vector<int64_t> ids;
            if (v < snapshot.nv())
              ids.push_back(v);
            else
              ids = { w.parent[size_t(v)][0], w.parent[size_t(v)][1] };
            for (int64_t x : ids)
              if (x >= 0 && x < snapshot.nv() && !again.frozen[size_t(x)])
              {
                again.frozen[size_t(x)] = 1;
                ++newlyFrozen;
              }
          }
      // Collapses move a vertex onto a neighbour: freeze the one-ring too after a few tries.
      if (attempt >= 2)
      {
        const Adjacency A(snapshot);
        std::vector<uint8_t> f = again.frozen;
        for (int64_t v = 0; v < snapshot.nv(); ++v)
          if (again.frozen[size_t(v)])
            for (int64_t n : A.vv[size_t(v)])
              if (!f[size_t(n)])
              {
                f[size_t(n)] = 1;
                ++newlyFrozen;
              }
        again.frozen = f;
      }
      ++R.redo_passes;
      w = std::move(again);
      if (newlyFrozen == 0 || attempt >= 8)
      {
        // Nothing left to freeze: keep the snapshot (intersection free) and move on.
        return int64_t(0);
      }
    }
  };

  // A collapse pass removes at most one edge per vertex neighbourhood, so coarsening a dense
  // surface (surface nets: ~1 voxel edges) to edges of several voxels needs more passes than
  // the given iterations: extra passes, up to 4x, while the last one still collapsed more than
  // 1 % of the faces.
  for (int it = 0; it < 4 * p.iterations; ++it)
  {
    compact(w);
    // Vertices frozen against intersections stay frozen for the rest of this iteration only
    // (in the extra collapse passes after the given iterations, for good): frozen for good from
    // the start, they kept the short edges and thin triangles of the dense input around them
    // (128^3 torso at 3.3 voxels: 97 frozen vertices, 16 triangles under 15 degrees).
    if (it + 1 < p.iterations)
      std::fill(w.frozen.begin(), w.frozen.end(), uint8_t(0));
    update_targets(w, p, lo, hi);
    R.splits += guarded([&](Work& x) { return split_pass(x, ref); });
    const int64_t collapsed = guarded([&](Work& x) { return collapse_pass(x, ref); });
    R.collapses += collapsed;
    R.flips += guarded([&](Work& x) { return flip_pass(x); });
    guarded(
      [&](Work& x)
      {
        relax_pass(x, ref);
        return int64_t(0);
      });
    R.flips += guarded([&](Work& x) { return angle_flip_pass(x); });
    prog(std::min(1.0, double(it + 1) / double(p.iterations)));
    if (it + 1 >= p.iterations && 100 * collapsed <= int64_t(w.T.size()))
      break;
  }
  compact(w);
  R.locked_vertices = int64_t(std::count(w.frozen.begin(), w.frozen.end(), uint8_t(1)));
  SurfaceMesh out = to_surface(w);
  R.faces_out = out.face_count();
  R.seconds = seconds_since(t0);
  if (report)
    *report = R;
  return out;
}
} // namespace biomesh

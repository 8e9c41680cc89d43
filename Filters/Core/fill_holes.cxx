#include "fill_holes.h"

#include <Eigen/Sparse>
#include <Eigen/SparseLU>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <map>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "errors.h"
#include "memory_budget.h"
#include "surface_adjacency.h"
#include "surface_check.h"
#include "triangle_geometry.h"

namespace biomesh
{
namespace
{
using geom::kPi;
using geom::V3;
// Twice the area of a triangle below this times its longest edge squared: degenerate.
constexpr double kDegenerate = 1e-10;

V3 pt(const std::vector<double>& P, int64_t id)
{
  return { P[size_t(3 * id)], P[size_t(3 * id + 1)], P[size_t(3 * id + 2)] };
}

using EdgeKey = std::pair<int64_t, int64_t>;
EdgeKey edge_key(int64_t a, int64_t b)
{
  return a < b ? EdgeKey{ a, b } : EdgeKey{ b, a };
}
std::array<int64_t, 3> sorted_key(int64_t a, int64_t b, int64_t c)
{
  std::array<int64_t, 3> k{ a, b, c };
  std::sort(k.begin(), k.end());
  return k;
}
struct TripleHash
{
  size_t operator()(const std::array<int64_t, 3>& k) const
  {
    uint64_t h = uint64_t(k[0]) * 0x9E3779B97F4A7C15ull;
    h ^= uint64_t(k[1]) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= uint64_t(k[2]) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return size_t(h);
  }
};
struct EdgeKeyHash
{
  size_t operator()(const EdgeKey& e) const
  {
    uint64_t h = uint64_t(e.first) * 0x9E3779B97F4A7C15ull;
    h ^= uint64_t(e.second) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    return size_t(h);
  }
};

// 1 - cos of the angle between two unit normals; 0 when either is missing (degenerate, zero).
inline double bend(const V3& a, const V3& b)
{
  const double d = geom::dot(a, b);
  if (d == 0 && (geom::dot(a, a) == 0 || geom::dot(b, b) == 0))
    return 0;
  return 1 - std::max(-1.0, std::min(1.0, d));
}

// Unit normal of (a, b, c), zero when degenerate.
V3 unit_normal(const V3& a, const V3& b, const V3& c, bool* degenerate = nullptr)
{
  const V3 n = geom::cross(geom::sub(b, a), geom::sub(c, a));
  const double len = geom::norm(n);
  const V3 e0 = geom::sub(b, a), e1 = geom::sub(c, b), e2 = geom::sub(a, c);
  const double longest2 = std::max({ geom::dot(e0, e0), geom::dot(e1, e1), geom::dot(e2, e2) });
  const bool deg = !(len > kDegenerate * longest2);
  if (degenerate)
    *degenerate = deg;
  return deg ? V3{ 0, 0, 0 } : geom::mul(n, 1.0 / len);
}

// Liepa's minimum-weight triangulation of the loop polygon P (edges i -> i+1, the last n-1 ->
// 0). bn[i]: unit normal of the existing face across edge i (or zero). forbidden[i*n+j]: the
// chord (i, j) exists elsewhere in the mesh. Weight of a triangulation, compared
// lexicographically: (degenerate triangles, largest bend with a neighbour, total area).
// Triangles (i, m, j), i < m < j, oriented like the loop. False when every triangulation
// needs a forbidden chord.
bool triangulate_polygon(const std::vector<V3>& P, const std::vector<V3>& bn,
  const std::vector<uint8_t>* forbidden, std::vector<std::array<int, 3>>& tris)
{
  const int n = int(P.size());
  const size_t nn = size_t(n) * size_t(n);
  // Best triangulation of the sub-polygon i..j: its weight, the normal of its triangle on the
  // chord (i, j) and that triangle's apex. Kept twice, by rows (i, j) and by columns (j, i),
  // so that the inner loop over the apex reads both contiguously.
  struct Cell
  {
    double angle = 0, area = 0;
    V3 normal{ 0, 0, 0 };
    int32_t degenerate = INT_MAX, mid = -1;
  };
  std::vector<Cell> row(nn), col(nn);
  auto at = [n](int i, int j) { return size_t(i) * size_t(n) + size_t(j); };
  for (int i = 0; i + 1 < n; ++i)
  {
    row[at(i, i + 1)].degenerate = 0;
    col[at(i + 1, i)].degenerate = 0;
  }
  for (int len = 2; len < n; ++len)
    for (int i = 0; i + len < n; ++i)
    {
      const int j = i + len;
      const bool closing = i == 0 && j == n - 1;
      if (forbidden && !closing && (*forbidden)[at(i, j)])
        continue;
      Cell best;
      const V3 &Pi = P[size_t(i)], &Pj = P[size_t(j)];
      const V3 dij = geom::sub(Pj, Pi);
      const double lij = geom::dot(dij, dij);
      const Cell* left = row.data() + at(i, 0);  // left[m]: sub-polygon i..m
      const Cell* right = col.data() + at(j, 0); // right[m]: sub-polygon m..j
      for (int m = i + 1; m < j; ++m)
      {
        const Cell &L = left[m], &R = right[m];
        if (L.degenerate == INT_MAX || R.degenerate == INT_MAX)
          continue;
        const V3& Pm = P[size_t(m)];
        const V3 dim = geom::sub(Pm, Pi), dmj = geom::sub(Pj, Pm);
        const V3 c = geom::cross(dim, dij);
        const double twice = geom::norm(c);
        const double longest2 = std::max({ lij, geom::dot(dim, dim), geom::dot(dmj, dmj) });
        const bool degenerate = !(twice > kDegenerate * longest2);
        const V3 N = degenerate ? V3{ 0, 0, 0 } : geom::mul(c, 1.0 / twice);
        const V3& nb1 = m == i + 1 ? bn[size_t(i)] : L.normal;
        const V3& nb2 = j == m + 1 ? bn[size_t(m)] : R.normal;
        double a = std::max({ L.angle, R.angle, bend(N, nb1), bend(N, nb2) });
        if (closing)
          a = std::max(a, bend(N, bn[size_t(n - 1)]));
        const int32_t D = L.degenerate + R.degenerate + (degenerate ? 1 : 0);
        const double A = L.area + R.area + 0.5 * twice;
        bool better = best.mid < 0;
        if (!better)
        {
          if (D != best.degenerate)
            better = D < best.degenerate;
          else if (std::abs(a - best.angle) > 1e-12)
            better = a < best.angle;
          else
            better = A < best.area;
        }
        if (better)
        {
          best.degenerate = D;
          best.angle = a;
          best.area = A;
          best.mid = m;
          best.normal = N;
        }
      }
      if (best.mid < 0)
        continue;
      row[at(i, j)] = best;
      col[at(j, i)] = best;
    }
  if (row[at(0, n - 1)].degenerate == INT_MAX)
    return false;
  tris.clear();
  std::vector<std::pair<int, int>> stack{ { 0, n - 1 } };
  while (!stack.empty())
  {
    const auto [i, j] = stack.back();
    stack.pop_back();
    const int m = row[at(i, j)].mid;
    tris.push_back({ i, m, j });
    if (m > i + 1)
      stack.push_back({ i, m });
    if (j > m + 1)
      stack.push_back({ m, j });
  }
  return true;
}

// Triangles of one patch with the (up to two) patch triangles at each edge.
struct Patch
{
  std::vector<std::array<int64_t, 3>> tris;
  std::unordered_map<EdgeKey, std::array<int32_t, 2>, EdgeKeyHash> edges;

  void link(int32_t t)
  {
    for (int i = 0; i < 3; ++i)
    {
      auto it =
        edges
          .emplace(edge_key(tris[size_t(t)][size_t(i)], tris[size_t(t)][size_t((i + 1) % 3)]),
            std::array<int32_t, 2>{ -1, -1 })
          .first;
      (it->second[0] < 0 ? it->second[0] : it->second[1]) = t;
    }
  }
  void unlink(int32_t t)
  {
    for (int i = 0; i < 3; ++i)
    {
      auto it =
        edges.find(edge_key(tris[size_t(t)][size_t(i)], tris[size_t(t)][size_t((i + 1) % 3)]));
      if (it == edges.end())
        continue;
      auto& s = it->second;
      if (s[0] == t)
      {
        s[0] = s[1];
        s[1] = -1;
      }
      else if (s[1] == t)
        s[1] = -1;
      if (s[0] < 0)
        edges.erase(it);
    }
  }
  int32_t add(const std::array<int64_t, 3>& t)
  {
    tris.push_back(t);
    link(int32_t(tris.size() - 1));
    return int32_t(tris.size() - 1);
  }
};

// Everything fill_holes needs to know about the input mesh and earlier patches.
struct Context
{
  std::vector<double>* points = nullptr;
  int64_t input_points = 0;
  std::vector<int64_t> offsets, nbrs; // CSR neighbours of every input point (input edges)
  // Edges of earlier patches at input points (both directions).
  std::unordered_map<int64_t, std::vector<int64_t>> extra;
  std::vector<double> sigma;                   // local edge length per point (-1: not computed yet)
  const std::vector<int64_t>* faces = nullptr; // input faces (non-degenerate ones listed below)
  const std::vector<int32_t>* materials = nullptr;
  std::vector<int64_t> vf_offsets, vf_faces; // CSR faces around every input point

  V3 P(int64_t id) const { return pt(*points, id); }
  bool input_edge(int64_t a, int64_t b) const
  {
    if (a >= input_points || b >= input_points)
      return false;
    const auto first = nbrs.begin() + offsets[size_t(a)],
               last = nbrs.begin() + offsets[size_t(a + 1)];
    return std::binary_search(first, last, b);
  }
  bool extra_edge(int64_t a, int64_t b) const
  {
    auto it = extra.find(a);
    return it != extra.end() &&
           std::find(it->second.begin(), it->second.end(), b) != it->second.end();
  }
  double local_length(int64_t v)
  {
    if (size_t(v) >= sigma.size())
      sigma.resize(size_t(v + 1), -1.0);
    if (sigma[size_t(v)] < 0 && v < input_points)
    {
      double sum = 0;
      int64_t count = 0;
      for (int64_t k = offsets[size_t(v)]; k < offsets[size_t(v + 1)]; ++k)
      {
        sum += geom::norm(geom::sub(P(nbrs[size_t(k)]), P(v)));
        ++count;
      }
      sigma[size_t(v)] = count ? sum / double(count) : 0.0;
    }
    return std::max(sigma[size_t(v)], 0.0);
  }
};

double angle_at(const V3& apex, const V3& a, const V3& b)
{
  const V3 u = geom::sub(a, apex), w = geom::sub(b, apex);
  return std::atan2(geom::norm(geom::cross(u, w)), geom::dot(u, w));
}

// Flips the edge (a, b) of the patch if it is not locally Delaunay (opposite angles summing
// to more than pi) and the flip is valid: the new edge is new everywhere and the two new
// triangles are not degenerate and keep the orientation of the old ones.
bool relax_edge(Patch& patch, const Context& ctx, const EdgeKey& e)
{
  auto it = patch.edges.find(e);
  if (it == patch.edges.end() || it->second[1] < 0)
    return false;
  int32_t t1 = it->second[0], t2 = it->second[1];
  const int64_t a = e.first, b = e.second;
  // Find t1 = (a, b, c) using a->b and t2 = (b, a, d).
  auto third = [&](int32_t t, int64_t from, int64_t to, int64_t& other) -> bool
  {
    const auto& T = patch.tris[size_t(t)];
    for (int i = 0; i < 3; ++i)
      if (T[size_t(i)] == from && T[size_t((i + 1) % 3)] == to)
      {
        other = T[size_t((i + 2) % 3)];
        return true;
      }
    return false;
  };
  int64_t c = -1, d = -1;
  if (!third(t1, a, b, c))
  {
    std::swap(t1, t2);
    if (!third(t1, a, b, c))
      return false;
  }
  if (!third(t2, b, a, d) || c == d)
    return false;
  const V3 A = ctx.P(a), B = ctx.P(b), C = ctx.P(c), D = ctx.P(d);
  if (!(angle_at(C, A, B) + angle_at(D, B, A) > kPi + 1e-9))
    return false;
  const EdgeKey ne = edge_key(c, d);
  if (patch.edges.count(ne) || ctx.input_edge(c, d) || ctx.extra_edge(c, d))
    return false;
  bool deg1 = false, deg2 = false;
  const V3 n1 = unit_normal(C, A, D, &deg1), n2 = unit_normal(D, B, C, &deg2);
  if (deg1 || deg2)
    return false;
  const V3 old = geom::add(unit_normal(A, B, C), unit_normal(B, A, D));
  if (!(geom::dot(n1, old) > 0 && geom::dot(n2, old) > 0))
    return false;
  patch.unlink(t1);
  patch.unlink(t2);
  patch.tris[size_t(t1)] = { c, a, d };
  patch.tris[size_t(t2)] = { d, b, c };
  patch.link(t1);
  patch.link(t2);
  return true;
}

// Relaxes every interior edge of the patch until none flips (bounded number of sweeps).
void relax_all(Patch& patch, const Context& ctx)
{
  for (int sweep = 0; sweep < 100; ++sweep)
  {
    std::vector<EdgeKey> interior;
    for (const auto& kv : patch.edges)
      if (kv.second[1] >= 0)
        interior.push_back(kv.first);
    std::sort(interior.begin(), interior.end());
    int64_t flips = 0;
    for (const auto& e : interior)
      flips += relax_edge(patch, ctx, e);
    if (!flips)
      break;
  }
}

// Liepa's refinement: centroid splits where the patch is coarser than the surrounding mesh,
// with Delaunay relaxation, until no triangle splits.
void refine_patch(Patch& patch, Context& ctx, double alpha)
{
  for (int round = 0; round < 60; ++round)
  {
    bool created = false;
    const size_t count = patch.tris.size();
    for (size_t t = 0; t < count; ++t)
    {
      const auto T = patch.tris[t];
      const V3 p0 = ctx.P(T[0]), p1 = ctx.P(T[1]), p2 = ctx.P(T[2]);
      bool degenerate = false;
      unit_normal(p0, p1, p2, &degenerate);
      if (degenerate)
        continue; // splitting would make three degenerate triangles; flips remove it instead
      const V3 c = geom::mul(geom::add(geom::add(p0, p1), p2), 1.0 / 3.0);
      const double s[3] = { ctx.local_length(T[0]), ctx.local_length(T[1]),
        ctx.local_length(T[2]) };
      const double sc = (s[0] + s[1] + s[2]) / 3.0;
      bool split = true;
      const V3 q[3] = { p0, p1, p2 };
      for (int k = 0; k < 3 && split; ++k)
      {
        const double dist = alpha * geom::norm(geom::sub(c, q[k]));
        split = dist > sc && dist > s[k];
      }
      if (!split)
        continue;
      const int64_t id = int64_t(ctx.points->size() / 3);
      ctx.points->insert(ctx.points->end(), c.begin(), c.end());
      ctx.sigma.resize(size_t(id + 1), -1.0);
      ctx.sigma[size_t(id)] = sc;
      patch.unlink(int32_t(t));
      patch.tris[t] = { T[0], T[1], id };
      patch.link(int32_t(t));
      patch.add({ T[1], T[2], id });
      patch.add({ T[2], T[0], id });
      for (int k = 0; k < 3; ++k)
        relax_edge(patch, ctx, edge_key(T[size_t(k)], T[size_t((k + 1) % 3)]));
      created = true;
    }
    if (!created)
      break;
    relax_all(patch, ctx);
  }
}

// Neighbour lists of the patch's vertices over the patch's edges.
std::map<int64_t, std::vector<int64_t>> patch_neighbours(const Patch& patch)
{
  std::map<int64_t, std::vector<int64_t>> nb;
  for (const auto& kv : patch.edges)
  {
    nb[kv.first.first].push_back(kv.first.second);
    nb[kv.first.second].push_back(kv.first.first);
  }
  for (auto& kv : nb)
    std::sort(kv.second.begin(), kv.second.end());
  return nb;
}

// Moves the patch's new points [first, last) (Gauss-Seidel umbrella sweeps).
void fair_umbrella(const Patch& patch, Context& ctx, int64_t first, int64_t last, int iterations)
{
  const auto nb = patch_neighbours(patch);
  std::vector<double>& X = *ctx.points;
  for (int it = 0; it < iterations; ++it)
    for (int64_t v = first; v < last; ++v)
    {
      auto f = nb.find(v);
      if (f == nb.end() || f->second.empty())
        continue;
      double s[3] = { 0, 0, 0 };
      for (int64_t w : f->second)
        for (int k = 0; k < 3; ++k)
          s[k] += X[size_t(3 * w + k)];
      for (int k = 0; k < 3; ++k)
        X[size_t(3 * v + k)] = s[k] / double(f->second.size());
    }
}

// Solves U^2(x) = 0 on the new points [first, last) with everything else fixed, U the
// normalised cotangent umbrella over the patch and, at loop vertices, the input faces of the
// patch's pair (lo, hi) (so that a loop vertex on a junction curve sees only its own sheet).
// False when the system cannot be solved (the caller restores the points).
bool fair_thin_plate(
  const Patch& patch, Context& ctx, int64_t first, int64_t last, int32_t lo, int32_t hi)
{
  const int64_t nu = last - first;
  std::vector<double>& X = *ctx.points;
  // Faces around every patch vertex.
  std::map<int64_t, std::vector<std::array<int64_t, 3>>> around;
  for (const auto& t : patch.tris)
    for (int i = 0; i < 3; ++i)
      around[t[size_t(i)]].push_back(t);
  for (auto& kv : around)
  {
    const int64_t v = kv.first;
    if (v >= ctx.input_points)
      continue;
    for (int64_t k = ctx.vf_offsets[size_t(v)]; k < ctx.vf_offsets[size_t(v + 1)]; ++k)
    {
      const int64_t f = ctx.vf_faces[size_t(k)];
      if ((*ctx.materials)[size_t(2 * f)] == lo && (*ctx.materials)[size_t(2 * f + 1)] == hi)
        kv.second.push_back({ (*ctx.faces)[size_t(3 * f)], (*ctx.faces)[size_t(3 * f + 1)],
          (*ctx.faces)[size_t(3 * f + 2)] });
    }
  }
  // Normalised cotangent weights (clamped at a small positive value), from the positions
  // before fairing.
  auto cot = [](const V3& apex, const V3& x, const V3& y)
  {
    const V3 u = geom::sub(x, apex), q = geom::sub(y, apex);
    const double c = geom::norm(geom::cross(u, q));
    return c > 0 ? geom::dot(u, q) / c : 0.0;
  };
  std::map<int64_t, std::vector<std::pair<int64_t, double>>> W;
  for (const auto& kv : around)
  {
    const int64_t v = kv.first;
    std::map<int64_t, double> w;
    for (const auto& t : kv.second)
    {
      int at = 0;
      while (t[size_t(at)] != v)
        ++at;
      const int64_t a = t[size_t((at + 1) % 3)], b = t[size_t((at + 2) % 3)];
      const V3 pv = ctx.P(v), pa = ctx.P(a), pb = ctx.P(b);
      w[a] += 0.5 * cot(pb, pv, pa);
      w[b] += 0.5 * cot(pa, pv, pb);
    }
    double sum = 0;
    auto& out = W[v];
    for (const auto& jw : w)
    {
      const double wt = std::max(jw.second, 1e-2);
      out.push_back({ jw.first, wt });
      sum += wt;
    }
    for (auto& jw : out)
      jw.second /= sum;
  }
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nu, 3);
  for (int64_t i = first; i < last; ++i)
  {
    // (U^2 x)_i = sum_j w_ij U_j - U_i, U_j = sum_k w_jk x_k - x_j.
    auto fi = W.find(i);
    if (fi == W.end() || fi->second.empty())
      return false;
    std::map<int64_t, double> coef;
    for (const auto& jw : fi->second)
    {
      auto fj = W.find(jw.first);
      if (fj == W.end() || fj->second.empty())
        return false;
      for (const auto& kw : fj->second)
        coef[kw.first] += jw.second * kw.second;
      coef[jw.first] -= jw.second;
    }
    for (const auto& kw : fi->second)
      coef[kw.first] -= kw.second;
    coef[i] += 1.0;
    for (const auto& kc : coef)
    {
      if (kc.first >= first && kc.first < last)
        trip.emplace_back(int(i - first), int(kc.first - first), kc.second);
      else
        for (int k = 0; k < 3; ++k)
          rhs(i - first, k) -= kc.second * X[size_t(3 * kc.first + k)];
    }
  }
  Eigen::SparseMatrix<double> A(nu, nu);
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success)
    return false;
  const Eigen::MatrixXd x = lu.solve(rhs);
  if (lu.info() != Eigen::Success || !x.allFinite())
    return false;
  for (int64_t i = 0; i < nu; ++i)
    for (int k = 0; k < 3; ++k)
      X[size_t(3 * (first + i) + k)] = x(i, k);
  return true;
}

// A boundary edge, in the direction the missing face (and so the patch) uses it.
struct LoopEdge
{
  int64_t from, to;
  int32_t lo, hi; // the two materials open at the edge: the missing face's pair
  V3 normal;      // unit outward normal of lo's boundary at the edge (an existing lo face)
};

struct Chain
{
  std::vector<int64_t> edges; // indices into the loop edge list, in order
  bool closed = false;
};

// Splits a closed chain visiting some vertex more than once into simple closed chains.
void split_simple(
  const std::vector<LoopEdge>& le, const std::vector<int64_t>& cycle, std::vector<Chain>& out)
{
  std::vector<int64_t> stack;
  std::unordered_map<int64_t, size_t> where; // vertex -> index in stack of the edge leaving it
  for (int64_t e : cycle)
  {
    const int64_t v = le[size_t(e)].from;
    auto it = where.find(v);
    if (it != where.end())
    {
      const size_t at = it->second; // `it` dies with the erasures below
      Chain c;
      c.closed = true;
      c.edges.assign(stack.begin() + int64_t(at), stack.end());
      for (int64_t x : c.edges)
        where.erase(le[size_t(x)].from);
      stack.resize(at);
      out.push_back(std::move(c));
    }
    where[v] = stack.size();
    stack.push_back(e);
  }
  if (!stack.empty())
  {
    Chain c;
    c.closed = true;
    c.edges = std::move(stack);
    out.push_back(std::move(c));
  }
}
} // namespace

SurfaceMesh fill_holes(const SurfaceMesh& s, const FillHolesParams& p, FillHolesReport* report,
  const ProgressFn& progress)
{
  p.validate();
  ProgressRange prog(progress);
  if (s.points.size() % 3 != 0)
    throw InvalidInputError("fill_holes: the point array does not hold x,y,z triples");
  const int64_t nf = s.face_count();
  if (nf > 0 && s.verts_per_face != 3)
    throw InvalidInputError("fill_holes needs a triangle surface (triangulate() quads first)");
  if (s.faces.size() != size_t(3 * nf) || s.materials.size() != size_t(2 * nf))
    throw InvalidInputError("fill_holes: the surface needs three point ids and two material "
                            "labels per face");
  // Edge maps, boundary loops, the output copy and the fairing system: ~350 bytes per face.
  check_memory("filling holes in " + std::to_string(nf) + " triangles",
    350.0 * double(nf) + 100.0 * double(s.point_count()));
  if (p.max_hole_edges < 0 || !(p.density > 0) || !std::isfinite(p.density) ||
      p.fair_iterations < 0)
    throw InvalidInputError(
      "fill_holes needs max_hole_edges >= 0, density > 0 and fair_iterations >= 0");
  const int64_t np = s.point_count();
  for (int64_t id : s.faces)
    if (id < 0 || id >= np)
      throw InvalidInputError(
        "fill_holes: a face uses point id " + std::to_string(id) + ", out of range");

  FillHolesReport rep;
  SurfaceMesh out = s;
  out.verts_per_face = 3;
  prog(0.0);

  // Edges of the input, each with its faces by face id and their directions. Faces with a
  // repeated vertex or equal labels are ignored.
  std::vector<uint8_t> sameLabels(static_cast<size_t>(nf), 0);
  for (int64_t f = 0; f < nf; ++f)
    sameLabels[size_t(f)] = s.materials[size_t(2 * f)] == s.materials[size_t(2 * f + 1)];
  SurfaceAdjacencyOptions adjOptions;
  adjOptions.skip = &sameLabels;
  adjOptions.skip_degenerate_faces = true;
  const SurfaceAdjacency adj = surface_adjacency(s.faces.data(), nf, 3, adjOptions);
  Context ctx;
  ctx.points = &out.points;
  ctx.input_points = np;
  auto face_normal = [&](int64_t f)
  {
    const int64_t* v = s.faces.data() + 3 * f;
    return unit_normal(pt(s.points, v[0]), pt(s.points, v[1]), pt(s.points, v[2]));
  };
  std::vector<LoopEdge> le;
  {
    struct Open
    {
      int32_t label;
      int count, balance; // faces, and their outward directions along a->b summed
      int64_t face;       // first face carrying the label
    };
    std::vector<Open> mats;
    for (int64_t e = 0; e < adj.edge_count(); ++e)
    {
      const int64_t ea = adj.edges[size_t(e)][0], eb = adj.edges[size_t(e)][1];
      // Per material: how many of its faces use the edge, and in which directions (lo's
      // outward boundary is the face as stored, hi's the reversed face).
      mats.clear();
      for (int64_t k = adj.offsets[size_t(e)]; k < adj.offsets[size_t(e + 1)]; ++k)
      {
        const int dir = adj.forward[size_t(k)] ? 1 : -1;
        const int64_t f = adj.faces[size_t(k)];
        for (int side = 0; side < 2; ++side)
        {
          const int32_t l = s.materials[size_t(2 * f + side)];
          auto it =
            std::find_if(mats.begin(), mats.end(), [&](const Open& o) { return o.label == l; });
          if (it == mats.end())
          {
            mats.push_back({ l, 0, 0, f });
            it = mats.end() - 1;
          }
          it->count++;
          it->balance += side == 0 ? dir : -dir;
        }
      }
      const Open* open[2] = { nullptr, nullptr };
      int nopen = 0;
      for (const Open& o : mats)
        if (o.count % 2)
        {
          if (nopen < 2)
            open[nopen] = &o;
          ++nopen;
        }
      if (nopen == 2)
      {
        const Open* x = open[0]->label < open[1]->label ? open[0] : open[1];
        const Open* y = x == open[0] ? open[1] : open[0];
        // The missing face, stored lo -> hi, must cancel both balances.
        if (std::abs(x->balance) == 1 && y->balance == -x->balance)
        {
          const int d = -x->balance;
          const int64_t from = d > 0 ? ea : eb, to = d > 0 ? eb : ea;
          V3 n = face_normal(x->face);
          if (s.materials[size_t(2 * x->face)] != x->label)
            n = geom::mul(n, -1.0);
          le.push_back({ from, to, x->label, y->label, n });
        }
        else
          ++rep.ambiguous_edges;
      }
      else if (nopen > 0)
        ++rep.ambiguous_edges;
    }
    ctx.offsets.assign(size_t(np + 1), 0);
    for (const auto& e : adj.edges)
    {
      ctx.offsets[size_t(e[0] + 1)]++;
      ctx.offsets[size_t(e[1] + 1)]++;
    }
    for (int64_t v = 0; v < np; ++v)
      ctx.offsets[size_t(v + 1)] += ctx.offsets[size_t(v)];
    ctx.nbrs.resize(size_t(ctx.offsets[size_t(np)]));
    std::vector<int64_t> fill(ctx.offsets.begin(), ctx.offsets.end() - 1);
    for (const auto& e : adj.edges)
    {
      ctx.nbrs[size_t(fill[size_t(e[0])]++)] = e[1];
      ctx.nbrs[size_t(fill[size_t(e[1])]++)] = e[0];
    }
    for (int64_t v = 0; v < np; ++v)
      std::sort(
        ctx.nbrs.begin() + ctx.offsets[size_t(v)], ctx.nbrs.begin() + ctx.offsets[size_t(v + 1)]);
  }
  rep.boundary_edges = int64_t(le.size());
  ctx.sigma.assign(size_t(np), -1.0);
  ctx.faces = &s.faces;
  ctx.materials = &s.materials;
  ctx.vf_offsets.assign(size_t(np + 1), 0);
  for (int64_t f = 0; f < nf; ++f)
  {
    const int64_t* v = s.faces.data() + 3 * f;
    if (v[0] != v[1] && v[1] != v[2] && v[2] != v[0])
      for (int i = 0; i < 3; ++i)
        ctx.vf_offsets[size_t(v[i] + 1)]++;
  }
  for (int64_t v = 0; v < np; ++v)
    ctx.vf_offsets[size_t(v + 1)] += ctx.vf_offsets[size_t(v)];
  ctx.vf_faces.resize(size_t(ctx.vf_offsets[size_t(np)]));
  {
    std::vector<int64_t> fill(ctx.vf_offsets.begin(), ctx.vf_offsets.end() - 1);
    for (int64_t f = 0; f < nf; ++f)
    {
      const int64_t* v = s.faces.data() + 3 * f;
      if (v[0] != v[1] && v[1] != v[2] && v[2] != v[0])
        for (int i = 0; i < 3; ++i)
          ctx.vf_faces[size_t(fill[size_t(v[i])]++)] = f;
    }
  }
  // Pair incoming and outgoing loop edges at every vertex.
  const int64_t nb = int64_t(le.size());
  std::vector<int64_t> next(size_t(nb), -1);
  std::vector<char> hasPrev(size_t(nb), 0);
  {
    struct End
    {
      int64_t vertex;
      int out; // 0: edge arrives at vertex, 1: leaves it
      int64_t edge;
      bool operator<(const End& o) const
      {
        return vertex != o.vertex ? vertex < o.vertex : out != o.out ? out < o.out : edge < o.edge;
      }
    };
    std::vector<End> ends;
    ends.reserve(size_t(2 * nb));
    for (int64_t e = 0; e < nb; ++e)
    {
      ends.push_back({ le[size_t(e)].to, 0, e });
      ends.push_back({ le[size_t(e)].from, 1, e });
    }
    std::sort(ends.begin(), ends.end());
    auto link = [&](int64_t in, int64_t outEdge)
    {
      next[size_t(in)] = outEdge;
      hasPrev[size_t(outEdge)] = 1;
    };
    size_t i = 0;
    while (i < ends.size())
    {
      size_t j = i;
      while (j < ends.size() && ends[j].vertex == ends[i].vertex)
        ++j;
      std::vector<int64_t> ins, outs;
      for (size_t k = i; k < j; ++k)
        (ends[k].out ? outs : ins).push_back(ends[k].edge);
      const int64_t v = ends[i].vertex;
      if (ins.size() == 1 && outs.size() == 1)
        link(ins[0], outs[0]);
      else if (!ins.empty() && !outs.empty())
      {
        // Around the normal of the faces at v's hole edges, counter-clockwise, a hole lies
        // between an outgoing edge and the incoming edge that follows it.
        V3 nv{ 0, 0, 0 };
        for (size_t k = i; k < j; ++k)
          nv = geom::add(nv, le[size_t(ends[k].edge)].normal);
        if (!(geom::norm(nv) > 1e-12))
          nv = le[size_t(ends[i].edge)].normal;
        if (!(geom::norm(nv) > 1e-12))
          nv = { 0, 0, 1 };
        nv = geom::mul(nv, 1.0 / geom::norm(nv));
        // Any direction across the normal: the axis of its smallest component.
        int ax = 0;
        for (int k = 1; k < 3; ++k)
          if (std::abs(nv[size_t(k)]) < std::abs(nv[size_t(ax)]))
            ax = k;
        V3 axis{ 0, 0, 0 };
        axis[size_t(ax)] = 1;
        V3 e1 = geom::cross(nv, axis);
        e1 = geom::mul(e1, 1.0 / geom::norm(e1));
        const V3 e2 = geom::cross(nv, e1);
        struct Item
        {
          double theta;
          int out;
          int64_t edge;
        };
        std::vector<Item> items;
        const V3 pv = pt(s.points, v);
        for (size_t k = i; k < j; ++k)
        {
          const LoopEdge& L = le[size_t(ends[k].edge)];
          const V3 d = geom::sub(pt(s.points, ends[k].out ? L.to : L.from), pv);
          items.push_back(
            { std::atan2(geom::dot(d, e2), geom::dot(d, e1)), ends[k].out, ends[k].edge });
        }
        // Candidate (incoming, outgoing) pairs, best first: the same pair of labels (one
        // sheet), then sharing the lower label of both (that material's hole continues), then
        // sharing a label as the higher of both, then anything; within a class, the smallest
        // counter-clockwise turn from the outgoing edge to the incoming one.
        struct Candidate
        {
          int score;
          double gap;
          int64_t in, out;
        };
        std::vector<Candidate> cand;
        for (const Item& o : items)
          for (const Item& n : items)
          {
            if (!o.out || n.out)
              continue;
            const LoopEdge &A = le[size_t(n.edge)], &B = le[size_t(o.edge)];
            const int score = A.lo == B.lo && A.hi == B.hi ? 3
                              : A.lo == B.lo               ? 2
                              : A.hi == B.hi               ? 1
                                                           : 0;
            double gap = n.theta - o.theta;
            if (gap < 0)
              gap += 2 * kPi;
            cand.push_back({ score, gap, n.edge, o.edge });
          }
        std::sort(cand.begin(), cand.end(),
          [](const Candidate& x, const Candidate& y)
          {
            if (x.score != y.score)
              return x.score > y.score;
            if (x.gap != y.gap)
              return x.gap < y.gap;
            return x.in != y.in ? x.in < y.in : x.out < y.out;
          });
        for (const Candidate& c : cand)
          if (next[size_t(c.in)] < 0 && !hasPrev[size_t(c.out)])
            link(c.in, c.out);
      }
      i = j;
    }
  }

  // Chains: open ones from their first edge, then the cycles.
  std::vector<Chain> chains;
  {
    std::vector<char> visited(size_t(nb), 0);
    for (int64_t e = 0; e < nb; ++e)
    {
      if (hasPrev[size_t(e)] || visited[size_t(e)])
        continue;
      Chain c;
      for (int64_t x = e; x >= 0 && !visited[size_t(x)]; x = next[size_t(x)])
      {
        visited[size_t(x)] = 1;
        c.edges.push_back(x);
      }
      chains.push_back(std::move(c));
    }
    for (int64_t e = 0; e < nb; ++e)
    {
      if (visited[size_t(e)])
        continue;
      std::vector<int64_t> cycle;
      int64_t x = e;
      while (x >= 0 && !visited[size_t(x)])
      {
        visited[size_t(x)] = 1;
        cycle.push_back(x);
        x = next[size_t(x)];
      }
      if (x == e)
        split_simple(le, cycle, chains);
      else
      {
        Chain c; // cannot happen with a one-to-one pairing; kept as an open chain
        c.edges = std::move(cycle);
        chains.push_back(std::move(c));
      }
    }
  }
  rep.loops_found = int64_t(chains.size());
  prog(0.1);

  // Fill the loops.
  struct PatchRecord
  {
    size_t hole;
    int64_t first_point;
    std::vector<double> unfaired; // coordinates of the new points before fairing
  };
  std::vector<PatchRecord> records;
  std::vector<int64_t> faceLoop; // patch index per output face beyond the input
  // Vertex sets of the faces so far, to refuse duplicates.
  std::unordered_set<std::array<int64_t, 3>, TripleHash> faceKeys;
  if (!chains.empty())
  {
    faceKeys.reserve(size_t(nf));
    for (int64_t f = 0; f < nf; ++f)
      faceKeys.insert(
        sorted_key(s.faces[size_t(3 * f)], s.faces[size_t(3 * f + 1)], s.faces[size_t(3 * f + 2)]));
  }
  for (size_t c = 0; c < chains.size(); ++c)
  {
    const Chain& ch = chains[c];
    HoleInfo info;
    info.edges = int64_t(ch.edges.size());
    info.first_point = le[size_t(ch.edges[0])].from;
    if (!ch.closed)
    {
      info.status = HoleStatus::NotClosed;
      rep.loops_not_closed++;
      rep.holes.push_back(info);
      continue;
    }
    if (info.edges > p.max_hole_edges)
    {
      info.status = HoleStatus::TooLarge;
      rep.loops_too_large++;
      rep.holes.push_back(info);
      continue;
    }
    const int n = int(ch.edges.size());
    std::vector<int64_t> verts(static_cast<size_t>(n));
    std::vector<V3> P(static_cast<size_t>(n)), bn(static_cast<size_t>(n));
    std::map<std::pair<int32_t, int32_t>, int64_t> pairs;
    for (int i = 0; i < n; ++i)
    {
      const LoopEdge& L = le[size_t(ch.edges[size_t(i)])];
      verts[size_t(i)] = L.from;
      P[size_t(i)] = pt(s.points, L.from);
      bn[size_t(i)] = L.normal;
      pairs[{ L.lo, L.hi }]++;
    }
    std::pair<int32_t, int32_t> pair = pairs.begin()->first;
    int64_t most = 0;
    for (const auto& kv : pairs)
      if (kv.second > most) // map order: ties go to the smallest pair
      {
        most = kv.second;
        pair = kv.first;
      }
    info.mixed_pairs = pairs.size() > 1;
    info.pair_edges = most;
    info.materials[0] = std::min(pair.first, pair.second);
    info.materials[1] = std::max(pair.first, pair.second);

    // Chords that already exist (outside the hole or in an earlier patch) are avoided.
    std::vector<uint8_t> forbidden(size_t(n) * size_t(n), 0);
    {
      std::unordered_map<int64_t, int> where;
      for (int i = 0; i < n; ++i)
        where[verts[size_t(i)]] = i;
      auto mark = [&](int i, int64_t w)
      {
        auto it = where.find(w);
        if (it == where.end())
          return;
        const int j = it->second;
        if (j == (i + 1) % n || i == (j + 1) % n || i == j)
          return;
        forbidden[size_t(i) * size_t(n) + size_t(j)] =
          forbidden[size_t(j) * size_t(n) + size_t(i)] = 1;
      };
      for (int i = 0; i < n; ++i)
      {
        const int64_t v = verts[size_t(i)];
        for (int64_t k = ctx.offsets[size_t(v)]; k < ctx.offsets[size_t(v + 1)]; ++k)
          mark(i, ctx.nbrs[size_t(k)]);
        auto it = ctx.extra.find(v);
        if (it != ctx.extra.end())
          for (int64_t w : it->second)
            mark(i, w);
      }
    }
    std::vector<std::array<int, 3>> local;
    if (!triangulate_polygon(P, bn, &forbidden, local))
      triangulate_polygon(P, bn, nullptr, local);
    // Never duplicate a face (only possible for triangles whose edges all exist already).
    bool duplicate = false;
    for (const auto& t : local)
      duplicate |= faceKeys.count(
                     sorted_key(verts[size_t(t[0])], verts[size_t(t[1])], verts[size_t(t[2])])) > 0;
    if (duplicate)
    {
      info.status = HoleStatus::Rejected;
      rep.loops_rejected++;
      rep.holes.push_back(info);
      continue;
    }

    Patch patch;
    for (const auto& t : local)
      patch.add({ verts[size_t(t[0])], verts[size_t(t[1])], verts[size_t(t[2])] });
    const int64_t firstNew = out.point_count();
    if (p.refine)
    {
      relax_all(patch, ctx);
      refine_patch(patch, ctx, p.density);
    }
    const int64_t lastNew = out.point_count();
    PatchRecord rec;
    rec.hole = rep.holes.size();
    rec.first_point = firstNew;
    rec.unfaired.assign(out.points.begin() + 3 * firstNew, out.points.end());
    if (p.fair_patch && lastNew > firstNew)
    {
      if (p.fairing == PatchFairing::ThinPlate)
      {
        info.faired =
          fair_thin_plate(patch, ctx, firstNew, lastNew, info.materials[0], info.materials[1]);
        if (!info.faired)
          std::copy(rec.unfaired.begin(), rec.unfaired.end(), out.points.begin() + 3 * firstNew);
      }
      else if (p.fair_iterations > 0)
      {
        fair_umbrella(patch, ctx, firstNew, lastNew, p.fair_iterations);
        info.faired = true;
      }
    }
    // Record the patch's edges at input points for later loops.
    for (const auto& kv : patch.edges)
    {
      const int64_t a = kv.first.first, b = kv.first.second;
      if (a < np && !ctx.input_edge(a, b))
      {
        auto& l = ctx.extra[a];
        if (std::find(l.begin(), l.end(), b) == l.end())
          l.push_back(b);
      }
      if (b < np && !ctx.input_edge(a, b))
      {
        auto& l = ctx.extra[b];
        if (std::find(l.begin(), l.end(), a) == l.end())
          l.push_back(a);
      }
    }
    info.status = HoleStatus::Filled;
    info.first_face = out.face_count();
    info.faces_added = int64_t(patch.tris.size());
    info.points_added = lastNew - firstNew;
    for (const auto& t : patch.tris)
    {
      faceKeys.insert(sorted_key(t[0], t[1], t[2]));
      out.faces.insert(out.faces.end(), t.begin(), t.end());
      out.materials.push_back(info.materials[0]);
      out.materials.push_back(info.materials[1]);
      faceLoop.push_back(int64_t(records.size()));
    }
    rep.loops_filled++;
    rep.mixed_pair_loops += info.mixed_pairs;
    rep.faces_added += info.faces_added;
    rep.points_added += info.points_added;
    records.push_back(std::move(rec));
    rep.holes.push_back(info);
    prog(0.1 + 0.8 * double(c + 1) / double(chains.size()));
  }

  // Undo the fairing of patches that intersect something.
  if (p.check_intersections && !records.empty())
  {
    std::vector<int64_t> query(faceLoop.size());
    for (size_t k = 0; k < query.size(); ++k)
      query[k] = nf + int64_t(k);
    auto hit_patches = [&]()
    {
      std::vector<char> hit(records.size(), 0);
      for (const auto& pr : find_intersections(out, query))
        for (int64_t f : { pr.first, pr.second })
          if (f >= nf)
            hit[size_t(faceLoop[size_t(f - nf)])] = 1;
      return hit;
    };
    std::vector<char> hit = hit_patches();
    bool reverted = false;
    for (size_t k = 0; k < records.size(); ++k)
    {
      HoleInfo& info = rep.holes[records[k].hole];
      if (!hit[k] || !info.faired)
        continue;
      std::copy(records[k].unfaired.begin(), records[k].unfaired.end(),
        out.points.begin() + 3 * records[k].first_point);
      info.faired = false;
      rep.fairing_reverted++;
      reverted = true;
    }
    if (reverted)
      hit = hit_patches();
    rep.intersecting_patches = int64_t(std::count(hit.begin(), hit.end(), char(1)));
  }
  prog(1.0);
  if (report)
    *report = std::move(rep);
  return out;
}
} // namespace biomesh

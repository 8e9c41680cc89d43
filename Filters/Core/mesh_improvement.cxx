#include "mesh_improvement.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <tuple>
#include <unordered_set>
#include <utility>
#include <vector>

#include "errors.h"
#include "improve/improver.h"
#include "memory_budget.h"
#include "quality.h"
#include "radix_sort.h"

namespace biomesh
{
namespace improve
{
// ---- flips (tets): 2-3 face removal and edge removal
// `near` (optional): only the cells it marks are candidates (the final worst-cell rounds
// pass the cells around the few bad ones instead of scanning the worst fifth of the mesh).
int64_t Improver::flip_pass(const std::vector<char>* near)
{
  if (!tets)
    return 0;
  const int64_t nt = m.cell_count();
  // The cells' qualities (replace_cells at the end changes the cache, after its last use).
  const std::vector<double>& q = mean_ratios();
  std::vector<char> touched(size_t(nt), 0);
  std::vector<std::array<int64_t, 4>> added;
  std::vector<int32_t> addedMat;
  std::vector<char> removed(size_t(nt), 0);
  int64_t flips = 0;
  // Tets around each vertex (the node-cell lists), for edge rings, shared faces and the "new
  // edge must not exist" test (an edge exists when a tet around one end holds the other, or
  // a flip of this pass made it). The pass used to build a sorted table of all faces and a
  // hash set of all edges each call (~0.8 s a call on 400 k tets).
  EdgeOracle edges{ m.cells, nc_off, nc, {} };

  // Edge removal around interior edges of the worst tets first.
  std::vector<int64_t> order;
  int64_t worstCount = 0;
  auto byQuality = [&](int64_t a, int64_t b)
  { return q[size_t(a)] != q[size_t(b)] ? q[size_t(a)] < q[size_t(b)] : a < b; };
  if (near)
  {
    for (int64_t t = 0; t < nt; ++t)
      if ((*near)[size_t(t)])
        order.push_back(t);
    std::sort(order.begin(), order.end(), byQuality);
    worstCount = int64_t(order.size());
  }
  else
  {
    // The worst fifth, sorted (byQuality is a total order: the same as a partial sort). Later
    // passes take only cells under the first pass's cut: as the mesh improves its worst fifth
    // holds better and better cells, whose edge removals nearly all fail (liver, 675 k tets:
    // the second pass's cut was 0.82, and of its 35 k cells above 0.7 0.7 % gained a flip).
    for (int64_t t = 0; t < nt; ++t)
      if (!(q[size_t(t)] >= flipCut))
        order.push_back(t);
    worstCount = std::min<int64_t>(std::max<int64_t>(1, nt / 5), int64_t(order.size()));
    if (worstCount > 0)
    {
      std::nth_element(order.begin(), order.begin() + (worstCount - 1), order.end(), byQuality);
      std::sort(order.begin(), order.begin() + worstCount, byQuality);
      if (!(flipCut < kInf))
        flipCut = q[size_t(order[size_t(worstCount - 1)])];
    }
  }
  // An edge that failed once in this pass fails again (positions do not change within the
  // pass; tets only become touched, edges only appear): each is tried once.
  FlatKeySet failed;
  for (int64_t oi = 0; oi < worstCount; ++oi)
  {
    const int64_t t0 = order[size_t(oi)];
    if (touched[size_t(t0)] || !active[size_t(t0)])
      continue;
    bool done = false;
    for (int i = 0; i < 4 && !done; ++i)
      for (int j = i + 1; j < 4 && !done; ++j)
      {
        const int64_t a = m.cells[size_t(4 * t0 + i)], b = m.cells[size_t(4 * t0 + j)];
        if (!movable_edge(a, b))
          continue;
        const uint64_t key = EdgeOracle::key(a, b);
        if (failed.contains(key))
          continue;
        done = try_edge_removal(a, b, q, touched, removed, added, addedMat, edges);
        if (!done)
          failed.insert(key);
      }
    flips += done;
    if (done)
      R.edge_removals++;
  }
  // The faces shared by two tets of which one is below worstQuality, in the order of their
  // sorted node triples (the order the full face table had).
  struct FaceRec
  {
    std::array<int64_t, 3> k;
    int64_t t1, t2;
  };
  std::vector<FaceRec> faces;
  {
    static const int fv[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
    for (int64_t t = 0; t < nt; ++t)
    {
      if (!(q[size_t(t)] <= worstQuality) || (near && !(*near)[size_t(t)]))
        continue;
      for (int i = 0; i < 4; ++i)
      {
        std::array<int64_t, 3> k{ m.cells[size_t(4 * t + fv[i][0])],
          m.cells[size_t(4 * t + fv[i][1])], m.cells[size_t(4 * t + fv[i][2])] };
        std::sort(k.begin(), k.end());
        // The face's two tets (the mesh was checked to have no face in three).
        const int64_t u = face_neighbour(t, k[0], k[1], k[2]);
        if (u >= 0)
          faces.push_back({ k, std::min(t, u), std::max(t, u) });
      }
    }
    std::sort(
      faces.begin(), faces.end(), [](const FaceRec& a, const FaceRec& b) { return a.k < b.k; });
    faces.erase(std::unique(faces.begin(), faces.end(),
                  [](const FaceRec& a, const FaceRec& b) { return a.k == b.k; }),
      faces.end());
  }
  // 2-3 face removal for faces of the worst tets.
  for (size_t i = 0; i < faces.size(); ++i)
  {
    const int64_t t1 = faces[i].t1, t2 = faces[i].t2;
    if (touched[size_t(t1)] || touched[size_t(t2)] || !active[size_t(t1)] || !active[size_t(t2)])
      continue;
    if (m.material[size_t(t1)] != m.material[size_t(t2)])
      continue;
    const double oldMin = std::min(q[size_t(t1)], q[size_t(t2)]);
    if (oldMin > worstQuality)
      continue;
    const auto& k = faces[i].k;
    // Apexes.
    int64_t d = -1, e = -1;
    for (int s = 0; s < 4; ++s)
    {
      const int64_t v1 = m.cells[size_t(4 * t1 + s)], v2 = m.cells[size_t(4 * t2 + s)];
      if (v1 != k[0] && v1 != k[1] && v1 != k[2])
        d = v1;
      if (v2 != k[0] && v2 != k[1] && v2 != k[2])
        e = v2;
    }
    if (d < 0 || e < 0 || edges.exists(d, e))
      continue;
    std::array<std::array<int64_t, 4>, 3> nt3;
    double newMin = kInf;
    bool ok = true;
    for (int s = 0; s < 3 && ok; ++s)
    {
      std::array<int64_t, 4> t{ k[size_t(s)], k[size_t((s + 1) % 3)], d, e };
      double p[4][3];
      for (int w = 0; w < 4; ++w)
        for (int a = 0; a < 3; ++a)
          p[w][a] = m.points[size_t(3 * t[size_t(w)] + a)];
      if (tet_signed_volume(p[0], p[1], p[2], p[3]) < 0)
      {
        std::swap(t[0], t[1]);
        for (int a = 0; a < 3; ++a)
          std::swap(p[0][a], p[1][a]);
      }
      const double qq = tet_mean_ratio(p);
      if (!(qq > 0))
        ok = false;
      newMin = std::min(newMin, qq);
      nt3[size_t(s)] = t;
    }
    // The three new tets must fill exactly the two old ones: their volumes add up.
    if (ok)
    {
      double vOld = 0, vNew = 0;
      for (int64_t t : { t1, t2 })
      {
        double p[4][3];
        load<4>(t, p);
        vOld += tet_signed_volume(p[0], p[1], p[2], p[3]);
      }
      for (const auto& t : nt3)
        vNew += tet_signed_volume(m.points.data() + 3 * t[0], m.points.data() + 3 * t[1],
          m.points.data() + 3 * t[2], m.points.data() + 3 * t[3]);
      ok = std::abs(vNew - vOld) <= 1e-9 * std::abs(vOld);
    }
    if (!ok || !(newMin > oldMin * 1.01))
      continue;
    touched[size_t(t1)] = touched[size_t(t2)] = 1;
    removed[size_t(t1)] = removed[size_t(t2)] = 1;
    for (const auto& t : nt3)
    {
      added.push_back(t);
      addedMat.push_back(m.material[size_t(t1)]);
    }
    edges.add(d, e);
    ++flips;
    R.flips23++;
  }
  if (flips == 0)
    return 0;
  replace_cells(removed, added, addedMat);
  return flips;
}

// The other tet holding the face (k0, k1, k2) of tet t, found through k0's node-cell list
// (the lowest-numbered, were there several); -1 on the boundary.
int64_t Improver::face_neighbour(int64_t t, int64_t k0, int64_t k1, int64_t k2) const
{
  for (int64_t x = nc_off[size_t(k0)]; x < nc_off[size_t(k0 + 1)]; ++x)
  {
    const int64_t u = nc[size_t(x)];
    if (u == t)
      continue;
    const int64_t* c = m.cells.data() + 4 * u;
    int hits = 0;
    for (int w = 0; w < 4; ++w)
      hits += (c[w] == k1) + (c[w] == k2);
    if (hits == 2)
      return u;
  }
  return -1;
}

bool Improver::movable_edge(int64_t a, int64_t b) const
{
  // Edges with both ends on the surface may lie on it: those are kept (checked exactly in
  // try_edge_removal by the closed ring of same-material tets).
  (void)a;
  (void)b;
  return true;
}

bool Improver::try_edge_removal(int64_t a, int64_t b, const std::vector<double>& q,
  std::vector<char>& touched, std::vector<char>& removed,
  std::vector<std::array<int64_t, 4>>& added, std::vector<int32_t>& addedMat, EdgeOracle& edges)
{
  // Rings of 3-7 tets, in fixed arrays (this runs for every edge of the worst fifth of the
  // tets, and most attempts fail).
  int64_t ring[7];
  size_t n = 0;
  for (int64_t i = nc_off[size_t(a)]; i < nc_off[size_t(a + 1)]; ++i)
  {
    const int64_t t = nc[size_t(i)];
    const int64_t* c = m.cells.data() + 4 * t;
    if (c[0] == b || c[1] == b || c[2] == b || c[3] == b)
    {
      if (n == 7)
        return false;
      ring[n++] = t;
    }
  }
  if (n < 3)
    return false;
  const int32_t mat = m.material[size_t(ring[0])];
  double oldMin = kInf;
  for (size_t r = 0; r < n; ++r)
  {
    const int64_t t = ring[r];
    if (touched[size_t(t)] || !active[size_t(t)] || m.material[size_t(t)] != mat)
      return false;
    oldMin = std::min(oldMin, q[size_t(t)]);
  }
  // Chain the opposite edges into a closed polygon.
  std::pair<int64_t, int64_t> opp[7];
  for (size_t r = 0; r < n; ++r)
  {
    const int64_t t = ring[r];
    int64_t o[2], k = 0;
    for (int i = 0; i < 4; ++i)
    {
      const int64_t v = m.cells[size_t(4 * t + i)];
      if (v != a && v != b)
        o[k++] = v;
    }
    opp[r] = { o[0], o[1] };
  }
  struct Poly
  {
    int64_t v[7];
    size_t count = 0;
    size_t size() const { return count; }
    int64_t back() const { return v[count - 1]; }
    int64_t front() const { return v[0]; }
    void push_back(int64_t x) { v[count++] = x; }
    int64_t operator[](size_t i) const { return v[i]; }
  } poly;
  poly.push_back(opp[0].first);
  poly.push_back(opp[0].second);
  char used[7] = { 0, 0, 0, 0, 0, 0, 0 };
  used[0] = 1;
  while (poly.size() < n)
  {
    bool found = false;
    for (size_t i = 0; i < n; ++i)
    {
      if (used[i])
        continue;
      if (opp[i].first == poly.back())
        poly.push_back(opp[i].second);
      else if (opp[i].second == poly.back())
        poly.push_back(opp[i].first);
      else
        continue;
      used[i] = 1;
      found = true;
      break;
    }
    if (!found)
      return false; // open ring: the edge is on the boundary or an interface
  }
  // The last opposite edge must close the polygon.
  {
    bool closes = false;
    for (size_t i = 0; i < n; ++i)
      if (!used[i] && ((opp[i].first == poly.back() && opp[i].second == poly.front()) ||
                        (opp[i].second == poly.back() && opp[i].first == poly.front())))
        closes = true;
    if (!closes)
      return false;
  }
  // Quality of triangle (i, j, k) of the polygon as two tets with a and b; values that are
  // certainly at most `thr` (the old worst quality x 1.01, which a new triangulation must
  // beat) may come back as any value <= thr: the DP then picks the same triangulation
  // whenever one beats thr, and none otherwise (most attempts fail, and the cube roots of
  // their hopeless tets were a quarter of the flip pass).
  const double thr = oldMin * 1.01;
  auto tri = [&](
               size_t i, size_t j, size_t k, std::array<int64_t, 4>& ta, std::array<int64_t, 4>& tb)
  {
    ta = { poly[i], poly[j], poly[k], a };
    tb = { poly[i], poly[k], poly[j], b };
    double qa, qb;
    {
      double p[4][3];
      for (int w = 0; w < 4; ++w)
        for (int c = 0; c < 3; ++c)
          p[w][c] = m.points[size_t(3 * ta[size_t(w)] + c)];
      if (tet_signed_volume(p[0], p[1], p[2], p[3]) < 0)
      {
        std::swap(ta[1], ta[2]);
        std::swap(tb[1], tb[2]);
        for (int c = 0; c < 3; ++c)
          std::swap(p[1][c], p[2][c]);
      }
      qa = tet_mean_ratio_above(p, thr);
      if (!(qa > thr))
        return qa;
    }
    {
      double p[4][3];
      for (int w = 0; w < 4; ++w)
        for (int c = 0; c < 3; ++c)
          p[w][c] = m.points[size_t(3 * tb[size_t(w)] + c)];
      qb = tet_signed_volume(p[0], p[1], p[2], p[3]) > 0 ? tet_mean_ratio_above(p, thr) : -1.0;
    }
    return std::min(qa, qb);
  };
  // Each triangle's value once (i < k < j). Every triangulation of the polygon has one
  // triangle on each polygon edge, so an edge none of whose triangles beats thr rules them
  // all out: the edges are checked first, which ends many failing attempts before the DP
  // (the liver's flip passes: 1.09 / 1.10 / 1.06 -> 0.97 / 0.79 / 0.87 s).
  double memo[7][7][7];
  bool known[7][7][7] = {};
  auto val = [&](size_t i, size_t k, size_t j)
  {
    if (!known[i][k][j])
    {
      std::array<int64_t, 4> ta, tb;
      memo[i][k][j] = tri(i, k, j, ta, tb);
      known[i][k][j] = true;
    }
    return memo[i][k][j];
  };
  for (size_t e = 0; e < n; ++e)
  {
    const size_t x = std::min(e, (e + 1) % n), y = std::max(e, (e + 1) % n);
    bool any = false;
    for (size_t k = 0; k < n && !any; ++k)
    {
      if (k == x || k == y)
        continue;
      // The triangle (x, y, k) with its corners in increasing order (x < y).
      any = k < x ? val(k, x, y) > thr : (k < y ? val(x, k, y) > thr : val(x, y, k) > thr);
    }
    if (!any)
      return false;
  }
  // DP over the polygon (Klingner and Shewchuk): best[i][j] = best min quality of a
  // triangulation of poly[i..j].
  double best[7][7];
  int split[7][7];
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j)
    {
      best[i][j] = kInf;
      split[i][j] = -1;
    }
  for (size_t len = 2; len < n; ++len)
    for (size_t i = 0; i + len < n; ++i)
    {
      const size_t j = i + len;
      best[i][j] = -kInf;
      for (size_t k = i + 1; k < j; ++k)
      {
        const double v = std::min({ best[i][k], best[k][j], val(i, k, j) });
        if (v > best[i][j])
        {
          best[i][j] = v;
          split[i][j] = int(k);
        }
      }
    }
  if (!(best[0][n - 1] > thr) || !(best[0][n - 1] > 0))
    return false;
  // Collect the triangles and check the new edges are new.
  std::vector<std::array<size_t, 3>> tris;
  std::vector<std::pair<size_t, size_t>> stack{ { 0, n - 1 } };
  while (!stack.empty())
  {
    auto [i, j] = stack.back();
    stack.pop_back();
    if (j - i < 2)
      continue;
    const size_t k = size_t(split[i][j]);
    tris.push_back({ i, k, j });
    stack.push_back({ i, k });
    stack.push_back({ k, j });
  }
  for (const auto& t : tris)
    for (int e = 0; e < 3; ++e)
    {
      const size_t x = t[size_t(e)], y = t[size_t((e + 1) % 3)];
      const bool polygonEdge =
        (y == x + 1) || (x == y + 1) || (x == 0 && y == n - 1) || (y == 0 && x == n - 1);
      if (!polygonEdge && edges.exists(poly[x], poly[y]))
        return false;
    }
  // Volumes must match (the new tets fill the old star exactly).
  double vOld = 0, vNew = 0;
  for (size_t r = 0; r < n; ++r)
  {
    double p[4][3];
    load<4>(ring[r], p);
    vOld += tet_signed_volume(p[0], p[1], p[2], p[3]);
  }
  std::vector<std::array<int64_t, 4>> newTets;
  for (const auto& t : tris)
  {
    std::array<int64_t, 4> ta, tb;
    tri(t[0], t[1], t[2], ta, tb);
    newTets.push_back(ta);
    newTets.push_back(tb);
    for (const auto& nt : { ta, tb })
      vNew += tet_signed_volume(m.points.data() + 3 * nt[0], m.points.data() + 3 * nt[1],
        m.points.data() + 3 * nt[2], m.points.data() + 3 * nt[3]);
  }
  if (std::abs(vNew - vOld) > 1e-9 * std::abs(vOld))
    return false;
  for (size_t r = 0; r < n; ++r)
  {
    touched[size_t(ring[r])] = 1;
    removed[size_t(ring[r])] = 1;
  }
  for (const auto& t : newTets)
  {
    added.push_back(t);
    addedMat.push_back(mat);
  }
  for (const auto& t : tris)
    for (int e = 0; e < 3; ++e)
      edges.add(poly[t[size_t(e)]], poly[t[size_t((e + 1) % 3)]]);
  return true;
}

// ---- vertex insertion and edge splits (tets)
// Vertex insertion (after Klingner and Shewchuk): for the worst tets that touch the
// boundary or an interface, insert a point a little inside from their constrained face,
// remove the tets whose circumsphere holds it (a cavity grown across unconstrained faces
// of one material only), and connect the cavity's faces to it. Accepted only when the new
// tets are all better than the worst tet they replace; the new node is free, so the
// smoothing that follows can move it further.
int64_t Improver::insert_pass(double threshold)
{
  if (!tets)
    return 0;
  const int64_t nt = m.cell_count();
  static const int fv[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
  // Neighbour across face i of tet t: the other tet holding its three nodes, when it has
  // the same material and both are active (-1: constrained or none). Looked up through the
  // node-cell lists near the worst tets only (a sorted table of all faces cost ~0.5 s a call
  // on 400 k tets).
  auto nbr_of = [&](int64_t t, int i) -> int64_t
  {
    const int64_t u = face_neighbour(t, m.cells[size_t(4 * t + fv[i][0])],
      m.cells[size_t(4 * t + fv[i][1])], m.cells[size_t(4 * t + fv[i][2])]);
    return u >= 0 && m.material[size_t(u)] == m.material[size_t(t)] && active[size_t(t)] &&
               active[size_t(u)]
             ? u
             : -1;
  };
  // The cells' qualities (replace_cells at the end changes the cache, after its last use).
  const std::vector<double>& q = mean_ratios();
  const std::vector<int64_t> order = worst_first(q, threshold);
  std::vector<char> touched(static_cast<size_t>(nt), 0), removed(static_cast<size_t>(nt), 0);
  std::vector<std::array<int64_t, 4>> added;
  std::vector<int32_t> addedMat;
  int64_t inserted = 0;
  auto P3 = [&](int64_t id) { return m.points.data() + 3 * id; };
  auto in_sphere = [&](int64_t t, const V3& p)
  {
    // Circumsphere test through the circumcentre.
    const double* a = P3(m.cells[size_t(4 * t)]);
    double A[3][3], rhs[3];
    for (int i = 0; i < 3; ++i)
    {
      const double* b = P3(m.cells[size_t(4 * t + i + 1)]);
      double n2 = 0;
      for (int c = 0; c < 3; ++c)
      {
        A[i][c] = b[c] - a[c];
        n2 += A[i][c] * A[i][c];
      }
      rhs[i] = 0.5 * n2;
    }
    const double d = det3(A);
    if (!(std::abs(d) > 0))
      return true;
    double x[3];
    for (int c = 0; c < 3; ++c)
    {
      double B[3][3];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          B[i][j] = j == c ? rhs[i] : A[i][j];
      x[c] = det3(B) / d;
    }
    double r2 = 0, d2 = 0;
    for (int c = 0; c < 3; ++c)
    {
      r2 += x[c] * x[c];
      const double e = p[size_t(c)] - a[c] - x[c];
      d2 += e * e;
    }
    return d2 < r2 * (1 - 1e-12);
  };
  const size_t budget = std::min<size_t>(order.size(), 2000);
  for (size_t oi = 0; oi < budget; ++oi)
  {
    const int64_t t0 = order[oi];
    if (touched[size_t(t0)])
      continue;
    // A constrained face of t0, and a point a little inside from it.
    int cf = -1;
    for (int i = 0; i < 4; ++i)
      if (nbr_of(t0, i) < 0)
        cf = i;
    const int64_t* c = m.cells.data() + 4 * t0;
    V3 p;
    if (cf >= 0)
    {
      const V3 a = pos(c[fv[cf][0]]), b = pos(c[fv[cf][1]]), d = pos(c[fv[cf][2]]);
      // fv faces are oriented outward for a positive tet: go against the normal.
      V3 n = geom::cross(geom::sub(b, a), geom::sub(d, a));
      const double nl = geom::norm(n);
      if (!(nl > 0))
        continue;
      n = geom::mul(n, -1.0 / nl);
      // Half way towards the opposite vertex's plane: inside the material even when the
      // tet spans a thin region between two nearby surfaces.
      const V3 apex = pos(c[cf]);
      const double ht = std::abs(geom::dot(geom::sub(apex, a), n));
      const double h =
        (geom::norm(geom::sub(b, a)) + geom::norm(geom::sub(d, b)) + geom::norm(geom::sub(a, d))) /
        3.0;
      p = geom::add(geom::mul(geom::add(geom::add(a, b), d), 1.0 / 3.0),
        geom::mul(n, std::min(0.5 * ht, 0.4 * h)));
    }
    else
    {
      p = geom::mul(
        geom::add(geom::add(pos(c[0]), pos(c[1])), geom::add(pos(c[2]), pos(c[3]))), 0.25);
    }
    // Cavity: from t0 across unconstrained faces, tets whose circumsphere holds p.
    std::vector<int64_t> cav{ t0 };
    std::unordered_set<int64_t> inCav{ t0 };
    for (size_t k = 0; k < cav.size() && cav.size() < 64; ++k)
      for (int i = 0; i < 4; ++i)
      {
        const int64_t n = nbr_of(cav[k], i);
        if (n < 0 || inCav.count(n) || touched[size_t(n)])
          continue;
        if (in_sphere(n, p))
        {
          cav.push_back(n);
          inCav.insert(n);
        }
      }
    // Star-shape: every cavity face must see p; drop offending tets (not t0) and retry.
    std::vector<std::array<int64_t, 4>> newTets;
    bool ok = false;
    for (int attempt = 0; attempt < 8 && !ok; ++attempt)
    {
      newTets.clear();
      bool bad = false;
      int64_t culprit = -1;
      for (int64_t t : cav)
        for (int i = 0; i < 4 && !bad; ++i)
        {
          const int64_t n = nbr_of(t, i);
          if (n >= 0 && inCav.count(n))
            continue;
          const int64_t* cc = m.cells.data() + 4 * t;
          std::array<int64_t, 4> nt4{ cc[fv[i][0]], cc[fv[i][2]], cc[fv[i][1]], -1 };
          // (face reversed so that p is on its positive side) + p
          const V3 x0 = pos(nt4[0]), x1 = pos(nt4[1]), x2 = pos(nt4[2]);
          if (!(tet_signed_volume(x0.data(), x1.data(), x2.data(), p.data()) > 0))
          {
            bad = true;
            culprit = t;
            break;
          }
          newTets.push_back(nt4);
        }
      if (!bad)
      {
        ok = true;
        break;
      }
      if (culprit == t0)
        break;
      cav.erase(std::remove(cav.begin(), cav.end(), culprit), cav.end());
      inCav.erase(culprit);
    }
    if (!ok || newTets.empty())
      continue;
    // Quality: new tets versus the worst cavity tet.
    double oldMin = kInf;
    for (int64_t t : cav)
      oldMin = std::min(oldMin, q[size_t(t)]);
    double newMin = kInf;
    for (auto& t : newTets)
    {
      double pp[4][3];
      for (int w = 0; w < 3; ++w)
        for (int a = 0; a < 3; ++a)
          pp[w][a] = m.points[size_t(3 * t[size_t(w)] + a)];
      for (int a = 0; a < 3; ++a)
        pp[3][a] = p[size_t(a)];
      newMin = std::min(newMin, tet_mean_ratio(pp));
    }
    if (!(newMin > oldMin * 1.05))
      continue;
    const int64_t id = m.point_count();
    m.points.insert(m.points.end(), p.begin(), p.end());
    state.push_back(NodeState::Free);
    slot.push_back(-1);
    for (auto& t : newTets)
    {
      t[3] = id;
      added.push_back(t);
      addedMat.push_back(m.material[size_t(t0)]);
    }
    for (int64_t t : cav)
    {
      touched[size_t(t)] = 1;
      removed[size_t(t)] = 1;
      // The cavity's neighbours must not be used by another insertion in this pass.
      for (int i = 0; i < 4; ++i)
        if (nbr_of(t, i) >= 0)
          touched[size_t(nbr_of(t, i))] = 1;
    }
    ++inserted;
  }
  if (!inserted)
    return 0;
  R.insertions += inserted;
  replace_cells(removed, added, addedMat);
  return inserted;
}

// Two kinds of bad tet resist smoothing and flips: a "cap" with all four nodes on the
// surface, whose two faces lie on the boundary or an interface where it bends (its nodes
// stay on the surface, and its surface edge is in no other tet), and a tet standing on an
// obtuse surface triangle. Splitting one of the bad tet's edges cuts every tet around the
// edge in two: an interior edge gets a free node, placed where the worst new tet is best;
// an edge inside one sheet of the surface gets a node on that sheet (its midpoint
// projected onto the input surface triangles of its ends), which then slides like the
// other sheet nodes. Junction-curve edges are never split. A split is kept only when the
// worst tet around the edge improves by 5 %.
int64_t Improver::split_pass(double threshold)
{
  if (!tets)
    return 0;
  const int64_t nt = m.cell_count();
  const std::vector<double> q = split_qualities();
  const std::vector<int64_t> order = worst_first(q, threshold);
  static const int te[6][2] = { { 0, 1 }, { 0, 2 }, { 0, 3 }, { 1, 2 }, { 1, 3 }, { 2, 3 } };
  const double cosCrease = std::cos(P.crease_angle * 3.14159265358979323846 / 180.0);
  std::vector<char> touched(static_cast<size_t>(nt), 0), removed(static_cast<size_t>(nt), 0);
  std::vector<std::array<int64_t, 4>> added;
  std::vector<int32_t> addedMat;
  struct NewNode
  {
    V3 x;
    NodeState state;
    Umbrella u;
    V3 normal;
  };
  std::vector<NewNode> newNodes;
  const int64_t np0 = m.point_count();
  int64_t splits = 0;
  const size_t budget = std::min<size_t>(order.size(), 2000);
  for (size_t oi = 0; oi < budget; ++oi)
  {
    const int64_t t0 = order[oi];
    if (touched[size_t(t0)])
      continue;
    const int64_t* c0 = m.cells.data() + 4 * t0;
    double bestMin = 0;
    std::vector<int64_t> bestRing;
    std::vector<std::array<int64_t, 4>> bestTets;
    NewNode best;
    for (const auto& e : te)
    {
      const int64_t a = c0[e[0]], b = c0[e[1]];
      std::vector<int64_t> ring;
      bool ok = true;
      for (int64_t i = nc_off[size_t(a)]; i < nc_off[size_t(a + 1)] && ok; ++i)
      {
        const int64_t t = nc[size_t(i)];
        const int64_t* c = m.cells.data() + 4 * t;
        if (c[0] != b && c[1] != b && c[2] != b && c[3] != b)
          continue;
        ok = active[size_t(t)] && !touched[size_t(t)];
        ring.push_back(t);
      }
      if (!ok)
        continue;
      // Faces around the edge: (link vertex, tet); a link vertex in one tet is a boundary
      // face, in two tets of different materials an interface face.
      std::vector<std::pair<int64_t, int64_t>> link;
      for (int64_t t : ring)
        for (int k = 0; k < 4; ++k)
        {
          const int64_t w = m.cells[size_t(4 * t + k)];
          if (w != a && w != b)
            link.push_back({ w, t });
        }
      std::sort(link.begin(), link.end());
      std::vector<std::pair<int32_t, int32_t>> pairs;
      for (size_t i = 0; i < link.size() && ok;)
      {
        size_t j = i;
        while (j < link.size() && link[j].first == link[i].first)
          ++j;
        const int32_t m0 = m.material[size_t(link[i].second)];
        if (j - i == 1)
          pairs.push_back({ m0, std::numeric_limits<int32_t>::min() });
        else if (j - i == 2)
        {
          const int32_t m1 = m.material[size_t(link[i + 1].second)];
          if (m0 != m1)
            pairs.push_back({ std::min(m0, m1), std::max(m0, m1) });
        }
        else
          ok = false;
        i = j;
      }
      const bool interior = pairs.empty();
      if (!ok || !(interior || (pairs.size() == 2 && pairs[0] == pairs[1])))
        continue;
      NewNode node;
      node.state = NodeState::Free;
      const V3 mid = geom::mul(geom::add(pos(a), pos(b)), 0.5);
      if (!interior)
      {
        // Only with sliding surfaces, and with the input triangles of the ends to project on.
        if (P.surface_nodes == SurfaceNodes::Fixed)
          continue;
        // The ends' input triangles of this sheet (ends on junction curves have others).
        for (int64_t end : { a, b })
          if (slot[size_t(end)] >= 0 && state[size_t(end)] != NodeState::Project)
          {
            const Umbrella& ue = umbrella[size_t(slot[size_t(end)])];
            for (size_t k = 0; k < ue.tris.size(); ++k)
              if (ue.pairs[k] == pairs[0])
              {
                node.u.tris.push_back(ue.tris[k]);
                node.u.pairs.push_back(ue.pairs[k]);
              }
          }
        if (node.u.tris.empty())
          continue;
        double dmin = kInf;
        for (const auto& t : node.u.tris)
        {
          V3 y;
          const double d = geom::point_triangle_distance(mid, t[0], t[1], t[2], &y);
          if (d < dmin)
          {
            dmin = d;
            node.x = y;
          }
        }
        node.state =
          flat_umbrella(node.u, cosCrease, node.normal) ? NodeState::Slide : NodeState::Fixed;
      }
      // The new tets: each ring tet with a, then with b, replaced by the new node (-1).
      std::vector<std::array<int64_t, 4>> nts;
      for (int64_t t : ring)
        for (int64_t end : { a, b })
        {
          std::array<int64_t, 4> n4;
          for (int k = 0; k < 4; ++k)
          {
            const int64_t w = m.cells[size_t(4 * t + k)];
            n4[size_t(k)] = w == end ? -1 : w;
          }
          nts.push_back(n4);
        }
      double oldMin = kInf;
      for (int64_t t : ring)
        oldMin = std::min(oldMin, q[size_t(t)]);
      auto worst_new = [&](const V3& x)
      {
        double w = kInf;
        for (const auto& n4 : nts)
          w = std::min(w, new_tet_quality(n4, x));
        return w;
      };
      double newMin;
      if (interior)
      {
        const double len = geom::norm(geom::sub(pos(a), pos(b)));
        node.x = optimise_new_point(nts, mid, len);
        newMin = worst_new(node.x);
        static const V3 axes[3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
        compass_maximise(
          worst_new, node.x, newMin, axes, 0.05 * len, 1e-3 * len, [](const V3& y) { return y; });
      }
      else
        newMin = worst_new(node.x);
      if (newMin > std::max(bestMin, oldMin * 1.05))
      {
        bestMin = newMin;
        bestRing = ring;
        bestTets = nts;
        best = std::move(node);
      }
    }
    if (bestRing.empty())
      continue;
    const int64_t id = np0 + int64_t(newNodes.size());
    for (size_t i = 0; i < bestTets.size(); ++i)
    {
      auto n4 = bestTets[i];
      for (auto& w : n4)
        if (w < 0)
          w = id;
      added.push_back(n4);
      addedMat.push_back(m.material[size_t(bestRing[i / 2])]);
    }
    for (int64_t t : bestRing)
    {
      touched[size_t(t)] = 1;
      removed[size_t(t)] = 1;
    }
    newNodes.push_back(std::move(best));
    ++splits;
  }
  if (!splits)
    return 0;
  for (NewNode& n : newNodes)
  {
    m.points.insert(m.points.end(), n.x.begin(), n.x.end());
    state.push_back(n.state);
    if (n.u.tris.empty())
      slot.push_back(-1);
    else
    {
      slot.push_back(int64_t(umbrella.size()));
      umbrella.push_back(std::move(n.u));
      slideNormal.push_back(n.normal);
    }
  }
  replace_cells(removed, added, addedMat);
  R.insertions += splits;
  R.edge_splits += splits;
  return splits;
}

// split_quality of a tet whose node -1 is at x.
double Improver::new_tet_quality(const std::array<int64_t, 4>& n4, const V3& x) const
{
  double p[4][3];
  for (int k = 0; k < 4; ++k)
    for (int c = 0; c < 3; ++c)
      p[k][c] = n4[size_t(k)] < 0 ? x[size_t(c)] : m.points[size_t(3 * n4[size_t(k)] + c)];
  return split_quality(p);
}

// Position of the node -1 of the tets `nts` minimising the sum of their inverse mean ratios
// to the fourth power (the worst tets dominate): gradient descent with backtracking from x0,
// which must leave every tet positive. `h` scales the first step.
V3 Improver::optimise_new_point(
  const std::vector<std::array<int64_t, 4>>& nts, V3 x, double h) const
{
  auto objective = [&](const V3& y, V3* grad, double bound = kInf)
  {
    (void)bound;
    double f = 0;
    V3 g{ 0, 0, 0 };
    for (const auto& n4 : nts)
    {
      double p[4][3], gr[4][3];
      int which = 0;
      for (int k = 0; k < 4; ++k)
      {
        if (n4[size_t(k)] < 0)
          which = k;
        for (int c = 0; c < 3; ++c)
          p[k][c] = n4[size_t(k)] < 0 ? y[size_t(c)] : m.points[size_t(3 * n4[size_t(k)] + c)];
      }
      const double v = tet_inverse_mean_ratio(p, grad ? gr : nullptr);
      if (!std::isfinite(v))
        return kInf;
      const double v3 = v * v * v;
      f += v3 * v;
      if (grad)
        for (int c = 0; c < 3; ++c)
          g[size_t(c)] += 4 * v3 * gr[which][c];
    }
    if (grad)
      *grad = g;
    return f;
  };
  V3 g;
  double f = objective(x, &g);
  if (!std::isfinite(f))
    return x;
  descend(
    objective, x, f, g, 0.1 * h, 40, 16, [](const V3& gr, const V3&) { return gr; },
    [](const V3& y) { return y; });
  return x;
}

// ---- construction, adjacency, colouring, cell order and the per-cell caches
// With `mortonCells` the cells are ordered along a Morton curve (order_cells) after the
// nodes are classified, before the one adjacency build.
Improver::Improver(const VolumeMesh& in, const ImproveParams& p, ImproveReport& r, bool mortonCells)
  : P(p)
  , R(r)
  , m(in)
{
  nvc = m.verts_per_cell;
  tets = nvc == 4;
  const int64_t np = m.point_count();
  active.assign(size_t(m.cell_count()), 1);
  if (!p.materials.empty())
    for (int64_t c = 0; c < m.cell_count(); ++c)
      active[size_t(c)] = std::find(p.materials.begin(), p.materials.end(),
                            m.material[size_t(c)]) != p.materials.end();
  if (!p.cells.empty())
  {
    std::vector<char> sel(size_t(m.cell_count()), 0);
    for (int64_t c : p.cells)
      sel[size_t(c)] = 1;
    for (int64_t c = 0; c < m.cell_count(); ++c)
      active[size_t(c)] = active[size_t(c)] && sel[size_t(c)];
  }
  classify_nodes(np);
  if (mortonCells)
    order_cells();
  rebuild();
}

// `changed` (optional): the nodes whose cells changed since the last rebuild; the others keep
// their edge neighbour lists (node ids do not change, only cell ids), which are copied
// instead of gathered again (after a topological pass a few percent of the nodes changed).
void Improver::rebuild(const std::vector<char>* changed)
{
  const int64_t np = m.point_count();
  std::vector<int64_t> oldOff, oldNb;
  const bool reuse = changed && !nb_off.empty();
  if (reuse)
  {
    oldOff.swap(nb_off);
    oldNb.swap(nb);
  }
  const int64_t oldNp = reuse ? int64_t(oldOff.size()) - 1 : 0;
  auto keeps = [&](int64_t v)
  { return v < oldNp && v < int64_t(changed->size()) && !(*changed)[size_t(v)]; };
  nc_off.assign(size_t(np) + 1, 0);
  for (int64_t c = 0; c < m.cell_count(); ++c)
    for (int i = 0; i < nvc; ++i)
      nc_off[size_t(m.cells[size_t(nvc * c + i)]) + 1]++;
  std::partial_sum(nc_off.begin(), nc_off.end(), nc_off.begin());
  nc.resize(size_t(nc_off.back()));
  std::vector<int64_t> fill(nc_off.begin(), nc_off.end() - 1);
  for (int64_t c = 0; c < m.cell_count(); ++c)
    for (int i = 0; i < nvc; ++i)
    {
      const int64_t v = m.cells[size_t(nvc * c + i)];
      nc[size_t(fill[size_t(v)]++)] = c;
    }
  // Edge neighbours, gathered per node from its cells (sorted, unique): counted, then
  // filled, each in parallel over the nodes. Duplicates are dropped as they are met (a
  // per-thread stamp per node), so that only the ~15 distinct neighbours are sorted, not the
  // ~65 corners of the node's tets.
  static const int hexEdges[12][2] = { { 0, 1 }, { 1, 2 }, { 2, 3 }, { 3, 0 }, { 4, 5 }, { 5, 6 },
    { 6, 7 }, { 7, 4 }, { 0, 4 }, { 1, 5 }, { 2, 6 }, { 3, 7 } };
  auto gather = [&](int64_t v, std::vector<int64_t>& l, std::vector<uint32_t>& mark,
                  uint32_t& stamp, bool sorted)
  {
    l.clear();
    if (++stamp == 0) // wrapped: clear the stamps of earlier nodes
    {
      std::fill(mark.begin(), mark.end(), 0u);
      stamp = 1;
    }
    auto add = [&](int64_t w)
    {
      if (mark[size_t(w)] != stamp)
      {
        mark[size_t(w)] = stamp;
        l.push_back(w);
      }
    };
    for (int64_t i = nc_off[size_t(v)]; i < nc_off[size_t(v + 1)]; ++i)
    {
      const int64_t* cv = m.cells.data() + nvc * nc[size_t(i)];
      if (tets)
      {
        for (int k = 0; k < 4; ++k)
          if (cv[k] != v)
            add(cv[k]);
      }
      else
        for (const auto& e : hexEdges)
        {
          if (cv[e[0]] == v)
            add(cv[e[1]]);
          else if (cv[e[1]] == v)
            add(cv[e[0]]);
        }
    }
    if (sorted)
      std::sort(l.begin(), l.end());
  };
  // One gathering pass into slots of 3 per node-cell incidence (a tet corner has three edge
  // neighbours in its tet, a hex corner three), then the lists packed: gathering twice (count,
  // then fill) was 12 % of the liver's improvement, run after every topological pass.
  nb_off.assign(size_t(np) + 1, 0);
  // Kept between rebuilds (only the slots of each node's list are read): at ~65 MB for the
  // liver's 635 k tets it is above malloc's mmap threshold, and a fresh one each rebuild
  // was mapped and zeroed by the kernel each time.
  std::vector<int64_t>& wide = wideScratch;
  if (wide.size() < 3 * size_t(nc_off.back()))
    wide.resize(3 * size_t(nc_off.back()));
  parallel_for(np, 4096,
    [&](int64_t b, int64_t e)
    {
      // Stamps grow per thread across calls, so stale ones never match.
      thread_local std::vector<uint32_t> mark;
      thread_local uint32_t stamp = 0;
      if (mark.size() < size_t(np))
        mark.resize(size_t(np), 0u);
      std::vector<int64_t> l;
      for (int64_t v = b; v < e; ++v)
      {
        if (reuse && keeps(v))
        {
          const int64_t ob = oldOff[size_t(v)], oe = oldOff[size_t(v + 1)];
          nb_off[size_t(v + 1)] = oe - ob;
          std::copy(oldNb.begin() + ob, oldNb.begin() + oe, wide.begin() + 3 * nc_off[size_t(v)]);
          continue;
        }
        gather(v, l, mark, stamp, true);
        nb_off[size_t(v + 1)] = int64_t(l.size());
        std::copy(l.begin(), l.end(), wide.begin() + 3 * nc_off[size_t(v)]);
      }
    });
  std::partial_sum(nb_off.begin(), nb_off.end(), nb_off.begin());
  nb.resize(size_t(nb_off.back()));
  parallel_for(np, 4096,
    [&](int64_t b, int64_t e)
    {
      for (int64_t v = b; v < e; ++v)
        std::copy(wide.begin() + 3 * nc_off[size_t(v)],
          wide.begin() + 3 * nc_off[size_t(v)] + (nb_off[size_t(v + 1)] - nb_off[size_t(v)]),
          nb.begin() + nb_off[size_t(v)]);
    });
  // Greedy colouring of the movable nodes: no two nodes of a colour share a cell. Each node
  // takes the smallest colour none of its already coloured cell neighbours has (`seen`
  // stamps the colours met; for tets the cell neighbours are the edge neighbours).
  colors.clear();
  std::vector<int> color(size_t(np), -1);
  std::vector<int64_t> seen;
  auto note = [&](int64_t w, int64_t v)
  {
    const int c = color[size_t(w)];
    if (c < 0)
      return;
    if (size_t(c) >= seen.size())
      seen.resize(size_t(c) + 1, -1);
    seen[size_t(c)] = v;
  };
  for (int64_t v = 0; v < np; ++v)
  {
    if (!movable(v) || nc_off[size_t(v)] == nc_off[size_t(v + 1)])
      continue;
    if (tets)
      for (int64_t i = nb_off[size_t(v)]; i < nb_off[size_t(v + 1)]; ++i)
        note(nb[size_t(i)], v);
    else
      for (int64_t i = nc_off[size_t(v)]; i < nc_off[size_t(v + 1)]; ++i)
      {
        const int64_t c = nc[size_t(i)];
        for (int k = 0; k < nvc; ++k)
          note(m.cells[size_t(nvc * c + k)], v);
      }
    int col = 0;
    while (size_t(col) < seen.size() && seen[size_t(col)] == v)
      ++col;
    color[size_t(v)] = col;
    if (size_t(col) >= colors.size())
      colors.resize(size_t(col) + 1);
    colors[size_t(col)].push_back(v);
  }
}

// Drops the cells marked in `removed` (survivors keep their order), appends `added` (active),
// and rebuilds the adjacency.
void Improver::replace_cells(const std::vector<char>& removed,
  const std::vector<std::array<int64_t, 4>>& added, const std::vector<int32_t>& addedMat)
{
  const int64_t nt = m.cell_count();
  std::vector<int64_t> cells;
  std::vector<int32_t> mats;
  std::vector<char> act;
  // The nodes of removed and added cells: only their edge neighbours can change.
  std::vector<char> changedNodes(size_t(m.point_count()), 0);
  for (int64_t t = 0; t < nt; ++t)
    if (removed[size_t(t)])
      for (int i = 0; i < 4; ++i)
        changedNodes[size_t(m.cells[size_t(4 * t + i)])] = 1;
  for (const auto& a : added)
    for (int64_t w : a)
      changedNodes[size_t(w)] = 1;
  cells.reserve(m.cells.size() + 4 * added.size());
  for (int64_t t = 0; t < nt; ++t)
  {
    if (removed[size_t(t)])
      continue;
    cells.insert(cells.end(), m.cells.begin() + 4 * t, m.cells.begin() + 4 * t + 4);
    mats.push_back(m.material[size_t(t)]);
    act.push_back(active[size_t(t)]);
  }
  for (size_t i = 0; i < added.size(); ++i)
  {
    cells.insert(cells.end(), added[i].begin(), added[i].end());
    mats.push_back(addedMat[i]);
    act.push_back(1);
  }
  m.cells.swap(cells);
  m.material.swap(mats);
  active.swap(act);
  splitCache.compact(removed, added.size());
  meanCache.compact(removed, added.size());
  order_cells();
  rebuild(&changedNodes);
}

// Orders the cells along a Morton curve of their centroids (the caller rebuilds the
// adjacency). A node's cells then sit close together in memory: in TetGen's order they are
// scattered over the whole cell array, and gathering a node's star missed the cache on almost
// every cell (liver mesh, 391 k tets: 64 % of the neighbour-list time was the load of a cell's
// first node). Only for tets with topological changes, whose passes renumber the cells anyway.
void Improver::order_cells()
{
  const int64_t nt = m.cell_count();
  const MortonFrame frame(m.points);
  std::vector<std::pair<uint64_t, int64_t>> key(static_cast<size_t>(nt));
  parallel_for(nt, 8192,
    [&](int64_t b, int64_t e)
    {
      for (int64_t c = b; c < e; ++c)
      {
        double x[3] = { 0, 0, 0 };
        for (int i = 0; i < nvc; ++i)
          for (int k = 0; k < 3; ++k)
            x[k] += m.points[size_t(3 * m.cells[size_t(nvc * c + i)] + k)] / nvc;
        key[size_t(c)] = { frame.code(x), c };
      }
    });
  radix_sort_by_first(key, &sortScratch); // the keys' second members are the cell ids, in order
  std::vector<int64_t> cells(m.cells.size());
  std::vector<int32_t> mats(static_cast<size_t>(nt));
  std::vector<char> act(static_cast<size_t>(nt));
  for (int64_t i = 0; i < nt; ++i)
  {
    const int64_t c = key[size_t(i)].second;
    std::copy(m.cells.begin() + nvc * c, m.cells.begin() + nvc * (c + 1), cells.begin() + nvc * i);
    mats[size_t(i)] = m.material[size_t(c)];
    act[size_t(i)] = active[size_t(c)];
  }
  m.cells.swap(cells);
  m.material.swap(mats);
  active.swap(act);
  splitCache.permute(key);
  meanCache.permute(key);
}

// What the splits and the worst-cell smoothing improve: 2.5 x the scaled Jacobian or the
// smallest dihedral angle / 36 degrees, whichever is lower (0.5 stands for SJ 0.2 or 18
// degrees). Not the mean ratio: a tet on an obtuse surface triangle has a fair mean ratio
// but one flat corner, which is what solvers and Verdict's tables see.
double Improver::split_quality(const double p[4][3])
{
  double lo, hi;
  tet_dihedral_range(p, lo, hi);
  return std::min(2.5 * tet_scaled_jacobian(p), lo / 36.0);
}

double Improver::split_quality(int64_t t) const
{
  double p[4][3];
  load<4>(t, p);
  return split_quality(p);
}

// split_quality of every cell (parallel). Kept between calls: set() marks the cells of a
// moved node stale, replace_cells and order_cells carry the values of the cells they keep;
// only stale cells are computed again (the final worst-cell rounds asked for all 369 k
// values of the liver mesh five times a round, 16 % of its improvement time).
std::vector<double> Improver::split_qualities() const
{
  return splitCache.fill(m.cell_count(), [&](int64_t t) { return split_quality(t); });
}

// cell_quality of every cell (parallel), kept between calls like the split qualities.
const std::vector<double>& Improver::mean_ratios() const
{
  return meanCache.fill(m.cell_count(), [&](int64_t t) { return cell_quality(t); });
}

// Cells sharing a node with a cell whose split_quality is below threshold (and those).
std::vector<char> Improver::cells_near_below(double threshold) const
{
  const std::vector<double> q = split_qualities();
  std::vector<char> near(size_t(m.cell_count()), 0);
  for (int64_t t = 0; t < m.cell_count(); ++t)
    if (active[size_t(t)] && q[size_t(t)] < threshold)
      for (int k = 0; k < 4; ++k)
      {
        const int64_t v = m.cells[size_t(4 * t + k)];
        for (int64_t i = nc_off[size_t(v)]; i < nc_off[size_t(v + 1)]; ++i)
          near[size_t(nc[size_t(i)])] = 1;
      }
  return near;
}

// Active cells whose split_quality is below `threshold`.
int64_t Improver::count_below(double threshold) const
{
  const std::vector<double> q = split_qualities();
  int64_t n = 0;
  for (int64_t t = 0; t < m.cell_count(); ++t)
    n += active[size_t(t)] && q[size_t(t)] < threshold;
  return n;
}

// The active cells whose quality q is below `threshold`, worst first (ties by id).
std::vector<int64_t> Improver::worst_first(const std::vector<double>& q, double threshold) const
{
  std::vector<int64_t> order;
  for (int64_t t = 0; t < int64_t(q.size()); ++t)
    if (active[size_t(t)] && q[size_t(t)] < threshold)
      order.push_back(t);
  std::sort(order.begin(), order.end(),
    [&](int64_t a, int64_t b)
    { return q[size_t(a)] != q[size_t(b)] ? q[size_t(a)] < q[size_t(b)] : a < b; });
  return order;
}

} // namespace improve

namespace
{
using improve::Improver;
using improve::MortonFrame;
using metrics::kInf;

void summarize(const VolumeMesh& m, double& mn, double& mean, int64_t& inverted)
{
  mn = kInf;
  double s = 0;
  inverted = 0;
  const int nv = m.verts_per_cell;
  for (int64_t c = 0; c < m.cell_count(); ++c)
  {
    double q;
    if (nv == 4)
    {
      double p[4][3];
      for (int i = 0; i < 4; ++i)
        for (int a = 0; a < 3; ++a)
          p[i][a] = m.points[size_t(3 * m.cells[size_t(4 * c + i)] + a)];
      q = tet_mean_ratio(p);
    }
    else
    {
      double p[8][3];
      for (int i = 0; i < 8; ++i)
        for (int a = 0; a < 3; ++a)
          p[i][a] = m.points[size_t(3 * m.cells[size_t(8 * c + i)] + a)];
      q = hex_mean_ratio(p);
    }
    mn = std::min(mn, q);
    s += q;
  }
  inverted = count_inverted(m);
  mean = m.cell_count() ? s / double(m.cell_count()) : 0;
}
} // namespace

VolumeMesh improve_mesh(
  const VolumeMesh& mesh, const ImproveParams& p, ImproveReport* report, const ProgressFn& progress)
{
  ProgressRange prog(progress);
  if (mesh.verts_per_cell != 4 && mesh.verts_per_cell != 8)
    throw InvalidInputError("mesh improvement needs tetrahedra or hexahedra");
  if (mesh.cell_count() == 0)
    throw InvalidInputError("the mesh has no cells");
  validate_cells(mesh, true); // node ids in range, one material per cell
  for (size_t i = 0; i < mesh.points.size(); ++i)
    if (!std::isfinite(mesh.points[i]))
      throw InvalidInputError("node " + std::to_string(i / 3) + " has a non-finite coordinate");
  // Cells that repeat a node, or tet faces shared by more than two tets, are not a mesh the
  // improvement can work on (found by fuzzing: edge removal read past its ring).
  {
    validate_distinct_nodes(mesh);
    const int nvc = mesh.verts_per_cell;
    auto overlap = [](int64_t a, int64_t b, int64_t c)
    {
      return InvalidInputError("the face (" + std::to_string(a) + ", " + std::to_string(b) + ", " +
                               std::to_string(c) +
                               ") is shared by more than two tets: the cells overlap");
    };
    // Up to 2^21 nodes a sorted face packs into one 64-bit key that sorts as the triple does
    // (the sort of 1.6 M triples was ~0.3 s on the liver; packed keys sort ~3x faster).
    if (nvc != 4)
    {
      // Hexes: no face test here.
    }
    else if (mesh.point_count() <= (int64_t(1) << 21))
    {
      std::vector<uint64_t> keys;
      keys.reserve(size_t(4 * mesh.cell_count()));
      for (int64_t c = 0; c < mesh.cell_count(); ++c)
      {
        const int64_t* q = mesh.cells.data() + 4 * c;
        for (int i = 0; i < 4; ++i)
        {
          std::array<int64_t, 3> f = { q[(i + 1) % 4], q[(i + 2) % 4], q[(i + 3) % 4] };
          std::sort(f.begin(), f.end());
          keys.push_back(uint64_t(f[0]) << 42 | uint64_t(f[1]) << 21 | uint64_t(f[2]));
        }
      }
      radix_sort(keys);
      const uint64_t m21 = (uint64_t(1) << 21) - 1;
      for (size_t i = 2; i < keys.size(); ++i)
        if (keys[i] == keys[i - 2])
          throw overlap(
            int64_t(keys[i] >> 42), int64_t((keys[i] >> 21) & m21), int64_t(keys[i] & m21));
    }
    else
    {
      std::vector<std::array<int64_t, 3>> faces;
      for (int64_t c = 0; c < mesh.cell_count(); ++c)
      {
        const int64_t* q = mesh.cells.data() + 4 * c;
        for (int i = 0; i < 4; ++i)
        {
          std::array<int64_t, 3> f = { q[(i + 1) % 4], q[(i + 2) % 4], q[(i + 3) % 4] };
          std::sort(f.begin(), f.end());
          faces.push_back(f);
        }
      }
      std::sort(faces.begin(), faces.end());
      for (size_t i = 2; i < faces.size(); ++i)
        if (faces[i] == faces[i - 2])
          throw overlap(faces[i][0], faces[i][1], faces[i][2]);
    }
  }
  // Positions (x3), node states, node-cell lists, colouring, per-cell quality: ~40 bytes per
  // cell corner and ~150 per node.
  check_memory("improving " + std::to_string(mesh.cell_count()) + " cells",
    40.0 * double(mesh.cell_count()) * mesh.verts_per_cell + 150.0 * double(mesh.point_count()));
  if (p.iterations < 0)
    throw InvalidInputError("iterations must be at least 0");
  for (int64_t id : p.pinned)
    if (id < 0 || id >= mesh.point_count())
      throw InvalidInputError("pinned point id " + std::to_string(id) + " is out of range");
  for (int64_t id : p.projected)
    if (id < 0 || id >= mesh.point_count())
      throw InvalidInputError("projected point id " + std::to_string(id) + " is out of range");
  if (!p.projected.empty() && !p.project)
    throw InvalidInputError("projected points need a projection function");
  for (int64_t c : p.cells)
    if (c < 0 || c >= mesh.cell_count())
      throw InvalidInputError("cell id " + std::to_string(c) + " is out of range");
  ImproveReport local;
  ImproveReport& r = report ? *report : local;
  r = ImproveReport();
  summarize(mesh, r.min_quality_before, r.mean_quality_before, r.inverted_before);
  // Tets under the full method: the nodes are numbered along a Morton curve for the run (the
  // Improver orders the cells too) and put back in their order afterwards (new nodes follow).
  // In TetGen's order neighbouring nodes are far apart in memory, and gathering a node's star
  // missed the cache on nearly every cell and point.
  const bool renumber =
    mesh.verts_per_cell == 4 && p.method == ImproveMethod::Full && p.topological;
  const int64_t np0 = mesh.point_count();
  std::vector<int64_t> oldOf; // run's node id -> input node id
  ImproveParams runParams;
  VolumeMesh sorted;
  if (renumber)
  {
    const MortonFrame frame(mesh.points);
    std::vector<std::pair<uint64_t, int64_t>> key(static_cast<size_t>(np0));
    for (int64_t i = 0; i < np0; ++i)
      key[size_t(i)] = { frame.code(mesh.points.data() + 3 * i), i };
    radix_sort_by_first(key); // the keys' second members are the node ids, in order
    oldOf.resize(size_t(np0));
    std::vector<int64_t> newOf(static_cast<size_t>(np0));
    sorted.verts_per_cell = 4;
    sorted.points.resize(mesh.points.size());
    for (int64_t k = 0; k < np0; ++k)
    {
      const int64_t o = key[size_t(k)].second;
      oldOf[size_t(k)] = o;
      newOf[size_t(o)] = k;
      std::copy(mesh.points.begin() + 3 * o, mesh.points.begin() + 3 * o + 3,
        sorted.points.begin() + 3 * k);
    }
    sorted.cells.resize(mesh.cells.size());
    for (size_t i = 0; i < mesh.cells.size(); ++i)
      sorted.cells[i] = newOf[size_t(mesh.cells[i])];
    sorted.material = mesh.material;
    runParams = p;
    for (int64_t& id : runParams.pinned)
      id = newOf[size_t(id)];
    for (int64_t& id : runParams.projected)
      id = newOf[size_t(id)];
  }
  Improver imp(renumber ? sorted : mesh, renumber ? runParams : p, r, renumber);
  sorted = VolumeMesh(); // the Improver has its copy
  if (r.free_nodes + r.sliding_nodes == 0)
    throw InvalidInputError("every node is fixed (pinned, on the boundary or outside the selected "
                            "materials): nothing to improve");
  prog(0.05);
  switch (p.method)
  {
    case ImproveMethod::Laplacian:
      imp.laplacian(p.iterations);
      break;
    case ImproveMethod::SmartLaplacian:
      imp.smart_laplacian(p.iterations);
      break;
    case ImproveMethod::Untangle:
      imp.untangle_robust(std::max(p.iterations, 1) * 5);
      break;
    case ImproveMethod::Shape:
      if (count_inverted(imp.m) > 0)
        r.note = "shape optimisation needs an untangled mesh: inverted cells are left as they are";
      imp.shape(p.iterations);
      break;
    case ImproveMethod::Full:
    {
      if (count_inverted(imp.m) > 0)
        imp.untangle_robust(std::max(p.iterations, 1) * 5);
      const int rounds = std::max(1, p.iterations / 6);
      auto clock = [] { return std::chrono::steady_clock::now(); };
      auto secs = [](std::chrono::steady_clock::time_point a)
      { return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count(); };
      // Sweeps: 2 first, 1 per round, 1 at the end. Each visit takes one Newton step (free
      // nodes) or up to three gradient steps, and the fewer sweeps cost little quality (torso
      // 128^3 average scaled Jacobian 0.6598 -> 0.6581 with 4 / 2 / 2 sweeps; liver 0.708 ->
      // 0.707) for 2.3-2.5 s less CPU on the liver's 369 k tets.
      auto t0 = clock();
      imp.shape(2);
      r.seconds_smoothing += secs(t0);
      for (int round = 0; round < rounds; ++round)
      {
        int64_t changes = 0;
        if (p.topological && imp.tets)
        {
          t0 = clock();
          changes += imp.flip_pass();
          changes += imp.insert_pass(0.3);
          changes += imp.split_pass(0.5);
          r.seconds_topology += secs(t0);
        }
        // Later rounds weigh the worst cells more.
        imp.power = round == 0 ? 1 : 4;
        t0 = clock();
        imp.shape(1);
        r.seconds_smoothing += secs(t0);
        prog(0.1 + 0.85 * double(round + 1) / double(rounds));
        // Tets: stop when the flips found nothing; hexes (no flips): run every round.
        if (imp.tets && changes == 0 && round > 0)
          break;
      }
      imp.power = 1;
      if (imp.tets)
      {
        t0 = clock();
        // A last average-weighted smoothing, then the worst cells on the measures users see.
        imp.shape(1);
        // Up to 16 rounds while cells below the bound remain: smoothing and splits of the worst
        // cells, then (only while some are left) a flip pass over the cells around them, which
        // frees nodes that the smoothing had boxed in. Rounds stop once two rounds in a row
        // mend fewer than a tenth of the cells left under the bound (where the worst cells
        // cannot be mended, e.g. at jagged junction curves, the flips would only cost time; a
        // single poor round is not enough: next to the flat caps of the torso seeded with the
        // interior lattice, the first round mended 3 of 168 cells and the next ones 63, 22,
        // 24, 26 and 15). The bound,
        // 0.52 in split_quality (scaled Jacobian 0.208, 18.7 degrees), lies a little above the
        // figures users are promised (0.2, 18) so that cells the rounds leave just under it
        // still meet them.
        const double bound = 0.52;
        int64_t bad = imp.count_below(bound);
        bool poor = false; // the previous round mended fewer than a tenth
        for (int k = 0; k < 16 && bad > 0; ++k)
        {
          int64_t changes = imp.maxmin_pass(bound);
          if (p.topological)
          {
            changes += imp.split_pass(bound);
            if (imp.count_below(bound) > 0)
            {
              const std::vector<char> near = imp.cells_near_below(bound);
              changes += imp.flip_pass(&near);
            }
          }
          const int64_t left = imp.count_below(bound);
          const bool poorNow = 10 * left > 9 * bad;
          if (changes == 0 || (poor && poorNow))
            break;
          poor = poorNow;
          bad = left;
        }
        imp.maxmin_pass(bound);
        r.seconds_smoothing += secs(t0);
      }
      break;
    }
  }
  summarize(imp.m, r.min_quality_after, r.mean_quality_after, r.inverted_after);
  prog(1.0);
  VolumeMesh out = std::move(imp.m);
  if (renumber)
  {
    std::vector<double> pts(out.points.size());
    for (int64_t k = 0; k < out.point_count(); ++k)
    {
      const int64_t to = k < np0 ? oldOf[size_t(k)] : k;
      std::copy(out.points.begin() + 3 * k, out.points.begin() + 3 * k + 3, pts.begin() + 3 * to);
    }
    out.points.swap(pts);
    for (int64_t& id : out.cells)
      if (id < np0)
        id = oldOf[size_t(id)];
  }
  return out;
}
} // namespace biomesh

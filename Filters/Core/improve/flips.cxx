// Topological passes (tets): edge removal (3-2, 4-4 .. 7 tets around an edge, Klingner and
// Shewchuk's dynamic programme) and 2-3 face removal.
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "improver.h"

namespace biomesh
{
namespace improve
{
// A set of 64-bit keys: open addressing with linear probing, grown at half full (the
// flip pass's set of failed edges took ~900 k insertions on the liver, and std::unordered_set
// allocated a node for each).
class FlatKeySet
{
public:
  bool contains(uint64_t k) const
  {
    if (k == 0)
      return hasZero; // 0 marks an empty slot
    if (slots.empty())
      return false;
    for (size_t i = index(k);; i = (i + 1) & (slots.size() - 1))
    {
      if (slots[i] == k)
        return true;
      if (slots[i] == 0)
        return false;
    }
  }
  void insert(uint64_t k)
  {
    if (k == 0)
    {
      hasZero = true;
      return;
    }
    if (2 * (count + 1) > slots.size())
      grow();
    for (size_t i = index(k);; i = (i + 1) & (slots.size() - 1))
    {
      if (slots[i] == k)
        return;
      if (slots[i] == 0)
      {
        slots[i] = k;
        ++count;
        return;
      }
    }
  }

private:
  std::vector<uint64_t> slots;
  size_t count = 0;
  bool hasZero = false;
  size_t index(uint64_t k) const
  {
    k ^= k >> 33;
    k *= 0xFF51AFD7ED558CCDull;
    k ^= k >> 33;
    return size_t(k) & (slots.size() - 1);
  }
  void grow()
  {
    std::vector<uint64_t> old;
    old.swap(slots);
    slots.assign(old.empty() ? 1024 : 2 * old.size(), 0);
    count = 0;
    for (uint64_t k : old)
      if (k)
        insert(k);
  }
};

// Whether an edge exists in a tet mesh during one flip pass: one in the mesh the pass started
// from (a tet around one end holds the other) or one a flip of the pass made.
struct EdgeOracle
{
  const std::vector<int64_t>& cells;
  const std::vector<int64_t>& off;
  const std::vector<int64_t>& inc;
  FlatKeySet made;

  static uint64_t key(int64_t a, int64_t b)
  {
    if (a > b)
      std::swap(a, b);
    return uint64_t(a) * 0x9E3779B97F4A7C15ull ^ uint64_t(b);
  }
  bool exists(int64_t a, int64_t b) const
  {
    for (int64_t i = off[size_t(a)]; i < off[size_t(a + 1)]; ++i)
    {
      const int64_t* c = cells.data() + 4 * inc[size_t(i)];
      if (c[0] == b || c[1] == b || c[2] == b || c[3] == b)
        return true;
    }
    return made.contains(key(a, b));
  }
  void add(int64_t a, int64_t b) { made.insert(key(a, b)); }
};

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

} // namespace improve
} // namespace biomesh

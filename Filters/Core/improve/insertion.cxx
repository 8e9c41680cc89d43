// Topological passes (tets): vertex insertion at constrained faces and edge splits.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_set>
#include <utility>
#include <vector>

#include "improver.h"

namespace biomesh
{
namespace improve
{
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

} // namespace improve
} // namespace biomesh

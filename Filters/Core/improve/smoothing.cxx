// Smoothing passes of the improver: Laplacian and smart Laplacian, Knupp's untangling,
// shape optimisation of the inverse mean ratio (Newton steps for tet nodes, gradient steps
// otherwise) and the worst-cell compass search.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "improver.h"

#include "greedy_colour.h"
#include "triangle_locator.h"

namespace biomesh
{
namespace improve
{
// The nodes of `nodes` for which keep(v) holds, in their order; keep is evaluated in parallel
// (chunks of fixed size, concatenated in order: the list does not depend on the threads).
template <class K>
std::vector<int64_t> Improver::select_nodes(const std::vector<int64_t>& nodes, const K& keep)
{
  const int64_t n = int64_t(nodes.size());
  std::vector<char> flag(nodes.size(), 0);
  parallel_for(n, 512,
    [&](int64_t b, int64_t e)
    {
      for (int64_t k = b; k < e; ++k)
        flag[size_t(k)] = keep(nodes[size_t(k)]) ? 1 : 0;
    });
  std::vector<int64_t> out;
  for (int64_t k = 0; k < n; ++k)
    if (flag[size_t(k)])
      out.push_back(nodes[size_t(k)]);
  return out;
}

double Improver::cell_inverse_quality(int64_t c, int64_t node, const V3& x, double grad[3]) const
{
  // Inverse mean ratio of cell c with node `node` at x; gradient wrt that node (tets).
  if (tets)
  {
    double p[4][3], g[4][3];
    int which = -1;
    for (int i = 0; i < 4; ++i)
    {
      const int64_t id = m.cells[size_t(4 * c + i)];
      const double* q = id == node ? x.data() : m.points.data() + 3 * id;
      if (id == node)
        which = i;
      p[i][0] = q[0];
      p[i][1] = q[1];
      p[i][2] = q[2];
    }
    const double v = tet_inverse_mean_ratio(p, grad ? g : nullptr);
    if (grad && which >= 0 && std::isfinite(v))
      for (int a = 0; a < 3; ++a)
        grad[a] += g[which][a];
    return v;
  }
  double p[8][3];
  int which = -1;
  for (int i = 0; i < 8; ++i)
  {
    const int64_t id = m.cells[size_t(8 * c + i)];
    const double* q = id == node ? x.data() : m.points.data() + 3 * id;
    if (id == node)
      which = i;
    p[i][0] = q[0];
    p[i][1] = q[1];
    p[i][2] = q[2];
  }
  // The gradient form also without a gradient: its value, rounded as at the accepted points,
  // is what the line search compares.
  double dummy[3] = { 0, 0, 0 };
  return hex_inverse_mean_ratio_grad(p, which, grad ? grad : dummy, power);
}

bool Improver::cell_valid_with(int64_t c, int64_t node, const V3& x) const
{
  if (tets)
  {
    double p[4][3];
    load<4>(c, p, node, &x);
    return tet_signed_volume(p[0], p[1], p[2], p[3]) > 0;
  }
  double p[8][3];
  load<8>(c, p, node, &x);
  for (int k = 0; k < 8; ++k)
    if (!(corner_det(p, k) > 0))
      return false;
  return true;
}

double Improver::cell_quality_with(int64_t c, int64_t node, const V3& x) const
{
  if (tets)
  {
    double p[4][3];
    load<4>(c, p, node, &x);
    return tet_mean_ratio(p);
  }
  double p[8][3];
  load<8>(c, p, node, &x);
  return hex_mean_ratio(p);
}

// Sliding nodes stay on their original surface triangles.
V3 Improver::constrain(int64_t v, const V3& x) const
{
  if (state[size_t(v)] == NodeState::Project)
    return P.project(x, nullptr);
  if (state[size_t(v)] == NodeState::Curve)
  {
    const auto& c = umbrella[size_t(slot[size_t(v)])].curve;
    const V3 a = geom::closest_point_on_segment(x, c[0], c[1]);
    const V3 b = geom::closest_point_on_segment(x, c[1], c[2]);
    return geom::norm(geom::sub(x, a)) <= geom::norm(geom::sub(x, b)) ? a : b;
  }
  if (state[size_t(v)] != NodeState::Slide)
    return x;
  const Umbrella& u = umbrella[size_t(slot[size_t(v)])];
  double best = kInf;
  V3 out = x;
  for (const auto& t : u.tris)
  {
    V3 q;
    const double d = geom::point_triangle_distance(x, t[0], t[1], t[2], &q);
    if (d < best)
    {
      best = d;
      out = q;
    }
  }
  return out;
}

// The input-surface point the envelope of surface node v is measured from, for v at x: the
// closest point of its sheet (sliding node) or curve (curve node), else its input position.
V3 Improver::envelope_centre(int64_t v, const V3& x) const
{
  const NodeState s = state[size_t(v)];
  return (s == NodeState::Slide || s == NodeState::Curve)
           ? constrain(v, x)
           : umbrella[size_t(slot[size_t(v)])].anchor;
}

// The directions of a compass search over the nonzero axes (the leading ones): the axes, the
// diagonals of each pair and, with three axes, the four diagonals of all three. Returns how
// many.
int Improver::axis_directions(const V3 (&axes)[3], V3 (&dirs)[13])
{
  int nd = 0;
  for (int i = 0; i < 3; ++i)
    if (geom::norm(axes[i]) > 0)
      dirs[nd++] = axes[i];
  const int na = nd;
  for (int i = 0; i < na; ++i)
    for (int j = i + 1; j < na; ++j)
      for (double sg : { 1.0, -1.0 })
        dirs[nd++] = geom::mul(geom::add(axes[i], geom::mul(axes[j], sg)), 1.0 / std::sqrt(2.0));
  if (na == 3)
    for (double s1 : { 1.0, -1.0 })
      for (double s2 : { 1.0, -1.0 })
        dirs[nd++] =
          geom::mul(geom::add(axes[0], geom::add(geom::mul(axes[1], s1), geom::mul(axes[2], s2))),
            1.0 / std::sqrt(3.0));
  return nd;
}

// A trial position of surface node v within the envelope: at most P.surface_envelope from the
// input surface (its sheet for a sliding node, its curve for a curve node, its input position
// otherwise) and, on the outer boundary, on the inner side of each of its input boundary faces
// (the outer boundary never grows into the background, where another part of it may be close).
V3 Improver::envelope(int64_t v, const V3& x) const
{
  const Umbrella& u = umbrella[size_t(slot[size_t(v)])];
  const V3 ref = envelope_centre(v, x);
  V3 d = geom::sub(x, ref);
  const bool inwards =
    geom::norm(u.outward) > 0 && !(size_t(v) < outwardClear.size() && outwardClear[size_t(v)]);
  if (inwards)
    for (int pass = 0; pass < 3; ++pass)
      for (size_t k = 0; k < u.tris.size(); ++k)
        if (u.pairs[k].second == std::numeric_limits<int32_t>::min())
        {
          const auto& t = u.tris[k];
          V3 n = geom::cross(geom::sub(t[1], t[0]), geom::sub(t[2], t[0]));
          const double nl = geom::norm(n);
          if (!(nl > 0))
            continue;
          n = geom::mul(n, 1.0 / nl);
          const double out = geom::dot(d, n);
          if (out > 0)
            d = geom::sub(d, geom::mul(n, out));
        }
  // Whatever the alternating projections left outside (two faces meeting at a sharp angle) is
  // taken out along the mean outward normal.
  const double outMean = geom::dot(d, u.outward);
  if (inwards && outMean > 0)
    d = geom::sub(d, geom::mul(u.outward, outMean));
  const double dl = geom::norm(d);
  if (dl > P.surface_envelope)
    d = geom::mul(d, P.surface_envelope / dl);
  return geom::add(ref, d);
}

void Improver::laplacian(int iterations)
{
  for (int it = 0; it < iterations; ++it)
  {
    std::vector<double> next = m.points;
    parallel_for(m.point_count(), 4096,
      [&](int64_t b, int64_t e)
      {
        for (int64_t v = b; v < e; ++v)
        {
          if (!movable(v))
            continue;
          const V3 x = constrain(v, centroid(v));
          next[size_t(3 * v)] = x[0];
          next[size_t(3 * v + 1)] = x[1];
          next[size_t(3 * v + 2)] = x[2];
        }
      });
    m.points.swap(next);
    splitCache.v.clear();
    meanCache.v.clear();
    ++R.sweeps;
  }
}

void Improver::smart_laplacian(int iterations)
{
  for (int it = 0; it < iterations; ++it)
  {
    int64_t moved = 0;
    for (const auto& color : colors)
    {
      std::vector<char> did(color.size(), 0);
      parallel_for(int64_t(color.size()), 256,
        [&](int64_t b, int64_t e)
        {
          for (int64_t k = b; k < e; ++k)
          {
            const int64_t v = color[size_t(k)];
            const V3 x = constrain(v, centroid(v));
            double oldMin = kInf, newMin = kInf;
            bool ok = true;
            for (int64_t i = nc_off[size_t(v)]; i < nc_off[size_t(v + 1)] && ok; ++i)
            {
              const int64_t c = nc[size_t(i)];
              oldMin = std::min(oldMin, cell_quality(c));
              if (!cell_valid_with(c, v, x))
                ok = false;
              else
                newMin = std::min(newMin, cell_quality_with(c, v, x));
            }
            if (ok && newMin >= oldMin && geom::norm(geom::sub(x, pos(v))) > 0)
            {
              set(v, x);
              did[size_t(k)] = 1;
            }
          }
        });
      moved += std::count(did.begin(), did.end(), 1);
    }
    R.moves += moved;
    ++R.sweeps;
    if (moved == 0)
      break;
  }
}

// Knupp's untangling: minimise sum(|a - beta| - (a - beta)) over the corner determinants a
// around each node (smoothed by eps), which is zero once every a >= beta.
void Improver::untangle(int sweeps)
{
  // Scale: median |det| of the corners.
  std::vector<double> dets;
  for (int64_t c = 0; c < m.cell_count(); c += std::max<int64_t>(1, m.cell_count() / 20000))
    dets.push_back(std::abs(cell_min_det(c)));
  std::nth_element(dets.begin(), dets.begin() + long(dets.size() / 2), dets.end());
  const double scale = dets.empty() ? 1.0 : std::max(dets[dets.size() / 2], 1e-300);
  const double beta = 0.02 * scale, eps = 1e-3 * scale;
  // Cells that may be tangled: those tangled when the sweep starts and those a move of this
  // sweep touched. A node's cells change only when one of their nodes moves, so a node with
  // no such cell is not tangled and needs no test: the same nodes are selected as by testing
  // every node of every colour, without the corner determinants of every node's cells per
  // colour (85 % of a real skull's layer insertion at 4 mm went to those tests).
  std::vector<char> hot(size_t(m.cell_count()), 0);
  for (int s = 0; s < sweeps; ++s)
  {
    std::vector<int64_t> counts(size_t((m.cell_count() + 4095) / 4096), 0);
    parallel_for(m.cell_count(), 4096,
      [&](int64_t b, int64_t e)
      {
        int64_t inv = 0;
        for (int64_t c = b; c < e; ++c)
        {
          const double d = cell_min_det(c);
          hot[size_t(c)] = d < beta ? 1 : 0;
          inv += d > 0 ? 0 : 1;
        }
        counts[size_t(b / 4096)] = inv;
      });
    int64_t inverted = 0;
    for (int64_t x : counts)
      inverted += x;
    if (inverted == 0)
      break;
    for (const auto& color : colors)
    {
      // The colour's tangled nodes first (nodes of one colour share no cell, so one's move
      // cannot change whether another is tangled), then those alone in small chunks: late
      // sweeps have a few tangled nodes, and chunks of 256 of the colour's nodes put them all
      // in one or two chunks (one thread did the untangling of a 1 M-hex grid's layers).
      const std::vector<int64_t> work = select_nodes(color,
        [&](int64_t v)
        {
          // Only interior nodes untangle: sliding surface nodes would drag the surface's
          // triangulation along (measured: one tet could stay inverted).
          if (state[size_t(v)] != NodeState::Free && state[size_t(v)] != NodeState::Project)
            return false;
          for (int64_t i = nc_off[size_t(v)]; i < nc_off[size_t(v + 1)]; ++i)
            if (hot[size_t(nc[size_t(i)])] && cell_min_det(nc[size_t(i)]) < beta)
              return true;
          return false;
        });
      parallel_for(int64_t(work.size()), 2,
        [&](int64_t b, int64_t e)
        {
          for (int64_t k = b; k < e; ++k)
            untangle_node(work[size_t(k)], beta, eps);
        });
      // The moved nodes' cells (nodes of one colour share no cell: no two threads write one).
      parallel_for(int64_t(work.size()), 64,
        [&](int64_t b, int64_t e)
        {
          for (int64_t k = b; k < e; ++k)
          {
            const int64_t v = work[size_t(k)];
            for (int64_t i = nc_off[size_t(v)]; i < nc_off[size_t(v + 1)]; ++i)
              hot[size_t(nc[size_t(i)])] = 1;
          }
        });
    }
    ++R.sweeps;
  }
}

// Untangling with rescue: where node-by-node optimisation gets stuck (each node would have
// to invert a neighbour to fix its own cell), relax the free nodes within two rings of the
// remaining inverted cells towards their neighbours' average, then untangle again.
void Improver::untangle_robust(int sweeps)
{
  untangle(sweeps);
  for (int rescue = 0; rescue < 6 && count_inverted_now() > 0; ++rescue)
  {
    std::vector<char> mark(size_t(m.point_count()), 0);
    for (int64_t c = 0; c < m.cell_count(); ++c)
      if (!(cell_min_det(c) > 0))
        for (int i = 0; i < nvc; ++i)
          mark[size_t(m.cells[size_t(nvc * c + i)])] = 1;
    for (int ring = 0; ring < 2; ++ring)
    {
      std::vector<char> grow = mark;
      for (int64_t v = 0; v < m.point_count(); ++v)
        if (mark[size_t(v)])
          for (int64_t i = nb_off[size_t(v)]; i < nb_off[size_t(v + 1)]; ++i)
            grow[size_t(nb[size_t(i)])] = 1;
      mark.swap(grow);
    }
    for (int it = 0; it < 3; ++it)
      for (int64_t v = 0; v < m.point_count(); ++v)
        if (mark[size_t(v)] && state[size_t(v)] == NodeState::Free)
          set(v, centroid(v));
    untangle(sweeps);
    R.note = "untangling needed " + std::to_string(rescue + 1) + " rescue rounds";
  }
}

double Improver::untangle_objective(int64_t v, const V3& x, double beta, double eps) const
{
  double f = 0;
  for (int64_t i = nc_off[size_t(v)]; i < nc_off[size_t(v + 1)]; ++i)
  {
    const int64_t c = nc[size_t(i)];
    if (tets)
    {
      double p[4][3];
      load<4>(c, p, v, &x);
      const double a = 6.0 * tet_signed_volume(p[0], p[1], p[2], p[3]) - beta;
      f += std::sqrt(a * a + eps * eps) - a;
    }
    else
    {
      double p[8][3];
      load<8>(c, p, v, &x);
      for (int k = 0; k < 8; ++k)
      {
        const double a = corner_det(p, k) - beta;
        f += std::sqrt(a * a + eps * eps) - a;
      }
    }
  }
  return f;
}

void Improver::untangle_node(int64_t v, double beta, double eps)
{
  V3 x = pos(v);
  const double h = local_size(v);
  double f = untangle_objective(v, x, beta, eps);
  for (int it = 0; it < 20; ++it)
  {
    V3 g;
    const double dh = 1e-6 * h;
    for (int a = 0; a < 3; ++a)
    {
      V3 xp = x, xm = x;
      xp[size_t(a)] += dh;
      xm[size_t(a)] -= dh;
      g[size_t(a)] =
        (untangle_objective(v, xp, beta, eps) - untangle_objective(v, xm, beta, eps)) / (2 * dh);
    }
    const double gn = geom::norm(g);
    if (!(gn > 0))
      break;
    double t = 0.5 * h / gn;
    bool improved = false;
    for (int ls = 0; ls < 20; ++ls, t *= 0.5)
    {
      const V3 y = constrain(v, geom::sub(x, geom::mul(g, t)));
      const double fy = untangle_objective(v, y, beta, eps);
      if (fy < f)
      {
        x = y;
        f = fy;
        improved = true;
        break;
      }
    }
    if (!improved || f <= 1e-12 * (eps + beta))
      break;
  }
  set(v, x);
}

double Improver::cell_min_det(int64_t c) const
{
  if (tets)
  {
    double p[4][3];
    load<4>(c, p);
    return 6.0 * tet_signed_volume(p[0], p[1], p[2], p[3]);
  }
  double p[8][3];
  load<8>(c, p);
  double d = kInf;
  for (int k = 0; k < 8; ++k)
    d = std::min(d, corner_det(p, k));
  return d;
}

// Shape optimisation: per node, minimise the summed inverse mean ratio of its cells by
// gradient steps with backtracking; a step is taken only if it lowers the sum and keeps
// every cell valid (the inverse mean ratio is infinite for inverted cells: a barrier).
double Improver::shape(int sweeps)
{
  // Active set: after the first sweep only nodes next to a node that moved are revisited.
  const int64_t np = m.point_count();
  std::vector<char> dirty(static_cast<size_t>(np), 1), moved(static_cast<size_t>(np), 0);
  // Cell qualities for shape_node's skip test, updated as nodes move (nodes of one colour
  // share no cell, so the updates of one colour's parallel sweep do not overlap).
  mean_ratios();
  stepMemory.resize(size_t(np), 0.0);
  double last = total_inverse();
  for (int s = 0; s < sweeps; ++s)
  {
    for (const auto& color : colors)
    {
      // The colour's dirty nodes that shape_node would not skip, then those alone in small
      // chunks (after the first sweep they sit in a few runs of ids, which chunks of the
      // colour's nodes gave to one thread). The skip test reads the qualities of the node's
      // cells, which no other node of the colour changes.
      const std::vector<int64_t> work =
        select_nodes(color, [&](int64_t v) { return dirty[size_t(v)] && !shape_skips(v); });
      parallel_for(int64_t(work.size()), 8,
        [&](int64_t b, int64_t e)
        {
          for (int64_t k = b; k < e; ++k)
          {
            const int64_t v = work[size_t(k)];
            moved[size_t(v)] = shape_node(v) ? 1 : 0;
          }
        });
    }
    std::fill(dirty.begin(), dirty.end(), 0);
    int64_t nmoved = 0;
    for (int64_t v = 0; v < np; ++v)
    {
      if (!moved[size_t(v)])
        continue;
      ++nmoved;
      moved[size_t(v)] = 0;
      for (int64_t i = nc_off[size_t(v)]; i < nc_off[size_t(v + 1)]; ++i)
      {
        const int64_t c = nc[size_t(i)];
        for (int k = 0; k < nvc; ++k)
          dirty[size_t(m.cells[size_t(nvc * c + k)])] = 1;
      }
    }
    ++R.sweeps;
    const double now = total_inverse();
    if (nmoved == 0 || !(now < last * (1 - P.tolerance)))
    {
      last = now;
      break;
    }
    last = now;
  }
  return last;
}

// Hexes: the sum of the inverse mean ratios of node v's cells with v at x (the worst corners
// weighed inside cell_inverse_quality by the corner power); tets use star_objective. Without
// a gradient the sum stops, returning +inf, once it reaches `bound` (the terms are positive
// and rounded sums of them never decrease, so whether the full sum is below the bound is
// decided exactly).
double Improver::node_objective(int64_t v, const V3& x, V3* grad, double bound) const
{
  double f = 0;
  double g[3] = { 0, 0, 0 };
  for (int64_t i = nc_off[size_t(v)]; i < nc_off[size_t(v + 1)]; ++i)
  {
    double gc[3] = { 0, 0, 0 };
    const double q = cell_inverse_quality(nc[size_t(i)], v, x, grad ? gc : nullptr);
    if (!std::isfinite(q))
      return kInf;
    f += q;
    for (int a = 0; a < 3; ++a)
      g[a] += gc[a];
    if (!grad && f >= bound)
      return kInf;
  }
  if (grad)
    *grad = { g[0], g[1], g[2] };
  return f;
}

// The Newton steps' line search: trials snap(x + t dir) for t = 1, 1/2, ... (`searches` of
// them); the first whose star objective is below fx is taken (x, fx updated). Returns that t,
// 0 when none was.
template <class S>
double Improver::backtrack(const std::vector<StarTet>& star, const V3& xs, V3& x, double& fx,
  const V3& dir, int searches, const S& snap) const
{
  double t = 1;
  for (int ls = 0; ls < searches; ++ls, t *= 0.5)
  {
    const V3 y = snap(geom::add(x, geom::mul(dir, t)));
    const double fy = star_objective(star, geom::sub(y, xs), nullptr, fx, power);
    if (fy < fx)
    {
      x = y;
      fx = fy;
      return t;
    }
  }
  return 0;
}

// Newton's method with backtracking for a free tet node (the star gathered at xs, x the
// current position, fx its objective): up to `iterations` steps along -H^-1 g, each at most
// `maxStep` long, halved up to `searches` times until the objective drops. Returns whether x
// moved; false without a move also when the Hessian is not positive definite (the caller
// then takes gradient steps).
// g0, H0: the gradient and Hessian at x when the caller has them (fx is then their value).
bool Improver::newton(const std::vector<StarTet>& star, const V3& xs, V3& x, double& fx,
  double maxStep, int iterations, int searches, bool& indefinite, const double* g0,
  const double* H0) const
{
  bool moved = false;
  indefinite = false;
  for (int it = 0; it < iterations; ++it)
  {
    double g[3], H[6];
    const double f = it == 0 && g0 ? fx : star_hessian(star, geom::sub(x, xs), g, H, power);
    if (it == 0 && g0)
    {
      std::copy(g0, g0 + 3, g);
      std::copy(H0, H0 + 6, H);
    }
    if (!std::isfinite(f))
      break;
    // Cholesky of [H0 H1 H2; H1 H3 H4; H2 H4 H5].
    const double l00 = H[0];
    if (!(l00 > 0))
    {
      indefinite = !moved;
      break;
    }
    const double L00 = std::sqrt(l00), L10 = H[1] / L00, L20 = H[2] / L00;
    const double l11 = H[3] - L10 * L10;
    if (!(l11 > 0))
    {
      indefinite = !moved;
      break;
    }
    const double L11 = std::sqrt(l11), L21 = (H[4] - L20 * L10) / L11;
    const double l22 = H[5] - L20 * L20 - L21 * L21;
    if (!(l22 > 0))
    {
      indefinite = !moved;
      break;
    }
    const double L22 = std::sqrt(l22);
    // Solve L L^T d = -g.
    const double z0 = -g[0] / L00, z1 = (-g[1] - L10 * z0) / L11,
                 z2 = (-g[2] - L20 * z0 - L21 * z1) / L22;
    const double d2 = z2 / L22, d1 = (z1 - L21 * d2) / L11, d0 = (z0 - L10 * d1 - L20 * d2) / L00;
    V3 dir{ d0, d1, d2 };
    const double len = geom::norm(dir);
    if (!(len > 1e-14))
      break;
    if (len > maxStep)
      dir = geom::mul(dir, maxStep / len);
    const double t = backtrack(star, xs, x, fx, dir, searches, [](const V3& y) { return y; });
    if (!(t > 0))
      break;
    moved = true;
    // Converged: the step was a tiny fraction of the allowed one.
    if (t * std::min(len, maxStep) < 1e-3 * maxStep)
      break;
  }
  return moved;
}

// One Newton step for a sliding tet node, within the tangent plane of its sheet (normal n):
// the Hessian and gradient reduced to the plane, the step snapped back onto the surface by
// `snap` and halved up to `searches` times until the objective drops. Returns whether x
// moved; `indefinite` when the reduced Hessian is not positive definite (the caller then
// takes gradient steps).
template <class S>
bool Improver::newton_slide(const std::vector<StarTet>& star, const V3& xs, V3& x, double& fx,
  double maxStep, int searches, const V3& n, const S& snap, bool& indefinite, const double* g0,
  const double* H0) const
{
  indefinite = false;
  double g[3], H[6];
  const double f = g0 ? fx : star_hessian(star, geom::sub(x, xs), g, H, power);
  if (g0)
  {
    std::copy(g0, g0 + 3, g);
    std::copy(H0, H0 + 6, H);
  }
  if (!std::isfinite(f))
    return false;
  V3 t1 = std::abs(n[0]) < 0.9 ? V3{ 1, 0, 0 } : V3{ 0, 1, 0 };
  t1 = geom::sub(t1, geom::mul(n, geom::dot(t1, n)));
  const double l1 = geom::norm(t1);
  if (!(l1 > 0))
  {
    indefinite = true;
    return false;
  }
  t1 = geom::mul(t1, 1.0 / l1);
  const V3 t2 = geom::cross(n, t1);
  auto Hv = [&](const V3& a)
  {
    return V3{ H[0] * a[0] + H[1] * a[1] + H[2] * a[2], H[1] * a[0] + H[3] * a[1] + H[4] * a[2],
      H[2] * a[0] + H[4] * a[1] + H[5] * a[2] };
  };
  const V3 h1 = Hv(t1), h2 = Hv(t2);
  const double a = geom::dot(t1, h1), b = geom::dot(t1, h2), c = geom::dot(t2, h2);
  const double det = a * c - b * b;
  if (!(a > 0) || !(det > 0))
  {
    indefinite = true;
    return false;
  }
  const V3 gv{ g[0], g[1], g[2] };
  const double g1 = geom::dot(t1, gv), g2 = geom::dot(t2, gv);
  const double d1 = -(c * g1 - b * g2) / det, d2 = -(a * g2 - b * g1) / det;
  V3 dir = geom::add(geom::mul(t1, d1), geom::mul(t2, d2));
  const double len = geom::norm(dir);
  if (!(len > 1e-14))
    return false;
  if (len > maxStep)
    dir = geom::mul(dir, maxStep / len);
  return backtrack(star, xs, x, fx, dir, searches, snap) > 0;
}

// The part of gradient g (at x) along which node v may move: all of it for free nodes,
// within the surface for sliding and projected nodes, along the curve for curve nodes.
V3 Improver::tangential(int64_t v, V3 g, const V3& x) const
{
  if (state[size_t(v)] == NodeState::Slide)
  {
    const V3& n = slideNormal[size_t(slot[size_t(v)])];
    g = geom::sub(g, geom::mul(n, geom::dot(g, n)));
  }
  else if (state[size_t(v)] == NodeState::Curve)
  {
    // slideNormal holds the curve's tangent.
    const V3& t = slideNormal[size_t(slot[size_t(v)])];
    g = geom::mul(t, geom::dot(g, t));
  }
  else if (state[size_t(v)] == NodeState::Project)
  {
    V3 n{ 0, 0, 0 };
    P.project(x, &n);
    const double nl = geom::norm(n);
    if (nl > 0)
    {
      n = geom::mul(n, 1.0 / nl);
      g = geom::sub(g, geom::mul(n, geom::dot(g, n)));
    }
  }
  return g;
}

// Nodes whose cells are all good gain little: shape_node skips them (most of a TetGen mesh).
bool Improver::shape_skips(int64_t v) const
{
  double worst = kInf;
  for (int64_t i = nc_off[size_t(v)]; i < nc_off[size_t(v + 1)]; ++i)
    worst = std::min(worst, meanCache.v[size_t(nc[size_t(i)])]);
  return worst > skipAbove;
}

// Returns true when the node moved by more than 1e-3 of its local size.
bool Improver::shape_node(int64_t v)
{
  if (shape_skips(v))
    return false;
  V3 x = pos(v);
  // Tets: the node's cells with their other corners copied once (the line search evaluates
  // them ~10 times; gathering the corners through the cell list each time cost more than the
  // arithmetic; the values are those of the gathered corners, bit for bit).
  thread_local std::vector<StarTet> star;
  const V3 xs = x; // where the star was gathered
  auto objective = [&](const V3& y, V3* gy, double bound)
  {
    return tets ? star_objective(star, geom::sub(y, xs), gy, bound, power)
                : node_objective(v, y, gy, bound);
  };
  if (tets)
  {
    star.clear();
    for (int64_t i = nc_off[size_t(v)]; i < nc_off[size_t(v + 1)]; ++i)
    {
      const int64_t c = nc[size_t(i)];
      double p[4][3];
      load<4>(c, p);
      int which = 0;
      for (int k = 0; k < 4; ++k)
        if (m.cells[size_t(4 * c + k)] == v)
          which = k;
      StarTet st;
      make_star_tet(p, which, st);
      star.push_back(st);
    }
  }
  // Free and sliding tet nodes take a Newton step (sliding ones within their sheet's tangent
  // plane, snapped back onto it): liver improvement 7.9-8.2 -> 6.2-6.9 s CPU against
  // gradient steps for the sliding nodes, whose trials each project onto the input triangles.
  // Their objective, gradient and Hessian come from one pass over the star (the objective and
  // gradient are the star_objective's, bit for bit: the same terms summed in the same order).
  const bool useNewton =
    tets && newtonSteps > 0 &&
    (state[size_t(v)] == NodeState::Free || state[size_t(v)] == NodeState::Slide);
  V3 g;
  double gH[3], H[6];
  double f;
  if (useNewton)
  {
    f = star_hessian(star, geom::sub(x, xs), gH, H, power);
    g = { gH[0], gH[1], gH[2] };
  }
  else
    f = objective(x, &g, kInf);
  if (!std::isfinite(f))
    return false;
  const double h = local_size(v);
  const V3 x0 = x;
  bool moved = false, indefinite = true;
  if (useNewton)
    moved = state[size_t(v)] == NodeState::Free
              ? newton(star, xs, x, f, 0.2 * h, newtonSteps, 8, indefinite, gH, H)
              : newton_slide(
                  star, xs, x, f, 0.2 * h, 8, slideNormal[size_t(slot[size_t(v)])],
                  [&](const V3& y) { return constrain(v, y); }, indefinite, gH, H);
  if (indefinite) // no Newton step (other nodes, hexes) or no positive definite Hessian
    moved = descend(
      objective, x, f, g, 0.2 * h, 3, 12,
      [&](const V3& gr, const V3& at) { return tangential(v, gr, at); },
      [&](const V3& y) { return constrain(v, y); }, &stepMemory[size_t(v)]);
  if (moved)
  {
    set(v, x);
    for (int64_t i = nc_off[size_t(v)]; i < nc_off[size_t(v + 1)]; ++i)
      meanCache.v[size_t(nc[size_t(i)])] = cell_quality(nc[size_t(i)]);
  }
  return moved && geom::norm(geom::sub(x, x0)) > 1e-3 * h;
}

// The sum of the active cells' inverse mean ratios, from meanCache (kept current by
// shape_node; computing the qualities again each sweep was 3 % of the liver's improvement).
double Improver::total_inverse() const
{
  const int64_t n = m.cell_count();
  const int64_t grain = 8192;
  std::vector<double> part(size_t((n + grain - 1) / grain + 1), 0.0);
  parallel_for(n, grain,
    [&](int64_t b, int64_t e)
    {
      double s = 0;
      for (int64_t c = b; c < e; ++c)
      {
        if (!active[size_t(c)])
          continue;
        const double q = meanCache.v[size_t(c)];
        s += q > 0 ? 1.0 / q : 1e6;
      }
      part[size_t(b / grain)] = s;
    });
  return std::accumulate(part.begin(), part.end(), 0.0);
}

// Worst-cell smoothing (tets): the nodes of cells whose split_quality is below `threshold`
// move, in colours (below), to where the worst cell around them is best (a compass search on
// the smallest of the qualities that Verdict reports, which the smooth mean-ratio objective of
// shape() only approximates). Sliding nodes stay on their surface. Returns the moves made.
int64_t Improver::maxmin_pass(double threshold)
{
  if (!tets)
    return 0;
  std::vector<int64_t> nodes;
  const std::vector<double> q = split_qualities();
  for (int64_t t = 0; t < m.cell_count(); ++t)
    if (active[size_t(t)] && q[size_t(t)] < threshold)
      for (int k = 0; k < 4; ++k)
        nodes.push_back(m.cells[size_t(4 * t + k)]);
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  int64_t moves = 0;
  // Nodes that may leave the input surface within the envelope: surface nodes (they have an
  // umbrella; pinned ones have none) other than projected ones.
  auto in_envelope = [&](int64_t v)
  {
    return P.surface_envelope > 0 && slot[size_t(v)] >= 0 && state[size_t(v)] != NodeState::Project;
  };
  if (P.surface_envelope > 0 && envelopeBudget.empty())
  {
    // Outer-boundary nodes with clear background outside: no other part of the boundary within
    // four envelopes along their outward normal (a segment from just outside the node), so
    // that even if both sides move out by the envelope a gap remains.
    outwardClear.assign(size_t(m.point_count()), 0);
    {
      static const int fv[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
      SurfaceMesh b;
      b.points = m.points;
      for (int64_t t = 0; t < m.cell_count(); ++t)
        for (int k = 0; k < 4; ++k)
        {
          const int64_t* c = m.cells.data() + 4 * t;
          if (face_neighbour(t, c[fv[k][0]], c[fv[k][1]], c[fv[k][2]]) < 0)
          {
            b.faces.insert(b.faces.end(), { c[fv[k][0]], c[fv[k][1]], c[fv[k][2]] });
            b.materials.insert(b.materials.end(), { 0, 1 });
          }
        }
      if (b.face_count() > 0)
      {
        const TriangleLocator loc(b);
        const double e = P.surface_envelope;
        parallel_for(m.point_count(), 1024,
          [&](int64_t lo, int64_t hi)
          {
            for (int64_t v = lo; v < hi; ++v)
            {
              if (slot[size_t(v)] < 0)
                continue;
              const V3& n = umbrella[size_t(slot[size_t(v)])].outward;
              if (!(geom::norm(n) > 0))
                continue;
              const V3 x = pos(v);
              outwardClear[size_t(v)] = !loc.segment_hits(
                geom::add(x, geom::mul(n, 1e-3 * e)), geom::add(x, geom::mul(n, 4 * e)));
            }
          });
      }
    }
    for (int64_t t = 0; t < m.cell_count(); ++t)
    {
      double p[4][3];
      load<4>(t, p);
      envelopeBudget[m.material[size_t(t)]] += tet_signed_volume(p[0], p[1], p[2], p[3]);
    }
    for (auto& kv : envelopeBudget)
    {
      kv.second *= P.envelope_volume_budget;
      envelopeDebt[kv.first] = 0;
    }
  }
  // The volume each material of v's cells gains when v moves from `from` to y.
  using Gains = std::vector<std::pair<int32_t, double>>;
  auto volume_gain = [&](int64_t v, const V3& from, const V3& y, Gains& gain)
  {
    gain.clear();
    for (int64_t i = nc_off[size_t(v)]; i < nc_off[size_t(v + 1)]; ++i)
    {
      const int64_t c = nc[size_t(i)];
      double a[4][3], b[4][3];
      load<4>(c, a, v, &from);
      load<4>(c, b, v, &y);
      const double d =
        tet_signed_volume(b[0], b[1], b[2], b[3]) - tet_signed_volume(a[0], a[1], a[2], a[3]);
      const int32_t mat = m.material[size_t(c)];
      auto it =
        std::find_if(gain.begin(), gain.end(), [&](const auto& g) { return g.first == mat; });
      if (it == gain.end())
        gain.emplace_back(mat, d);
      else
        it->second += d;
    }
  };
  // Whether moving v from `from` to y keeps every material within its budget (or brings it
  // closer), against the debts as they stand (read only: the searches of a colour run in
  // parallel, and only the serial apply step below changes the debts).
  auto within_budget = [&](int64_t v, const V3& from, const V3& y, Gains& gain)
  {
    volume_gain(v, from, y, gain);
    for (const auto& g : gain)
    {
      const double now = envelopeDebt.at(g.first), next = now + g.second;
      if (std::abs(next) > envelopeBudget.at(g.first) && std::abs(next) > std::abs(now))
        return false;
    }
    return true;
  };
  // One node's search from the positions as they stand: where it would move (`x`), whether
  // that differs from where it is, and whether the last part was a move off the surface
  // within the envelope (from `surfaceX`, where the moves along the surface had left it).
  struct Search
  {
    V3 x, surfaceX;
    bool moved = false, movedOnSurface = false, offSurface = false;
  };
  auto search = [&](int64_t v, Search& out)
  {
    Gains gain;
    // The worst split_quality of v's cells with v at x, exact when above `bound`; at most
    // `bound` otherwise (the compass searches take a trial only when it beats the value they
    // hold, so they stop a trial at the first cell that is no better: the same moves for a
    // fraction of the quality evaluations). The cell that was worst at the last accepted
    // position goes first, since a move that fails mostly fails there.
    int64_t worstCell = nc_off[size_t(v)];
    auto worst_below = [&](const V3& x, double bound)
    {
      double w = kInf;
      const int64_t b = nc_off[size_t(v)], e = nc_off[size_t(v + 1)];
      int64_t arg = worstCell;
      for (int64_t k = 0; k < e - b; ++k)
      {
        const int64_t i = k == 0 ? worstCell : (b + k - 1 < worstCell ? b + k - 1 : b + k);
        const int64_t c = nc[size_t(i)];
        double p[4][3];
        load<4>(c, p, v, &x);
        if (!(tet_signed_volume(p[0], p[1], p[2], p[3]) > 0))
          return -kInf;
        const double qc = split_quality_above(p, bound);
        if (qc < w)
        {
          w = qc;
          arg = i;
        }
        if (!(w > bound))
          return w;
      }
      worstCell = arg;
      return w;
    };
    V3 x = pos(v);
    double f = worst_below(x, -kInf);
    // Bounded by the value the search holds (f, which the compass searches update).
    auto worst_with = [&](const V3& y) { return worst_below(y, f); };
    const double h = local_size(v);
    const double step = 0.1 * h;
    V3 axes[3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
    if (state[size_t(v)] == NodeState::Slide)
    {
      // Two directions within the surface.
      const V3& n = slideNormal[size_t(slot[size_t(v)])];
      V3 a = std::abs(n[0]) < 0.9 ? V3{ 1, 0, 0 } : V3{ 0, 1, 0 };
      a = geom::sub(a, geom::mul(n, geom::dot(a, n)));
      a = geom::mul(a, 1.0 / geom::norm(a));
      axes[0] = a;
      axes[1] = geom::cross(n, a);
      axes[2] = { 0, 0, 0 };
    }
    else if (state[size_t(v)] == NodeState::Curve)
    {
      axes[0] = slideNormal[size_t(slot[size_t(v)])];
      axes[1] = axes[2] = { 0, 0, 0 };
    }
    bool moved = false;
    if (movable(v))
      moved = compass_maximise(
        worst_with, x, f, axes, step, 1e-3 * h, [&](const V3& y) { return constrain(v, y); });
    if (f < threshold && movable(v))
    {
      // Still below: the diagonals of the axes too (where two cells are equally worst, each
      // axis move helps one and hurts the other while a diagonal may help both).
      V3 dirs[13];
      const int nd = axis_directions(axes, dirs);
      moved |= compass_maximise_dirs(
        worst_with, x, f, dirs, nd, step, 1e-3 * h, [&](const V3& y) { return constrain(v, y); },
        300);
    }
    out.surfaceX = x;
    out.movedOnSurface = moved;
    if (f < threshold && in_envelope(v))
    {
      // Still below: off the surface, in any direction within the envelope.
      static const V3 xyz[3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
      V3 dirs[13];
      const int nd = axis_directions(xyz, dirs);
      const double before = f;
      const V3 from = x;
      // Volume-neutral directions: orthogonal to the gradient of every material's volume in
      // v's cells (volumes are affine in one node's position, so differences are exact). A
      // sheet node keeps two directions, a curve node one, a corner none; what the curvature
      // still changes is held by the budget.
      std::vector<V3> basis;
      {
        // volume_gain lists the materials in the order of v's cells, the same for each axis.
        std::vector<V3> grads;
        for (int a = 0; a < 3; ++a)
        {
          V3 y = from;
          y[size_t(a)] += 1.0;
          volume_gain(v, from, y, gain);
          grads.resize(gain.size(), V3{ 0, 0, 0 });
          for (size_t k = 0; k < gain.size(); ++k)
            grads[k][size_t(a)] = gain[k].second;
        }
        for (const V3& e : grads)
        {
          V3 g = e;
          for (const V3& q : basis)
            g = geom::sub(g, geom::mul(q, geom::dot(g, q)));
          const double gl = geom::norm(g);
          if (gl > 1e-9 * geom::norm(e) && gl > 0)
            basis.push_back(geom::mul(g, 1.0 / gl));
        }
      }
      auto neutral = [&](const V3& y)
      {
        V3 d = geom::sub(y, from);
        for (const V3& q : basis)
          d = geom::sub(d, geom::mul(q, geom::dot(d, q)));
        return envelope(v, geom::add(from, d));
      };
      auto worst_within = [&](const V3& y)
      { return within_budget(v, from, y, gain) ? worst_with(y) : -kInf; };
      // Volume-neutral moves first; where they leave the cells below the bound, any move
      // within the envelope and the budget.
      const double envStep = std::min(step, 0.5 * P.surface_envelope);
      if (basis.size() < 3)
        compass_maximise_dirs(worst_within, x, f, dirs, nd, envStep, 1e-3 * h, neutral, 300);
      if (f < threshold)
        compass_maximise_dirs(
          worst_within, x, f, dirs, nd, envStep, 1e-3 * h,
          [&](const V3& y) { return envelope(v, y); }, 300);
      if (f > before)
      {
        moved = true;
        out.offSurface = true;
      }
    }
    out.x = x;
    out.moved = moved;
  };
  // The nodes in colours (greedy in id order; no two of a colour share a tet, i.e. an edge):
  // a colour's nodes search in parallel, each reading only its own tets, whose other nodes no
  // search of the colour moves. Then the moves are applied in the colour's order, each move
  // off the surface checked again against the debts as the earlier ones of the colour left
  // them (a move the budget no longer allows falls back to where it left the surface). The
  // result depends on the colouring, which depends only on the mesh: any thread count gives
  // the same mesh.
  std::vector<int64_t> visit;
  for (int64_t v : nodes)
    if ((movable(v) || in_envelope(v)) && state[size_t(v)] != NodeState::Project)
      visit.push_back(v);
  std::vector<int32_t> colour(size_t(m.point_count()), -1);
  const std::vector<std::vector<int64_t>> groups = greedy_colour(visit, colour,
    [&](int64_t v, const auto& note)
    {
      for (int64_t i = nb_off[size_t(v)]; i < nb_off[size_t(v + 1)]; ++i)
        note(nb[size_t(i)]);
    });
  std::vector<Search> found;
  Gains gain;
  for (const std::vector<int64_t>& g : groups)
  {
    found.assign(g.size(), Search());
    parallel_for(int64_t(g.size()), 4,
      [&](int64_t b, int64_t e)
      {
        for (int64_t k = b; k < e; ++k)
          search(g[size_t(k)], found[size_t(k)]);
      });
    for (size_t k = 0; k < g.size(); ++k)
    {
      const int64_t v = g[k];
      Search& r = found[k];
      if (r.offSurface)
      {
        if (within_budget(v, r.surfaceX, r.x, gain))
        {
          ++R.envelope_moves;
          for (const auto& d : gain)
            envelopeDebt[d.first] += d.second;
          R.envelope_max_offset =
            std::max(R.envelope_max_offset, geom::norm(geom::sub(r.x, envelope_centre(v, r.x))));
        }
        else
        {
          r.x = r.surfaceX;
          r.moved = r.movedOnSurface;
        }
      }
      if (r.moved)
      {
        set(v, r.x);
        ++moves;
      }
    }
  }
  R.moves += moves;
  return moves;
}

} // namespace improve
} // namespace biomesh

#pragma once
// The improver behind improve_mesh() (improve_mesh.h): the mesh being improved, its
// node classification, adjacency, colouring and per-cell caches, shared by the passes in
// improve/*.cxx (classification, smoothing, flips, insertion and splits, rebuild). Private
// to Filters/Core (not installed).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include "cell_metrics.h"
#include "cell_metrics_kernels.h"
#include "improve_mesh.h"
#include "parallel.h"
#include "triangle_geometry.h"
#include "volume_mesh.h"

namespace biomesh
{
namespace improve
{
using namespace metrics; // kInf, V3, the mean-ratio kernels and the star terms

// Morton (Z-order) keys of points in a box: 21 bits per axis, interleaved. `scale` maps the
// box's longest side onto the 21 bits.
struct MortonFrame
{
  double lo[3] = { kInf, kInf, kInf };
  double scale = 0;
  explicit MortonFrame(const std::vector<double>& xyz)
  {
    double hi[3] = { -kInf, -kInf, -kInf };
    for (size_t i = 0; i + 2 < xyz.size(); i += 3)
      for (int k = 0; k < 3; ++k)
      {
        lo[k] = std::min(lo[k], xyz[i + size_t(k)]);
        hi[k] = std::max(hi[k], xyz[i + size_t(k)]);
      }
    double side = 0;
    for (int k = 0; k < 3; ++k)
      side = std::max(side, hi[k] - lo[k]);
    scale = side > 0 ? double((1 << 21) - 1) / side : 0.0;
  }
  // Spreads the low 21 bits of x to every third bit.
  static uint64_t spread(uint64_t x)
  {
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffULL;
    x = (x | x << 16) & 0x1f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    x = (x | x << 2) & 0x1249249249249249ULL;
    return x;
  }
  uint64_t code(const double x[3]) const
  {
    uint64_t c = 0;
    for (int k = 0; k < 3; ++k)
    {
      // Clamped into the 21 bits; NaN goes to 0, as converting it to an integer would be
      // undefined (improve_mesh refuses non-finite points; this keeps the key defined anyway).
      double q = (x[k] - lo[k]) * scale;
      if (!(q > 0))
        q = 0;
      q = std::min(q, double((1 << 21) - 1));
      c |= spread(uint64_t(q)) << k;
    }
    return c;
  }
};

// Per-cell values kept between the improvement's passes (the split qualities, the mean
// ratios). An entry at kStale is computed again by the next fill(); a cache whose size is not
// the cell count keeps nothing. kStale is a value neither quality can return (they return at
// most 2.5 and may return NaN, which is then simply computed again).
struct CellCache
{
  static constexpr double kStale = 1e300;
  std::vector<double> v;

  // Every stale value of n cells from f (in parallel); a cache of another size starts over.
  template <class F>
  const std::vector<double>& fill(int64_t n, const F& f)
  {
    if (v.size() != size_t(n))
      v.assign(size_t(n), kStale);
    parallel_for(n, 4096,
      [&](int64_t b, int64_t e)
      {
        for (int64_t t = b; t < e; ++t)
          if (!(v[size_t(t)] < kStale))
            v[size_t(t)] = f(t);
      });
    return v;
  }
  void mark_stale(int64_t c)
  {
    if (!v.empty())
      v[size_t(c)] = kStale;
  }
  // The cells marked in `removed` dropped (the others keep their order), `appended` new
  // ones at the end.
  void compact(const std::vector<char>& removed, size_t appended)
  {
    if (v.size() != removed.size())
    {
      v.clear();
      return;
    }
    std::vector<double> out;
    out.reserve(v.size() + appended);
    for (size_t t = 0; t < v.size(); ++t)
      if (!removed[t])
        out.push_back(v[t]);
    out.insert(out.end(), appended, kStale);
    v.swap(out);
  }
  // New cell i is old cell order[i].second.
  void permute(const std::vector<std::pair<uint64_t, int64_t>>& order)
  {
    if (v.size() != order.size())
    {
      v.clear();
      return;
    }
    std::vector<double> out(v.size());
    for (size_t i = 0; i < order.size(); ++i)
      out[i] = v[size_t(order[i].second)];
    v.swap(out);
  }
};

// Edges of a tet mesh during one flip pass (flips.cxx).
struct EdgeOracle;

enum class NodeState : uint8_t
{
  Free,
  Slide, // on one sheet: moves within its input surface triangles
  Fixed,
  Project, // onto the caller's surface
  Curve    // on a junction curve: moves along its two input curve segments
};

struct Umbrella
{
  std::vector<std::array<V3, 3>> tris;            // the original surface triangles around a node
  std::vector<std::pair<int32_t, int32_t>> pairs; // the material pair of each
  std::array<V3, 3> curve{};                      // Curve nodes: neighbour, node, neighbour
  V3 anchor{};  // the node's input position (the centre of its envelope)
  V3 outward{}; // unit outward normal of its outer-boundary faces (zero: none)
};

class Improver
{
public:
  Improver(
    const VolumeMesh& in, const ImproveParams& p, ImproveReport& r, bool mortonCells = false);

  double cell_quality(int64_t c) const
  {
    if (tets)
    {
      double p[4][3];
      load<4>(c, p);
      return tet_mean_ratio(p);
    }
    double p[8][3];
    load<8>(c, p);
    return hex_mean_ratio(p);
  }

  template <int N>
  void load(int64_t c, double p[N][3], int64_t node = -1, const V3* x = nullptr) const
  {
    for (int i = 0; i < N; ++i)
    {
      const int64_t id = m.cells[size_t(N * c + i)];
      const double* q = (id == node && x) ? x->data() : m.points.data() + 3 * id;
      p[i][0] = q[0];
      p[i][1] = q[1];
      p[i][2] = q[2];
    }
  }

  V3 pos(int64_t v) const
  {
    return { m.points[size_t(3 * v)], m.points[size_t(3 * v + 1)], m.points[size_t(3 * v + 2)] };
  }

  void set(int64_t v, const V3& x)
  {
    m.points[size_t(3 * v)] = x[0];
    m.points[size_t(3 * v + 1)] = x[1];
    m.points[size_t(3 * v + 2)] = x[2];
    // The cached qualities of v's cells are stale (parallel callers move nodes of one colour,
    // which share no cell).
    for (int64_t i = nc_off[size_t(v)]; i < nc_off[size_t(v + 1)]; ++i)
    {
      splitCache.mark_stale(nc[size_t(i)]);
      meanCache.mark_stale(nc[size_t(i)]);
    }
  }

  bool movable(int64_t v) const { return state[size_t(v)] != NodeState::Fixed; }

  // Gradient descent with backtracking from x (objective fx, gradient g): up to `iterations`
  // steps, each along -tangent(g, x) of length `step` first, halved up to `searches` times
  // until f(y) drops below fx; `snap` maps a trial point to an allowed one. Trials are
  // evaluated without the gradient and bounded by fx (f(y, nullptr, fx): may stop at fx), the
  // gradient is computed at accepted points only when another step follows. Returns whether x
  // moved (x, fx updated). With `memory` (the length of the node's last accepted step, 0 for
  // none) the first trial is at most 4x that long and later steps start at twice the last
  // accepted one (never above `step`): trials mostly succeeded only after 4-6 halvings of the
  // fixed first length (liver mesh: 6 evaluations a step on average).
  template <class F, class T, class S>
  static bool descend(const F& f, V3& x, double& fx, V3 g, double step, int iterations,
    int searches, const T& tangent, const S& snap, double* memory = nullptr)
  {
    bool moved = false;
    double length = step;
    if (memory && *memory > 0)
      length = std::min(step, 4.0 * *memory);
    for (int it = 0; it < iterations; ++it)
    {
      g = tangent(g, x);
      const double gn = geom::norm(g);
      if (!(gn > 1e-14))
        break;
      double t = length / gn;
      bool improved = false;
      for (int ls = 0; ls < searches; ++ls, t *= 0.5)
      {
        const V3 y = snap(geom::sub(x, geom::mul(g, t)));
        const double fy = f(y, nullptr, fx);
        if (fy < fx)
        {
          x = y;
          fx = fy;
          if (it + 1 < iterations)
            f(y, &g, kInf);
          improved = true;
          if (memory)
          {
            *memory = t * gn;
            length = std::min(step, 2.0 * t * gn);
          }
          break;
        }
      }
      if (!improved)
        break;
      moved = true;
    }
    return moved;
  }

  // Compass search: moves x by +-step along each axis (zero axes skipped) while f grows,
  // halving the step when no move helps, down to minStep or 60 evaluations. `snap` maps a
  // trial point to an allowed one. Returns whether x moved (x, fx updated).
  template <class F, class S>
  static bool compass_maximise(
    const F& f, V3& x, double& fx, const V3 (&axes)[3], double step, double minStep, const S& snap)
  {
    return compass_maximise_dirs(f, x, fx, axes, 3, step, minStep, snap, 60);
  }

  template <class F, class S>
  static bool compass_maximise_dirs(const F& f, V3& x, double& fx, const V3* axes, int nAxes,
    double step, double minStep, const S& snap, int maxEvals)
  {
    bool moved = false;
    for (int evals = 0; evals < maxEvals && step > minStep;)
    {
      bool improved = false;
      for (int ai = 0; ai < nAxes; ++ai)
      {
        const V3& d = axes[ai];
        if (geom::norm(d) == 0)
          continue;
        for (double sgn : { 1.0, -1.0 })
        {
          const V3 y = snap(geom::add(x, geom::mul(d, sgn * step)));
          const double fy = f(y);
          ++evals;
          if (fy > fx)
          {
            x = y;
            fx = fy;
            improved = true;
          }
        }
      }
      if (!improved)
        step *= 0.5;
      moved |= improved;
    }
    return moved;
  }

  V3 centroid(int64_t v) const
  {
    V3 c{ 0, 0, 0 };
    const int64_t b = nb_off[size_t(v)], e = nb_off[size_t(v + 1)];
    for (int64_t i = b; i < e; ++i)
      c = geom::add(c, pos(nb[size_t(i)]));
    return e > b ? geom::mul(c, 1.0 / double(e - b)) : pos(v);
  }

  double local_size(int64_t v) const
  {
    double s = 0;
    const int64_t b = nb_off[size_t(v)], e = nb_off[size_t(v + 1)];
    for (int64_t i = b; i < e; ++i)
      s += geom::norm(geom::sub(pos(nb[size_t(i)]), pos(v)));
    return e > b ? s / double(e - b) : 1.0;
  }

  int64_t count_inverted_now() const { return count_inverted(m); }

  // ---- node classification (improve/classify.cxx) -----------------------------------------------
  bool curve_node(int64_t v, const std::vector<int64_t>& nbr,
    std::vector<std::pair<int32_t, int32_t>> pairs, Umbrella& u, double cosCrease, V3& t) const;
  static bool flat_umbrella(const Umbrella& u, double cosCrease, V3& n);
  void classify_nodes(int64_t np);

  // ---- smoothing: Laplacian, untangling, shape (Newton), worst cells (improve/smoothing.cxx) ----
  double cell_inverse_quality(int64_t c, int64_t node, const V3& x, double grad[3]) const;
  bool cell_valid_with(int64_t c, int64_t node, const V3& x) const;
  double cell_quality_with(int64_t c, int64_t node, const V3& x) const;
  V3 constrain(int64_t v, const V3& x) const;
  V3 envelope(int64_t v, const V3& x) const;
  V3 envelope_centre(int64_t v, const V3& x) const;
  static int axis_directions(const V3 (&axes)[3], V3 (&dirs)[13]);
  void laplacian(int iterations);
  void smart_laplacian(int iterations);
  void untangle(int sweeps);
  void untangle_robust(int sweeps);
  double untangle_objective(int64_t v, const V3& x, double beta, double eps) const;
  void untangle_node(int64_t v, double beta, double eps);
  double cell_min_det(int64_t c) const;
  double shape(int sweeps);
  double node_objective(int64_t v, const V3& x, V3* grad, double bound = kInf) const;
  template <class S>
  double backtrack(const std::vector<StarTet>& star, const V3& xs, V3& x, double& fx, const V3& dir,
    int searches, const S& snap) const;
  bool newton(const std::vector<StarTet>& star, const V3& xs, V3& x, double& fx, double maxStep,
    int iterations, int searches, bool& indefinite, const double* g0 = nullptr,
    const double* H0 = nullptr) const;
  template <class S>
  bool newton_slide(const std::vector<StarTet>& star, const V3& xs, V3& x, double& fx,
    double maxStep, int searches, const V3& n, const S& snap, bool& indefinite,
    const double* g0 = nullptr, const double* H0 = nullptr) const;
  V3 tangential(int64_t v, V3 g, const V3& x) const;
  bool shape_node(int64_t v);
  bool shape_skips(int64_t v) const;
  template <class K>
  static std::vector<int64_t> select_nodes(const std::vector<int64_t>& nodes, const K& keep);
  double total_inverse() const;
  int64_t maxmin_pass(double threshold);

  // ---- flips (tets): 2-3 face removal, edge removal (improve/flips.cxx) -------------------------
  int64_t flip_pass(const std::vector<char>* near = nullptr);
  int64_t face_neighbour(int64_t t, int64_t k0, int64_t k1, int64_t k2) const;
  bool movable_edge(int64_t a, int64_t b) const;
  bool try_edge_removal(int64_t a, int64_t b, const std::vector<double>& q,
    std::vector<char>& touched, std::vector<char>& removed,
    std::vector<std::array<int64_t, 4>>& added, std::vector<int32_t>& addedMat, EdgeOracle& edges);

  // ---- vertex insertion and edge splits (tets) (improve/insertion.cxx) --------------------------
  int64_t insert_pass(double threshold);
  int64_t split_pass(double threshold);
  double new_tet_quality(const std::array<int64_t, 4>& n4, const V3& x) const;
  V3 optimise_new_point(const std::vector<std::array<int64_t, 4>>& nts, V3 x, double h) const;

  // ---- adjacency, colouring, cell order, per-cell caches (improve/rebuild.cxx) ------------------
  void rebuild(const std::vector<char>* changed = nullptr);
  void replace_cells(const std::vector<char>& removed,
    const std::vector<std::array<int64_t, 4>>& added, const std::vector<int32_t>& addedMat);
  void order_cells();
  static double split_quality(const double p[4][3]);
  double split_quality(int64_t t) const;
  /// split_quality(p) when that is above `bound`; otherwise some value at most `bound` (the
  /// scaled Jacobian alone when it already decides, without the dihedral angles' arc cosines).
  static double split_quality_above(const double p[4][3], double bound);
  std::vector<double> split_qualities() const;
  const std::vector<double>& mean_ratios() const;
  std::vector<char> cells_near_below(double threshold) const;
  int64_t count_below(double threshold) const;
  std::vector<int64_t> worst_first(const std::vector<double>& q, double threshold) const;

  // ---- state ------------------------------------------------------------------------------------
  const ImproveParams& P;
  ImproveReport& R;
  VolumeMesh m;
  int nvc = 4;
  bool tets = true;
  double worstQuality = 0.5;      // flips are tried on tets below this mean ratio
  int power = 1;                  // exponent of the shape objective
  mutable CellCache meanCache;    // cell_quality() of each cell
  mutable CellCache splitCache;   // split_qualities() between calls
  std::vector<double> stepMemory; // each node's last accepted step length in shape()
  int newtonSteps = 1; // Newton steps per visit of a free tet node in shape() (0: gradient steps)
  double flipCut =
    kInf; // flip_pass: the first full pass's quality cut (later passes stay under it)
  double skipAbove = 0.9; // shape optimisation leaves nodes whose cells are all above this
  std::vector<char> active;
  std::vector<NodeState> state;
  std::vector<int64_t> slot;
  std::vector<Umbrella> umbrella;
  std::vector<V3> slideNormal;
  std::vector<int64_t> nc_off, nc, nb_off, nb;
  std::vector<int64_t> wideScratch; // rebuild(): the neighbour lists before packing
  std::vector<std::pair<uint64_t, int64_t>> sortScratch; // order_cells(): the radix sort's buffer
  std::vector<std::vector<int64_t>> colors;
  // Envelope moves (maxmin_pass): each material's summed volume change and its allowance.
  std::map<int32_t, double> envelopeDebt, envelopeBudget;
  std::vector<char> outwardClear; // maxmin_pass: boundary nodes that may move outwards
};
} // namespace improve
} // namespace biomesh

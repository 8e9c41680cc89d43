// The decimation's private state, shared by decimate.cxx (the collapses, flips and clean-up),
// decimate_relax.cxx (the tangential relaxation and its projections onto the input) and
// decimate_intersection_grid.cxx (the incremental grid of the current surface's triangles
// that answers the intersection tests). Not installed; include decimate.h instead.
#pragma once

#include "decimate.h"
#include "errors.h"
#include "memory_budget.h"
#include "parallel.h"
#include "surface_check.h"
#include "surface_features.h"
#include "surface_thickness.h"
#include "triangle_geometry.h"
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <queue>

namespace biomesh
{
namespace decimate_detail
{
using geom::kPi;
using geom::V3;

// Symmetric 4x4 quadric: cost(x) = x^T A x + 2 b^T x + c, stored as the upper triangle.
struct Quadric
{
  double q[10] = { 0, 0, 0, 0, 0, 0, 0, 0, 0, 0 }; // xx xy xz xw yy yz yw zz zw ww

  void add_plane(const V3& n, double d, double w = 1.0)
  {
    const double p[4] = { n[0], n[1], n[2], d };
    int k = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i; j < 4; ++j)
        q[k++] += w * p[i] * p[j];
  }
  Quadric& operator+=(const Quadric& o)
  {
    for (int i = 0; i < 10; ++i)
      q[i] += o.q[i];
    return *this;
  }
  double eval(const V3& x) const
  {
    const double X = x[0], Y = x[1], Z = x[2];
    return q[0] * X * X + 2 * q[1] * X * Y + 2 * q[2] * X * Z + 2 * q[3] * X + q[4] * Y * Y +
           2 * q[5] * Y * Z + 2 * q[6] * Y + q[7] * Z * Z + 2 * q[8] * Z + q[9];
  }
  Eigen::Matrix3d A() const
  {
    Eigen::Matrix3d m;
    m << q[0], q[1], q[2], q[1], q[4], q[5], q[2], q[5], q[7];
    return m;
  }
  Eigen::Vector3d b() const { return Eigen::Vector3d(q[3], q[6], q[8]); }
};

struct Candidate
{
  double cost;
  int64_t u, v; // u is removed, v kept (moved to target)
  uint32_t vu, vv;
  V3 target;
};

// What a decimation of one block of a surface takes from the whole surface (decimate()'s
// blocks): the per-point thickness and the median edge measured on the whole input, so that
// the sizing and the bounds derived from the median edge are those of the whole surface.
struct DecimatorSetup
{
  const std::vector<double>* thickness = nullptr; ///< point_thickness() per point of s
  double median_edge = 0;                         ///< > 0: used instead of s's own
  const std::vector<Quadric>* quadrics = nullptr; ///< per point of s: the starting quadrics
};

void initial_quadrics(const SurfaceMesh& s, const SurfaceFeatures& F, std::vector<Quadric>* Q,
  std::vector<double>& edgeLengths);

// The median of the distinct edges' lengths (1 when there is none): the unit of the
// decimation's bounds. Reorders `edgeLengths`.
double median_length(std::vector<double>& edgeLengths);

// What the blocks of a decimation share, measured once on the whole input: the starting
// quadrics, the median edge (over the faces' edge uses) and the per-point thickness (empty
// without thickness sizing).
struct WholeInput
{
  std::vector<Quadric> quadrics;
  double median_edge = 1;
  std::vector<double> thickness;
};
WholeInput measure_whole_input(const SurfaceMesh& s, const DecimateParams& p);

class Decimator
{
public:
  Decimator(const SurfaceMesh& s, const DecimateParams& p, DecimateReport& r,
    const DecimatorSetup& setup = {});

  void run(int64_t targetFaces, const ProgressRange& prog);

  // Edge flips within sheets that raise the smaller angle of the two triangles, keep the
  // normals close and create no intersection: cleans up the slivers the collapses leave.
  int64_t improve_by_flips(int rounds);

  bool try_flip(int64_t f, int64_t a, int64_t b);

  bool flip_intersects(const std::vector<std::array<V3, 3>>& tris,
    const std::vector<std::array<int64_t, 3>>& ids, int64_t f, int64_t g)
  {
    // (Dead faces are never in the grid: the collapse that kills a face removes it.)
    if (grid_hits(tris, ids, std::array<int64_t, 2>{ f, g }))
      return true;
    return pair_intersects(tris[0], ids[0], tris[1], ids[1]);
  }

  // Triangles below the angle bound (left by the input, e.g. a faired stair-step surface):
  // flip one of their edges if that helps, else collapse their shortest edge (all topology,
  // normal and intersection checks apply; the error bound does not). Returns how many remain.
  // `gentle` (the finishing pass, for triangles that are within the bound but thin): flips
  // only between nearly flat pairs and collapses only within the error bound, so that thin
  // structures keep their volume.
  int64_t remove_small_angles(int rounds, double angle, bool gentle = false);

  // Sheet vertices with three faces: the tet under such a vertex has three faces on the
  // surface, and neither TetGen nor the improvement can mend it (the worst tet of the 128^3
  // torso after improvement). Each is removed by a half-edge collapse into one of its
  // neighbours, which stays where it is (the other vertices do not move), within the error
  // bound and with every check of a collapse. Returns how many were removed.
  int64_t remove_valence3();

  // Tangential relaxation (after Botsch and Kobbelt's remeshing): each sheet vertex moves
  // halfway towards the centroid of its neighbours within its tangent plane, and is projected
  // back onto the input surface of its own sheet; moves that would turn a normal by more than
  // 30 degrees, create a triangle worse than the bound (or worse than before), or an
  // intersection are skipped. Interleaved with edge flips. Makes the triangles rounder, which
  // is what TetGen's quality refinement needs (long thin boundary triangles make it split the
  // boundary over and over).
  int64_t relax(int iterations);

  void build_reference_grid()
  {
    // The frame of the first intersection grid, or (without one) of the surface as it is now.
    refFrame = P.prevent_intersections ? frame0 : make_frame(2.0 * medianEdge);
    refCells.assign(refFrame.count(), {});
    for (size_t f = 0; f < refFaces.size(); ++f)
    {
      const auto& t = refFaces[f];
      const std::array<V3, 3> tr{ refPos[size_t(t[0])], refPos[size_t(t[1])],
        refPos[size_t(t[2])] };
      const auto r = refFrame.range_of(tr);
      const GridEntry e = entry_of(int64_t(f), tr);
      for (int64_t z = r[4]; z <= r[5]; ++z)
        for (int64_t y = r[2]; y <= r[3]; ++y)
          for (int64_t x = r[0]; x <= r[1]; ++x)
            refCells[refFrame.cell(x, y, z)].push_back(e);
    }
  }

  // Squared distance from p to the box [lo, hi] (0 inside).
  static double box_distance2(const V3& p, const double lo[3], const double hi[3])
  {
    double d2 = 0;
    for (int a = 0; a < 3; ++a)
    {
      const double t = p[size_t(a)] < lo[a] ? lo[a] - p[size_t(a)]
                                            : (p[size_t(a)] > hi[a] ? p[size_t(a)] - hi[a] : 0.0);
      d2 += t * t;
    }
    return d2;
  }

  // Closest point to p on the input faces of material pair pr, within two grid cells. The 27
  // cells around p are visited nearest first and those farther from p than the best face so
  // far are skipped (the relaxation's projections were 9 % of the liver pipeline's CPU time,
  // testing ~300 faces each); ties go to the face the plain z-y-x scan meets first, so the
  // result is the scan's.
  //
  // `hint` (optional): a face likely to be the nearest (where the point was projected before):
  // when the scan would meet it, it is the first best, so that the cells and faces beyond it
  // are pruned at once; the tie rule makes the result the scan's all the same. `face` gets the
  // nearest face's id.
  // Whether `hint` is a face project(p, pr, ..., hint) takes as its first best and lies within
  // `bound` of p: then the projection would succeed and be no farther than bound (the sag test
  // of the relaxation asks only that, and its hint usually answers it without the search).
  bool hint_within(
    const V3& p, const std::pair<int32_t, int32_t>& pr, int64_t hint, double bound) const
  {
    int64_t lo[3], hi[3];
    block_around(p, lo, hi);
    if (!hint_in_block(hint, pr, lo, hi))
      return false;
    const auto& t = refFaces[size_t(hint)];
    return geom::point_triangle_distance(
             p, refPos[size_t(t[0])], refPos[size_t(t[1])], refPos[size_t(t[2])]) <= bound;
  }

  // The reference grid's block of up to 3x3x3 cells around p's cell (clamped to the grid).
  void block_around(const V3& p, int64_t lo[3], int64_t hi[3]) const
  {
    const Frame& G = refFrame;
    for (int a = 0; a < 3; ++a)
    {
      const int64_t c =
        std::clamp(int64_t(std::floor((p[size_t(a)] - G.lo[a]) / G.h)), int64_t(0), G.n[a] - 1);
      lo[a] = std::max<int64_t>(0, c - 1);
      hi[a] = std::min(G.n[a] - 1, c + 1);
    }
  }

  // Whether input face `hint` is one project() takes as its first best for a point with block
  // [lo, hi]: a face of pair pr whose cell range meets the block.
  bool hint_in_block(int64_t hint, const std::pair<int32_t, int32_t>& pr, const int64_t lo[3],
    const int64_t hi[3]) const
  {
    if (hint < 0 || !(pairs[size_t(hint)] == pr))
      return false;
    const auto& t = refFaces[size_t(hint)];
    const auto r =
      refFrame.range_of({ refPos[size_t(t[0])], refPos[size_t(t[1])], refPos[size_t(t[2])] });
    return r[0] <= hi[0] && r[1] >= lo[0] && r[2] <= hi[1] && r[3] >= lo[1] && r[4] <= hi[2] &&
           r[5] >= lo[2];
  }

  bool project(const V3& p, const std::pair<int32_t, int32_t>& pr, V3& out, V3* normal = nullptr,
    int64_t hint = -1, int64_t* face = nullptr) const;

  bool moved_intersects(const std::vector<std::array<V3, 3>>& tris,
    const std::vector<std::array<int64_t, 3>>& ids, int64_t v)
  {
    for (size_t i = 0; i < tris.size(); ++i)
      for (size_t j = i + 1; j < tris.size(); ++j)
        if (pair_intersects(tris[i], ids[i], tris[j], ids[j]))
          return true;
    return grid_hits(tris, ids, vf[size_t(v)]);
  }

  SurfaceMesh result() const;

  // The quadrics of result()'s points, in its order.
  std::vector<Quadric> result_quadrics() const
  {
    std::vector<Quadric> q;
    for (size_t v = 0; v < pos.size(); ++v)
      if (vertAlive[v] && !vf[v].empty())
        q.push_back(Q[v]);
    return q;
  }

  // The input ids of result()'s points, in its order.
  std::vector<int64_t> result_sources() const
  {
    std::vector<int64_t> src;
    for (size_t v = 0; v < pos.size(); ++v)
      if (vertAlive[v] && !vf[v].empty())
        src.push_back(int64_t(v));
    return src;
  }

  int64_t alive_faces() const { return aliveFaces; }

private:
  const DecimateParams& P;
  DecimateReport& R;
  std::vector<V3> pos;
  std::vector<std::array<int64_t, 3>> faces;
  std::vector<std::pair<int32_t, int32_t>> pairs;
  std::vector<char> faceAlive, vertAlive, locked;
  std::vector<std::vector<int64_t>> vf;
  std::vector<VertexKind> kind;
  std::vector<Quadric> Q;
  std::vector<uint32_t> version;
  // Partners of refused collapses, reconsidered when the vertex's neighbourhood changes.
  std::vector<std::vector<int64_t>> refused;
  // The candidates: a binary heap of small entries (cost and edge, 24 bytes; cheapest first,
  // ties by edge), their targets and versions in a pool of slots.
  // The heap holds many stale entries (1.5 M pushes for 137 k collapses on the liver) and
  // its pops were ~20 % of the decimation with 56-byte candidates in it; the heap's moves
  // depend only on the comparisons, so the order of the pops is the same.
  struct HeapEntry
  {
    double cost;
    uint32_t u, v, slot;
    bool operator>(const HeapEntry& o) const
    {
      if (cost != o.cost)
        return cost > o.cost;
      if (u != o.u)
        return u > o.u;
      return v > o.v;
    }
  };
  struct Slot
  {
    V3 target;
    uint32_t vu, vv;
  };
  std::priority_queue<HeapEntry, std::vector<HeapEntry>, std::greater<HeapEntry>> heap;
  std::vector<Slot> slots;
  std::vector<uint32_t> freeSlots;

  void push_candidate(const Candidate& c)
  {
    uint32_t k;
    if (!freeSlots.empty())
    {
      k = freeSlots.back();
      freeSlots.pop_back();
    }
    else
    {
      k = uint32_t(slots.size());
      slots.emplace_back();
    }
    slots[k] = { c.target, c.vu, c.vv };
    heap.push({ c.cost, uint32_t(c.u), uint32_t(c.v), k });
  }

  Candidate pop()
  {
    const HeapEntry e = heap.top();
    heap.pop();
    const Slot& sl = slots[e.slot];
    Candidate c;
    c.cost = e.cost;
    c.u = e.u;
    c.v = e.v;
    c.vu = sl.vu;
    c.vv = sl.vv;
    c.target = sl.target;
    freeSlots.push_back(e.slot);
    return c;
  }
  int64_t aliveFaces = 0;
  double medianEdge = 1, maxError = -1, cosNormal = 0.5;
  double maxFlipAngle = 10.0, maxFlipVolume = 2e-3, sinMinAngle = 0;
  double maxEdge2 = 0;        // squared longest edge a collapse may create (0: none)
  std::vector<double> limit2; // per vertex: squared longest edge of the thickness sizing
  std::vector<int64_t> scratchFuv, scratchChanged, scratchOpp, scratchNu, scratchNv, scratchCommon,
    scratchRing, scratchAgain;
  mutable std::vector<int64_t> scratchAround; // optimum() (const)
  std::vector<int64_t> scratchGone;
  std::vector<FanFace> scratchFan;
  std::vector<std::array<int64_t, 2>> scratchEdges;
  std::vector<std::array<int64_t, 3>> scratchOld;
  std::vector<std::pair<int32_t, int32_t>> scratchPairs;
  std::vector<std::array<V3, 3>> scratchTri;
  std::vector<std::array<int64_t, 3>> scratchIds;
  // The input surface, for projecting relaxed vertices back onto it.
  std::vector<V3> refPos;
  std::vector<std::array<int64_t, 3>> refFaces;
  // Grid cells (of the input surface and of the current one) list the faces whose bounding box
  // meets them, with that box (in floats rounded outwards): the intersection tests and the
  // projections reject most faces from the list alone, without loading the face and its
  // points (those loads were the decimation's largest cost).
  struct GridEntry
  {
    int64_t f;
    float lo[3], hi[3];
  };
  // A uniform grid's placement: low corner, cell size, cells per axis.
  struct Frame
  {
    double lo[3] = { 0, 0, 0 }, h = 1;
    int64_t n[3] = { 1, 1, 1 };
    size_t cell(int64_t x, int64_t y, int64_t z) const { return size_t(x + n[0] * (y + n[1] * z)); }
    size_t count() const { return size_t(n[0] * n[1] * n[2]); }
    // The cells (clamped to the grid) under triangle t's bounding box: x0 x1 y0 y1 z0 z1.
    std::array<int64_t, 6> range_of(const std::array<V3, 3>& t) const
    {
      std::array<int64_t, 6> r;
      for (int a = 0; a < 3; ++a)
      {
        const double l = std::min({ t[0][size_t(a)], t[1][size_t(a)], t[2][size_t(a)] });
        const double u = std::max({ t[0][size_t(a)], t[1][size_t(a)], t[2][size_t(a)] });
        r[size_t(2 * a)] = std::clamp(int64_t(std::floor((l - lo[a]) / h)), int64_t(0), n[a] - 1);
        r[size_t(2 * a + 1)] =
          std::clamp(int64_t(std::floor((u - lo[a]) / h)), int64_t(0), n[a] - 1);
      }
      return r;
    }
  };
  // Reference grid (the input surface, for projections) and its frame.
  Frame refFrame;
  std::vector<std::vector<GridEntry>> refCells;
  // Intersection grid (the current surface). Its cells start at twice the median input edge
  // and grow with the faces: whenever the faces have halved since the grid was built it is
  // built again with cells sqrt(2) as large (with the input's cells a collapse late in the
  // liver's decimation scanned ~50 cells of thin faces; the tests' answers do not depend on
  // the cell size, only the time does).
  Frame frame0, grid;
  int64_t gridFaces = 0; // alive faces when the intersection grid was last built
  std::vector<std::vector<GridEntry>> cells;
  std::vector<std::array<int64_t, 6>> faceRange;
  std::vector<std::array<double, 6>> boxScratch;
  std::vector<uint32_t> stamp;
  uint32_t curStamp = 0;

  VertexKind eff_kind(int64_t v) const
  {
    return locked[size_t(v)] ? VertexKind::Corner : kind[size_t(v)];
  }

  // Faces around edge (a, b).
  void edge_faces(int64_t a, int64_t b, std::vector<int64_t>& out) const
  {
    out.clear();
    for (int64_t f : vf[size_t(a)])
    {
      const auto& t = faces[size_t(f)];
      if (t[0] == b || t[1] == b || t[2] == b)
        out.push_back(f);
    }
  }

  bool is_feature(int64_t a, int64_t b) const;

  static double face_min_angle(const V3& a, const V3& b, const V3& c)
  {
    return geom::min_angle_deg(a, b, c);
  }
  // Sine of the smallest angle: monotonic in the angle (which is at most 60 degrees), and
  // much cheaper than the angle itself.
  static double min_angle_sin(const V3& a, const V3& b, const V3& c)
  {
    const V3 ab = geom::sub(b, a), ac = geom::sub(c, a), bc = geom::sub(c, b);
    const double la = geom::dot(bc, bc), lb = geom::dot(ac, ac), lc = geom::dot(ab, ab);
    if (!(la > 0 && lb > 0 && lc > 0))
      return 0;
    const double area2 = geom::norm(geom::cross(ab, ac));
    const double big = la <= lb && la <= lc ? lb * lc : (lb <= la && lb <= lc ? la * lc : la * lb);
    return area2 / std::sqrt(big);
  }

  // Chooses direction and target of the collapse of edge (a, b); false if not allowed.
  bool plan(int64_t a, int64_t b, Candidate& c) const;

  // Quadric optimum of a sheet collapse, volume-preserving if asked; falls back to the best
  // of the endpoints and the midpoint when the system is singular.
  V3 optimum(const Quadric& q, int64_t u, int64_t v) const;

  void push(int64_t a, int64_t b)
  {
    Candidate c;
    if (plan(a, b, c))
      push_candidate(c);
  }

  // The distinct neighbours of v, sorted, in n (cleared first).
  void neighbours_into(int64_t v, std::vector<int64_t>& n) const
  {
    n.clear();
    for (int64_t f : vf[size_t(v)])
      for (int64_t w : faces[size_t(f)])
        if (w != v)
          n.push_back(w);
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }

  // ---- material wedges (surface_wedges.h) ------------------------------------------------
  // The edges of `tris` (vertex ids), each once.
  static void edges_of(
    const std::vector<std::array<int64_t, 3>>& tris, std::vector<std::array<int64_t, 2>>& edges)
  {
    edges.clear();
    for (const auto& t : tris)
      for (int i = 0; i < 3; ++i)
        edges.push_back({ std::min(t[size_t(i)], t[size_t((i + 1) % 3)]),
          std::max(t[size_t(i)], t[size_t((i + 1) % 3)]) });
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  }

  // The smallest wedge ratio (fan_wedge_ratio) over `edges` in the mesh after a tentative
  // change: the live faces holding each edge, less `gone` (faces removed or replaced), plus
  // those of `added` (vertex ids, labels `addedPairs`) holding it; points at at(id).
  template <class At>
  double wedge_ratio(const std::vector<std::array<int64_t, 2>>& edges,
    const std::vector<int64_t>& gone, const std::vector<std::array<int64_t, 3>>& added,
    const std::vector<std::pair<int32_t, int32_t>>& addedPairs, const At& at)
  {
    double r = std::numeric_limits<double>::infinity();
    std::vector<FanFace>& fan = scratchFan;
    auto push = [&](const std::array<int64_t, 3>& t, const std::pair<int32_t, int32_t>& pr,
                  int64_t x, int64_t y)
    {
      const V3 p0 = at(t[0]), p1 = at(t[1]), p2 = at(t[2]);
      const V3 n = geom::cross(geom::sub(p1, p0), geom::sub(p2, p0));
      const int64_t apex = t[0] != x && t[0] != y ? t[0] : t[1] != x && t[1] != y ? t[1] : t[2];
      const V3 q = at(apex);
      fan.push_back({ { q[0], q[1], q[2] }, { n[0], n[1], n[2] }, pr.first, pr.second });
    };
    for (const auto& e : edges)
    {
      const int64_t x = e[0], y = e[1];
      fan.clear();
      for (int64_t f : vf[size_t(x)])
      {
        if (!faceAlive[size_t(f)] || std::find(gone.begin(), gone.end(), f) != gone.end())
          continue;
        const auto& t = faces[size_t(f)];
        if (t[0] == y || t[1] == y || t[2] == y)
          push(t, pairs[size_t(f)], x, y);
      }
      for (size_t k = 0; k < added.size(); ++k)
      {
        const auto& t = added[k];
        const bool hx = t[0] == x || t[1] == x || t[2] == x;
        const bool hy = t[0] == y || t[1] == y || t[2] == y;
        if (hx && hy)
          push(t, addedPairs[k], x, y);
      }
      const V3 a = at(x), b = at(y);
      r = std::min(r, fan_wedge_ratio(a.data(), b.data(), fan.data(), int(fan.size()), P.wedge));
      if (r == 0)
        break;
    }
    return r;
  }

  // Whether a change may be made as far as wedges go: the new smallest ratio over the edges of
  // the `added` faces is at least 1 or no worse than the old one over the edges of the faces
  // it replaces (`gone`).
  template <class At>
  bool wedges_allow(const std::vector<int64_t>& gone,
    const std::vector<std::array<int64_t, 3>>& added,
    const std::vector<std::pair<int32_t, int32_t>>& addedPairs, const At& at)
  {
    std::vector<std::array<int64_t, 2>>& edges = scratchEdges;
    edges_of(added, edges);
    const double after = wedge_ratio(edges, gone, added, addedPairs, at);
    if (after >= 1.0)
      return true;
    std::vector<std::array<int64_t, 3>>& old = scratchOld;
    old.clear();
    for (int64_t f : gone)
      old.push_back(faces[size_t(f)]);
    edges_of(old, edges);
    static const std::vector<int64_t> none;
    static const std::vector<std::array<int64_t, 3>> noFaces;
    static const std::vector<std::pair<int32_t, int32_t>> noPairs;
    const double before =
      wedge_ratio(edges, none, noFaces, noPairs, [&](int64_t w) { return pos[size_t(w)]; });
    return after >= before;
  }

  bool try_collapse(const Candidate& c);

  // ---- intersection grid ----------------------------------------------------------------
  void build_grid()
  {
    frame0 = grid = make_frame(2.0 * medianEdge);
    fill_grid();
  }

  // (Re)fills the intersection grid with the alive faces.
  void fill_grid()
  {
    cells.assign(grid.count(), {});
    faceRange.resize(faces.size());
    for (size_t f = 0; f < faces.size(); ++f)
      if (faceAlive[f])
        grid_insert(int64_t(f));
    gridFaces = aliveFaces;
  }

  // After collapses: a coarser intersection grid once the faces have halved.
  void maybe_regrid()
  {
    if (!P.prevent_intersections || 2 * aliveFaces >= gridFaces)
      return;
    grid = make_frame(
      frame0.h * std::sqrt(double(faces.size()) / double(std::max<int64_t>(aliveFaces, 1))));
    fill_grid();
  }

  // A frame around the current points with cells of size h (or larger: at most 8 M cells and
  // a few per face).
  Frame make_frame(double h) const;

  std::array<V3, 3> tri(int64_t f) const
  {
    const auto& t = faces[size_t(f)];
    return { pos[size_t(t[0])], pos[size_t(t[1])], pos[size_t(t[2])] };
  }

  // Face f with triangle t's bounding box, rounded outwards to floats.
  static GridEntry entry_of(int64_t f, const std::array<V3, 3>& t)
  {
    GridEntry e;
    e.f = f;
    for (int a = 0; a < 3; ++a)
    {
      const double lo = std::min({ t[0][size_t(a)], t[1][size_t(a)], t[2][size_t(a)] });
      const double hi = std::max({ t[0][size_t(a)], t[1][size_t(a)], t[2][size_t(a)] });
      e.lo[a] = float(lo);
      if (double(e.lo[a]) > lo)
        e.lo[a] = std::nextafter(e.lo[a], -std::numeric_limits<float>::infinity());
      e.hi[a] = float(hi);
      if (double(e.hi[a]) < hi)
        e.hi[a] = std::nextafter(e.hi[a], std::numeric_limits<float>::infinity());
    }
    return e;
  }

  void grid_insert(int64_t f)
  {
    const auto t = tri(f);
    const auto r = grid.range_of(t);
    faceRange[size_t(f)] = r;
    const GridEntry e = entry_of(f, t);
    for (int64_t z = r[4]; z <= r[5]; ++z)
      for (int64_t y = r[2]; y <= r[3]; ++y)
        for (int64_t x = r[0]; x <= r[1]; ++x)
          cells[grid.cell(x, y, z)].push_back(e);
  }

  // Whether one of the triangles `tris` (node ids `ids`) intersects a face of the grid other
  // than those in the `skipped` ranges of face ids (the faces the change replaces or that
  // share its nodes; marked as seen before the scan, so that it never loads their records).
  // The cells under the triangles' common bounding box are scanned once (the triangles of one
  // collapse, flip or move share a node and mostly the same cells), and each face met is
  // tested once against the triangles whose box it meets.
  template <class... Skipped>
  bool grid_hits(const std::vector<std::array<V3, 3>>& tris,
    const std::vector<std::array<int64_t, 3>>& ids, const Skipped&... skipped)
  {
    if (tris.empty())
      return false;
    if (++curStamp == 0)
    {
      std::fill(stamp.begin(), stamp.end(), 0);
      curStamp = 1;
    }
    auto mark = [&](const auto& faceIds)
    {
      for (int64_t f : faceIds)
        stamp[size_t(f)] = curStamp;
    };
    (mark(skipped), ...);
    const size_t n = tris.size();
    boxScratch.resize(n);
    double all[6] = { 1e300, -1e300, 1e300, -1e300, 1e300, -1e300 };
    for (size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a)
      {
        const auto& t = tris[i];
        boxScratch[i][size_t(2 * a)] =
          std::min({ t[0][size_t(a)], t[1][size_t(a)], t[2][size_t(a)] });
        boxScratch[i][size_t(2 * a + 1)] =
          std::max({ t[0][size_t(a)], t[1][size_t(a)], t[2][size_t(a)] });
        all[2 * a] = std::min(all[2 * a], boxScratch[i][size_t(2 * a)]);
        all[2 * a + 1] = std::max(all[2 * a + 1], boxScratch[i][size_t(2 * a + 1)]);
      }
    auto apart = [](const GridEntry& e, const double* b)
    {
      // Boxes apart: pair_intersects would say no.
      return double(e.hi[0]) < b[0] || double(e.lo[0]) > b[1] || double(e.hi[1]) < b[2] ||
             double(e.lo[1]) > b[3] || double(e.hi[2]) < b[4] || double(e.lo[2]) > b[5];
    };
    const auto r = grid.range_of(
      { V3{ all[0], all[2], all[4] }, V3{ all[1], all[3], all[5] }, V3{ all[0], all[2], all[4] } });
    for (int64_t z = r[4]; z <= r[5]; ++z)
      for (int64_t y = r[2]; y <= r[3]; ++y)
        for (int64_t x = r[0]; x <= r[1]; ++x)
          for (const GridEntry& e : cells[grid.cell(x, y, z)])
          {
            if (apart(e, all))
              continue;
            // An entry whose box meets the union of the new faces' boxes but none of them
            // cannot intersect: decided from the entry alone, before loading the face.
            bool near = false;
            for (size_t i = 0; i < n && !near; ++i)
              near = !apart(e, boxScratch[i].data());
            if (!near)
              continue;
            const int64_t g = e.f;
            if (stamp[size_t(g)] == curStamp)
              continue;
            stamp[size_t(g)] = curStamp;
            const auto tg = tri(g);
            for (size_t i = 0; i < n; ++i)
              if (!apart(e, boxScratch[i].data()) &&
                  pair_intersects(tris[i], ids[i], tg, faces[size_t(g)]))
                return true;
          }
    return false;
  }

  void grid_remove(int64_t f)
  {
    if (!P.prevent_intersections)
      return;
    const auto r = faceRange[size_t(f)];
    for (int64_t z = r[4]; z <= r[5]; ++z)
      for (int64_t y = r[2]; y <= r[3]; ++y)
        for (int64_t x = r[0]; x <= r[1]; ++x)
        {
          auto& c = cells[grid.cell(x, y, z)];
          c.erase(std::remove_if(c.begin(), c.end(), [f](const GridEntry& e) { return e.f == f; }),
            c.end());
        }
  }

  // Face f moved: its entry is rewritten in the cells of both its old and its new range,
  // dropped from the cells it left and added to those it reached (the order of a cell's
  // entries does not matter: grid_hits answers whether any face intersects).
  void grid_update(int64_t f);

  bool intersects(const std::vector<std::array<V3, 3>>& tris,
    const std::vector<std::array<int64_t, 3>>& ids, int64_t u, int64_t v)
  {
    // New faces against each other (they all share v).
    for (size_t i = 0; i < tris.size(); ++i)
      for (size_t j = i + 1; j < tris.size(); ++j)
        if (pair_intersects(tris[i], ids[i], tris[j], ids[j]))
          return true;
    // Against every other face near them, except those replaced or removed by this collapse
    // or among the new faces.
    return grid_hits(tris, ids, vf[size_t(u)], vf[size_t(v)]);
  }

  static bool pair_intersects(const std::array<V3, 3>& ta, const std::array<int64_t, 3>& ia,
    const std::array<V3, 3>& tb, const std::array<int64_t, 3>& ib);
};
// Wall seconds by phase of decimate() (DecimateReport's seconds_*).
struct PassTimes
{
  double setup = 0, collapse = 0, cleanup = 0, check = 0;
};

// Per vertex the vertices of its faces (itself included, with repeats): the neighbourhood held
// where a result must be undone locally.
std::vector<std::vector<int64_t>> vertex_rings(const SurfaceMesh& m);

// The clean-up after the collapses: flips, small angles, relaxation.
void clean_up(Decimator& d, const DecimateParams& p, DecimateReport& r);

// The finishing clean-up (finish_angle).
void finish(Decimator& d, const DecimateParams& p, DecimateReport& r);

// The blocks decimate() uses (DecimateParams::blocks; 0 resolved by the face count).
int block_count(const SurfaceMesh& s, const DecimateParams& p);
int cut_axis(const SurfaceMesh& s, const std::array<double, 3>& spacing);

// Decimation in blocks (decimate_blocks.cxx): `src` gets the output points' input ids.
SurfaceMesh decimate_in_blocks(const SurfaceMesh& s, const DecimateParams& q, int blocks,
  int64_t target, const WholeInput& whole, DecimateReport& r, std::vector<int64_t>& src,
  PassTimes& times, const ProgressRange& prog);
} // namespace decimate_detail
} // namespace biomesh

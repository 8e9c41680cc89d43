#include "tet_refine.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <unordered_map>

#include "errors.h"
#include "memory_budget.h"

namespace biomesh
{
namespace
{
using Edge = std::pair<int64_t, int64_t>;

struct Refiner
{
  std::vector<double> P;
  std::vector<std::array<int64_t, 4>> T;
  std::vector<int32_t> M;
  std::vector<int64_t> par;
  std::vector<uint8_t> alive, flag;
  std::vector<double> target; // squared longest-edge goal of flagged tets (halving mode)
  struct EdgeHash
  {
    size_t operator()(const Edge& e) const
    {
      return size_t(
        uint64_t(e.first) * 0x9E3779B97F4A7C15ull ^ (uint64_t(e.second) + 0x632BE59BD9B4E019ull));
    }
  };
  // The tets around each edge (a small vector: 4-8 tets on average).
  std::unordered_map<Edge, std::vector<int64_t>, EdgeHash> edgeTets;
  int64_t bisections = 0;

  static Edge key(int64_t a, int64_t b) { return { std::min(a, b), std::max(a, b) }; }

  double len2(const Edge& e) const
  {
    double s = 0;
    for (int k = 0; k < 3; ++k)
    {
      const double d = P[size_t(3 * e.first + k)] - P[size_t(3 * e.second + k)];
      s += d * d;
    }
    return s;
  }
  // Strict total order: longer first, ties by node ids.
  bool longer(const Edge& a, const Edge& b) const
  {
    const double la = len2(a), lb = len2(b);
    if (la != lb)
      return la > lb;
    return a < b;
  }
  Edge longest_edge(int64_t t) const
  {
    const auto& v = T[size_t(t)];
    Edge best = key(v[0], v[1]);
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
      {
        const Edge e = key(v[size_t(i)], v[size_t(j)]);
        if (longer(e, best))
          best = e;
      }
    return best;
  }
  void add_tet(
    const std::array<int64_t, 4>& v, int32_t m, uint8_t f, int64_t parent, double goal = 0)
  {
    const int64_t t = int64_t(T.size());
    T.push_back(v);
    M.push_back(m);
    par.push_back(parent);
    alive.push_back(1);
    flag.push_back(f);
    target.push_back(goal);
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        edgeTets[key(v[size_t(i)], v[size_t(j)])].push_back(t);
  }
  void remove_tet(int64_t t)
  {
    alive[size_t(t)] = 0;
    const auto& v = T[size_t(t)];
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
      {
        auto it = edgeTets.find(key(v[size_t(i)], v[size_t(j)]));
        auto& l = it->second;
        l.erase(std::remove(l.begin(), l.end(), t), l.end());
        if (l.empty())
          edgeTets.erase(it);
      }
  }
  // Bisects edge e after making it the longest edge of every tet around it (LEPP).
  void bisect(const Edge& e)
  {
    for (;;)
    {
      auto it = edgeTets.find(e);
      if (it == edgeTets.end())
        return; // already split by a recursive call
      bool ready = true;
      const std::vector<int64_t> around = it->second;
      for (int64_t t : around)
      {
        const Edge le = longest_edge(t);
        if (le != e)
        {
          bisect(le); // strictly longer: the recursion ends
          ready = false;
          break;
        }
      }
      if (ready)
        break;
    }
    const std::vector<int64_t> around = edgeTets.at(e);
    const int64_t m = int64_t(P.size() / 3);
    for (int k = 0; k < 3; ++k)
      P.push_back(0.5 * (P[size_t(3 * e.first + k)] + P[size_t(3 * e.second + k)]));
    for (int64_t t : around)
    {
      const std::array<int64_t, 4> v = T[size_t(t)];
      const int32_t mat = M[size_t(t)];
      const uint8_t f = flag[size_t(t)];
      const double goal = target[size_t(t)];
      const int64_t pa = par[size_t(t)];
      remove_tet(t);
      std::array<int64_t, 4> c1 = v, c2 = v;
      for (int i = 0; i < 4; ++i)
      {
        if (v[size_t(i)] == e.first)
          c1[size_t(i)] = m; // replacing a node by a point of its edge keeps the orientation
        if (v[size_t(i)] == e.second)
          c2[size_t(i)] = m;
      }
      add_tet(c1, mat, f, pa, goal);
      add_tet(c2, mat, f, pa, goal);
    }
    ++bisections;
  }
};
} // namespace

void validate_refine_input(const VolumeMesh& m, int vertsPerCell, const char* wrongType, int levels,
  int maxLevels, size_t marks, const std::vector<std::array<double, 4>>& spheres)
{
  if (m.verts_per_cell != vertsPerCell)
    throw InvalidInputError(wrongType);
  validate_cells(m, true);
  validate_distinct_nodes(m);
  if (m.cell_count() == 0)
    throw InvalidInputError("the mesh has no cells");
  if (levels < 0 || levels > maxLevels)
    throw InvalidInputError("refinement levels must be between 0 and " + std::to_string(maxLevels));
  if (marks != 0 && marks != size_t(m.cell_count()))
    throw InvalidInputError("the refinement marks need one value per cell");
  for (const auto& s : spheres)
    if (!(s[3] > 0) || !std::isfinite(s[0] + s[1] + s[2] + s[3]))
      throw InvalidInputError("a refinement sphere needs a finite centre and a positive radius");
  for (double x : m.points)
    if (!std::isfinite(x))
      throw InvalidInputError("the mesh has non-finite points");
}

std::string describe_empty_marks(const VolumeMesh& m,
  const std::vector<std::array<double, 4>>& spheres, const std::vector<int32_t>& materials)
{
  double lo[3] = { HUGE_VAL, HUGE_VAL, HUGE_VAL }, hi[3] = { -HUGE_VAL, -HUGE_VAL, -HUGE_VAL };
  for (size_t i = 0; i + 2 < m.points.size(); i += 3)
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], m.points[i + size_t(k)]);
      hi[k] = std::max(hi[k], m.points[i + size_t(k)]);
    }
  std::vector<int32_t> labels(m.material);
  std::sort(labels.begin(), labels.end());
  labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
  auto num = [](double x)
  {
    char b[32];
    std::snprintf(b, sizeof b, "%g", x);
    return std::string(b);
  };
  std::string r;
  if (!spheres.empty())
  {
    r += "the sphere(s)";
    for (const auto& s : spheres)
      r += " (" + num(s[0]) + ", " + num(s[1]) + ", " + num(s[2]) + ") r " + num(s[3]);
    r += " contain no node or cell centre of the mesh, whose bounds are (" + num(lo[0]) + ", " +
         num(lo[1]) + ", " + num(lo[2]) + ") - (" + num(hi[0]) + ", " + num(hi[1]) + ", " +
         num(hi[2]) + ")";
  }
  if (!materials.empty())
  {
    r += r.empty() ? "" : "; ";
    r += "the mesh has materials";
    for (size_t i = 0; i < labels.size() && i < 20; ++i)
      r += " " + std::to_string(labels[i]);
    r += ", not the ones asked for";
  }
  if (r.empty())
    r = "the cell marks are all zero";
  return r;
}

VolumeMesh refine_tets(const VolumeMesh& mesh, const TetRefineParams& p, TetRefineReport* report,
  const ProgressFn& progress, std::vector<int64_t>* parent)
{
  p.validate();
  validate_refine_input(mesh, 4,
    "tet refinement needs tetrahedra (use BioMesh Refine Hex for hexahedra)", p.levels, 8,
    p.marked.size(), p.near);
  if (p.bisections_per_level < 0 || p.bisections_per_level > 3)
    throw InvalidInputError("bisections per level must be 0 (halve the longest edge), 1, 2 or 3");
  const ProgressRange prog(progress);
  Refiner R;
  R.P = mesh.points;
  R.edgeTets.reserve(size_t(mesh.cell_count()) * 2);
  const int64_t nc = mesh.cell_count();
  int64_t marked = 0;
  for (int64_t c = 0; c < nc; ++c)
  {
    const int64_t* q = mesh.cells.data() + 4 * c;
    bool mark = !p.marked.empty() && p.marked[size_t(c)];
    mark |= std::find(p.materials.begin(), p.materials.end(), mesh.material[size_t(c)]) !=
            p.materials.end();
    for (const auto& s : p.near)
    {
      if (mark)
        break;
      double cen[3] = { 0, 0, 0 };
      for (int i = 0; i < 4 && !mark; ++i)
      {
        double d2 = 0;
        for (int k = 0; k < 3; ++k)
        {
          const double x = mesh.points[size_t(3 * q[i] + k)];
          cen[k] += 0.25 * x;
          d2 += (x - s[size_t(k)]) * (x - s[size_t(k)]);
        }
        mark = d2 <= s[3] * s[3];
      }
      double d2 = 0;
      for (int k = 0; k < 3; ++k)
        d2 += (cen[k] - s[size_t(k)]) * (cen[k] - s[size_t(k)]);
      mark |= d2 <= s[3] * s[3];
    }
    marked += mark;
    R.add_tet({ q[0], q[1], q[2], q[3] }, mesh.material[size_t(c)], mark ? 1 : 0, c);
  }
  if (marked == 0 && p.levels > 0 && (!p.near.empty() || !p.materials.empty() || !p.marked.empty()))
    throw InvalidInputError(
      "no tet is marked for refinement: " + describe_empty_marks(mesh, p.near, p.materials));
  // 8x the cells of the marked region per level, plus propagation: ~200 bytes per new tet.
  check_memory(
    "refining " + std::to_string(marked) + " tets " + std::to_string(p.levels) + " levels",
    200.0 * (double(nc) +
              double(marked) *
                std::pow(p.bisections_per_level > 0 ? std::pow(2.0, p.bisections_per_level) : 12.0,
                  p.levels) *
                1.5));
  if (p.bisections_per_level > 0)
  {
    const int rounds = p.bisections_per_level * p.levels;
    for (int r = 0; r < rounds; ++r)
    {
      // The tets flagged now (their children inherit the flag and wait for the next round).
      std::vector<int64_t> todo;
      for (int64_t t = 0; t < int64_t(R.T.size()); ++t)
        if (R.alive[size_t(t)] && R.flag[size_t(t)])
          todo.push_back(t);
      // Each tet flagged at the start of the round is bisected once across its longest edge,
      // unless propagation split it already (its flagged children wait for the next round).
      for (int64_t t : todo)
        if (R.alive[size_t(t)])
          R.bisect(R.longest_edge(t));
      prog(double(r + 1) / double(std::max(rounds, 1)));
    }
  }
  else
  {
    // Halving: each level, every flagged tet's descendants are bisected until their longest
    // edge is at most half the tet's longest edge at the start of the level.
    for (int level = 0; level < p.levels; ++level)
    {
      for (int64_t t = 0; t < int64_t(R.T.size()); ++t)
        if (R.alive[size_t(t)] && R.flag[size_t(t)])
          R.target[size_t(t)] = 0.25 * R.len2(R.longest_edge(t));
      for (int round = 0; round < 64; ++round)
      {
        std::vector<int64_t> todo;
        for (int64_t t = 0; t < int64_t(R.T.size()); ++t)
          if (R.alive[size_t(t)] && R.flag[size_t(t)] &&
              R.len2(R.longest_edge(t)) > R.target[size_t(t)] * (1 + 1e-12))
            todo.push_back(t);
        if (todo.empty())
          break;
        // A round at most doubles the flagged tets (plus their neighbours): stay in the budget.
        check_memory(
          "tet refinement round", 200.0 * (double(R.T.size()) + 4.0 * double(todo.size())));
        for (int64_t t : todo)
          if (R.alive[size_t(t)])
            R.bisect(R.longest_edge(t));
      }
      prog(double(level + 1) / double(std::max(p.levels, 1)));
    }
  }
  VolumeMesh out;
  out.verts_per_cell = 4;
  out.points = R.P;
  if (parent)
    parent->clear();
  for (int64_t t = 0; t < int64_t(R.T.size()); ++t)
    if (R.alive[size_t(t)])
    {
      if (parent)
        parent->push_back(R.par[size_t(t)]);
      out.cells.insert(out.cells.end(), R.T[size_t(t)].begin(), R.T[size_t(t)].end());
      out.material.push_back(R.M[size_t(t)]);
    }
  if (report)
  {
    report->cells_in = nc;
    report->cells_out = out.cell_count();
    report->points_out = out.point_count();
    report->marked = marked;
    report->bisections = R.bisections;
  }
  return out;
}
} // namespace biomesh
